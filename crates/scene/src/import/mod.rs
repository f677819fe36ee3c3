//! Importers: real maps and generated floor plans as Vantage scenes.
//!
//! | module | reads | how |
//! |---|---|---|
//! | [`ros`] | ROS `map_server` / nav2 YAML + PGM/PNG, or a bare image with a resolution | nav2 `map_io` pixel semantics, then [`raster`] |
//! | [`raster`] | an occupancy grid | free component → marching-squares boundary → simplified walls and region, start by distance transform |
//! | [`houseexpo`] | HouseExpo JSON | the boundary polygon is the region and one closed wall |
//! | [`generate`] | a seed | office-like plans: rooms, corridors, doors, furniture |
//! | [`options`] | — | the options every importer shares |
//! | [`survey`] | a folder | every map under it imported, and a Markdown report of the outcomes |
//!
//! Every importer returns a validated [`Scene`] or a [`SceneError`] naming the file, the field
//! and the reason; none panics on user data. [`import_path`] picks the importer by the file's
//! extension; [`crate::load()`] reaches it from a scene name (`map.yaml`, `image.pgm@0.05`,
//! `generated:SEED`).

pub mod generate;
pub mod houseexpo;
pub mod options;
pub mod raster;
pub mod ros;
pub mod survey;

pub use options::ImportOptions;

use crate::error::SceneError;
use crate::scene::Scene;
use raster::RasterReport;
use std::path::Path;

/// The kinds of file the importers read, by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapFormat {
    /// `.yaml` / `.yml`.
    RosYaml,
    /// `.json`.
    HouseExpo,
    /// `.png` / `.pgm`.
    RawImage,
}

impl MapFormat {
    /// The format a path's extension names, if any (case-insensitive).
    pub fn of(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_string_lossy().to_ascii_lowercase();
        match ext.as_str() {
            "yaml" | "yml" => Some(Self::RosYaml),
            "json" => Some(Self::HouseExpo),
            "png" | "pgm" => Some(Self::RawImage),
            _ => None,
        }
    }
}

/// A scene and, for raster maps, what the conversion did.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The validated scene.
    pub scene: Scene,
    /// Raster statistics (ROS maps and bare images).
    pub raster: Option<RasterReport>,
}

/// Imports a map file by its extension.
pub fn import_path(path: &Path, opts: &ImportOptions) -> Result<Imported, SceneError> {
    let source = path.display().to_string();
    let format = MapFormat::of(path).ok_or_else(|| {
        SceneError::new(
            &source,
            "file",
            "unknown map format: expected .yaml/.yml (ROS map), .json (HouseExpo), .png/.pgm (image)",
        )
    })?;
    if !path.is_file() {
        return Err(SceneError::new(&source, "file", "no such file"));
    }
    match format {
        MapFormat::RosYaml => ros::load_yaml(path, opts).map(|(scene, r)| Imported {
            scene,
            raster: Some(r),
        }),
        MapFormat::HouseExpo => houseexpo::load_json(path, opts).map(|scene| Imported {
            scene,
            raster: None,
        }),
        MapFormat::RawImage => {
            let resolution = opts.resolution_m.ok_or_else(|| {
                let beside = path.with_extension("yaml");
                let hint = if beside.is_file() {
                    format!(" (or import {} beside it)", beside.display())
                } else {
                    String::new()
                };
                SceneError::new(
                    &source,
                    "resolution",
                    format!(
                        "a bare image needs its resolution: pass --resolution M, or name it as {source}@M (metres per pixel){hint}"
                    ),
                )
            })?;
            ros::load_raw_image(path, resolution, opts).map(|(scene, r)| Imported {
                scene,
                raster: Some(r),
            })
        }
    }
}
