//! The odometry model and the drift it implies: how unsure the robot is of its pose after a
//! move.
//!
//! The thesis' corner experiments (Ch 4–5) assume perfect odometry. A real robot's wheels
//! report each drive with an error proportional to its length and each rotation with an
//! error proportional to its angle (§2.1, §2.7: an error "proportional to the distance that
//! the robot moves and rotates"). Integrated move after move, the heading error grows with
//! the square root of the rotations, and every metre driven with a wrong heading moves the
//! position sideways:
//!
//! ```text
//! σθ² ← σθ² + (σr·|rotate|)² + (σr·|turn|)²
//! σp² ← σp² + (σd·L)² + (L·σθ)²          (L: the drive, σθ: heading σ at the drive)
//! ```

use crate::robot::{Move, PoseUncertainty};
use serde::{Deserialize, Serialize};

/// A robot's odometry as its data sheet states it (what a robot integrator knows of their
/// wheels). Default: perfect.
///
/// Two kinds of error, both proportional to the move (§2.1, §2.7):
/// - random: Gaussian errors with σ proportional to each drive's length and each rotation's
///   angle, plus a heading error per metre driven (wheel slip), so the error grows like a
///   random walk;
/// - systematic (a miscalibrated wheel radius or wheel base): the robot really drives
///   `(1 + distance_bias_fraction)` times and turns `(1 + rotation_bias_rad_per_rad)` times
///   what odometry reports, so the error grows linearly with the path.
///
/// The explorer believes it: its pose uncertainty grows by the random σ's of drives and
/// rotations ([`PoseUncertainty::after_move`]), and the vision mapper's prediction by all of
/// it, the biases added to the σ's. The simulator draws its robot's errors from the same
/// model, with its own seeded random numbers; nothing on the explorer's side draws.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OdometryModel {
    /// σ of a drive, as a fraction of its length (0.02 = 2 %).
    pub distance_sigma_fraction: f64,
    /// σ of a rotation, radians per radian rotated (1°/rad = 0.01745).
    pub rotation_sigma_rad_per_rad: f64,
    /// σ of the heading error per metre driven (wheel slip on straight drives), rad/m.
    pub heading_sigma_rad_per_m: f64,
    /// Systematic distance error as a fraction of the distance driven (0.02 = 2 % farther).
    pub distance_bias_fraction: f64,
    /// Systematic rotation error per radian turned (1°/rad = 0.01745).
    pub rotation_bias_rad_per_rad: f64,
}

impl OdometryModel {
    /// True when the explorer takes its odometry as exact (no drift, no correction): the
    /// random σ's of drives and rotations are zero.
    pub fn is_perfect(&self) -> bool {
        !(self.distance_sigma_fraction > 0.0 || self.rotation_sigma_rad_per_rad > 0.0)
    }
}

impl PoseUncertainty {
    /// The uncertainty after executing `mv` with odometry `model` (the propagation above).
    pub fn after_move(self, mv: &Move, model: &OdometryModel) -> Self {
        let sr = model.rotation_sigma_rad_per_rad.max(0.0);
        let sd = model.distance_sigma_fraction.max(0.0);
        let rotate = sr * mv.rotate_rad.abs();
        let heading_at_drive = (self.heading_sigma_rad.powi(2) + rotate.powi(2)).sqrt();
        let drive = mv.drive_m.max(0.0);
        let position = (self.position_sigma_m.powi(2)
            + (sd * drive).powi(2)
            + (drive * heading_at_drive).powi(2))
        .sqrt();
        let heading = (heading_at_drive.powi(2) + (sr * mv.turn_rad.abs()).powi(2)).sqrt();
        let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
        Self {
            position_sigma_m: finite(position),
            heading_sigma_rad: finite(heading),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncertainty_grows_with_moves_and_not_without_noise() {
        let mv = Move {
            rotate_rad: 1.0,
            drive_m: 1.0,
            turn_rad: 0.5,
        };
        let model = OdometryModel {
            distance_sigma_fraction: 0.02,
            rotation_sigma_rad_per_rad: 0.02,
            ..OdometryModel::default()
        };
        let a = PoseUncertainty::default().after_move(&mv, &model);
        let b = a.after_move(&mv, &model);
        assert!(a.position_sigma_m > 0.0 && b.position_sigma_m > a.position_sigma_m);
        assert!(b.heading_sigma_rad > a.heading_sigma_rad);
        let none = PoseUncertainty::default().after_move(&mv, &OdometryModel::default());
        assert_eq!(none, PoseUncertainty::default());
    }
}
