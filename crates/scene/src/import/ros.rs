//! ROS `map_server` / nav2 maps: a YAML file and its PGM or PNG image.
//!
//! ```yaml
//! image: office.pgm          # relative to the YAML file
//! mode: trinary              # optional: trinary (default), scale or raw
//! resolution: 0.05           # metres per pixel
//! origin: [-10.0, -10.0, 0.0]  # pose of the lower-left pixel: x, y (m), yaw (rad)
//! negate: 0                  # 0/1 or false/true
//! occupied_thresh: 0.65
//! free_thresh: 0.196
//! ```
//!
//! Pixels are read as nav2's `map_io` reads them. The shade `s ∈ [0, 1]` is the mean of the
//! pixel's colour channels (in trinary mode the alpha channel joins the mean when the image has
//! one); the occupancy is `p = 1 − s` (`p = s` when `negate`), i.e. `p = (255 − v)/255` for an
//! 8-bit grey value `v`. Then:
//!
//! | mode | occupied | free | otherwise |
//! |---|---|---|---|
//! | trinary | `p > occupied_thresh` | `p < free_thresh` | unknown |
//! | scale | same, and any pixel that is not fully opaque is unknown | same | unknown (nav2 keeps a percentage; a scene has no "partly occupied", so it is opaque and not traversable) |
//! | raw | the grey value `v` is the occupancy percent (0–100; anything above is unknown); thresholds applied to `v/100` | | unknown |
//!
//! Image row 0 is the top of the map; the origin is the lower-left corner of the lower-left
//! pixel. The rest — components, walls, region, start — is [`super::raster`].
//!
//! An image without YAML ([`load_raw_image`]) needs its resolution from the user; it is read in
//! trinary mode with the thresholds `map_saver` writes (occupied 0.65, free 0.196, no negate)
//! and origin (0, 0, 0).

use super::options::{ImportOptions, file_stem};
use super::raster::{self, Cell, OccupancyGrid, RasterReport};
use crate::error::SceneError;
use crate::scene::Scene;
use std::path::{Path, PathBuf};
use vantage_geometry::Pose;
use yaml_rust2::{Yaml, YamlLoader};

/// How pixel values become occupancy (nav2's `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapMode {
    /// Occupied, free or unknown by the two thresholds.
    Trinary,
    /// Like trinary, and translucent pixels are unknown.
    Scale,
    /// The grey value is the occupancy percent.
    Raw,
}

/// The contents of a map YAML file.
#[derive(Debug, Clone, PartialEq)]
pub struct MapYaml {
    /// The image, resolved against the YAML file's folder.
    pub image: PathBuf,
    /// How pixel values are read.
    pub mode: MapMode,
    /// Metres per pixel.
    pub resolution_m: f64,
    /// Pose of the lower-left pixel (x, y in metres, yaw in radians).
    pub origin: Pose,
    /// White is occupied instead of free.
    pub negate: bool,
    /// Occupancy above which a cell is occupied.
    pub occupied_thresh: f64,
    /// Occupancy below which a cell is free.
    pub free_thresh: f64,
}

impl MapYaml {
    /// The parameters `map_saver` writes, for an image that came without YAML.
    pub fn defaults_for_image(image: PathBuf, resolution_m: f64) -> Self {
        Self {
            image,
            mode: MapMode::Trinary,
            resolution_m,
            origin: Pose::new(0.0, 0.0, 0.0),
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
        }
    }
}

/// Parses map YAML text; `source` names the file in errors, `base_dir` resolves `image`.
pub fn parse_yaml(text: &str, source: &str, base_dir: &Path) -> Result<MapYaml, SceneError> {
    let err = |field: &str, reason: String| SceneError::new(source, field, reason);
    let docs =
        YamlLoader::load_from_str(text).map_err(|e| err("file", format!("not valid YAML: {e}")))?;
    let doc = match docs.first() {
        Some(d @ Yaml::Hash(_)) => d,
        Some(_) => return Err(err("file", "expected a mapping of keys to values".into())),
        None => return Err(err("file", "empty file: expected the map's keys".into())),
    };
    let get = |key: &str| -> Result<&Yaml, SceneError> {
        match &doc[key] {
            Yaml::BadValue => Err(err(key, "missing".into())),
            v => Ok(v),
        }
    };
    let image = match get("image")? {
        Yaml::String(s) if !s.trim().is_empty() => base_dir.join(s.trim()),
        other => {
            return Err(err(
                "image",
                format!("must be a file name, got {}", describe(other)),
            ));
        }
    };
    let mode = match &doc["mode"] {
        Yaml::BadValue => MapMode::Trinary,
        Yaml::String(s) => match s.as_str() {
            "trinary" => MapMode::Trinary,
            "scale" => MapMode::Scale,
            "raw" => MapMode::Raw,
            other => {
                return Err(err(
                    "mode",
                    format!("must be trinary, scale or raw, got {other:?}"),
                ));
            }
        },
        other => {
            return Err(err(
                "mode",
                format!("must be trinary, scale or raw, got {}", describe(other)),
            ));
        }
    };
    let resolution_m = number(source, "resolution", get("resolution")?)?;
    raster::check_resolution(source, "resolution", resolution_m)?;
    let origin = match get("origin")? {
        Yaml::Array(items) if items.len() == 3 => {
            let mut v = [0.0; 3];
            for (i, item) in items.iter().enumerate() {
                v[i] = number(source, &format!("origin[{i}]"), item)?;
                if !v[i].is_finite() {
                    return Err(err(
                        &format!("origin[{i}]"),
                        format!("must be a finite number, got {}", v[i]),
                    ));
                }
            }
            Pose::new(v[0], v[1], v[2])
        }
        other => {
            return Err(err(
                "origin",
                format!(
                    "must be [x, y, yaw] (three numbers), got {}",
                    describe(other)
                ),
            ));
        }
    };
    let negate = match get("negate")? {
        Yaml::Integer(0) | Yaml::Boolean(false) => false,
        Yaml::Integer(1) | Yaml::Boolean(true) => true,
        other => {
            return Err(err(
                "negate",
                format!("must be 0, 1, false or true, got {}", describe(other)),
            ));
        }
    };
    let occupied_thresh = threshold(source, "occupied_thresh", get("occupied_thresh")?)?;
    let free_thresh = threshold(source, "free_thresh", get("free_thresh")?)?;
    if free_thresh > occupied_thresh {
        return Err(err(
            "free_thresh",
            format!(
                "{free_thresh} is above occupied_thresh {occupied_thresh}: a cell cannot be both"
            ),
        ));
    }
    Ok(MapYaml {
        image,
        mode,
        resolution_m,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
    })
}

