//! The free space of the robot's centre on a grid, shortest paths on it, and straight drives
//! along them.
//!
//! A cell is free when its centre lies in the region and keeps `radius + margin` from every
//! wall, where the margin covers the half-diagonal of a cell plus [`DRIVE_MARGIN_M`]: then the
//! straight drive between two neighbouring free centres keeps at least `radius +
//! DRIVE_MARGIN_M` from every wall, so every grid path can be driven without touching a wall.
//! Only the component of the start is kept (flood fill), so every free cell is reachable.
//!
//! Shortest paths: Dijkstra on the 8-connected grid (a diagonal step only when both of its
//! orthogonal neighbours are free). The grid search is written out rather than taken from a
//! crate because one search runs from every chosen pose over up to a few hundred thousand cells,
//! on dense arrays; a map-keyed search (the `pathfinding` crate) would be several times slower.
//! Grid distances over-estimate the Euclidean shortest path by at most ≈ 8 % (8-connectivity).
//!
//! Driving a path: string pulling — from the current point, drive straight to the farthest path
//! cell whose straight drive keeps `radius + DRIVE_MARGIN_M` from every wall (the same capsule
//! test as the bumper, [`vantage_geometry::segment_capsule_clearance`]).

use crate::index::SegmentIndex;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, VecDeque};
use vantage_geometry::{Grid, Segment, Vec2, segment_capsule_clearance};
use vantage_scene::Scene;

/// Clearance a planned straight drive keeps beyond the robot's radius, metres.
pub const DRIVE_MARGIN_M: f64 = 0.01;

/// Free cells of the robot's centre, connected to the start.
#[derive(Debug, Clone)]
pub struct PathGrid {
    grid: Grid,
    free: Vec<bool>,
    start_cell: usize,
}

impl PathGrid {
    /// The free component of `start` for a robot of `radius_m`, on cells of `cell_m`. `None`
    /// when no free cell lies within 1 m of the start by a clear straight drive.
    pub fn new(
        scene: &Scene,
        index: &SegmentIndex,
        radius_m: f64,
        cell_m: f64,
        start: Vec2,
    ) -> Option<Self> {
        let (lo, hi) = scene.bounds();
        let layout = Grid::covering(lo, hi, cell_m, 1, usize::MAX);
        let mut grid = Self {
            grid: layout,
            free: vec![false; layout.len()],
            start_cell: 0,
        };
        let need = radius_m + DRIVE_MARGIN_M + cell_m * std::f64::consts::FRAC_1_SQRT_2 + 1e-3;
        let ok = |g: &Self, i: usize| {
            let c = g.centre(i);
            scene.in_region(c) && index.clearance_within(c, need + 0.01) >= need
        };
        // The start's cell: the nearest acceptable cell that a straight drive reaches.
        let (sx, sy) = grid.coords(start)?;
        let rings = (1.0 / cell_m).ceil() as i64;
        let mut best: Option<(f64, usize)> = None;
        for dy in -rings..=rings {
            for dx in -rings..=rings {
                let Some(i) = grid.grid.at(sx as i64 + dx, sy as i64 + dy) else {
                    continue;
                };
                let d = (grid.centre(i) - start).length();
                if best.is_some_and(|(b, _)| b <= d) || !ok(&grid, i) {
                    continue;
                }
                if drive_is_clear(index, start, grid.centre(i), radius_m) {
                    best = Some((d, i));
                }
            }
        }
        let (_, start_cell) = best?;
        grid.start_cell = start_cell;
        let mut tested = vec![false; grid.grid.len()];
        let mut queue = VecDeque::from([start_cell]);
        grid.free[start_cell] = true;
        tested[start_cell] = true;
        while let Some(i) = queue.pop_front() {
            let next: Vec<usize> = grid.neighbours4(i).map(|(j, _)| j).collect();
            for j in next {
                if !tested[j] {
                    tested[j] = true;
                    if ok(&grid, j) {
                        grid.free[j] = true;
                        queue.push_back(j);
                    }
                }
            }
        }
        Some(grid)
    }

    fn coords(&self, p: Vec2) -> Option<(usize, usize)> {
        self.grid.coords(p)
    }

    /// The centre of cell `i`.
    pub fn centre(&self, i: usize) -> Vec2 {
        self.grid.centre(i)
    }

    /// The cell the start connects to.
    pub fn start_cell(&self) -> usize {
        self.start_cell
    }

