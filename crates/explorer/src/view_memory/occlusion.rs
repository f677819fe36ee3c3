//! A raster of the world map's obstacles, for fast "is this cell visible from there" queries.
//!
//! The view memory asks thousands of visibility questions per decision (every area cell in
//! every candidate's field of view). Exact segment tests against every obstacle line would cost
//! O(lines) each; marching a ray through a raster of the obstacle lines costs O(distance).
//! Lines are rasterised with a plus-shaped footprint so that a ray cannot slip through a
//! diagonal line between two cells that touch at a corner.

use crate::world_map::{ConstructionLine, FeatureId};
use vantage_geometry::{Grid, Segment, Vec2};

/// Obstacle cells on a fine grid covering the explorable region.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OcclusionGrid {
    grid: Grid,
    /// For each cell, the id pair of one obstacle line through it (u32::MAX pair when free).
    cells: Vec<(FeatureId, FeatureId)>,
}

const FREE: (FeatureId, FeatureId) = (FeatureId::MAX, FeatureId::MAX);

/// The tag of cells a wall face of the floor boundary passes through.
const FACE: (FeatureId, FeatureId) = (FeatureId::MAX - 1, FeatureId::MAX - 1);

impl OcclusionGrid {
    /// Rasterises the wall `faces` and then the obstacle `lines` onto a grid of `cell_m`
    /// covering `lo..hi` (a line drawn later takes the cells it shares with earlier ones and
    /// with faces, so that looking at a line ignores all of its cells).
    pub fn new(
        lo: Vec2,
        hi: Vec2,
        cell_m: f64,
        lines: impl Iterator<Item = ConstructionLine>,
        faces: &[Segment],
    ) -> Self {
        let grid = Grid::covering(lo, hi, cell_m, 1, 20_000);
        let mut cells = vec![FREE; grid.len()];
        for face in faces {
            for i in grid.segment_cells(face) {
                cells[i] = FACE;
            }
        }
        for line in lines {
            for i in grid.segment_cells(&line.segment) {
                cells[i] = (line.a, line.b);
            }
        }
        Self { grid, cells }
    }

    /// Centres of the cells whose obstacle differs between `self` and `other` (every cell of
    /// `other` when the grids differ in layout).
    pub fn changed_cells(&self, other: &OcclusionGrid) -> Vec<Vec2> {
        let same_layout = self.grid == other.grid;
        (0..other.cells.len())
            .filter(|&i| !same_layout || self.cells[i] != other.cells[i])
            .map(|i| other.grid.centre(i))
            .collect()
    }

    /// True when the straight line from `from` to `to` meets no obstacle cell, ignoring cells of
    /// the line `ignore` (the obstacle being looked at) and the last `end_slack_m` metres
    /// before `to` (a point on a wall is visible from its own side).
    pub fn visible(
        &self,
        from: Vec2,
        to: Vec2,
        ignore: Option<(FeatureId, FeatureId)>,
        end_slack_m: f64,
    ) -> bool {
        let d = to - from;
        let len = d.length();
        if len < 1e-9 {
            return true;
        }
        let step = self.grid.cell_m * 0.5;
        let stop = (len - end_slack_m).max(0.0);
        let n = (stop / step) as usize;
        let dir = d / len;
        // Skip the first half cell: the camera may stand next to a line.
        for s in 1..=n {
            let Some(i) = self.grid.index(from + dir * (s as f64 * step)) else {
                continue;
            };
            let c = self.cells[i];
            if c != FREE && Some(c) != ignore {
                return false;
            }
        }
        true
    }

    /// Walks a ray from `from` in unit direction `dir` for up to `range_m`, calling `visit` with
    /// every point sampled (every half cell) until the ray meets an obstacle cell.
    pub fn march(&self, from: Vec2, dir: Vec2, range_m: f64, mut visit: impl FnMut(Vec2)) {
        let step = self.grid.cell_m * 0.5;
        let n = (range_m / step) as usize;
        for s in 1..=n {
            let p = from + dir * (s as f64 * step);
            if let Some(i) = self.grid.index(p)
                && self.cells[i] != FREE
            {
                return;
            }
            visit(p);
        }
    }
}
