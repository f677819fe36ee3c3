//! The path layer every grid-planning strategy uses: which cells of the occupancy grid the
//! robot may stand on, the shortest paths to them from where it stands, and those paths
//! smoothed to a few straight legs the shared safety rule accepts.
//!
//! A cell is *traversable* when it is free and a disc of the robot's radius plus the safety
//! margin at its centre — or, failing that, at one of a few points shifted off the centre
//! inside the cell ([`ANCHOR_SHIFTS`]), the cell's *anchor* — clears the region boundary and
//! the map (obstacle lines, feature pairs, wall faces), and covers only known cells (seen or
//! proven free). Paths run between anchors.
//!
//! Under a rule whose floor views must prove ([`FloorTrust::needs_looking`](crate::exploration::safety::FloorTrust::needs_looking): `certified`, and
//! `certified-or-seen` with a camera that reports the floor, whose rays must have seen it), a
//! strategy chooses what the layer plans over ([`PlanOver`]):
//! - [`PlanOver::ProvenFloor`]: the disc must also lie on floor proven free (or seen by a
//!   floor ray, [`FloorTrust::disc_is_trusted`](crate::exploration::safety::FloorTrust::disc_is_trusted)), so every path
//!   the layer finds can be driven now. The frontier peers plan so: they choose a goal by
//!   its path, and a goal behind unproven floor would be blacklisted as unreachable.
//! - [`PlanOver::KnownFloor`]: a path may lead over floor seen but not yet proven free; the
//!   robot drives only its first leg the rule accepts ([`PathLayer::smoothed`]), up to the
//!   proven floor's edge, and looks from there, which proves more. The whole-map planner
//!   plans so: over proven floor alone it could not plan past the edge of what the last
//!   views proved, and a narrow passage seen but not yet proven left it a few square metres
//!   to plan in.
//!
//! With the corner camera under `certified-or-seen` both are the same. Dijkstra (the
//! `pathfinding` crate) runs from the robot's cell over 8-connected traversable cells; a
//! diagonal step needs both cells beside it traversable, or else the disc traversable at its
//! midpoint and clear of the map along it, so a path never cuts a corner of what the robot
//! may not cross.
//!
//! A strategy may hand the layer what the robot learned by driving ([`Driving`]): steps it
//! found it cannot drive are left out, and straight legs it drove join the cells at their ends
//! where the steps do not, while the map finds them safe, so a squeeze between two jambs that a
//! leg passed and no chain of quarter-metre steps fits stays open behind the robot.
//!
//! The layer is built for each decision from the view memory's area histogram and the map as
//! they are then, on the area histogram's grid (0.25 m). Its paths are searched afresh; over
//! known floor the cells' anchors may come from the last decision's ([`AnchorCache`],
//! [`PathLayer::build_cached`]): a view changes the inputs of a few hundred cells of the
//! hospital's 12,000 free ones, and only those are tested again. The cells' tests and their
//! steps run in parallel (see `benches/decision.rs` and docs/bench.md for the cost).

mod driven;
mod footing;
mod legs;

pub use driven::Driving;
pub use footing::{ANCHOR_SHIFTS, traversable};

use super::anchor_cache::{Anchor, AnchorCache};
use super::occupancy_grid::{CellState, OccupancyGrid, cells_near};
use crate::exploration::strategy::StrategyContext;
use crate::view_memory::AreaHistogram;
use driven::Graph;
use footing::{region_edges, shifted_points, traversable_within};
use rayon::prelude::*;
use std::collections::HashMap;
use vantage_geometry::{Grid, Vec2};

/// Cost units per metre (Dijkstra needs integer costs).
pub const COST_PER_M: f64 = 1000.0;

/// The cost of a straight step from `a` to `b`, in [`COST_PER_M`] units.
fn step_cost(a: Vec2, b: Vec2) -> u64 {
    ((b - a).length() * COST_PER_M).round() as u64
}

/// What the path layer plans over when views must prove the floor (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanOver {
    /// Floor proven free only: every path found can be driven now.
    ProvenFloor,
    /// Known floor: seen or proven; only the legs driven must be proven.
    KnownFloor,
}

/// Traversable cells and the shortest paths to them from the robot's cell.
#[derive(Debug, Clone)]
pub struct PathLayer {
    grid: Grid,
    /// Per cell, the point the robot stands at in it: its centre, or the first of
    /// [`ANCHOR_SHIFTS`] where the disc is traversable when it is not at the centre.
    anchors: Vec<Vec2>,
    traversable: Vec<bool>,
    start: usize,
    /// Per reached cell (the start excluded): its parent on the shortest path and the cost.
    reached: HashMap<usize, (usize, u64)>,
    /// Reached cells and the start, ascending.
    reachable: Vec<usize>,
    /// Per cell, the cost of its shortest path ([`UNREACHED`] when it has none): the
    /// viewpoint searches look up every cell around a point.
    cost: Vec<u64>,
}

