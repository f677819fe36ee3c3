//! Viewpoints anywhere reachable, each scored with the joint improvement IJ (eq 5.1) as its
//! gain and weighed against the time it takes to get there (thesis §6.2).
//!
//! # Where the viewpoints are
//!
//! - **Obstacle sides.** For every side of every obstacle line (Co ≥ 0.7), anywhere in the map:
//!   a viewpoint in front of the line at the stand-off from which the line fills 80 % of the
//!   field of view, `d = L / (2 tan(0.4 · fov))`, clamped to
//!   [[`PlannerSettings::standoff_min_m`], [`PlannerSettings::standoff_max_m`]]; facing the
//!   line. Lines longer than twice the longest stand-off get three viewpoints, at a quarter,
//!   half and three quarters of their length. This is the opening case of Chapter 3
//!   (eq 3.12: the position that maximises the angle the opening subtends lies on its
//!   perpendicular bisector) with the distance left free, as §6.2 asks; the point is then
//!   moved to the nearest reachable cell of the path layer within
//!   [`PlannerSettings::snap_m`].
//! - **The boundary of the seen area.** For every frontier of the occupancy grid at least
//!   [`crate::exploration::strategies::frontier::MIN_FRONTIER_SIZE_M`] long: the reachable
//!   cell nearest its centroid within 1 m of it, facing whichever of eight headings sees the
//!   most unseen area.
//!
//! # Gain
//!
//! The gain is eq 5.1 with E5, `IJ = Oi · (Ĩo + Ĩa + 1 − Ĩp)`, evaluated at the viewpoint with
//! the view memory as it is, plus, for a **hypothesis** — an obstacle line no line of sight
//! has tested (Co = 1) — the unseen area behind it (normalised like Ia) that a view testing
//! it would open. Deviations, each for a reason:
//! - `Oi` enters relative to the initial importance (100) and capped at
//!   [`PlannerSettings::max_importance_ratio`]: importance grows by the surprise in m² with
//!   no bound (§5.2.1), and uncapped, one surprise would be worth crossing the building for.
//!   A frontier viewpoint has no obstacle; it counts as a side never seen (relative Oi 1).
//! - A viewpoint is **informative** only when it would see at least
//!   [`PlannerSettings::min_new_m2`] of unseen area, improve its side's histogram by
//!   Ĩo ≥ [`PlannerSettings::min_io_n`], or test a hypothesis hiding that much area; and its
//!   gain must reach [`PlannerSettings::min_gain`]. The `1 − Ĩp` term of IJ is never zero,
//!   so without this gate every viewpoint would look worth a trip and no run would end.
//!
//! # Utility
//!
//! `U = gain · 2^(−t / T½)`, with `t` the seconds to get there and look (the path length at
//! the drive speed, the turns at the turn rate, one view; [`super::MotionModel`]) and `T½`
//! [`PlannerSettings::half_life_s`]. An exponential discount, not gain per second, because
//! gain per second favours any tiny gain next to the robot (its time is near zero) and keeps
//! the robot dithering, the very failure of the local strategy; with the discount a viewpoint
//! twice as far away must be worth a fixed factor more, whatever the scale of the gains.

use super::motion::MotionModel;
use super::occupancy_grid::OccupancyGrid;
use super::path_layer::PathLayer;
use crate::exploration::strategies::frontier::{GOAL_REACH_M, MIN_FRONTIER_SIZE_M};
use crate::exploration::strategy::StrategyContext;
use crate::measures::area_view::area_view_improvement;
use crate::measures::importance::INITIAL_IMPORTANCE;
use crate::measures::joint::Normalisation;
use crate::measures::obstacle_view::obstacle_view_improvement;
use crate::measures::similarity::{ViewPositions, grouped_similarity};
use crate::view_memory::obstacle_histogram::{bin_centres, visible_bins};
use crate::view_memory::{ObstacleHistogram, OcclusionGrid, Side, SideKey, ViewMemory};
use crate::world_map::ConstructionLine;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2, angle_between};

/// Viewpoints the planner will not choose: `excluded(position, heading)` (heading `None` for a
/// goal whose heading is not chosen yet).
pub type Excluded<'a> = dyn Fn(Vec2, Option<f64>) -> bool + Sync + 'a;

/// At most this many targets are ordered by the tour of a decision.
pub const TOUR_SIZE: usize = 8;

