//! A raster of the world map's obstacles, for fast "is this cell visible from there" queries.
//!
//! The view memory asks thousands of visibility questions per decision (every area cell in
//! every candidate's field of view). Exact segment tests against every obstacle line would cost
//! O(lines) each; marching a ray through a raster of the obstacle lines costs O(distance).
//! Lines are rasterised with a plus-shaped footprint so that a ray cannot slip through a
//! diagonal line between two cells that touch at a corner.

use crate::world_map::{ConstructionLine, FeatureId};
use vantage_geometry::Vec2;

/// Obstacle cells on a fine grid covering the explorable region.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OcclusionGrid {
    origin: Vec2,
    cell_m: f64,
    nx: usize,
    ny: usize,
    /// For each cell, the id pair of one obstacle line through it (u32::MAX pair when free).
    cells: Vec<(FeatureId, FeatureId)>,
}

const FREE: (FeatureId, FeatureId) = (FeatureId::MAX, FeatureId::MAX);

impl OcclusionGrid {
    /// Rasterises `lines` onto a grid of `cell_m` covering `lo..hi`.
    pub fn new(
        lo: Vec2,
        hi: Vec2,
        cell_m: f64,
        lines: impl Iterator<Item = ConstructionLine>,
    ) -> Self {
        let origin = lo - Vec2::splat(cell_m);
        let nx = (((hi.x - lo.x) / cell_m).ceil() as usize + 3).clamp(1, 20_000);
        let ny = (((hi.y - lo.y) / cell_m).ceil() as usize + 3).clamp(1, 20_000);
        let mut grid = Self {
            origin,
            cell_m,
            nx,
            ny,
            cells: vec![FREE; nx * ny],
        };
        let h = cell_m * 0.25;
        for line in lines {
            let len = line.segment.length();
            let n = (len / (cell_m * 0.25)).ceil() as usize + 1;
            for k in 0..=n {
                let p = line.segment.point_at(k as f64 / n as f64);
                for d in [
                    Vec2::ZERO,
                    Vec2::new(h, 0.0),
                    Vec2::new(-h, 0.0),
                    Vec2::new(0.0, h),
                    Vec2::new(0.0, -h),
                ] {
                    if let Some(i) = grid.index(p + d) {
                        grid.cells[i] = (line.a, line.b);
                    }
                }
            }
        }
        grid
    }

    /// Centres of the cells whose obstacle differs between `self` and `other` (every cell of
    /// `other` when the grids differ in shape).
    pub fn changed_cells(&self, other: &OcclusionGrid) -> Vec<Vec2> {
        let same_shape = self.nx == other.nx
            && self.ny == other.ny
            && self.origin == other.origin
            && self.cell_m == other.cell_m;
        (0..other.cells.len())
            .filter(|&i| !same_shape || self.cells[i] != other.cells[i])
            .map(|i| {
                other.origin
                    + (Vec2::new((i % other.nx) as f64, (i / other.nx) as f64) + 0.5) * other.cell_m
            })
            .collect()
    }

    fn index(&self, p: Vec2) -> Option<usize> {
        let q = (p - self.origin) / self.cell_m;
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return None;
        }
        let (x, y) = (q.x as usize, q.y as usize);
        (x < self.nx && y < self.ny).then_some(y * self.nx + x)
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
        let step = self.cell_m * 0.5;
        let stop = (len - end_slack_m).max(0.0);
        let n = (stop / step) as usize;
        let dir = d / len;
        // Skip the first half cell: the camera may stand next to a line.
        for s in 1..=n {
            let Some(i) = self.index(from + dir * (s as f64 * step)) else {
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
        let step = self.cell_m * 0.5;
        let n = (range_m / step) as usize;
        for s in 1..=n {
            let p = from + dir * (s as f64 * step);
            if let Some(i) = self.index(p)
                && self.cells[i] != FREE
            {
                return;
            }
            visit(p);
        }
    }
}
