//! The `oracle` strategy: a known-map bound for the benchmark.
//!
//! **The oracle sees the whole map.** It is not an exploration strategy: it is given the
//! ground-truth [`Scene`] when it is built and plans with it, which is why it lives here, in the
//! simulator crate, and not among the explorer's strategies (those see only the explorer's
//! own observations, `vantage_explorer::exploration::StrategyContext`). It drives with the same
//! robot through the same run loop — the same move model (rotate, straight drive, turn), the
//! same bumper, camera (60° field of view, 8 m range by default), coverage metric and move cap —
//! so its distance to 90/95/99 % of the area is a yardstick of what is possible: how far every
//! other strategy is from it.
//!
//! # The plan (made at the first decision, after the initial scan)
//!
//! 1. **Free space** ([`grid`]): the cells the robot's centre may occupy with a margin, on a
//!    0.1 m grid, connected to the robot.
//! 2. **Candidates**: free cells on a stride of [`OracleConfig::stride_m`] (coarser on large
//!    maps, at most about [`OracleConfig::max_positions`]), each with
//!    [`OracleConfig::headings`] headings. A view is exactly what the coverage metric would
//!    count for its camera pose ([`CoverageGrid::view_cells`]: the sim's visibility, limited by
//!    field of view and range). Turning costs no distance, so a position stands for the union
//!    of its headings' views.
//! 3. **Greedy set cover** ([`cover`]) of the available area by positions, starting from what
//!    the initial scan saw, until [`OracleConfig::target_pct`] (99 %) is covered or no position
//!    adds anything.
//! 4. **Tour** ([`tour`]): nearest neighbour then 2-opt over the free-space path lengths
//!    between the chosen positions, starting at the robot.
//! 5. **Driving**: each leg's grid path is pulled into straight drives that keep the robot's
//!    radius plus [`grid::DRIVE_MARGIN_M`] from every wall; on arrival the robot turns, one
//!    move per heading, to the headings that still add cells (most first), skipping a visit
//!    that adds none. One drive or turn is one move. When the tour is done the run ends
//!    ([`Termination::Converged`]).
//!
//! A bound, not an optimum: greedy cover and 2-opt are approximations, and the candidates are
//! sampled; the visiting order minimises the whole tour, not the distance to 95 %.
//! The oracle follows its estimated pose (`StrategyContext::robot`), which is the true pose in
//! the noise-free benchmark; with odometry noise it would drift like any open-loop plan.

pub mod cover;
pub mod grid;
pub mod tour;

use crate::index::SegmentIndex;
use crate::metrics::{CoverageConfig, CoverageGrid};
use std::collections::VecDeque;
use vantage_explorer::exploration::{Decision, Strategy, StrategyContext, Termination};
use vantage_explorer::robot::{Move, RobotConfig};
use vantage_geometry::{Pose, Vec2};
use vantage_scene::Scene;

/// The strategy's command-line name.
pub const NAME: &str = "oracle";

/// Settings of the oracle's plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OracleConfig {
    /// Spacing of candidate positions, metres. Default 0.5.
    pub stride_m: f64,
    /// Most candidate positions (the stride grows on large maps). Default 800.
    pub max_positions: usize,
    /// Candidate headings per position (30° apart by default: half the field of view). Default 12.
    pub headings: usize,
    /// Stop the cover at this percent of the available area. Default 99.
    pub target_pct: f64,
    /// Cell of the free-space grid, metres. Default 0.1.
    pub path_cell_m: f64,
}

impl Default for OracleConfig {
    fn default() -> Self {
        Self {
            stride_m: 0.5,
            max_positions: 800,
            headings: 12,
            target_pct: 99.0,
            path_cell_m: 0.1,
        }
    }
}

/// What the oracle planned.
#[derive(Debug, Clone, PartialEq)]
pub struct OraclePlan {
    /// Candidate views considered.
    pub candidates: usize,
    /// The chosen poses in tour order.
    pub poses: Vec<Pose>,
    /// Area the scan and the chosen views cover, % of the available area (the plan's promise).
    pub covered_pct: f64,
    /// Tour length on the free-space grid, metres.
    pub tour_m: f64,
    /// Straight drives planned.
    pub drives: usize,
}

/// One planned drive: where to, and the heading to turn to on arrival (`None`: keep the
/// drive's direction).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Drive {
    to: Vec2,
    view_rad: Option<f64>,
}