/// Settings of the whole-map planner. Defaults are documented per field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSettings {
    /// Seconds per move (default [`MotionModel::default`]).
    pub motion: MotionModel,
    /// Half-life of the utility's time discount, seconds (default 30: 9 m at 0.3 m/s).
    pub half_life_s: f64,
    /// Unseen area a view must reveal to be informative, m² (default 0.5, eight cells).
    pub min_new_m2: f64,
    /// Normalised obstacle-view improvement Ĩo that makes a view informative (default 0.05).
    pub min_io_n: f64,
    /// The smallest gain worth a trip (default 0.01: a side divided by 10 twice).
    pub min_gain: f64,
    /// Cap on relative obstacle importance Oi / 100 (default 10).
    pub max_importance_ratio: f64,
    /// Nearest stand-off of an obstacle viewpoint, metres (default 0.6).
    pub standoff_min_m: f64,
    /// Farthest stand-off of an obstacle viewpoint, metres (default 3.0).
    pub standoff_max_m: f64,
    /// An obstacle viewpoint moves to the nearest reachable cell within this, metres
    /// (default 0.75).
    pub snap_m: f64,
    /// Longest drive of one move, metres (default 2.0): the map grows, and the plan is
    /// checked, after every move on the way.
    pub max_leg_m: f64,
    /// Targets whose utility is at least this share of the best one's are ordered by the tour
    /// (default 0.5).
    pub competitive_ratio: f64,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            motion: MotionModel::default(),
            half_life_s: 30.0,
            min_new_m2: 0.5,
            min_io_n: 0.05,
            min_gain: 0.01,
            max_importance_ratio: 10.0,
            standoff_min_m: 0.6,
            standoff_max_m: 3.0,
            snap_m: 0.75,
            max_leg_m: 2.0,
            competitive_ratio: 0.5,
        }
    }
}

/// What a viewpoint looks at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Target {
    /// A side of an obstacle line.
    Side(SideKey),
    /// The boundary of the seen area: a frontier, by its first cell.
    Frontier(usize),
}

/// A scored viewpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct Viewpoint {
    /// What it looks at.
    pub target: Target,
    /// The reachable cell it stands on.
    pub cell: usize,
    /// Robot position, metres (the cell's centre).
    pub position: Vec2,
    /// View heading, radians.
    pub heading_rad: f64,
    /// The obstacle line, for side viewpoints.
    pub line: Option<ConstructionLine>,
    /// Io, Ia, Ip (eqs 4.2–4.4) and their normalised forms.
    pub io: f64,
    /// Area-view improvement.
    pub ia: f64,
    /// Position similarity.
    pub ip: f64,
    /// Ĩo.
    pub io_n: f64,
    /// Ĩa.
    pub ia_n: f64,
    /// Ĩp.
    pub ip_n: f64,
    /// Relative obstacle importance used.
    pub oi_rel: f64,
    /// Unseen area in view, m².
    pub new_m2: f64,
    /// The side's line has Co = 1: no line of sight has crossed it.
    pub untested: bool,
    /// Area cells visible from the viewpoint (for the importance feedback).
    pub predicted_cells: usize,
    /// The gain (see the module doc).
    pub gain: f64,
    /// Seconds to get there and take the view.
    pub time_s: f64,
    /// Path length there, metres.
    pub path_m: f64,
    /// `gain · 2^(−time / T½)`.
    pub utility: f64,
    /// Passes the informative gate.
    pub informative: bool,
}

/// Everything a decision's viewpoints are scored against.
pub struct Scoring<'a> {
    /// The explorer's knowledge.
    pub ctx: &'a StrategyContext<'a>,
    /// The view memory.
    pub memory: &'a ViewMemory,
    /// The path layer of this decision.
    pub layer: &'a PathLayer,
    /// Relative importance of a side (Oi / 100, before the cap).
    pub importance: &'a (dyn Fn(&SideKey) -> f64 + Sync),
    /// The planner's settings.
    pub settings: &'a PlannerSettings,
    /// Views grouped by position, for Ip.
    pub views: &'a ViewPositions,
    /// Radius D of eq 4.4, metres.
    pub similarity_radius_m: f64,
    /// The occlusion raster views are predicted with: the view memory's, less the
    /// hypotheses ([`optimistic_occlusion`]).
    pub occlusion: &'a OcclusionGrid,
}

/// True when `line` is a hypothesis: no line of sight has crossed it (Co = 1) and neither
/// side has been viewed well from a target (`importance` of both sides, relative to the
/// initial 100, not divided yet; §5.2.1 divides a side's importance by 10 when a view
/// chosen for it sees more than 70 % of it).
pub fn is_hypothesis(line: &ConstructionLine, importance: &dyn Fn(&SideKey) -> f64) -> bool {
    line.co >= 1.0 - 1e-9
        && [Side::Left, Side::Right]
            .iter()
            .all(|&s| importance(&(line.a, line.b, s)) >= 1.0)
}

