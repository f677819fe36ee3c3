//! What every importer shares: the options a user sets, and the name a file gives its scene.

use super::raster::RasterOptions;
use std::path::Path;
use vantage_geometry::Pose;

/// Options shared by the importers.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// The robot's radius, metres.
    pub robot_radius_m: f64,
    /// The start pose; automatic when `None`.
    pub start: Option<Pose>,
    /// Metres per pixel for a bare image (no YAML).
    pub resolution_m: Option<f64>,
    /// Polyline simplification tolerance, cells.
    pub simplify_tolerance_cells: f64,
    /// Obstacles (holes in the free space) smaller than this are dropped, metres; `None` uses
    /// the robot's radius.
    pub min_obstacle_m: Option<f64>,
}

impl ImportOptions {
    /// Defaults for a robot of this radius.
    pub fn new(robot_radius_m: f64) -> Self {
        Self {
            robot_radius_m,
            start: None,
            resolution_m: None,
            simplify_tolerance_cells: 1.0,
            min_obstacle_m: None,
        }
    }

    /// The options of the raster conversion ([`RasterOptions`]) these imply.
    pub fn raster(&self) -> RasterOptions {
        RasterOptions {
            robot_radius_m: self.robot_radius_m,
            start: self.start,
            simplify_tolerance_cells: self.simplify_tolerance_cells,
            min_obstacle_m: self.min_obstacle_m,
        }
    }
}

/// The file stem as a scene name.
pub(crate) fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "map".into())
}