/// The known-map bound (see the module docs: it sees the whole map).
#[derive(Debug, Clone)]
pub struct Oracle {
    scene: Scene,
    robot: RobotConfig,
    coverage: CoverageConfig,
    config: OracleConfig,
    plan: Option<OraclePlan>,
    drives: VecDeque<Drive>,
    grid: Option<CoverageGrid>,
}

impl Oracle {
    /// An oracle for `scene` (ground truth), planning for `robot` and measuring with the
    /// coverage settings the run uses.
    pub fn new(
        scene: Scene,
        robot: RobotConfig,
        coverage: CoverageConfig,
        config: OracleConfig,
    ) -> Self {
        Self {
            scene,
            robot,
            coverage,
            config,
            plan: None,
            drives: VecDeque::new(),
            grid: None,
        }
    }

    /// Uses `grid` (the run's coverage grid, nothing seen yet) instead of computing it again;
    /// it must be of the same scene, robot and coverage settings.
    pub fn with_coverage_grid(mut self, grid: CoverageGrid) -> Self {
        self.grid = Some(grid);
        self
    }

    /// The plan, once the first decision has made it.
    pub fn plan(&self) -> Option<&OraclePlan> {
        self.plan.as_ref()
    }

    /// Plans the cover and the tour from `robot` (after the scan whose camera poses are
    /// `views`). `None` when the robot has no free space around it.
    fn make_plan(&mut self, robot: Pose, views: &[Pose]) -> Option<()> {
        let r = self.robot;
        let coverage = match self.grid.take() {
            Some(g) => g,
            None => CoverageGrid::new(&self.scene, r.radius_m, r.range_m, self.coverage),
        };
        let index = SegmentIndex::new(self.scene.segments(), 1.0);
        let grid = grid::PathGrid::new(
            &self.scene,
            &index,
            r.radius_m,
            self.config.path_cell_m.max(0.02),
            robot.position,
        )?;
        // Candidate positions on the stride, coarser when there would be too many.
        let cell = grid.cell_m();
        let free_m2 = grid.free_count() as f64 * cell * cell;
        let mut stride = self.config.stride_m.max(cell);
        let max_positions = self.config.max_positions.max(1) as f64;
        if free_m2 / (stride * stride) > max_positions {
            stride = (free_m2 / max_positions).sqrt();
        }
        let mut k = ((stride / cell).round() as usize).max(1);
        let mut cells = grid.free_cells_on_stride(k);
        while cells.len() > 2 * self.config.max_positions.max(1) {
            k += 1;
            cells = grid.free_cells_on_stride(k);
        }
        if !cells.contains(&grid.start_cell()) {
            cells.push(grid.start_cell());
        }
        let positions: Vec<Vec2> = cells.iter().map(|&c| grid.centre(c)).collect();
        let headings = self.config.headings.max(1);
        let view_of = |p: &Pose| coverage.view_cells(&r.camera_pose(p), r.fov_rad, r.range_m);
        // Rotating costs no distance, so a position covers what all its headings see: the
        // cover picks positions by their full turn, and each visit then turns only to the
        // headings that still add cells.
        let position_views: Vec<Vec<u32>> = positions
            .iter()
            .map(|&p| {
                let mut all: Vec<u32> = cover::candidate_poses(&[p], headings)
                    .iter()
                    .flat_map(view_of)
                    .collect();
                all.sort_unstable();
                all.dedup();
                all
            })
            .collect();
        let seen: Vec<Vec<u32>> = views
            .iter()
            .map(|cam| coverage.view_cells(cam, r.fov_rad, r.range_m))
            .collect();
        let chosen = cover::greedy_cover(&coverage, &position_views, &seen, self.config.target_pct);
        drop(position_views);
        // Tour over node 0 = the robot's cell and the chosen positions.
        let mut node_cells = vec![grid.start_cell()];
        node_cells.extend(chosen.chosen.iter().map(|&i| cells[i]));
        let n = node_cells.len();
        let mut d = vec![f64::INFINITY; n * n];
        for (a, &ca) in node_cells.iter().enumerate() {
            let (dist, _) = grid.dijkstra(ca, None);
            for (b, &cb) in node_cells.iter().enumerate() {
                d[a * n + b] = dist[cb];
            }
        }
        // Symmetrise against float asymmetry of the two searches.
        for a in 0..n {
            for b in a + 1..n {
                let m = d[a * n + b].min(d[b * n + a]);
                d[a * n + b] = m;
                d[b * n + a] = m;
            }
        }
        let order = tour::tour(&d, n);
        let tour_m = tour::length(&order, &d, n);
        // What is covered as the tour goes (the scan first), to pick each visit's headings.
        let mut covered = vec![false; coverage.cell_count()];
        for c in seen.iter().flatten() {
            covered[*c as usize] = true;
        }
        // Drives: to the start cell first (it may be off the robot's exact position), then
        // leg by leg, then the turns of each visit.
        let mut drives = VecDeque::new();
        let start_centre = grid.centre(grid.start_cell());
        if (start_centre - robot.position).length() > 1e-9 {
            drives.push_back(Drive {
                to: start_centre,
                view_rad: None,
            });
        }
        let mut ordered_poses = Vec::new();
        let mut at_cell = grid.start_cell();
        for &node in order.iter().skip(1) {
            let target = node_cells[node];
            let position = grid.centre(target);
            // The visit's headings, most new cells first, while any adds a cell.
            let mut options: Vec<(Pose, Vec<u32>)> = cover::candidate_poses(&[position], headings)
                .into_iter()
                .map(|p| {
                    let v = view_of(&p);
                    (p, v)
                })
                .collect();
            let mut turns = Vec::new();
            loop {
                let best = options
                    .iter()
                    .enumerate()
                    .map(|(k, (_, v))| (v.iter().filter(|&&c| !covered[c as usize]).count(), k))
                    .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)));
                let Some((gain, k)) = best.filter(|(g, _)| *g > 0) else {
                    break;
                };
                let _ = gain;
                let (pose, cells_seen) = options.swap_remove(k);
                for c in cells_seen {
                    covered[c as usize] = true;
                }
                turns.push(pose);
            }
            if turns.is_empty() {
                continue; // earlier visits already saw everything this one would
            }
            if target != at_cell {
                let (_, path) = grid.dijkstra(at_cell, Some(target));
                let Some(path) = path else { continue };
                let from = grid.centre(at_cell);
                let points: Vec<Vec2> = path.iter().skip(1).map(|&c| grid.centre(c)).collect();
                let way = grid::pull_string(&index, from, &points, r.radius_m);
                let last = way.len().saturating_sub(1);
                for (k, p) in way.into_iter().enumerate() {
                    drives.push_back(Drive {
                        to: p,
                        view_rad: (k == last).then_some(turns[0].heading_rad),
                    });
                }
                at_cell = target;
            } else {
                drives.push_back(Drive {
                    to: position,
                    view_rad: Some(turns[0].heading_rad),
                });
            }
            for t in turns.iter().skip(1) {
                drives.push_back(Drive {
                    to: position,
                    view_rad: Some(t.heading_rad),
                });
            }
            ordered_poses.extend(turns);
        }
        let candidates = positions.len() * headings;
        self.plan = Some(OraclePlan {
            candidates,
            poses: ordered_poses,
            covered_pct: chosen.covered_pct,
            tour_m,
            drives: drives.len(),
        });
        self.drives = drives;
        Some(())
    }
}

