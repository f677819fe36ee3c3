//! A raster of the world map's obstacles, for fast "is this cell visible from there" queries.
//!
//! The view memory asks thousands of visibility questions per decision (every area cell in
//! every candidate's field of view). Exact segment tests against every obstacle line would cost
//! O(lines) each; marching a ray through a raster of the obstacle lines costs O(distance).
//! Lines are rasterised with a plus-shaped footprint so that a ray cannot slip through a
//! diagonal line between two cells that touch at a corner.
//!
//! A cell holds the obstacle line with the greatest id pair among those through it (the last
//! one drawn in the map's order), else the wall-face tag when a face passes through it, else
//! free. The rule depends only on which drawings cover a cell, so a change of a few lines
//! redraws just the cells of their old and new drawings ([`OcclusionGrid::redrawn_cells`]),
//! with the result of drawing everything again.

use crate::world_map::{ConstructionLine, FeatureId};
use vantage_geometry::{Grid, Segment, Vec2};

/// Obstacle cells on a fine grid covering the explorable region.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(from = "Raster")]
pub struct OcclusionGrid {
    grid: Grid,
    /// For each cell, the id pair of one obstacle line through it (u32::MAX pair when free).
    cells: Vec<(FeatureId, FeatureId)>,
    /// For each cell, true when it is not [`FREE`]: what a marching ray asks, a byte per cell
    /// rather than the eight of a tag, so that a large map's raster stays in the cache.
    #[serde(skip_serializing)]
    blocked: Vec<bool>,
}

/// The stored form of an [`OcclusionGrid`]: its tags (the flags follow from them).
#[derive(serde::Deserialize)]
struct Raster {
    grid: Grid,
    cells: Vec<(FeatureId, FeatureId)>,
}

impl From<Raster> for OcclusionGrid {
    fn from(r: Raster) -> Self {
        Self::from_tags(r.grid, r.cells)
    }
}

/// The tag of cells no obstacle passes through.
pub const FREE: CellTag = (FeatureId::MAX, FeatureId::MAX);

/// The tag of cells a wall face of the floor boundary passes through.
const FACE: (FeatureId, FeatureId) = (FeatureId::MAX - 1, FeatureId::MAX - 1);

/// What a raster cell holds: the id pair of an obstacle line, or a face or free tag.
pub type CellTag = (FeatureId, FeatureId);

