//! Standoff views: where to look from to prove floor the camera cannot see from where it stands.
//!
//! A floor camera sees the floor only from a distance on: the image's bottom row shows the
//! floor at [`GroundPlane::nearest_range_m`] (0.92 m ahead of the camera by default), and
//! nothing nearer. The floor a leg needs right in front of the robot — under a wall's end
//! beside a door, say — can be proven only from farther back. Facing it from where the robot
//! stands sees past it; the view that proves it is a step back, facing it.
//!
//! A view *can prove* a spot when the spot lies inside the field of view (less a margin), at a
//! range the floor profile measures (from the nearest floor the image shows to
//! [`USEFUL_RANGE_M`]), with a sight line that crosses no obstacle line or wall face and keeps
//! [`SIGHT_CLEARANCE_M`] from every mapped corner: the floor lemma cuts a wedge at any corner inside it
//! ([`crate::free_space`]), so floor seen just past a corner is not proven by that view.

use super::path_layer::PathLayer;
use crate::exploration::safety::path_is_safe;
use crate::exploration::strategy::StrategyContext;
use crate::observation::GroundPlane;
use vantage_geometry::{Pose, Vec2, wrap_angle};

/// The farthest a standoff view stands from the spot it proves, metres: the floor profile's
/// σ grows with range² (eq F.3), and the certificate's margins with it.
pub const USEFUL_RANGE_M: f64 = 2.5;
/// The spot must lie this much beyond the nearest floor the image shows, metres.
const NEAR_MARGIN_M: f64 = 0.15;
/// The spot's bearing must lie this much inside the field of view's edge, radians (5°).
const EDGE_MARGIN_RAD: f64 = 0.087;
/// Clearance of the sight line from mapped corners, metres.
pub const SIGHT_CLEARANCE_M: f64 = 0.1;
/// Half-width of the sight line that obstacle lines and wall faces may not cross, metres.
const SIGHT_WIDTH_M: f64 = 0.02;

/// True when a view from `camera` (the camera's pose) can prove the floor at `spot` (see the
/// module doc).
pub fn can_prove(
    ctx: &StrategyContext<'_>,
    ground: &GroundPlane,
    camera: &Pose,
    spot: Vec2,
) -> bool {
    let d = spot - camera.position;
    let range = d.length();
    if !(range.is_finite() && range > 0.0) {
        return false;
    }
    let bearing = wrap_angle(d.y.atan2(d.x) - camera.heading_rad);
    if bearing.abs() > 0.5 * ctx.config.robot.fov_rad - EDGE_MARGIN_RAD {
        return false;
    }
    if range < ground.nearest_range_m(bearing) + NEAR_MARGIN_M || range > USEFUL_RANGE_M {
        return false;
    }
    // The sight line, stopped short of the spot (the spot itself may lie near a wall): no
    // obstacle line, feature pair or wall face may cross it, and no corner come near it.
    let end = camera.position + d * ((range - SIGHT_CLEARANCE_M).max(0.0) / range);
    ctx.map.path_is_safe(camera.position, end, SIGHT_WIDTH_M)
        && ctx
            .map
            .features_near_path(camera.position, end, SIGHT_CLEARANCE_M)
            .next()
            .is_none()
}

/// True when some view taken so far can prove `spot`: a view back from it has looked.
pub fn seen_from_afar(ctx: &StrategyContext<'_>, ground: &GroundPlane, spot: Vec2) -> bool {
    ctx.views.iter().any(|v| can_prove(ctx, ground, v, spot))
}

/// The nearest traversable cell of `layer` that a straight drive of at most `max_leg_m` from
/// the robot reaches safely ([`path_is_safe`]) and from which a robot facing `spot` can prove
/// it; `None` when none can. One leg, so that the view from it is the next one: a standoff
/// reached over several moves would be given up as soon as the path ahead looks drivable
/// from a point on the way. Ties go to the lower cell index.
pub fn standoff_cell(
    ctx: &StrategyContext<'_>,
    ground: &GroundPlane,
    layer: &PathLayer,
    spot: Vec2,
    max_leg_m: f64,
) -> Option<Vec2> {
    let robot = ctx.robot.position;
    let mut candidates: Vec<(f64, usize, Vec2)> = layer
        .cells_within(
            spot,
            USEFUL_RANGE_M + ctx.config.robot.camera_in_robot().length(),
        )
        .filter(|&i| layer.is_traversable(i))
        .map(|i| {
            let p = layer.centre(i);
            ((p - robot).length(), i, p)
        })
        .filter(|&(d, _, p)| {
            let e = spot - p;
            let facing = Pose {
                position: p,
                heading_rad: e.y.atan2(e.x),
            };
            d > 1e-3
                && d <= max_leg_m
                && can_prove(ctx, ground, &ctx.config.robot.camera_pose(&facing), spot)
        })
        .collect();
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    candidates
        .into_iter()
        .find(|&(_, _, p)| path_is_safe(ctx, robot, p))
        .map(|(_, _, p)| p)
}