fn describe(v: &Yaml) -> String {
    match v {
        Yaml::Real(s) => s.clone(),
        Yaml::Integer(i) => i.to_string(),
        Yaml::String(s) => format!("{s:?}"),
        Yaml::Boolean(b) => b.to_string(),
        Yaml::Array(a) => format!("a list of {}", a.len()),
        Yaml::Hash(_) => "a mapping".into(),
        Yaml::Null => "nothing".into(),
        _ => "an unreadable value".into(),
    }
}

fn number(source: &str, field: &str, v: &Yaml) -> Result<f64, SceneError> {
    let parsed = match v {
        Yaml::Integer(i) => Some(*i as f64),
        Yaml::Real(s) => parse_yaml_float(s),
        _ => None,
    };
    parsed.ok_or_else(|| {
        SceneError::new(
            source,
            field,
            format!("must be a number, got {}", describe(v)),
        )
    })
}

fn parse_yaml_float(s: &str) -> Option<f64> {
    match s.trim_start_matches('+') {
        ".nan" | ".NaN" | ".NAN" => Some(f64::NAN),
        ".inf" | ".Inf" | ".INF" => Some(f64::INFINITY),
        "-.inf" | "-.Inf" | "-.INF" => Some(f64::NEG_INFINITY),
        t => t.parse().ok(),
    }
}

fn threshold(source: &str, field: &str, v: &Yaml) -> Result<f64, SceneError> {
    let t = number(source, field, v)?;
    if (0.0..=1.0).contains(&t) {
        Ok(t)
    } else {
        Err(SceneError::new(
            source,
            field,
            format!("must be a number from 0 to 1, got {t}"),
        ))
    }
}

/// Classifies one pixel. `shade` is the mean of the colour channels in `[0, 1]` (alpha
/// included in trinary mode when the image has one, as nav2 does), `opaque` whether its alpha
/// is full.
pub fn classify(shade: f64, opaque: bool, params: &MapYaml) -> Cell {
    let p = match params.mode {
        MapMode::Raw => {
            let percent = (shade * 255.0).round();
            if percent > 100.0 {
                return Cell::Unknown;
            }
            percent / 100.0
        }
        _ => {
            if params.negate {
                shade
            } else {
                1.0 - shade
            }
        }
    };
    if params.mode == MapMode::Scale && !opaque {
        Cell::Unknown
    } else if p > params.occupied_thresh {
        Cell::Occupied
    } else if p < params.free_thresh {
        Cell::Free
    } else {
        Cell::Unknown
    }
}

/// Reads the image named by `params` into a grid; `source` names the YAML in errors.
pub fn read_grid(params: &MapYaml, source: &str) -> Result<OccupancyGrid, SceneError> {
    let path = &params.image;
    let err = |reason: String| SceneError::new(source, "image", reason);
    if !path.is_file() {
        return Err(err(format!("{} not found", path.display())));
    }
    let bytes =
        std::fs::read(path).map_err(|e| err(format!("cannot read {}: {e}", path.display())))?;
    decode_grid(&bytes, params, source)
}