/// How far, in cells, a line drawn through a cell can lie from another line drawn through the
/// same cell: the plus-shaped footprint reaches a quarter cell to each side of a line and a
/// cell is √2 across, so 0.25 + √2 + 0.25 ≈ 1.92, rounded up with room to spare.
pub const SHARED_CELL_REACH: f64 = 2.5;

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
        Self::from_tags(grid, cells)
    }

    fn from_tags(grid: Grid, cells: Vec<CellTag>) -> Self {
        let blocked = cells.iter().map(|&c| c != FREE).collect();
        Self {
            grid,
            cells,
            blocked,
        }
    }

    /// The grid's layout.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// What cell `i` holds.
    pub fn tag(&self, i: usize) -> CellTag {
        self.cells[i]
    }

    /// One flag per cell: true where one of `faces` passes through it.
    pub fn face_cells(&self, faces: &[Segment]) -> Vec<bool> {
        let mut mask = vec![false; self.grid.len()];
        self.mark_faces(&mut mask, faces);
        mask
    }

    /// Sets the flags of `mask` (one per cell) where one of `faces` passes through.
    pub fn mark_faces(&self, mask: &mut [bool], faces: &[Segment]) {
        for face in faces {
            for i in self.grid.segment_cells(face) {
                mask[i] = true;
            }
        }
    }

    /// The cells covered by the drawings of `dirty` (segments removed from, added to or moved
    /// in the raster, and new faces) whose tag differs in a full redraw of `lines` and of the
    /// faces marked in `face` (one flag per cell), each with its redrawn tag, in cell order.
    ///
    /// `lines` must hold every current obstacle line that passes through a cell of a dirty
    /// drawing; lines farther away are ignored, so any superset will do (for example the lines
    /// within [`SHARED_CELL_REACH`] cells of a dirty segment).
    pub fn redrawn_cells(
        &self,
        dirty: &[Segment],
        lines: &[ConstructionLine],
        face: &[bool],
    ) -> Vec<(usize, CellTag)> {
        let mut cells: Vec<usize> = dirty
            .iter()
            .flat_map(|s| self.grid.segment_cells(s))
            .collect();
        cells.sort_unstable();
        cells.dedup();
        let mut top: Vec<Option<CellTag>> = vec![None; cells.len()];
        for line in lines {
            for i in self.grid.segment_cells(&line.segment) {
                if let Ok(k) = cells.binary_search(&i) {
                    let tag = (line.a, line.b);
                    if top[k].is_none_or(|t| t < tag) {
                        top[k] = Some(tag);
                    }
                }
            }
        }
        cells
            .into_iter()
            .zip(top)
            .map(|(i, t)| (i, t.unwrap_or(if face[i] { FACE } else { FREE })))
            .filter(|&(i, t)| self.cells[i] != t)
            .collect()
    }

    /// Sets cells to the tags given (as [`Self::redrawn_cells`] returns them).
    pub fn set_cells(&mut self, changes: &[(usize, CellTag)]) {
        for &(i, t) in changes {
            self.cells[i] = t;
            self.blocked[i] = t != FREE;
        }
    }

    /// The cells whose tag in `other` differs from `self`, with `other`'s tag, in cell order
    /// (`None` when the grids differ in layout).
    pub fn differences(&self, other: &OcclusionGrid) -> Option<Vec<(usize, CellTag)>> {
        (self.grid == other.grid).then(|| {
            (0..other.cells.len())
                .filter(|&i| self.cells[i] != other.cells[i])
                .map(|i| (i, other.cells[i]))
                .collect()
        })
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

    /// Walks a ray from `from` in unit direction `dir` for up to `range_m`, sampling a point
    /// every half cell, until the ray meets an obstacle cell; calls `visit` with the points
    /// sampled between `near_m` and `far_m` from `from` (and a sample or two beyond, so that
    /// rounding drops none between) and stops past `far_m`. Every point visited is the one a
    /// walk over the whole range would visit there.
    pub fn march_between(
        &self,
        from: Vec2,
        dir: Vec2,
        range_m: f64,
        near_m: f64,
        far_m: f64,
        mut visit: impl FnMut(Vec2),
    ) {
        let step = self.grid.cell_m * 0.5;
        let n = ((range_m / step) as usize).min(((far_m / step) as usize).saturating_add(2));
        let first = near_m - step;
        for s in 1..=n {
            let t = s as f64 * step;
            let p = from + dir * t;
            if let Some(i) = self.grid.index(p)
                && self.blocked[i]
            {
                return;
            }
            if t >= first {
                visit(p);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::BTreeMap;

    fn line((a, b): (FeatureId, FeatureId), s: Segment) -> ConstructionLine {
        ConstructionLine {
            a,
            b,
            segment: s,
            co: 1.0,
        }
    }

    fn segment(c: [f64; 4]) -> Segment {
        Segment::new(Vec2::new(c[0], c[1]), Vec2::new(c[2], c[3]))
    }

    proptest! {
        /// After any sequence of lines added, moved and removed and faces added, redrawing the
        /// cells of the changed drawings gives the raster a full redraw gives.
        #[test]
        fn redrawing_changed_cells_equals_a_full_redraw(
            steps in proptest::collection::vec(
                (0u32..6, 0u32..6, proptest::array::uniform4(0.0f64..4.0), 0u8..4),
                1..40,
            ),
        ) {
            let (lo, hi) = (Vec2::ZERO, Vec2::splat(4.0));
            let mut lines: BTreeMap<(FeatureId, FeatureId), Segment> = BTreeMap::new();
            let mut faces: Vec<Segment> = Vec::new();
            let mut grid = OcclusionGrid::new(lo, hi, 0.1, std::iter::empty(), &[]);
            let mut face = grid.face_cells(&faces);
            for (a, b, coords, op) in steps {
                let key = (a.min(b), a.max(b) + 1);
                let s = segment(coords);
                let mut dirty = Vec::new();
                match op {
                    0 => {
                        faces.push(s);
                        grid.mark_faces(&mut face, &[s]);
                        dirty.push(s);
                    }
                    1 => dirty.extend(lines.remove(&key)),
                    _ => {
                        dirty.push(s);
                        dirty.extend(lines.insert(key, s));
                    }
                }
                let current: Vec<ConstructionLine> =
                    lines.iter().map(|(&k, &s)| line(k, s)).collect();
                let changes = grid.redrawn_cells(&dirty, &current, &face);
                grid.set_cells(&changes);
                let full = OcclusionGrid::new(lo, hi, 0.1, current.into_iter(), &faces);
                prop_assert!(grid == full);
            }
        }
    }

    #[test]
    fn a_stored_raster_reads_back_blocking_the_same_rays() {
        let a = line((0, 1), segment([0.5, 0.5, 3.5, 0.5]));
        let grid = OcclusionGrid::new(Vec2::ZERO, Vec2::splat(4.0), 0.1, [a].into_iter(), &[]);
        let text = serde_json::to_string(&grid).expect("serialises");
        assert!(!text.contains("blocked"), "the flags are not stored");
        let back: OcclusionGrid = serde_json::from_str(&text).expect("reads back");
        assert!(back == grid);
        let reach = |g: &OcclusionGrid| {
            let mut last = Vec2::ZERO;
            g.march_between(
                Vec2::new(2.0, 2.0),
                Vec2::new(0.0, -1.0),
                4.0,
                0.0,
                4.0,
                |p| last = p,
            );
            last.y
        };
        // The ray from above stops just short of the line's cells.
        assert!(
            reach(&back) > 0.5 && reach(&back) < 0.75,
            "{}",
            reach(&back)
        );
    }

    #[test]
    fn a_redraw_missing_a_line_differs_from_a_full_redraw() {
        let (lo, hi) = (Vec2::ZERO, Vec2::splat(4.0));
        let a = line((0, 1), segment([0.5, 0.5, 3.5, 3.5]));
        let b = line((1, 2), segment([0.5, 3.5, 3.5, 0.5]));
        let mut grid = OcclusionGrid::new(lo, hi, 0.1, [a].into_iter(), &[]);
        let face = grid.face_cells(&[]);
        let full = OcclusionGrid::new(lo, hi, 0.1, [a, b].into_iter(), &[]);
        // Told of the new line but not of the old one it crosses, the crossing cells are wrong.
        let changes = grid.redrawn_cells(&[b.segment], &[b], &face);
        let mut partial = grid.clone();
        partial.set_cells(&changes);
        assert!(
            partial == full,
            "the greater id pair wins where the lines cross"
        );
        let changes = grid.redrawn_cells(&[a.segment], &[b], &face);
        grid.set_cells(&changes);
        assert!(grid != full, "cells of the old line alone were cleared");
    }
}
