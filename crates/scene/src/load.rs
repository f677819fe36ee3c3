//! One way in: a scene named on a command line, in a suite or in a test becomes a [`Scene`].
//!
//! [`load`] accepts, in this order:
//! - a built-in name ([`builtin::NAMES`]), or `basic:SEED` (the basic scene with its obstacles
//!   drawn from another seed);
//! - `generated:SEED` or `generated:SEED:ROOMS` — a generated office plan
//!   ([`generate::DEFAULT_ROOMS`] rooms by default);
//! - `map.yaml` / `map.yml` — a ROS map;
//! - `plan.json` — a HouseExpo plan;
//! - `image.png@0.05` / `image.pgm@0.05` — a bare image at 0.05 m per pixel (a bare image
//!   without `@RES` is refused with a message asking for one: a resolution cannot be guessed);
//! - any other path — a scene file in the TOML format ([`format`](mod@format)).
//!
//! Every answer is validated for the given robot radius, so what this returns can be explored.

use crate::builtin;
use crate::error::SceneError;
use crate::format;
use crate::import::{self, ImportOptions, MapFormat, generate};
use crate::scene::Scene;
use std::path::Path;

/// Loads a scene by built-in name, `generated:…` spec, map file or scene file (see the module
/// docs), validated for a robot of `robot_radius_m`.
pub fn load(name_or_path: &str, robot_radius_m: f64) -> Result<Scene, SceneError> {
    if let Some(scene) = builtin::by_name(name_or_path) {
        return scene.validated(name_or_path, robot_radius_m);
    }
    if let Some(result) = load_import(name_or_path, robot_radius_m) {
        return result;
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        let names: Vec<&str> = builtin::NAMES.to_vec();
        return Err(SceneError::new(
            name_or_path,
            "scene",
            format!(
                "no such file, and not a built-in scene (built-ins: {})",
                names.join(", ")
            ),
        ));
    }
    format::load_file(path, robot_radius_m)
}

/// Loads `spec` if it names something the importers read: `None` when it is neither a map file
/// nor `generated:…`, so [`load`] can try a scene file.
fn load_import(spec: &str, robot_radius_m: f64) -> Option<Result<Scene, SceneError>> {
    if let Some(rest) = spec.strip_prefix("generated:") {
        return Some(generate::by_spec(rest, spec).and_then(|s| s.validated(spec, robot_radius_m)));
    }
    let mut opts = ImportOptions::new(robot_radius_m);
    let mut path = Path::new(spec);
    if let Some((before, after)) = spec.rsplit_once('@')
        && MapFormat::of(Path::new(before)) == Some(MapFormat::RawImage)
    {
        match after.parse::<f64>() {
            Ok(r) => opts.resolution_m = Some(r),
            Err(_) => {
                return Some(Err(SceneError::new(
                    before,
                    "resolution",
                    format!("`@{after}` is not a number of metres per pixel"),
                )));
            }
        }
        path = Path::new(before);
    }
    MapFormat::of(path)?;
    Some(import::import_path(path, &opts).map(|i| i.scene))
}
