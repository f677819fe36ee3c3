//! Candidate viewpoints (thesis §4.4): for every obstacle side that may be worth a view, a
//! viewpoint for each move distance r ∈ {0, 0.4, 1.2} m (the direction that maximises the
//! angle the side subtends, [`line_viewpoint_direction`]), and at each the view orientations
//! from which the obstacle would be in the field of view; only candidates whose path is safe
//! ([`super::safety`]) and from which the obstacle is visible are kept.

use super::safety::path_is_safe;
use super::strategy::StrategyContext;
use crate::measures::similarity::{ViewPositions, grouped_similarity};
use crate::robot::Move;
use crate::view_memory::obstacle_histogram::{bin_centres, visible_bins};
use crate::view_memory::{Side, SideKey, ViewMemory};
use crate::world_map::ConstructionLine;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2, angle_between};

/// Settings of candidate generation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CandidateConfig {
    /// Move distances r, metres (§4.4: 0, 0.4, 1.2).
    pub moves_m: Vec<f64>,
    /// Radius D of the similarity measure, metres (eq 4.4: 3r, with r the longest move; the
    /// default is 3 × 1.2 m, and a strategy built with other moves sets 3 × their longest).
    pub similarity_radius_m: f64,
}

impl Default for CandidateConfig {
    fn default() -> Self {
        Self {
            moves_m: vec![0.0, 0.4, 1.2],
            similarity_radius_m: 3.6,
        }
    }
}

/// One candidate: a move, the pose it reaches and what the camera would see there.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The obstacle side the move views.
    pub side: SideKey,
    /// The line itself.
    pub line: ConstructionLine,
    /// Move distance, metres.
    pub r_m: f64,
    /// World direction of the drive, radians.
    pub direction_rad: f64,
    /// Robot position after the move.
    pub target: Vec2,
    /// World view orientation after the move, radians.
    pub view_rad: f64,
    /// The camera pose after the move.
    pub camera: Pose,
    /// The move.
    pub mv: Move,
    /// Obstacle bins visible from the camera pose: (bin, ξ).
    pub visible_bins: Vec<(usize, f64)>,
    /// Bins of the obstacle side.
    pub bins_total: usize,
    /// Area cells visible from the camera pose.
    pub visible_cells: Vec<usize>,
    /// Position similarity Ip (eq 4.4).
    pub similarity: f64,
}

