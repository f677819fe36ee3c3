//! How much margin pose doubt means: the one place where the localiser's uncertainty becomes
//! metres (and radians) of clearance.
//!
//! Every consumer of the pose doubt that keeps a margin for it asks [`doubt_margin`]: the path
//! checks of the safety module (through [`clearance_margin_m`]), the free-space certificates of
//! the station and floor views ([`VIEW_DOUBT_SIGMAS`]) and the floor the body swept. One
//! function, so that what "k σ of doubt" means cannot drift apart between them: a certificate
//! that kept less margin than the path check expects would let a path cross floor that only
//! the wrong pose proved free.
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

/// The σ of pose doubt a view's free-space certificate keeps as margin: 2σ of position on
/// every side and 2σ of heading across every line of sight. Fixed, not the path check's
/// `SafetyConfig::clearance_sigmas`: a certificate stays in the free-space map for every later
/// path, so its margin belongs to the certificate, not to one path check's setting.
pub const VIEW_DOUBT_SIGMAS: f64 = 2.0;

/// A margin for pose doubt: `k σ` of position, metres, and of heading, radians.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DoubtMargin {
    /// `k · σp`, metres.
    pub position_m: f64,
    /// `k · σθ`, radians (metres sideways per metre of range).
    pub heading_rad: f64,
}

/// The margin `k_sigma` standard deviations of `doubt` mean (a negative `k` counts as 0).
pub fn doubt_margin(doubt: &PoseUncertainty, k_sigma: f64) -> DoubtMargin {
    let k = k_sigma.max(0.0);
    DoubtMargin {
        position_m: k * doubt.position_sigma_m,
        heading_rad: k * doubt.heading_sigma_rad,
    }
}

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
    let margin = doubt_margin(&after, k_sigma).position_m;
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

    #[test]
    fn a_path_without_a_drive_keeps_the_doubt_margin_of_the_pose() {
        // Standing still adds no execution error: the path check keeps exactly what the
        // views' certificates keep for the same doubt and k.
        let model = OdometryModel {
            distance_sigma_fraction: 0.02,
            rotation_sigma_rad_per_rad: 0.02,
            ..OdometryModel::default()
        };
        let a = PoseUncertainty {
            position_sigma_m: 0.07,
            heading_sigma_rad: 0.03,
        };
        let m = clearance_margin_m(&a, &model, 3.0, Vec2::X, Vec2::X, 0.0, true);
        let view = doubt_margin(&a, 3.0);
        assert!((m - view.position_m).abs() < 1e-15, "{m} vs {view:?}");
        assert!((view.position_m - 0.21).abs() < 1e-12, "{view:?}");
        assert!((view.heading_rad - 0.09).abs() < 1e-12, "{view:?}");
        assert_eq!(doubt_margin(&a, -1.0), DoubtMargin::default());
    }
}
