//! Viewpoints anywhere reachable, each scored with the information terms of the joint
//! improvement (eq 5.1) as its gain and weighed against the time it takes to get there
//! (thesis §6.2).
//!
//! # Where the viewpoints are
//!
//! - **Obstacle sides.** For every side of every obstacle line (Co ≥ 0.7), anywhere in the map:
//!   a viewpoint in front of the line at the stand-off from which the line fills 80 % of the
//!   field of view, `d = L / (2 tan(0.4 · fov))`, clamped to
//!   [[`PlannerSettings::standoff_min_m`], [`PlannerSettings::standoff_max_m`]]; facing the
//!   line. Lines longer than twice the longest stand-off get three viewpoints, at a quarter,
//!   half and three quarters of their length. Where that point is not reachable, nearer
//!   points and points turned up to 60° off the perpendicular are tried. This is the
//!   opening case of Chapter 3 (eq 3.12: the position that maximises the angle the opening subtends lies on its
//!   perpendicular bisector) with the distance left free, as §6.2 asks; the point is then
//!   moved to the nearest reachable cell of the path layer within
//!   [`PlannerSettings::snap_m`].
//! - **The boundary of the seen area.** For every frontier of the occupancy grid at least
//!   [`crate::exploration::strategies::frontier::MIN_FRONTIER_SIZE_M`] long: the reachable
//!   cell nearest its centroid within [`PlannerSettings::standoff_max_m`] of one of its
//!   cells, and [`FRONTIER_GOALS`] − 1 more spread over the reachable cells near it, facing
//!   whichever of eight headings sees the most unseen area from whichever of them. A
//!   frontier with no reachable cell that near is looked at from the reachable cells nearest
//!   [`FRONTIER_SAMPLES`] of its cells within the camera's range. (The frontier
//!   peers stand within 1 m of a frontier; a camera sees it from farther, and under the
//!   certified rule the proven floor can end metres short of the seen area, as at the
//!   mouth of a corridor seen but not yet looked down.)
//! - **Here.** The robot's own cell, facing each of eight headings: a turn costs no
//!   distance and little time, so a view that a turn alone would improve is taken first.
//!
//! # Gain
//!
//! The gain is `Oi · (Ĩo + Ĩa)`, eq 5.1's information terms (Ĩo times
//! [`PlannerSettings::io_weight`], 1 by default), evaluated at the viewpoint with
//! the view memory as it is, the views predicted through **hypotheses** — obstacle lines no
//! line of sight has crossed and no target view has seen well ([`is_hypothesis`]) — so that
//! a view which would test one scores the unseen area behind it. Deviations, each for a
//! reason:
//! - E5's `1 − Ĩp` is left out. It is a constant offset that does not change the thesis'
//!   local argmax (every candidate costs the same there), but under a cost discount it
//!   rewards nearness whatever a view would show; and Ĩp, a count of views nearby, vetoes
//!   views of much unseen floor only because the robot has passed near. Io and Ia already
//!   discount what earlier views saw (their products over views, eqs 4.2–4.3).
//! - `Oi` enters relative to the initial importance (100) and capped at
//!   [`PlannerSettings::max_importance_ratio`]: importance grows by the surprise in m² with
//!   no bound (§5.2.1), and uncapped, one surprise would be worth crossing the building for.
//!   A frontier viewpoint has no obstacle. With the floor boundary it counts as the most
//!   important side may ([`PlannerSettings::frontier_importance_ratio`], 10): Oi is the
//!   pioneering instinct, grown by the surprise of views, and the unseen floor beyond a
//!   frontier the floor boundary drew is what every surprise came from. Counted as a side
//!   never seen (1), the sides a surprising view had found outbid the frontiers tenfold, and
//!   the robot toured every obstacle's sides before the building's unseen rooms
//!   (Explore-Bench `corner`: 229 of 238 m to 95 % driven to side targets; docs/planning.md).
//!   With the corner camera alone it counts as a side never seen: its seen-area histogram
//!   reaches through walls it has not mapped, so its frontiers are weak evidence of unseen
//!   floor, and the corner camera maps by viewing sides (weighted first, `basic` took 75 m
//!   to 99 % instead of 41, and `complex` stopped at 87.6 %).
//! - Within [`LOCAL_REACH_M`] of the robot (the thesis' longest move) Io is eq 4.2 and Ia
//!   eq 4.3; farther away Io counts only the bins of the side no view has seen, and Ia only
//!   the cells no view has seen (each worth 1, the empty product). Seeing a seen wall or seen
//!   floor from a better angle is worth a step, as in Chapter 5, but not a trip across the
//!   building: with the full Io, re-views of the walls near the robot outbid a far frontier
//!   worth twice as much once the discount was applied; with the full Ia, in an open hall
//!   whose walls lie beyond the camera's range, the robot drove to views of floor it had
//!   seen from other directions, and saw less new floor per metre than frontier
//!   (docs/planning.md).
//! - A viewpoint is **informative** only when it would see at least
//!   [`PlannerSettings::min_new_m2`] of unseen area, improve its side's histogram by
//!   Ĩo ≥ [`PlannerSettings::min_io_n`]; and its gain must reach
//!   [`PlannerSettings::min_gain`]. Ia also rewards seeing seen floor from new directions, so
//!   without this gate some viewpoint would always look worth a trip and no run would end.
//!   A frontier goal the robot has not stood at stays informative, at the smallest gain,
//!   whatever the prediction (the map it uses is incomplete).
//!
//! When views must prove the floor ([`FloorTrust::needs_looking`]) and the camera reports the
//! floor boundary, the floor a view would prove (in view, within the boundary's reach, not
//! yet trusted) counts beside the unseen area, in the gate and in the gain (normalised like
//! Ia): the rule crosses only floor that views proved or rays saw, so such a view opens the
//! way on as a view of unseen floor does.
//!
//! # Utility
//!
//! `U = gain · 2^(−t / T½)`, with `t` the seconds to get there and look (the path length at
//! the drive speed, the turns at the turn rate, one view; [`super::MotionModel`]) and `T½`
//! [`PlannerSettings::half_life_s`]. An exponential discount, not gain per second, because
//! gain per second favours any tiny gain next to the robot (its time is near zero) and keeps
//! the robot dithering, the very failure of the local strategy; with the discount a viewpoint
//! twice as far away must be worth a fixed factor more, whatever the scale of the gains.

