//! Entry points shared by the fuzz targets (`fuzz/` at the repository root, run with
//! `cargo +nightly fuzz run TARGET`) and the corpus replay test (`crates/sim/tests/fuzz_corpus.rs`,
//! run by `cargo test`; it sits in the simulator crate because it replays the explorer's world-map
//! target too), so that CI replays every kept input through exactly the code the fuzzer
//! exercised, without a nightly toolchain.
//!
//! Each function takes arbitrary bytes, feeds them to one reader of user files, and **panics
//! only when an invariant is broken**: a rejection (`Err`) is the expected answer to garbage,
//! but a scene that is accepted must be one the rest of Vantage can use — a simple region of
//! three or more finite points, walls of finite points without zero-length pieces, a start
//! inside the region at least the robot's radius from every wall, and (for the scene format)
//! a TOML export that loads back.
//!
//! | function | reads | input layout |
//! |---|---|---|
//! | [`scene_toml`] | the scene format ([`crate::format::parse_str`]) | the TOML text |
//! | [`ros_map`] | ROS map YAML + image ([`crate::import::ros`]) | YAML text, a NUL byte, the image bytes |
//! | [`houseexpo`] | HouseExpo JSON ([`crate::import::houseexpo::parse_str`]) | the JSON text |
//! | [`raw_image`] | a bare PGM/PNG with a resolution | one byte choosing the resolution ([`RAW_RESOLUTIONS_M`]), the image bytes |

use crate::format;
use crate::import::raster::{self, RasterOptions};
use crate::import::{ImportOptions, houseexpo as hx, ros};
use crate::scene::Scene;
use crate::validate::validate;
use std::path::{Path, PathBuf};

/// The robot radius every entry point uses, metres (the default robot's).
pub const ROBOT_RADIUS_M: f64 = 0.25;

/// Resolutions a raw-image input may select with its first byte (modulo the length): sensible
/// ones and hostile ones (zero, negative, non-finite, absurdly small and large).
pub const RAW_RESOLUTIONS_M: [f64; 10] = [
    0.05,
    0.025,
    0.1,
    1.0,
    0.0,
    -0.05,
    f64::NAN,
    f64::INFINITY,
    1e-9,
    1e300,
];

/// Largest image, in pixels, the raster entry points convert (a 4 KiB PNG can inflate to
/// millions of pixels; converting those is slow, not wrong, and would only make the fuzzer
/// report timeouts).
pub const MAX_FUZZ_PIXELS: usize = 1 << 20;

/// Fuzzes the scene TOML parser: any text; an accepted scene must satisfy the scene
/// invariants and survive an export/re-import round trip.
pub fn scene_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(scene) = format::parse_str(text, "fuzz.toml", "fuzz", ROBOT_RADIUS_M) {
        check_scene(&scene, "scene_toml");
        let exported = format::to_toml(&scene);
        if let Err(e) = format::parse_str(&exported, "export", "fuzz", ROBOT_RADIUS_M) {
            panic!(
                "scene_toml: an accepted scene does not load back after export: {e}\n{exported}"
            );
        }
    }
}

/// Fuzzes the ROS map reader: YAML text, a NUL byte, then the image bytes (PGM or PNG).
pub fn ros_map(data: &[u8]) {
    let split = data.iter().position(|&b| b == 0).unwrap_or(data.len());
    let Ok(text) = std::str::from_utf8(&data[..split]) else {
        return;
    };
    let image = data.get(split + 1..).unwrap_or(&[]);
    let Ok(params) = ros::parse_yaml(text, "fuzz.yaml", Path::new("")) else {
        return;
    };
    assert!(
        params.resolution_m.is_finite() && params.resolution_m > 0.0,
        "ros_map: accepted resolution {}",
        params.resolution_m
    );
    assert!(
        (0.0..=1.0).contains(&params.free_thresh)
            && (0.0..=1.0).contains(&params.occupied_thresh)
            && params.free_thresh <= params.occupied_thresh,
        "ros_map: accepted thresholds {} / {}",
        params.free_thresh,
        params.occupied_thresh
    );
    assert!(
        params.origin.is_finite(),
        "ros_map: accepted a non-finite origin"
    );
    grid_to_checked_scene(image, &params, "ros_map");
}