/// How far from a cell's centre, in cells, a point of a step from it can lie: a shifted
/// anchor (at most 0.4 of a cell off on an axis) or the midpoint of a diagonal step between
/// two anchors (half a cell's diagonal plus the anchors' shifts).
const STEP_REACH_CELLS: f64 = 1.2;

/// [`PathLayer::cost`] of a cell with no path.
const UNREACHED: u64 = u64::MAX;

/// A step of the layer from one cell to an adjacent one, by cell index.
pub type Step = (usize, usize);

impl PathLayer {
    /// The layer for the robot at `robot`, or `None` when the robot stands outside the grid.
    pub fn build(
        ctx: &StrategyContext<'_>,
        area: &AreaHistogram,
        occupancy: &OccupancyGrid,
        robot: Vec2,
        over: PlanOver,
    ) -> Option<Self> {
        Self::build_from(ctx, area, occupancy, robot, over, Driving::default(), None)
    }

    /// [`Self::build`] over known floor with what the robot learned by driving
    /// ([`Driving`]: steps it could not drive are left out, legs it drove are steps), reading
    /// from `cache` the anchors of the cells whose inputs did not change since the last layer
    /// it stored (see [`AnchorCache`]): the layer a test of every cell gives, faster when the
    /// map changed in few places.
    pub fn build_cached(
        ctx: &StrategyContext<'_>,
        area: &AreaHistogram,
        occupancy: &OccupancyGrid,
        robot: Vec2,
        driving: Driving<'_>,
        cache: &mut AnchorCache,
    ) -> Option<Self> {
        let over = PlanOver::KnownFloor;
        Self::build_from(ctx, area, occupancy, robot, over, driving, Some(cache))
    }

    fn build_from(
        ctx: &StrategyContext<'_>,
        area: &AreaHistogram,
        occupancy: &OccupancyGrid,
        robot: Vec2,
        over: PlanOver,
        driving: Driving<'_>,
        cache: Option<&mut AnchorCache>,
    ) -> Option<Self> {
        let radius = ctx.config.robot.radius_m + ctx.config.safety.margin_m;
        // The cells whose disc reaches the region's boundary, from each boundary edge's
        // neighbourhood: the test of every cell against every edge would cost the map's
        // cells times its boundary's edges.
        let edges = region_edges(ctx);
        let near_boundary = cells_near(&occupancy.grid, &edges, radius);
        // The cells a disc at a point of a step from them (a shifted anchor, or the midpoint
        // of a step between anchors, within [`STEP_REACH_CELLS`] cells of the centre) may
        // bring within the radius of the boundary: only they ask the boundary again.
        let near_boundary_wide = cells_near(
            &occupancy.grid,
            &edges,
            radius + STEP_REACH_CELLS * area.cell_m(),
        );
        let clears_boundary =
            |i: usize, p: Vec2| !near_boundary_wide[i] || ctx.region.boundary_distance(p) >= radius;
        let n = occupancy.cells.len();
        let cell_m = area.cell_m();
        // Each cell's anchor depends on that cell alone: the cells are tested in parallel.
        let test = |i: usize| {
            let c = area.centre(i);
            if occupancy.cells[i] != CellState::Free {
                return (c, false, false);
            }
            if !near_boundary[i] && traversable_within(ctx, area, occupancy, c, radius, over) {
                return (c, false, true);
            }
            match shifted_points(c, cell_m).find(|&p| {
                clears_boundary(i, p) && traversable_within(ctx, area, occupancy, p, radius, over)
            }) {
                Some(p) => (p, true, true),
                None => (c, false, false),
            }
        };
        let found: Vec<Anchor>;
        let tested: &[Anchor] = match cache {
            Some(cache) => cache.anchors(
                occupancy,
                ctx.map.safety_geometry(),
                radius,
                ctx.config.robot.radius_m,
                test,
            ),
            None => {
                found = (0..n).into_par_iter().map(test).collect();
                &found
            }
        };
        let anchors: Vec<Vec2> = tested.iter().map(|t| t.0).collect();
        let shifted: Vec<bool> = tested.iter().map(|t| t.1).collect();
        let trav: Vec<bool> = tested.iter().map(|t| t.2).collect();
        let start = area.cell_of(robot)?;
        let step = |a: usize, b: usize| step_cost(anchors[a], anchors[b]);
        let nx = occupancy.grid.nx;
        // Every edge of the search asks: sorted, so that the question costs a binary search.
        let mut closed = driving.closed.to_vec();
        closed.sort_unstable();
        // A diagonal step beside an untraversable cell is driven only when the disc clears
        // the map all along it and is traversable at its midpoint: a door's jamb and a box
        // beside it can leave both side cells too near one of them while the straight drive
        // between them clears both.
        // The same test joins a shifted anchor to its neighbours: discs at two anchors clear
        // of the map do not make the drive between them clear.
        let drive_clear = |i: usize, j: usize| {
            let (a, b) = (anchors[i], anchors[j]);
            let mid = (a + b) * 0.5;
            clears_boundary(i, mid)
                && traversable_within(ctx, area, occupancy, mid, radius, over)
                && ctx.map.path_is_safe(a, b, radius)
        };
        // A cell's steps depend on the cells alone: found in parallel, then searched.
        let steps: Vec<Vec<(usize, u64)>> = (0..n)
            .into_par_iter()
            .map(|i| {
                if !trav[i] && i != start {
                    return Vec::new();
                }
                occupancy
                    .neighbours(i, true)
                    .filter(|&j| {
                        trav[j]
                            && closed.binary_search(&(i, j)).is_err()
                            && if shifted[i] || shifted[j] {
                                drive_clear(i, j)
                            } else {
                                j % nx == i % nx
                                    || j / nx == i / nx
                                    || (trav[(i / nx) * nx + j % nx]
                                        && trav[(j / nx) * nx + i % nx])
                                    || drive_clear(i, j)
                            }
                    })
                    .map(|j| (j, step(i, j)))
                    .collect()
            })
            .collect();
        let search = |steps: &[Vec<(usize, u64)>]| {
            pathfinding::prelude::dijkstra_all(&start, |&i| steps[i].iter().copied())
        };
        let reached = search(&steps);
        let mut steps = steps;
        let reached = driven::bridge(
            ctx,
            area,
            driving.driven,
            Graph {
                anchors: &anchors,
                trav: &trav,
                start,
                closed: &closed,
                radius,
            },
            &mut steps,
            reached,
            search,
        );
        let mut reachable: Vec<usize> = reached.keys().copied().collect();
        reachable.push(start);
        reachable.sort_unstable();
        reachable.dedup();
        let mut cost = vec![UNREACHED; occupancy.cells.len()];
        for (&i, &(_, c)) in &reached {
            cost[i] = c;
        }
        cost[start] = 0;
        Some(Self {
            grid: occupancy.grid,
            anchors,
            traversable: trav,
            start,
            reached,
            reachable,
            cost,
        })
    }