pub use super::frontier_viewpoints::{FRONTIER_GOALS, FRONTIER_SAMPLES};
pub use super::hypotheses::{is_hypothesis, optimistic_occlusion, relative_importance};
use super::occupancy_grid::OccupancyGrid;
use super::path_layer::PathLayer;
pub use super::settings::{PlannerSettings, TOUR_SIZE};
pub use super::visited::{VISITED_HEADING_RAD, VISITED_RADIUS_M, Visited};
use crate::exploration::safety::FloorTrust;
use crate::exploration::strategy::StrategyContext;
use crate::measures::area_view::area_view_improvement;
use crate::measures::joint::Normalisation;
use crate::measures::obstacle_view::obstacle_view_improvement;
use crate::measures::similarity::{ViewPositions, grouped_similarity};
use crate::view_memory::obstacle_histogram::{bin_centres, visible_bins};
use crate::view_memory::{ObstacleHistogram, OcclusionGrid, Side, SideKey, ViewMemory};
use crate::world_map::ConstructionLine;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2, angle_between};

/// The longest move of the thesis' candidates (§4.4: r = 1.2 m), metres: within it a side's
/// Io counts in full, beyond it only the bins no view has seen.
pub const LOCAL_REACH_M: f64 = 1.2;

/// Where an obstacle viewpoint is looked for, in order: (turn from the side's normal in
/// degrees, share of the stand-off).
const STANDOFF_TRIES: [(f64, f64); 9] = [
    (0.0, 1.0),
    (0.0, 0.5),
    (30.0, 1.0),
    (-30.0, 1.0),
    (30.0, 0.5),
    (-30.0, 0.5),
    (60.0, 1.0),
    (-60.0, 1.0),
    (0.0, 1.5),
];

