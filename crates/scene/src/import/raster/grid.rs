//! The occupancy grid a raster importer reads: cells, resolution and nav2's frame.
//!
//! Conventions follow nav2's `map_io`: row 0 is the top of the image, `origin` is the pose of
//! the lower-left corner of the lower-left pixel, `resolution` is metres per cell, and the
//! origin's yaw rotates the map about that corner. [`OccupancyGrid::grid_to_world`] and its
//! inverse are the only places that know this, so every later step works in cell units.

use crate::error::SceneError;
use vantage_geometry::{Pose, Vec2};

/// What a raster map says about one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cell {
    /// Known empty: the robot may drive and see through it.
    Free,
    /// Known obstacle.
    Occupied,
    /// Never observed: opaque and not traversable.
    Unknown,
}

/// A raster map in nav2's conventions.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Row-major cells, row 0 at the top of the image.
    pub cells: Vec<Cell>,
    /// Cell side, metres.
    pub resolution_m: f64,
    /// Pose of the lower-left corner of the lower-left cell in the world.
    pub origin: Pose,
}

impl OccupancyGrid {
    /// A grid, checked: non-empty, `cells.len() == width * height`, resolution positive and
    /// finite, origin finite. `source` names the map in errors.
    pub fn new(
        source: &str,
        width: usize,
        height: usize,
        cells: Vec<Cell>,
        resolution_m: f64,
        origin: Pose,
    ) -> Result<Self, SceneError> {
        if width == 0 || height == 0 {
            return Err(SceneError::new(
                source,
                "image",
                format!("empty map ({width} × {height} cells)"),
            ));
        }
        if cells.len() != width * height {
            return Err(SceneError::new(
                source,
                "image",
                format!("{} cells for a {width} × {height} grid", cells.len()),
            ));
        }
        check_resolution(source, "resolution", resolution_m)?;
        if !origin.is_finite() {
            return Err(SceneError::new(source, "origin", "must be finite numbers"));
        }
        Ok(Self {
            width,
            height,
            cells,
            resolution_m,
            origin,
        })
    }

    /// The world point at grid coordinates `(gx, gy)`: cell units, x to the right from the
    /// image's left edge, y *down* from its top edge (cell `(c, r)` spans `[c, c+1] × [r, r+1]`).
    pub fn grid_to_world(&self, gx: f64, gy: f64) -> Vec2 {
        let local = Vec2::new(gx, self.height as f64 - gy) * self.resolution_m;
        self.origin.transform_point(local)
    }

    /// Inverse of [`OccupancyGrid::grid_to_world`].
    pub fn world_to_grid(&self, p: Vec2) -> Vec2 {
        let local = self.origin.inverse_transform_point(p) / self.resolution_m;
        Vec2::new(local.x, self.height as f64 - local.y)
    }

    /// Counts of (free, occupied, unknown) cells.
    pub fn counts(&self) -> (usize, usize, usize) {
        let mut c = (0, 0, 0);
        for cell in &self.cells {
            match cell {
                Cell::Free => c.0 += 1,
                Cell::Occupied => c.1 += 1,
                Cell::Unknown => c.2 += 1,
            }
        }
        c
    }
}

/// Checks a resolution: positive and finite.
pub fn check_resolution(source: &str, field: &str, resolution_m: f64) -> Result<(), SceneError> {
    if resolution_m.is_finite() && resolution_m > 0.0 {
        Ok(())
    } else {
        Err(SceneError::new(
            source,
            field,
            format!("must be a positive number of metres per cell, got {resolution_m}"),
        ))
    }
}

/// A grid from rows of text, for tests: `.` free, `#` occupied, anything else unknown; origin
/// (0, 0, 0).
#[cfg(test)]
pub(super) fn grid_from(rows: &[&str], res: f64) -> OccupancyGrid {
    let h = rows.len();
    let w = rows[0].len();
    let cells = rows
        .iter()
        .flat_map(|r| {
            r.chars().map(|ch| match ch {
                '.' => Cell::Free,
                '#' => Cell::Occupied,
                _ => Cell::Unknown,
            })
        })
        .collect();
    OccupancyGrid::new("test", w, h, cells, res, Pose::new(0.0, 0.0, 0.0)).unwrap()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_frame_follows_nav2() {
        let g = OccupancyGrid::new(
            "t",
            4,
            2,
            vec![Cell::Free; 8],
            0.5,
            Pose::new(10.0, 20.0, 0.0),
        )
        .unwrap();
        // Lower-left corner of the lower-left pixel is the origin; row 0 is the top.
        let ll = g.grid_to_world(0.0, 2.0);
        assert!((ll - Vec2::new(10.0, 20.0)).length() < 1e-12);
        let top_right = g.grid_to_world(4.0, 0.0);
        assert!((top_right - Vec2::new(12.0, 21.0)).length() < 1e-12);
        let back = g.world_to_grid(Vec2::new(11.0, 20.25));
        assert!((back - Vec2::new(2.0, 1.5)).length() < 1e-12);
    }
}
