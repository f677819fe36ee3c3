//! A regular grid of square cells on the floor: the one layout every raster in Vantage uses
//! (occlusion, seen area, free space, frontiers, coverage, the oracle's paths).
//!
//! Cell `(x, y)` covers `[origin + (x, y)·cell, origin + (x + 1, y + 1)·cell)`; cells are
//! numbered row by row, `i = y·nx + x`. The grid holds only the layout: each raster keeps its
//! own values in a `Vec` indexed by `i`.

use crate::{Segment, Vec2};
use serde::{Deserialize, Serialize};

/// Layout of a regular grid of square cells.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Lower-left corner of cell 0, metres.
    pub origin: Vec2,
    /// Side of a cell, metres.
    pub cell_m: f64,
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
}

/// The 4-neighbourhood, then the diagonals: the order every search over a grid visits
/// neighbours in (ties in a search are broken by it, so it is part of the output).
const NEIGHBOURS: [(i64, i64); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

impl Grid {
    /// A grid of `nx` × `ny` cells of `cell_m` from `origin`.
    pub fn new(origin: Vec2, cell_m: f64, nx: usize, ny: usize) -> Self {
        Self {
            origin,
            cell_m,
            nx,
            ny,
        }
    }

    /// A grid covering the box `lo..hi` with `margin` cells to spare below it and `2·margin`
    /// above (one of which absorbs the rounding up of the box's size), at most `max_cells`
    /// and at least one cell along each axis.
    pub fn covering(lo: Vec2, hi: Vec2, cell_m: f64, margin: usize, max_cells: usize) -> Self {
        let count = |extent: f64| {
            ((extent / cell_m).ceil() as usize)
                .saturating_add(3 * margin)
                .clamp(1, max_cells.max(1))
        };
        Self {
            origin: lo - Vec2::splat(margin as f64 * cell_m),
            cell_m,
            nx: count(hi.x - lo.x),
            ny: count(hi.y - lo.y),
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// True when the grid has no cell.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Column and row of the cell holding `p`, if inside the grid.
    #[inline]
    pub fn coords(&self, p: Vec2) -> Option<(usize, usize)> {
        let q = (p - self.origin) / self.cell_m;
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return None;
        }
        let (x, y) = (q.x as usize, q.y as usize);
        (x < self.nx && y < self.ny).then_some((x, y))
    }

    /// The cell holding `p`, if inside the grid.
    #[inline]
    pub fn index(&self, p: Vec2) -> Option<usize> {
        self.coords(p).map(|(x, y)| y * self.nx + x)
    }

    /// Column and row of cell `i`.
    pub fn xy(&self, i: usize) -> (usize, usize) {
        (i % self.nx, i / self.nx)
    }

    /// Centre of cell `i`.
    pub fn centre(&self, i: usize) -> Vec2 {
        let (x, y) = self.xy(i);
        self.origin + (Vec2::new(x as f64, y as f64) + 0.5) * self.cell_m
    }

    /// Lower-left corner of cell `(x, y)`.
    pub fn corner(&self, x: usize, y: usize) -> Vec2 {
        self.origin + Vec2::new(x as f64, y as f64) * self.cell_m
    }

    /// The cell at column `x`, row `y`, if inside the grid.
    pub fn at(&self, x: i64, y: i64) -> Option<usize> {
        (x >= 0 && y >= 0 && (x as usize) < self.nx && (y as usize) < self.ny)
            .then(|| y as usize * self.nx + x as usize)
    }

    /// The 4-neighbours of cell `i` inside the grid: right, left, up, down.
    pub fn neighbours4(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.neighbours(i, false)
    }

    /// The 8-neighbours of cell `i` inside the grid: the 4-neighbours, then the diagonals.
    pub fn neighbours8(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.neighbours(i, true)
    }

    /// The 4-neighbours of cell `i` inside the grid, then with `diagonal` the diagonal ones.
    pub fn neighbours(&self, i: usize, diagonal: bool) -> impl Iterator<Item = usize> + '_ {
        let (x, y) = self.xy(i);
        let n = if diagonal { 8 } else { 4 };
        NEIGHBOURS[..n]
            .iter()
            .filter_map(move |(dx, dy)| self.at(x as i64 + dx, y as i64 + dy))
    }

    /// The cells a segment covers, drawn with a plus-shaped footprint a quarter cell wide so
    /// that a ray stepping through the grid cannot slip through a diagonal segment between two
    /// cells that touch at a corner. Points every quarter cell along the segment, each with its
    /// footprint (centre, right, left, up, down); a cell may be visited more than once.
    pub fn segment_cells(&self, segment: &Segment) -> impl Iterator<Item = usize> + '_ {
        let h = self.cell_m * 0.25;
        let n = (segment.length() / (self.cell_m * 0.25)).ceil() as usize + 1;
        let segment = *segment;
        (0..=n).flat_map(move |k| {
            let p = segment.point_at(k as f64 / n as f64);
            [
                Vec2::ZERO,
                Vec2::new(h, 0.0),
                Vec2::new(-h, 0.0),
                Vec2::new(0.0, h),
                Vec2::new(0.0, -h),
            ]
            .into_iter()
            .filter_map(move |d| self.index(p + d))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_round_trip_through_their_centres() {
        let g = Grid::covering(Vec2::new(-1.0, 2.0), Vec2::new(3.0, 4.5), 0.25, 1, 10_000);
        assert_eq!((g.nx, g.ny), (19, 13));
        for i in 0..g.len() {
            assert_eq!(g.index(g.centre(i)), Some(i));
        }
        assert_eq!(g.index(g.origin - Vec2::splat(1e-9)), None);
        assert_eq!(g.index(g.corner(g.nx, 0)), None);
    }

    #[test]
    fn neighbours_stay_inside_in_a_fixed_order() {
        let g = Grid::new(Vec2::ZERO, 1.0, 3, 3);
        assert_eq!(
            g.neighbours8(4).collect::<Vec<_>>(),
            [5, 3, 7, 1, 8, 2, 6, 0]
        );
        assert_eq!(g.neighbours4(0).collect::<Vec<_>>(), [1, 3]);
        assert_eq!(g.neighbours8(8).collect::<Vec<_>>(), [7, 5, 4]);
    }

    #[test]
    fn a_diagonal_segment_leaves_no_gap_between_corner_touching_cells() {
        let g = Grid::new(Vec2::ZERO, 0.1, 50, 50);
        let s = Segment::new(Vec2::new(0.5, 0.5), Vec2::new(4.5, 4.3));
        let mut cells = vec![false; g.len()];
        for i in g.segment_cells(&s) {
            cells[i] = true;
        }
        // Every pair of consecutive covered cells along the diagonal shares an edge.
        for i in (0..g.len()).filter(|&i| cells[i]) {
            let (x, y) = g.xy(i);
            if x + 1 < g.nx && y + 1 < g.ny && cells[g.at(x as i64 + 1, y as i64 + 1).unwrap()] {
                let side = cells[g.at(x as i64 + 1, y as i64).unwrap()]
                    || cells[g.at(x as i64, y as i64 + 1).unwrap()];
                assert!(side, "diagonal gap at {x},{y}");
            }
        }
    }
}