/// What a viewpoint looks at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Target {
    /// A side of an obstacle line.
    Side(SideKey),
    /// The boundary of the seen area: a frontier, by its first cell.
    Frontier(usize),
    /// A turn on the spot to one of eight headings (k · 45° from −180°): the r = 0
    /// candidates of §4.4, which cost no distance.
    Here(usize),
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
    /// Floor in view that is seen but not proven free, within the floor boundary's reach,
    /// under the certified rule (0 otherwise), m².
    pub proves_m2: f64,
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

/// What a view from a cell would see: the first part of scoring it, enough to compare the
/// headings of a frontier goal ([`Scoring::in_view`]).
pub(super) struct InView {
    /// The cell the robot stands on.
    pub cell: usize,
    /// View heading, radians.
    pub heading_rad: f64,
    /// The camera's pose.
    pub camera: Pose,
    /// Area cells in view.
    pub cells: Vec<usize>,
    /// [`Viewpoint::new_m2`].
    pub new_m2: f64,
    /// [`Viewpoint::proves_m2`].
    pub proves_m2: f64,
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

/// Viewpoints of this decision and what the planner could not reach.
#[derive(Debug, Clone, Default)]
pub struct Viewpoints {
    /// Reachable viewpoints, scored, in generation order (sides by line, then frontiers).
    pub reachable: Vec<Viewpoint>,
    /// Obstacle sides never viewed well (importance not decayed) with no reachable viewpoint,
    /// and frontiers with no reachable goal or only goals already looked from.
    pub unreachable: usize,
}

impl Scoring<'_> {
    fn norm(&self) -> Normalisation {
        let r = &self.ctx.config.robot;
        let m = self.memory.config();
        Normalisation::for_camera(r.fov_rad, r.range_m, m.obstacle_bin_m, m.area_cell_m)
    }

    /// Scores a viewpoint at `cell` facing `heading_rad`.
    pub(super) fn score(
        &self,
        target: Target,
        cell: usize,
        heading_rad: f64,
        line: Option<&ConstructionLine>,
    ) -> Option<Viewpoint> {
        self.score_view(target, line, self.in_view(cell, heading_rad))
    }

