//! The clearance a path keeps for pose doubt.
//!
//! A path is checked with the robot's radius, the fixed safety margin, and `k` standard
//! deviations of where the robot may really be at the end of the move: the pose uncertainty
//! so far plus the move's own execution error — the rotation's error times the drive
//! (sideways) and the drive's error (along), the propagation of [`super::odometry`]. The
//! margin is a pure function of the doubt, the odometry model and the path, so that every
//! path check can ask for it without holding the localiser.

use super::odometry::OdometryModel;
use crate::robot::{Move, PoseUncertainty};
use vantage_geometry::Vec2;

/// Extra clearance for uncertainty on a straight path from `from` to `to`, metres:
/// `k · √(σp² + (L·√(σθ² + (σr·|ρ|)²))² + (σd·L)²)` with `L` the drive, `ρ` the rotation
/// before it (from `heading_rad` to the drive direction; π when `from` is not the robot's
/// position, `robot_at_from` false, as for a later leg of a multi-leg path). Zero with a
/// perfect odometry model and no uncertainty.
pub fn clearance_margin_m(
    uncertainty: &PoseUncertainty,
    model: &OdometryModel,
    k_sigma: f64,
    from: Vec2,
    to: Vec2,
    heading_rad: f64,
    robot_at_from: bool,
) -> f64 {
    let d = to - from;
    let drive = d.length();
    let rotation = if !robot_at_from {
        std::f64::consts::PI
    } else if drive > 1e-9 {
        vantage_geometry::angle_between(heading_rad, d.y.atan2(d.x)).abs()
    } else {
        0.0
    };
    let after = uncertainty.after_move(
        &Move {
            rotate_rad: rotation,
            drive_m: drive,
            turn_rad: 0.0,
        },
        model,
    );
    let margin = k_sigma.max(0.0) * after.position_sigma_m;
    if margin.is_finite() { margin } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_margin_covers_the_doubt_and_vanishes_without_noise() {
        let model = OdometryModel {
            distance_sigma_fraction: 0.02,
            rotation_sigma_rad_per_rad: 0.02,
            ..OdometryModel::default()
        };
        let a = PoseUncertainty {
            position_sigma_m: 0.05,
            heading_sigma_rad: 0.02,
        };
        let m = clearance_margin_m(&a, &model, 2.0, Vec2::ZERO, Vec2::X, 0.0, true);
        assert!(m >= 2.0 * a.position_sigma_m);
        let none_m = clearance_margin_m(
            &PoseUncertainty::default(),
            &OdometryModel::default(),
            2.0,
            Vec2::ZERO,
            Vec2::X,
            1.0,
            true,
        );
        assert!(none_m.abs() < 1e-15, "{none_m}");
    }
}