/// Decodes image bytes (PGM or PNG, format guessed from the content) into a grid with the
/// pixel semantics of `params` (its `image` path is used only to name the image in errors);
/// `source` names the YAML in errors. The path-free core of [`read_grid`], also what the fuzz
/// targets call.
pub fn decode_grid(
    bytes: &[u8],
    params: &MapYaml,
    source: &str,
) -> Result<OccupancyGrid, SceneError> {
    let path = &params.image;
    let err = |reason: String| SceneError::new(source, "image", reason);
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes));
    if let Ok(format) = image::ImageFormat::from_path(path) {
        reader.set_format(format); // the extension, unless the content says otherwise
    }
    let img = reader
        .with_guessed_format()
        .map_err(|e| err(format!("cannot read {}: {e}", path.display())))?
        .decode()
        .map_err(|e| err(format!("cannot decode {}: {e}", path.display())))?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    let cells: Vec<Cell> = match &img {
        image::DynamicImage::ImageLuma8(g) => {
            let lut: Vec<Cell> = (0..=255u8)
                .map(|v| classify(f64::from(v) / 255.0, true, params))
                .collect();
            g.as_raw().iter().map(|&v| lut[v as usize]).collect()
        }
        other => {
            let has_alpha = other.color().has_alpha();
            let rgba = other.to_rgba32f();
            rgba.pixels()
                .map(|px| {
                    let [r, g, b, a] = px.0.map(f64::from);
                    let shade = if has_alpha && params.mode == MapMode::Trinary {
                        (r + g + b + a) / 4.0
                    } else {
                        (r + g + b) / 3.0
                    };
                    classify(shade, a >= 1.0, params)
                })
                .collect()
        }
    };
    OccupancyGrid::new(source, w, h, cells, params.resolution_m, params.origin)
}

/// Imports a map YAML file and its image as a validated scene.
pub fn load_yaml(path: &Path, opts: &ImportOptions) -> Result<(Scene, RasterReport), SceneError> {
    let source = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::new(&source, "file", format!("cannot read: {e}")))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let params = parse_yaml(&text, &source, base)?;
    let grid = read_grid(&params, &source)?;
    let name = file_stem(path);
    let description = describe_grid("ROS map", &params, &grid);
    raster::grid_to_scene(&grid, &name, &description, &source, &opts.raster())
}

/// Imports a bare PGM/PNG image with a resolution given by the user (origin (0, 0, 0),
/// `map_saver`'s thresholds).
pub fn load_raw_image(
    path: &Path,
    resolution_m: f64,
    opts: &ImportOptions,
) -> Result<(Scene, RasterReport), SceneError> {
    let source = path.display().to_string();
    raster::check_resolution(&source, "resolution", resolution_m)?;
    let params = MapYaml::defaults_for_image(path.to_path_buf(), resolution_m);
    let grid = read_grid(&params, &source)?;
    let name = file_stem(path);
    let description = describe_grid("raw image", &params, &grid);
    raster::grid_to_scene(&grid, &name, &description, &source, &opts.raster())
}

fn describe_grid(kind: &str, params: &MapYaml, grid: &OccupancyGrid) -> String {
    format!(
        "imported {kind} {} ({} × {} px at {} m/px)",
        params
            .image
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        grid.width,
        grid.height,
        params.resolution_m
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> MapYaml {
        MapYaml::defaults_for_image(PathBuf::from("x.pgm"), 0.05)
    }

    #[test]
    fn trinary_values_classify_as_nav2() {
        let p = params();
        let c = |v: u8| classify(f64::from(v) / 255.0, true, &p);
        assert_eq!(c(0), Cell::Occupied);
        assert_eq!(c(205), Cell::Unknown);
        assert_eq!(c(254), Cell::Free);
        assert_eq!(c(255), Cell::Free);
        // p = (255 − v)/255: 89 → 0.651 occupied, 90 → 0.647 unknown.
        assert_eq!(c(89), Cell::Occupied);
        assert_eq!(c(90), Cell::Unknown);
        let neg = MapYaml {
            negate: true,
            ..params()
        };
        assert_eq!(classify(0.0, true, &neg), Cell::Free);
        assert_eq!(classify(1.0, true, &neg), Cell::Occupied);
    }

    #[test]
    fn raw_and_scale_modes() {
        let raw = MapYaml {
            mode: MapMode::Raw,
            ..params()
        };
        let c = |v: u8| classify(f64::from(v) / 255.0, true, &raw);
        assert_eq!(c(0), Cell::Free);
        assert_eq!(c(100), Cell::Occupied);
        assert_eq!(c(255), Cell::Unknown);
        assert_eq!(c(50), Cell::Unknown);
        let scale = MapYaml {
            mode: MapMode::Scale,
            ..params()
        };
        assert_eq!(classify(1.0, false, &scale), Cell::Unknown);
        assert_eq!(classify(1.0, true, &scale), Cell::Free);
    }

    #[test]
    fn yaml_parses_and_resolves_the_image() {
        let y = parse_yaml(
            "image: m.pgm\nresolution: 0.1\norigin: [-1, 2.5, 0.0]\nnegate: false\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n",
            "m.yaml",
            Path::new("/maps"),
        )
        .unwrap();
        assert_eq!(y.image, PathBuf::from("/maps/m.pgm"));
        assert_eq!(y.mode, MapMode::Scale);
        assert!((y.origin.position.x + 1.0).abs() < 1e-12);
        assert!(!y.negate);
    }
}