    /// What a view from `cell` facing `heading_rad` would see.
    pub(super) fn in_view(&self, cell: usize, heading_rad: f64) -> InView {
        let robot_cfg = &self.ctx.config.robot;
        let area = self.memory.area();
        let pose = Pose {
            position: self.layer.centre(cell),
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
        // When views must prove the floor, the floor boundary proves it, and floor in view
        // but not trusted is floor the robot may not cross: a view that proves it opens the
        // way as a view of unseen floor does.
        let trust = FloorTrust::of(self.ctx);
        let proves_m2 = match self.ctx.config.sensing.floor {
            Some(plane) if trust.needs_looking() => {
                let reach = plane.max_range_m;
                cells
                    .iter()
                    .filter(|&&i| {
                        let c = area.centre(i);
                        area.is_seen(i)
                            && (c - camera.position).length() <= reach
                            && !trust.is_trusted(self.ctx.free, c)
                    })
                    .count() as f64
                    * cell_m2
            }
            _ => 0.0,
        };
        InView {
            cell,
            heading_rad,
            camera,
            cells,
            new_m2,
            proves_m2,
        }
    }

    /// Scores the viewpoint of `view`.
    pub(super) fn score_view(
        &self,
        target: Target,
        line: Option<&ConstructionLine>,
        view: InView,
    ) -> Option<Viewpoint> {
        let robot_cfg = &self.ctx.config.robot;
        let area = self.memory.area();
        let InView {
            cell,
            heading_rad,
            camera,
            cells,
            new_m2,
            proves_m2,
        } = view;
        let position = self.layer.centre(cell);
        let cell_m2 = area.cell_m().powi(2);
        let path_m = self.layer.cost_m(cell)?;
        // Within the thesis' reach Io and Ia are eqs 4.2 and 4.3; beyond it, a trip is worth
        // what no view has seen (see the module doc).
        let local = path_m <= LOCAL_REACH_M;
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
                let io = if local {
                    obstacle_view_improvement(hist, &bins)
                } else {
                    bins.iter()
                        .filter(|(i, _)| hist.bins.get(*i).is_none_or(|b| b.is_empty()))
                        .count() as f64
                };
                (
                    io,
                    (self.importance)(&key).min(self.settings.max_importance_ratio),
                    line.co >= 1.0 - 1e-9,
                )
            }
            (Target::Frontier(_), _) if self.ctx.config.sensing.floor.is_some() => {
                (0.0, self.settings.frontier_importance_ratio, false)
            }
            _ => (0.0, 1.0, false),
        };
        let ia = if local {
            area_view_improvement(area, camera.position, &cells)
        } else {
            new_m2 / cell_m2
        };
        let ip = grouped_similarity(&camera, self.views, self.similarity_radius_m);
        let norm = self.norm();
        let (io_n, ia_n, ip_n) = norm.apply(io, ia, ip);
        let proves_n = (proves_m2 / (norm.ia_max * cell_m2)).clamp(0.0, 1.0);
        let s = self.settings;
        let io_w = s.io_weight * io_n;
        let gain = oi_rel * (io_w + (ia_n + proves_n).min(1.0));
        let informative = gain.is_finite()
            && gain >= s.min_gain
            && (new_m2 + proves_m2 >= s.min_new_m2 || io_w >= s.min_io_n);
        let robot = self.ctx.robot;
        let d = position - robot.position;
        let turns = if d.length() > 1e-6 {
            let dir = d.y.atan2(d.x);
            angle_between(robot.heading_rad, dir).abs() + angle_between(dir, heading_rad).abs()
        } else {
            angle_between(robot.heading_rad, heading_rad).abs()
        };
        let time_s = s.motion.drive_s(path_m) + s.motion.turn_s(turns) + s.motion.view_s;
        let utility = gain * self.discount(time_s);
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
            proves_m2,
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
                // The stand-off on the perpendicular first; failing that, the same distance
                // and nearer, turned up to 60° either way (a side whose perpendicular runs
                // into a wall or unproven floor is still seen obliquely).
                let cell = STANDOFF_TRIES.iter().find_map(|&(turn_deg, share)| {
                    let d = (standoff * share).max(s.standoff_min_m);
                    let dir = Vec2::from_angle(turn_deg.to_radians()).rotate(normal);
                    let cell = self.layer.nearest_reachable(foot + dir * d, s.snap_m)?;
                    (Side::of(line, self.layer.centre(cell)) == side).then_some(cell)
                });
                let Some(cell) = cell else {
                    continue;
                };
                let w = foot - self.layer.centre(cell);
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

    /// The utility's time discount `2^(−t / T½)`.
    pub(super) fn discount(&self, time_s: f64) -> f64 {
        (-time_s / self.settings.half_life_s * std::f64::consts::LN_2).exp()
    }

    /// Every viewpoint of this decision: obstacle sides anywhere, then frontiers.
    pub fn generate(&self, occupancy: &OccupancyGrid, visited: &Visited) -> Viewpoints {
        let lines: Vec<ConstructionLine> = self.ctx.map.obstacles().collect();
        let per_line: Vec<(Vec<Viewpoint>, usize)> =
            lines.par_iter().map(|l| self.side_viewpoints(l)).collect();
        let mut out = Viewpoints::default();
        for (vs, u) in per_line {
            out.reachable.extend(
                vs.into_iter()
                    .filter(|v| !visited.excludes(v.position, v.heading_rad)),
            );
            out.unreachable += u;
        }
        let (fs, u) = self.frontier_viewpoints(occupancy, visited);
        out.reachable.extend(fs);
        let here: Vec<Viewpoint> = (0..8)
            .into_par_iter()
            .filter_map(|k| self.score(Target::Here(k), self.layer.start(), heading_of(k), None))
            .collect();
        out.reachable.extend(
            here.into_iter()
                .filter(|v| !visited.excludes(v.position, v.heading_rad)),
        );
        out.unreachable += u;
        out
    }
}

/// The k-th of eight headings, radians: −180° + k · 45°.
pub(super) fn heading_of(k: usize) -> f64 {
    -std::f64::consts::PI + k as f64 * std::f64::consts::FRAC_PI_4
}