impl Strategy for Oracle {
    fn name(&self) -> &str {
        NAME
    }

    fn decide(&mut self, ctx: &StrategyContext<'_>) -> Result<Decision, Termination> {
        if self.plan.is_none() {
            self.make_plan(ctx.robot, ctx.views)
                .ok_or(Termination::NoCandidate)?;
        }
        let drive = self.drives.pop_front().ok_or(Termination::Converged)?;
        let from = ctx.robot;
        let delta = drive.to - from.position;
        let length = delta.length();
        let mv = if length < 1e-9 {
            Move::rotate(vantage_geometry::angle_between(
                from.heading_rad,
                drive.view_rad.unwrap_or(from.heading_rad),
            ))
        } else {
            let direction = delta.y.atan2(delta.x);
            Move::towards(
                &from,
                direction,
                length,
                drive.view_rad.unwrap_or(direction),
            )
        };
        let plan = self.plan.as_ref();
        Ok(Decision {
            mv,
            label: NAME.into(),
            target: Some(drive.to),
            score: plan.map_or(0.0, |p| p.covered_pct),
            parts: vec![
                ("planned_pct".into(), plan.map_or(0.0, |p| p.covered_pct)),
                ("drives_left".into(), self.drives.len() as f64),
            ],
            candidates: plan.map_or(0, |p| p.candidates),
            ..Decision::default()
        })
    }
}