    /// The robot's cell.
    pub fn start(&self) -> usize {
        self.start
    }

    /// Where the robot stands in cell `i`, metres: its centre, or a point shifted off the
    /// centre by at most 0.4 of a cell where only that point is traversable.
    pub fn centre(&self, i: usize) -> Vec2 {
        self.anchors
            .get(i)
            .copied()
            .unwrap_or_else(|| self.grid.centre(i))
    }

    /// True when cell `i` is traversable (reachable or not).
    pub fn is_traversable(&self, i: usize) -> bool {
        self.traversable.get(i).copied().unwrap_or(false)
    }

    /// The cost of the shortest path to cell `i` in [`COST_PER_M`] units, `None` when it is
    /// not reachable.
    pub fn cost_units(&self, i: usize) -> Option<u64> {
        self.cost.get(i).copied().filter(|&c| c != UNREACHED)
    }

    /// The length of the shortest path to cell `i`, metres.
    pub fn cost_m(&self, i: usize) -> Option<f64> {
        self.cost_units(i).map(|c| c as f64 / COST_PER_M)
    }

    /// Reachable cells (the start included), ascending.
    pub fn reachable(&self) -> &[usize] {
        &self.reachable
    }

    /// The reachable cell nearest `p` within `within_m` of it; ties go to the lower index.
    pub fn nearest_reachable(&self, p: Vec2, within_m: f64) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        // Cells come in ascending index order: on a tie the first, lower index stays.
        for i in self.cells_within(p, within_m) {
            let d = (self.centre(i) - p).length();
            if self.cost_units(i).is_some() && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, i));
            }
        }
        best.map(|(_, i)| i)
    }

    /// The cells whose centres lie within `within_m` of `p`, ascending.
    pub fn cells_within(&self, p: Vec2, within_m: f64) -> impl Iterator<Item = usize> + '_ {
        let cell = self.grid.cell_m;
        let k = (within_m / cell).ceil() as i64 + 1;
        let c = ((p - self.grid.origin) / cell).floor();
        let (cx, cy) = (c.x as i64, c.y as i64);
        let (nx, ny) = (self.grid.nx as i64, self.grid.ny as i64);
        ((cy - k).max(0)..=(cy + k).min(ny - 1))
            .flat_map(move |y| ((cx - k).max(0)..=(cx + k).min(nx - 1)).map(move |x| (x, y)))
            .map(move |(x, y)| (y * nx + x) as usize)
            .filter(move |&i| (self.centre(i) - p).length() <= within_m)
    }

    /// The cells of the shortest path to `goal`, the start excluded, in driving order; empty
    /// when `goal` is the start or unreachable.
    pub fn cells_to(&self, goal: usize) -> Vec<usize> {
        if goal == self.start || !self.reached.contains_key(&goal) {
            return Vec::new();
        }
        let mut path = vec![goal];
        while let Some(&(parent, _)) = self.reached.get(path.last().unwrap_or(&self.start)) {
            if parent == self.start {
                break;
            }
            path.push(parent);
            if path.len() > self.traversable.len() {
                break;
            }
        }
        path.reverse();
        path
    }
}