/// Fuzzes the HouseExpo reader: any text.
pub fn houseexpo(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let opts = ImportOptions::new(ROBOT_RADIUS_M);
    if let Ok(scene) = hx::parse_str(text, "fuzz.json", "fuzz", &opts) {
        check_scene(&scene, "houseexpo");
    }
}

/// Fuzzes the bare-image reader: the first byte picks a resolution from
/// [`RAW_RESOLUTIONS_M`], the rest is the image.
pub fn raw_image(data: &[u8]) {
    let Some((&pick, image)) = data.split_first() else {
        return;
    };
    let resolution_m = RAW_RESOLUTIONS_M[usize::from(pick) % RAW_RESOLUTIONS_M.len()];
    if raster::check_resolution("fuzz.pgm", "resolution", resolution_m).is_err() {
        return;
    }
    let params = ros::MapYaml::defaults_for_image(PathBuf::from("fuzz.pgm"), resolution_m);
    grid_to_checked_scene(image, &params, "raw_image");
}

fn grid_to_checked_scene(image: &[u8], params: &ros::MapYaml, what: &str) {
    let Ok(grid) = ros::decode_grid(image, params, "fuzz") else {
        return;
    };
    assert_eq!(
        grid.cells.len(),
        grid.width * grid.height,
        "{what}: grid size"
    );
    if grid.cells.len() > MAX_FUZZ_PIXELS {
        return;
    }
    let opts = RasterOptions::new(ROBOT_RADIUS_M);
    if let Ok((scene, report)) = raster::grid_to_scene(&grid, "fuzz", "", "fuzz", &opts) {
        check_scene(&scene, what);
        assert!(
            report.chosen_cells <= grid.cells.len(),
            "{what}: report {report:?}"
        );
    }
}

/// Panics unless `scene` satisfies what every accepted scene promises (see the module docs).
pub fn check_scene(scene: &Scene, what: &str) {
    let finite = |p: &vantage_geometry::Vec2| p.is_finite();
    assert!(
        scene.region.len() >= 3,
        "{what}: region of {} points",
        scene.region.len()
    );
    assert!(scene.region.iter().all(finite), "{what}: non-finite region");
    assert!(
        scene.region_area_m2() > 0.0 && scene.region_area_m2().is_finite(),
        "{what}: region area {}",
        scene.region_area_m2()
    );
    for (i, w) in scene.walls.iter().enumerate() {
        assert!(
            w.points.len() >= 2,
            "{what}: wall {i} has {} points",
            w.points.len()
        );
        assert!(w.points.iter().all(finite), "{what}: wall {i} not finite");
    }
    for s in scene.segments() {
        assert!(
            s.segment.length() > 0.0,
            "{what}: zero-length segment in wall {}",
            s.wall
        );
    }
    assert!(scene.start.is_finite(), "{what}: start {:?}", scene.start);
    assert!(
        scene.in_region(scene.start.position),
        "{what}: start outside the region"
    );
    let clearance = scene.clearance(scene.start.position);
    assert!(
        clearance >= ROBOT_RADIUS_M,
        "{what}: start {clearance} m from a wall"
    );
    assert!(
        validate(scene, what, ROBOT_RADIUS_M).is_ok(),
        "{what}: accepted scene fails validation"
    );
}

/// A fuzz entry point: arbitrary bytes in, a panic only on a broken invariant.
pub type Target = fn(&[u8]);

/// The fuzz targets of this crate by name, for the corpus replay test.
pub const TARGETS: [(&str, Target); 4] = [
    ("scene_toml", scene_toml),
    ("ros_map", ros_map),
    ("houseexpo", houseexpo),
    ("raw_image", raw_image),
];
