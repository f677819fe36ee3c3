//! The viewpoints on the boundary of the seen area (see [`super::viewpoints`]): for each
//! frontier of the occupancy grid, goals near it or, failing those, within the camera's range,
//! and the heading from which the most unseen area shows.

use super::occupancy_grid::OccupancyGrid;
use super::viewpoints::{InView, Scoring, Target, Viewpoint, Visited, heading_of};
use crate::exploration::strategies::frontier::MIN_FRONTIER_SIZE_M;
use rayon::prelude::*;
use vantage_geometry::Vec2;

/// Goals tried per frontier: the one nearest its centroid and others spread along it.
pub const FRONTIER_GOALS: usize = 3;

/// Cells of a frontier searched for a distant goal when none lies near it.
pub const FRONTIER_SAMPLES: usize = 6;

impl Scoring<'_> {
    /// The frontier viewpoints (see the module doc); the second value counts the frontiers
    /// left for good: those with no reachable goal, and those whose goals the robot has all
    /// looked from without seeing the unseen floor there (it shows from nowhere the path
    /// rule reaches, so a run that ends with one ends `unreachable`, not `complete`).
    pub(super) fn frontier_viewpoints(
        &self,
        occupancy: &OccupancyGrid,
        visited: &Visited,
    ) -> (Vec<Viewpoint>, usize) {
        let area = self.memory.area();
        let cell_m = area.cell_m();
        let range_m = self.ctx.config.robot.range_m;
        let frontiers: Vec<Vec<usize>> = occupancy
            .frontiers()
            .into_iter()
            .filter(|f| f.len() as f64 * cell_m >= MIN_FRONTIER_SIZE_M)
            .collect();
        let scored: Vec<Option<Viewpoint>> = frontiers
            .par_iter()
            .map(|cells| {
                let centres: Vec<Vec2> = cells.iter().map(|&i| area.centre(i)).collect();
                let centroid = centres.iter().copied().sum::<Vec2>() / centres.len() as f64;
                // Near goals first; failing those (none, or none informative), the reachable
                // cells nearest some of the frontier's cells within the camera's range (a
                // corridor seen but not yet proven free is looked down from its mouth).
                let near: Vec<usize> = centres
                    .iter()
                    .filter_map(|&c| {
                        self.layer
                            .nearest_reachable(c, self.settings.standoff_max_m)
                    })
                    .collect();
                let best = self.frontier_goal(cells[0], near, centroid, visited);
                if best.as_ref().is_some_and(|v| v.informative) {
                    return best;
                }
                let step = centres.len().div_ceil(FRONTIER_SAMPLES).max(1);
                let far: Vec<usize> = centres
                    .iter()
                    .step_by(step)
                    .filter_map(|&c| self.layer.nearest_reachable(c, range_m))
                    .collect();
                match self.frontier_goal(cells[0], far, centroid, visited) {
                    Some(v) if v.informative => Some(v),
                    other => best.or(other),
                }
            })
            .collect();
        let unreachable = scored
            .iter()
            .filter(|v| v.as_ref().is_none_or(|v| !v.informative))
            .count();
        (scored.into_iter().flatten().collect(), unreachable)
    }

    /// The best viewpoint of frontier `first_cell` among `goals`: the goal nearest the
    /// centroid and others spread along the frontier (from one place a wall may hide what
    /// another sees), at eight headings each, the one seeing the most unseen area.
    fn frontier_goal(
        &self,
        first_cell: usize,
        mut goals: Vec<usize>,
        centroid: Vec2,
        visited: &Visited,
    ) -> Option<Viewpoint> {
        goals.sort_by(|&a, &b| {
            (self.layer.centre(a) - centroid)
                .length()
                .total_cmp(&(self.layer.centre(b) - centroid).length())
                .then(a.cmp(&b))
        });
        goals.dedup();
        let mut picks: Vec<usize> = (0..FRONTIER_GOALS)
            .filter_map(|k| goals.get(k * goals.len() / FRONTIER_GOALS))
            .copied()
            .collect();
        picks.dedup();
        // The heading is chosen by what the view would see; only the chosen one is scored
        // in full (every goal is reachable, so every view has a score).
        picks
            .iter()
            .flat_map(|&goal| {
                (0..8)
                    .filter(move |&k| !visited.excludes(self.layer.centre(goal), heading_of(k)))
                    .map(move |k| self.in_view(goal, heading_of(k)))
            })
            .fold(None, |best: Option<InView>, v| match best {
                Some(b) if b.new_m2 + b.proves_m2 >= v.new_m2 + v.proves_m2 => Some(b),
                _ => Some(v),
            })
            .and_then(|view| self.score_view(Target::Frontier(first_cell), None, view))
            .map(|v| self.unvisited_frontier(v, visited))
    }

    /// A frontier is where unseen floor begins, whatever the prediction says: the map the
    /// prediction uses is incomplete (walls and openings not yet seen), so a frontier goal
    /// the robot has not stood at stays informative, with at least the smallest gain worth a
    /// trip, until it has looked from there.
    fn unvisited_frontier(&self, mut v: Viewpoint, visited: &Visited) -> Viewpoint {
        if !v.informative && !visited.near(v.position) {
            v.informative = true;
            v.gain = v.gain.max(self.settings.min_gain);
            v.utility = v.gain * self.discount(v.time_s);
        }
        v
    }
}