/// The drive direction that maximises the angle the line subtends from the end of a move of
/// `r_m` (the opening case of Chapter 3, J2 = tan(ψ1 − ψ2), eq 3.12), with the end on `side`.
/// `None` when no direction ends on that side.
///
/// Why not [`crate::nbv::opening_viewpoint`]: Chapter 3 has no side to end on (the far side of
/// an obstacle is a candidate of its own here, §4.4), and it maximises the tangent, which the
/// nbv module saturates past 90° so that every position close to a short obstacle ties. Using
/// it where its target fell on the right side was tried: `complex` then stopped at 83 % area
/// instead of 99.5 % (`scripts/thesis-table.sh`), so the angle itself is maximised here.
pub fn line_viewpoint_direction(
    robot: Vec2,
    line: &ConstructionLine,
    side: Side,
    r_m: f64,
) -> Option<f64> {
    let subtended = |theta: f64| {
        let p = robot + Vec2::from_angle(theta) * r_m;
        if Side::of(line, p) != side {
            return -1.0;
        }
        let (u, v) = (line.segment.a - p, line.segment.b - p);
        angle_between(u.y.atan2(u.x), v.y.atan2(v.x)).abs()
    };
    // A coarse scan, then golden-section refinement around the best sample.
    let n = 72;
    let step = std::f64::consts::TAU / n as f64;
    let (mut best, mut best_v) = (0.0, -1.0);
    for k in 0..n {
        let t = k as f64 * step;
        let v = subtended(t);
        if v > best_v {
            best = t;
            best_v = v;
        }
    }
    if best_v < 0.0 {
        return None;
    }
    let (mut lo, mut hi) = (best - step, best + step);
    let g = 0.618_033_988_75;
    for _ in 0..30 {
        let (m1, m2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if subtended(m1) >= subtended(m2) {
            hi = m2
        } else {
            lo = m1
        }
    }
    let t = 0.5 * (lo + hi);
    Some(if subtended(t) >= best_v { t } else { best })
}

/// All candidates for the current state, in a deterministic order (side, r, orientation).
pub fn generate(
    ctx: &StrategyContext<'_>,
    memory: &ViewMemory,
    config: &CandidateConfig,
) -> Vec<Candidate> {
    let robot_cfg = &ctx.config.robot;
    let bin_m = memory.config().obstacle_bin_m;
    // A line farther than this from the robot has no bin within range of any candidate's
    // camera (the camera lies within the longest move plus its offset of the robot), so it
    // gives no candidate: only the obstacles near the robot are tried.
    let sight_reach_m = config.moves_m.iter().copied().fold(0.0, f64::max)
        + robot_cfg.camera_in_robot().length()
        + robot_cfg.range_m
        + 1e-6;
    let lines: Vec<ConstructionLine> = if sight_reach_m.is_finite() {
        ctx.map
            .obstacles_near(ctx.robot.position, sight_reach_m)
            .collect()
    } else {
        ctx.map.obstacles().collect()
    };
    // Eq 4.4 sums over the views within D of a candidate's camera, and every candidate's
    // camera lies within the longest move plus the camera's offset of the robot: the views
    // farther than that plus D from the robot never count. They are dropped once per
    // decision, and the rest grouped by position (see `ViewPositions`), so a decision late in
    // a long run costs the distinct positions near the robot, not every view so far.
    let reach_m = config.moves_m.iter().copied().fold(0.0, f64::max)
        + robot_cfg.camera_in_robot().length()
        + config.similarity_radius_m
        + 1e-6;
    let nearby_views = ViewPositions::new(
        ctx.views
            .iter()
            .filter(|v| (v.position - ctx.robot.position).length() < reach_m),
    );
    let per_line = |line: &ConstructionLine| -> Vec<Candidate> {
        let mut out = Vec::new();
        let centres = bin_centres(line, bin_m);
        for side in [Side::Left, Side::Right] {
            let key = (line.a, line.b, side);
            for &r in &config.moves_m {
                let target_and_dir = if r <= 0.0 {
                    Some((ctx.robot.position, ctx.robot.heading_rad))
                } else {
                    line_viewpoint_direction(ctx.robot.position, line, side, r)
                        .map(|d| (ctx.robot.position + Vec2::from_angle(d) * r, d))
                };
                let Some((target, direction)) = target_and_dir else {
                    continue;
                };
                if Side::of(line, target) != side || !path_is_safe(ctx, ctx.robot.position, target)
                {
                    continue;
                }
                for view in view_orientations(target, line, robot_cfg.fov_rad) {
                    if r <= 0.0
                        && angle_between(ctx.robot.heading_rad, view).abs() < 2f64.to_radians()
                    {
                        continue; // not a move
                    }
                    let robot_pose = Pose {
                        position: target,
                        heading_rad: view,
                    };
                    let camera = robot_cfg.camera_pose(&robot_pose);
                    let visible = visible_bins(
                        line,
                        side,
                        &centres,
                        &camera,
                        robot_cfg.fov_rad,
                        robot_cfg.range_m,
                        memory.occlusion(),
                    );
                    if visible.is_empty() {
                        continue;
                    }
                    let cells = memory.area().visible_cells(
                        &camera,
                        robot_cfg.fov_rad,
                        robot_cfg.range_m,
                        memory.occlusion(),
                    );
                    let similarity =
                        grouped_similarity(&camera, &nearby_views, config.similarity_radius_m);
                    out.push(Candidate {
                        side: key,
                        line: *line,
                        r_m: r,
                        direction_rad: direction,
                        target,
                        view_rad: view,
                        camera,
                        mv: Move::towards(&ctx.robot, direction, r, view),
                        visible_bins: visible,
                        bins_total: centres.len(),
                        visible_cells: cells,
                        similarity,
                    });
                }
            }
        }
        out
    };
    // Lines are independent: score them on every core, keep the order (deterministic).
    lines.par_iter().map(per_line).collect::<Vec<_>>().concat()
}

/// The view orientations at `target` that put the line in the field of view: facing its
/// middle, and turned so that either end sits just inside the edge of the view.
pub fn view_orientations(target: Vec2, line: &ConstructionLine, fov_rad: f64) -> Vec<f64> {
    let dir = |p: Vec2| (p - target).y.atan2((p - target).x);
    let mid = dir(line.segment.midpoint());
    let (da, db) = (dir(line.segment.a), dir(line.segment.b));
    let inset = fov_rad / 2.0 * 0.8;
    let mut out = vec![mid];
    for end in [da, db] {
        let off = angle_between(mid, end);
        // Turn towards the end so that it lies `inset` inside the view's edge.
        let o = vantage_geometry::wrap_angle(end - off.signum() * inset);
        if out
            .iter()
            .all(|v: &f64| angle_between(*v, o).abs() > 5f64.to_radians())
        {
            out.push(o);
        }
    }
    out
}