    /// Cell size, metres.
    pub fn cell_m(&self) -> f64 {
        self.grid.cell_m
    }

    /// The free cells on a stride of `k` cells (every k-th column and row), in index order.
    pub fn free_cells_on_stride(&self, k: usize) -> Vec<usize> {
        let k = k.max(1);
        (0..self.free.len())
            .filter(|&i| {
                let (x, y) = self.grid.xy(i);
                self.free[i] && x.is_multiple_of(k) && y.is_multiple_of(k)
            })
            .collect()
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.free.iter().filter(|f| **f).count()
    }

    fn neighbours4(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.grid.neighbours4(i).map(|j| (j, self.grid.cell_m))
    }

    /// Free 8-neighbours with step lengths (no corner cutting).
    fn neighbours8(&self, i: usize, out: &mut Vec<(usize, f64)>) {
        out.clear();
        let (x, y) = self.grid.xy(i);
        let (x, y) = (x as i64, y as i64);
        let at = |u: i64, v: i64| self.grid.at(u, v).filter(|&j| self.free[j]);
        let diag = self.grid.cell_m * std::f64::consts::SQRT_2;
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            if let Some(j) = at(x + dx, y + dy) {
                out.push((j, self.grid.cell_m));
            }
        }
        for (dx, dy) in [(1, 1), (1, -1), (-1, 1), (-1, -1)] {
            if at(x + dx, y).is_some()
                && at(x, y + dy).is_some()
                && let Some(j) = at(x + dx, y + dy)
            {
                out.push((j, diag));
            }
        }
    }

    /// Path lengths (metres) from `source` to every cell (infinite where unreached). With
    /// `target`, stops once it is settled and also returns the path to it (cells, source first).
    pub fn dijkstra(&self, source: usize, target: Option<usize>) -> (Vec<f64>, Option<Vec<usize>>) {
        let mut dist = vec![f64::INFINITY; self.free.len()];
        let mut parent = vec![u32::MAX; if target.is_some() { self.free.len() } else { 0 }];
        // Distances as integer micrometres in the heap: a total order without float keys.
        let key = |d: f64| (d * 1e6).round() as u64;
        let mut heap = BinaryHeap::new();
        dist[source] = 0.0;
        heap.push(Reverse((0u64, source)));
        let mut nbrs = Vec::with_capacity(8);
        while let Some(Reverse((k, i))) = heap.pop() {
            if k > key(dist[i]) {
                continue;
            }
            if Some(i) == target {
                break;
            }
            self.neighbours8(i, &mut nbrs);
            for &(j, step) in &nbrs {
                let d = dist[i] + step;
                if d < dist[j] {
                    dist[j] = d;
                    if target.is_some() {
                        parent[j] = i as u32;
                    }
                    heap.push(Reverse((key(d), j)));
                }
            }
        }
        let path = target.and_then(|t| {
            if !dist[t].is_finite() {
                return None;
            }
            let mut cells = vec![t];
            let mut c = t;
            while c != source {
                c = parent[c] as usize;
                cells.push(c);
            }
            cells.reverse();
            Some(cells)
        });
        (dist, path)
    }
}

/// True when a disc of `radius_m` driving straight from `from` to `to` keeps `radius_m +`
/// [`DRIVE_MARGIN_M`] from every wall.
pub fn drive_is_clear(index: &SegmentIndex, from: Vec2, to: Vec2, radius_m: f64) -> bool {
    let need = radius_m + DRIVE_MARGIN_M;
    let pad = Vec2::splat(need + 0.01);
    let path = Segment::new(from, to);
    index
        .near_box(from.min(to) - pad, from.max(to) + pad)
        .into_iter()
        .all(|w| segment_capsule_clearance(&path, w) >= need)
}

/// Straight drives along a grid path: the way points (excluding `from`), each the farthest
/// path point a clear straight drive reaches from the previous one.
pub fn pull_string(index: &SegmentIndex, from: Vec2, path: &[Vec2], radius_m: f64) -> Vec<Vec2> {
    let mut out = Vec::new();
    let mut at = from;
    let mut i = 0;
    while i < path.len() {
        // The farthest clear point; the next one is always taken (grid steps are clear).
        let mut j = i;
        let mut k = i + 1;
        while k < path.len() && drive_is_clear(index, at, path[k], radius_m) {
            j = k;
            k += 1;
        }
        if (path[j] - at).length() > 1e-9 {
            out.push(path[j]);
        }
        at = path[j];
        i = j + 1;
    }
    out
}