/// The occlusion raster of the map's obstacle lines and wall faces without the hypotheses: a
/// view is predicted to see through a line nothing has tested, since it may be an opening.
pub fn optimistic_occlusion(
    ctx: &StrategyContext<'_>,
    memory: &ViewMemory,
    importance: &dyn Fn(&SideKey) -> f64,
) -> OcclusionGrid {
    let (lo, hi) = ctx.region.bounds();
    let faces: Vec<vantage_geometry::Segment> =
        ctx.map.wall_faces().iter().map(|f| f.segment).collect();
    OcclusionGrid::new(
        lo,
        hi,
        memory.config().occlusion_cell_m,
        ctx.map
            .obstacles()
            .filter(|l| !is_hypothesis(l, importance)),
        &faces,
    )
}

/// Viewpoints of this decision and what the planner could not reach.
#[derive(Debug, Clone, Default)]
pub struct Viewpoints {
    /// Reachable viewpoints, scored, in generation order (sides by line, then frontiers).
    pub reachable: Vec<Viewpoint>,
    /// Obstacle sides never viewed well (importance not decayed) with no reachable viewpoint,
    /// and frontiers with no reachable goal.
    pub unreachable: usize,
}

impl Scoring<'_> {
    fn norm(&self) -> Normalisation {
        let r = &self.ctx.config.robot;
        let m = self.memory.config();
        Normalisation::for_camera(r.fov_rad, r.range_m, m.obstacle_bin_m, m.area_cell_m)
    }

    /// Scores a viewpoint at `cell` facing `heading_rad`.
    fn score(
        &self,
        target: Target,
        cell: usize,
        heading_rad: f64,
        line: Option<&ConstructionLine>,
    ) -> Option<Viewpoint> {
        let robot_cfg = &self.ctx.config.robot;
        let area = self.memory.area();
        let position = self.layer.centre(cell);
        let pose = Pose {
            position,
            heading_rad,
        };
        let camera = robot_cfg.camera_pose(&pose);
        let cells = area.visible_cells(
            &camera,
            robot_cfg.fov_rad,
            robot_cfg.range_m,
            self.occlusion,
        );
        let cell_m2 = area.cell_m().powi(2);
        let new_m2 = cells.iter().filter(|&&i| !area.is_seen(i)).count() as f64 * cell_m2;
        let (io, oi_rel, untested) = match (target, line) {
            (Target::Side(key), Some(line)) => {
                let centres = bin_centres(line, self.memory.config().obstacle_bin_m);
                let bins = visible_bins(
                    line,
                    key.2,
                    &centres,
                    &camera,
                    robot_cfg.fov_rad,
                    robot_cfg.range_m,
                    self.occlusion,
                );
                if bins.is_empty() {
                    return None;
                }
                let empty = ObstacleHistogram::default();
                let hist = self.memory.obstacle(&key).unwrap_or(&empty);
                (
                    obstacle_view_improvement(hist, &bins),
                    (self.importance)(&key).min(self.settings.max_importance_ratio),
                    line.co >= 1.0 - 1e-9,
                )
            }
            _ => (0.0, 1.0, false),
        };
        let ia = area_view_improvement(area, camera.position, &cells);
        let ip = grouped_similarity(&camera, self.views, self.similarity_radius_m);
        let norm = self.norm();
        let (io_n, ia_n, ip_n) = norm.apply(io, ia, ip);
        let gain = oi_rel * (io_n + ia_n);
        let s = self.settings;
        let informative = gain.is_finite()
            && gain >= s.min_gain
            && (new_m2 >= s.min_new_m2 || io_n >= s.min_io_n);
        let path_m = self.layer.cost_m(cell)?;
        let robot = self.ctx.robot;
        let d = position - robot.position;
        let turns = if d.length() > 1e-6 {
            let dir = d.y.atan2(d.x);
            angle_between(robot.heading_rad, dir).abs() + angle_between(dir, heading_rad).abs()
        } else {
            angle_between(robot.heading_rad, heading_rad).abs()
        };
        let time_s = s.motion.drive_s(path_m) + s.motion.turn_s(turns) + s.motion.view_s;
        let utility = gain * (-time_s / s.half_life_s * std::f64::consts::LN_2).exp();
        Some(Viewpoint {
            target,
            cell,
            position,
            heading_rad,
            line: line.copied(),
            io,
            ia,
            ip,
            io_n,
            ia_n,
            ip_n,
            oi_rel,
            new_m2,
            untested,
            predicted_cells: cells.len(),
            gain,
            time_s,
            path_m,
            utility,
            informative,
        })
    }

    /// The obstacle-side viewpoints of `line` (see the module doc), reachable ones scored;
    /// the second value counts the sides never viewed well that have none.
    fn side_viewpoints(&self, line: &ConstructionLine) -> (Vec<Viewpoint>, usize) {
        let s = self.settings;
        let fov = self.ctx.config.robot.fov_rad;
        let length = line.segment.length();
        let standoff =
            (length / (2.0 * (0.4 * fov).tan())).clamp(s.standoff_min_m, s.standoff_max_m);
        let stations: &[f64] = if length > 2.0 * s.standoff_max_m {
            &[0.25, 0.5, 0.75]
        } else {
            &[0.5]
        };
        let mut out = Vec::new();
        let mut unreachable = 0;
        for side in [Side::Left, Side::Right] {
            let key = (line.a, line.b, side);
            let normal = side.normal(line);
            let before = out.len();
            for &t in stations {
                let foot = line.segment.a + line.segment.delta() * t;
                let ideal = foot + normal * standoff;
                let Some(cell) = self.layer.nearest_reachable(ideal, s.snap_m) else {
                    continue;
                };
                let p = self.layer.centre(cell);
                if Side::of(line, p) != side {
                    continue;
                }
                let w = foot - p;
                if let Some(v) = self.score(Target::Side(key), cell, w.y.atan2(w.x), Some(line)) {
                    out.push(v);
                }
            }
            // A side never viewed well with no reachable viewpoint, whose viewpoint lies in the
            // region on floor nobody has seen: there is something left to see there.
            let ideal = line.segment.midpoint() + normal * standoff;
            let area = self.memory.area();
            if out.len() == before
                && (self.importance)(&key) >= 1.0
                && self.ctx.region.contains(ideal)
                && area.cell_of(ideal).is_some_and(|i| !area.is_seen(i))
            {
                unreachable += 1;
            }
        }
        (out, unreachable)
    }

    /// The frontier viewpoints (see the module doc); the second value counts frontiers with
    /// no reachable goal.
    fn frontier_viewpoints(
        &self,
        occupancy: &OccupancyGrid,
        excluded: &Excluded<'_>,
    ) -> (Vec<Viewpoint>, usize) {
        let area = self.memory.area();
        let cell_m = area.cell_m();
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
                let goal = centres
                    .iter()
                    .filter_map(|&c| self.layer.nearest_reachable(c, GOAL_REACH_M))
                    .filter(|&g| !excluded(self.layer.centre(g), None))
                    .min_by(|&a, &b| {
                        (self.layer.centre(a) - centroid)
                            .length()
                            .total_cmp(&(self.layer.centre(b) - centroid).length())
                            .then(a.cmp(&b))
                    })?;
                (0..8)
                    .filter_map(|k| {
                        let h = -std::f64::consts::PI + k as f64 * std::f64::consts::FRAC_PI_4;
                        self.score(Target::Frontier(cells[0]), goal, h, None)
                    })
                    .fold(None, |best: Option<Viewpoint>, v| match best {
                        Some(b) if b.new_m2 >= v.new_m2 => Some(b),
                        _ => Some(v),
                    })
            })
            .collect();
        let unreachable = scored.iter().filter(|v| v.is_none()).count();
        (scored.into_iter().flatten().collect(), unreachable)
    }

    /// Every viewpoint of this decision: obstacle sides anywhere, then frontiers.
    pub fn generate(&self, occupancy: &OccupancyGrid, excluded: &Excluded<'_>) -> Viewpoints {
        let lines: Vec<ConstructionLine> = self.ctx.map.obstacles().collect();
        let per_line: Vec<(Vec<Viewpoint>, usize)> =
            lines.par_iter().map(|l| self.side_viewpoints(l)).collect();
        let mut out = Viewpoints::default();
        for (vs, u) in per_line {
            out.reachable.extend(
                vs.into_iter()
                    .filter(|v| !excluded(v.position, Some(v.heading_rad))),
            );
            out.unreachable += u;
        }
        let (fs, u) = self.frontier_viewpoints(occupancy, excluded);
        out.reachable.extend(fs);
        out.unreachable += u;
        out
    }
}

/// Relative importance for [`Scoring::importance`]: Oi / 100.
pub fn relative_importance(oi: f64) -> f64 {
    oi / INITIAL_IMPORTANCE
}
