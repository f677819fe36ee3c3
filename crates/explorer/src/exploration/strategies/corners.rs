//! The corner strategy of §3.5.4: the operator-guided exploration of Fig 3.16 with the
//! operator replaced by the rule of §3.5.3.
//!
//! Each move has the fixed length `r`. The targets are the openings and single corners
//! visible from the current position whose threshold the robot's path has not crossed:
//! - an *opening* is a construction line wide enough for the robot, between two features that
//!   each end an obstacle, that occludes a region (unseen area behind it, as the robot sees
//!   it) or is already known to be open (Co < 0.7);
//! - a *single corner* is a feature that ends exactly one obstacle line; its wall side is the
//!   side that line runs off to, as seen from the robot (§3.5.2).
//!
//! The direction maximises the summed utility JN (eq 3.33) over all targets ("utilities
//! summed", §3.5.4). If the path in that direction is not safe, the next best direction of the
//! utility curve that is safe is taken. The thesis ignores the field of view here; the command
//! line gives this strategy an all-round camera for that reason.

use crate::exploration::Termination;
use crate::exploration::safety::path_is_safe;
use crate::exploration::strategy::{Decision, Strategy, StrategyContext};
use crate::nbv::{
    Corner, Opening, ViewTarget, WallSide, path_crossed_opening, targets_viewpoint, utility_curve,
};
use crate::robot::Move;
use crate::view_memory::ViewMemory;
use crate::world_map::FeatureId;
use vantage_geometry::{Segment, Vec2};

/// Depth of the band behind a line searched for unseen area, metres.
const OCCLUDED_BAND_M: f64 = 1.0;
/// Unseen area behind a line that makes it an opening worth looking through, m².
const OCCLUDED_MIN_M2: f64 = 0.5;

/// Directions sampled when the best direction is not safe.
const FALLBACK_SAMPLES: usize = 72;

/// The §3.5.4 corner strategy with move length `r_m`.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct CornersStrategy {
    r_m: f64,
    staleness: crate::exploration::stopping::Staleness,
}

/// Moves without a new feature or new seen area after which the corner strategy stops (the
/// same rule as the view-improvement strategies' default).
pub const STALE_MOVES: usize = 100;

impl CornersStrategy {
    /// Moves of `r_m` metres (the thesis uses 2 m in Fig 3.16).
    pub fn new(r_m: f64) -> Self {
        Self {
            r_m,
            staleness: Default::default(),
        }
    }

    /// The targets of §3.5.3 for the current state: those visible from the current position,
    /// or, when none is (an operator would then point elsewhere), every uncrossed one.
    pub fn targets(&self, ctx: &StrategyContext<'_>, memory: &ViewMemory) -> Vec<ViewTarget> {
        let visible = self.targets_with(ctx, memory, true);
        if visible.is_empty() {
            self.targets_with(ctx, memory, false)
        } else {
            visible
        }
    }

    fn targets_with(
        &self,
        ctx: &StrategyContext<'_>,
        memory: &ViewMemory,
        need_visible: bool,
    ) -> Vec<ViewTarget> {
        let map = ctx.map;
        let robot = ctx.robot.position;
        let threshold = map.config().obstacle_co;
        let path: Vec<Segment> = ctx
            .path
            .windows(2)
            .map(|w| Segment::new(w[0].position, w[1].position))
            .collect();
        let mut obstacle_ends: std::collections::BTreeMap<FeatureId, Vec<FeatureId>> =
            Default::default();
        for l in map.obstacles() {
            obstacle_ends.entry(l.a).or_default().push(l.b);
            obstacle_ends.entry(l.b).or_default().push(l.a);
        }
        let visible =
            |id: FeatureId| !need_visible || map.is_visible(robot, map.anchor(id), Some(id));
        let min_gap = 2.0 * ctx.config.robot.radius_m + ctx.config.safety.margin_m;
        let mut targets = Vec::new();
        for l in map.lines() {
            if l.segment.length() < min_gap {
                continue;
            }
            // An opening occludes a region (unseen area behind it, seen from the robot's side)
            // or is a gap already known to be open (Co < 0.7).
            let front = crate::view_memory::Side::of(&l, robot).normal(&l);
            let occludes = memory
                .area()
                .unseen_behind(&l.segment, front, OCCLUDED_BAND_M)
                >= OCCLUDED_MIN_M2;
            if l.co >= threshold && !occludes {
                continue;
            }
            if !(obstacle_ends.contains_key(&l.a)
                && obstacle_ends.contains_key(&l.b)
                && visible(l.a)
                && visible(l.b))
            {
                continue;
            }
            let opening = Opening {
                a: l.segment.a,
                b: l.segment.b,
            };
            if !path_crossed_opening(&path, &opening) {
                targets.push(ViewTarget::Opening(opening));
            }
        }
        for (&id, others) in &obstacle_ends {
            if others.len() != 1 || !visible(id) {
                continue;
            }
            let corner = map.anchor(id);
            let wall = map.anchor(others[0]) - corner;
            let side = if (corner - robot).perp_dot(wall) > 0.0 {
                WallSide::Left
            } else {
                WallSide::Right
            };
            if (corner - robot).length() > 1e-6 {
                targets.push(ViewTarget::Corner(Corner {
                    position: corner,
                    wall: Some(side),
                }));
            }
        }
        targets
    }
}

impl Strategy for CornersStrategy {
    fn save_state(&self) -> Option<crate::exploration::StrategyState> {
        Some(crate::exploration::StrategyState::Corners(Box::new(
            self.clone(),
        )))
    }

    fn name(&self) -> &str {
        "corners"
    }

    fn decide(&mut self, ctx: &StrategyContext<'_>) -> Result<Decision, Termination> {
        let memory = ctx.memory;
        if self.staleness.stalled(
            memory.area().seen_cells(),
            ctx.map.features().len(),
            STALE_MOVES,
        ) {
            return Err(Termination::Converged);
        }
        let targets = self.targets(ctx, memory);
        let robot = ctx.robot.position;
        // The thesis keeps r fixed; where no direction of length r is safe (a wall just
        // ahead), we try r/2 and r/4 before giving up.
        let mut chosen = None;
        for r in [self.r_m, self.r_m / 2.0, self.r_m / 4.0] {
            let safe = |dir: f64| path_is_safe(ctx, robot, robot + Vec2::from_angle(dir) * r);
            chosen = match targets_viewpoint(robot, &targets, r) {
                Some(v) if safe(v.direction_rad) => Some((v.direction_rad, v.utility, r)),
                Some(_) => {
                    let mut curve = utility_curve(robot, &targets, r, FALLBACK_SAMPLES);
                    curve.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.total_cmp(&b.0)));
                    curve
                        .into_iter()
                        .find(|(t, u)| u.is_finite() && safe(*t))
                        .map(|(t, u)| (t, u, r))
                }
                None => None,
            };
            if chosen.is_some() {
                break;
            }
        }
        let Some((direction, utility, r)) = chosen else {
            return Err(Termination::NoCandidate);
        };
        Ok(Decision {
            mv: Move::towards(&ctx.robot, direction, r, direction),
            label: "corners".into(),
            obstacle: None,
            target: Some(robot + Vec2::from_angle(direction) * r),
            score: utility,
            parts: vec![
                ("JN".into(), utility),
                ("targets".into(), targets.len() as f64),
            ],
            candidates: targets.len(),
            considered: Vec::new(),
            leg: Default::default(),
            plan: Vec::new(),
            tour: Vec::new(),
        })
    }
}
