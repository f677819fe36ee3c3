//! The occupancy grid the frontier peers search (Yamauchi 1997, as explore_lite builds it from a
//! costmap): the cells of the view memory's area histogram, each unknown (neither seen nor
//! proven free), free, on an obstacle line, on a wall face of the world map, or outside the
//! region; and the frontiers, known cells with an unknown 4-neighbour, grouped 8-connected.
//!
//! A cell on an obstacle line counts as a frontier cell when unknown space borders it: to the
//! corner camera an opening looks like a wall between its ends, so the robot must go and look.
//! A cell on a wall face does not: the floor boundary saw the wall itself, so what lies behind
//! it is another room, to be reached round the wall, not through it (a face is a wall whether
//! or not its cell was seen, so unseen cells under a face are not unknown either).

use crate::exploration::strategy::StrategyContext;
use crate::view_memory::AreaHistogram;
use vantage_geometry::{Grid, Segment, Vec2, distance_point_segment};

/// A cell within this share of a cell size of an obstacle line is occupied.
const OCCUPIED_BAND_CELLS: f64 = 0.75;

/// State of one occupancy cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellState {
    /// Outside the region.
    Outside,
    /// Not seen yet.
    Unknown,
    /// Seen (or certified free) and not on an obstacle line.
    Free,
    /// On an obstacle line.
    Occupied,
    /// On a wall face the floor boundary saw: known, never a frontier.
    Wall,
}

/// The occupancy grid over the area histogram's cells.
#[derive(Debug, Clone)]
pub struct OccupancyGrid {
    /// The layout: the area histogram's.
    pub grid: Grid,
    /// Per cell, row-major.
    pub cells: Vec<CellState>,
}

/// Per cell of `grid`: its centre lies closer than `band` to one of `segments` (each segment
/// visits only the cells of its box widened by `band`).
pub(super) fn cells_near(grid: &Grid, segments: &[Segment], band: f64) -> Vec<bool> {
    let mut near = vec![false; grid.len()];
    let span = |v: f64, n: usize| ((v / grid.cell_m).floor().max(0.0) as usize).min(n - 1);
    for s in segments {
        let lo = s.a.min(s.b) - Vec2::splat(band) - grid.origin;
        let hi = s.a.max(s.b) + Vec2::splat(band) - grid.origin;
        if grid.is_empty() || hi.x < 0.0 || hi.y < 0.0 {
            continue;
        }
        for y in span(lo.y, grid.ny)..=span(hi.y, grid.ny) {
            for x in span(lo.x, grid.nx)..=span(hi.x, grid.nx) {
                let i = y * grid.nx + x;
                near[i] = near[i] || distance_point_segment(grid.centre(i), s) < band;
            }
        }
    }
    near
}

impl OccupancyGrid {
    /// Builds the grid from the view memory, the world map's obstacles and the free-space
    /// certificate.
    pub fn build(ctx: &StrategyContext<'_>, area: &AreaHistogram) -> Self {
        let grid = *area.grid();
        let obstacles: Vec<Segment> = ctx.map.obstacles().map(|l| l.segment).collect();
        let faces: Vec<Segment> = ctx.map.wall_faces().iter().map(|f| f.segment).collect();
        let band = OCCUPIED_BAND_CELLS * area.cell_m();
        let near = cells_near(&grid, &obstacles, band);
        let on_face = cells_near(&grid, &faces, band);
        let cells = (0..grid.len())
            .map(|i| {
                let c = area.centre(i);
                if area.cell_of(c) != Some(i) {
                    CellState::Outside
                } else if on_face[i] {
                    CellState::Wall
                } else if !(area.is_seen(i) || ctx.free.is_free(c)) {
                    CellState::Unknown
                } else if near[i] {
                    CellState::Occupied
                } else {
                    CellState::Free
                }
            })
            .collect();
        Self { grid, cells }
    }

    /// The 8 (or 4) neighbours of cell `i` inside the grid.
    pub fn neighbours(&self, i: usize, diagonal: bool) -> impl Iterator<Item = usize> + '_ {
        self.grid.neighbours(i, diagonal)
    }

    /// Frontier cells (known cells, free or on an obstacle line, with an unknown 4-neighbour)
    /// grouped into frontiers (8-connected), each in index order, the groups
    /// ordered by their first cell.
    pub fn frontiers(&self) -> Vec<Vec<usize>> {
        let is_frontier = |i: usize| {
            matches!(self.cells[i], CellState::Free | CellState::Occupied)
                && self
                    .neighbours(i, false)
                    .any(|j| self.cells[j] == CellState::Unknown)
        };
        let mut done = vec![false; self.cells.len()];
        let mut groups = Vec::new();
        for start in 0..self.cells.len() {
            if done[start] || !is_frontier(start) {
                continue;
            }
            done[start] = true;
            let mut group = vec![start];
            let mut k = 0;
            while k < group.len() {
                let i = group[k];
                k += 1;
                for j in self.neighbours(i, true) {
                    if !done[j] && is_frontier(j) {
                        done[j] = true;
                        group.push(j);
                    }
                }
            }
            group.sort_unstable();
            groups.push(group);
        }
        groups
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_geometry::Vec2;

    fn grid(rows: &[&str]) -> OccupancyGrid {
        let ny = rows.len();
        let nx = rows[0].len();
        let mut cells = Vec::new();
        // Row 0 of the grid is the last string (y up).
        for r in rows.iter().rev() {
            for ch in r.chars() {
                cells.push(match ch {
                    '.' => CellState::Free,
                    '?' => CellState::Unknown,
                    '#' => CellState::Occupied,
                    'W' => CellState::Wall,
                    _ => CellState::Outside,
                });
            }
        }
        OccupancyGrid {
            grid: Grid::new(Vec2::ZERO, 1.0, nx, ny),
            cells,
        }
    }

    #[test]
    fn frontiers_are_free_cells_next_to_unknown_grouped() {
        let g = grid(&["..??", "..#?", "....", "?..."]);
        let f = g.frontiers();
        // (0,1)+(1,0) touch the bottom-left '?' and each other diagonally; (1,3), the known
        // line cell (2,2) and (3,1) touch the top-right block and connect through (2,2).
        assert_eq!(f.len(), 2, "{f:?}");
        assert_eq!(f[1].len(), 3, "{f:?}");
        assert_eq!(f[0].len(), 2, "{f:?}");
        assert!(
            f.iter()
                .all(|c| c.iter().all(|&i| g.cells[i] != CellState::Unknown))
        );
    }

    #[test]
    fn wall_face_cells_are_known_and_no_frontier() {
        // The same layout with a wall face instead of an obstacle line: the face cell (2,2) is
        // no frontier cell, and the free cells beside it touch no unknown cell through it.
        let g = grid(&["..??", "..W?", "....", "?..."]);
        let f = g.frontiers();
        assert!(f.iter().all(|c| !c.contains(&(2 * 4 + 2))), "{f:?}");
        let line = grid(&["..??", "..#?", "....", "?..."]);
        assert!(line.frontiers().iter().any(|c| c.contains(&(2 * 4 + 2))));
    }

    #[test]
    fn no_unknown_no_frontier() {
        let g = grid(&["....", ".##.", "...."]);
        assert!(g.frontiers().is_empty());
    }
}
