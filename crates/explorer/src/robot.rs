//! The robot's own geometry and the moves it can make.
//!
//! The thesis' robot is a Pioneer P2-DX with a pan-only camera mounted off its rotation centre
//! (§2.2): rotating in place then moves the camera sideways, which gives the baseline for
//! back-projection during the initial scan (§4.4). A move is: rotate by θ, drive `r` straight,
//! then turn to the chosen view orientation (§3.1, §4.4).

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use vantage_geometry::{Pose, Vec2};

/// The robot's body and camera. Defaults are documented per field (docs/design.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotConfig {
    /// Radius of the robot's circular footprint, metres. Default 0.25: the Pioneer P2-DX is
    /// about half a metre across (§2.2 prints "50 cm radius"; we read it as the diameter).
    pub radius_m: f64,
    /// Camera centre in the robot frame (x forward, y left), metres. Default 0.15 m forward.
    pub camera_offset_m: [f64; 2],
    /// Horizontal field of view, radians. Default 60°, a typical 2005 webcam (not in the thesis).
    pub fov_rad: f64,
    /// Range beyond which edges are not reported, metres. Default 8 m (not in the thesis: a
    /// 2005 webcam resolves a vertical edge across an office; at 6 m the dead-end corridor of
    /// `complex` cannot be seen into from its entrance, see README).
    pub range_m: f64,
}

impl Default for RobotConfig {
    fn default() -> Self {
        Self {
            radius_m: 0.25,
            camera_offset_m: [0.15, 0.0],
            fov_rad: 60f64.to_radians(),
            range_m: 8.0,
        }
    }
}

impl RobotConfig {
    /// The camera's offset from the rotation centre, in the robot frame.
    pub fn camera_in_robot(&self) -> Vec2 {
        Vec2::from(self.camera_offset_m)
    }

    /// The camera pose in the world for a robot pose (the camera faces the robot's heading).
    pub fn camera_pose(&self, robot_in_world: &Pose) -> Pose {
        Pose {
            position: robot_in_world.transform_point(self.camera_in_robot()),
            heading_rad: robot_in_world.heading_rad,
        }
    }

    /// Checks every field is finite and in range; the message names the field.
    pub fn validate(&self) -> Result<(), String> {
        let [cx, cy] = self.camera_offset_m;
        if !(self.radius_m.is_finite() && self.radius_m > 0.0) {
            return Err(format!(
                "robot.radius_m must be a positive number, got {}",
                self.radius_m
            ));
        }
        if !(cx.is_finite() && cy.is_finite()) {
            return Err("robot.camera_offset_m must be finite".into());
        }
        if !(self.fov_rad.is_finite() && self.fov_rad > 0.0 && self.fov_rad < 2.0 * PI) {
            return Err(format!(
                "robot.fov_rad must be in (0, 2π), got {}",
                self.fov_rad
            ));
        }
        if !(self.range_m.is_finite() && self.range_m > 0.0) {
            return Err(format!(
                "robot.range_m must be a positive number, got {}",
                self.range_m
            ));
        }
        Ok(())
    }
}

/// One move of the robot (thesis §3.1): rotate by `rotate_rad`, drive `drive_m` straight ahead,
/// then turn by `turn_rad` to the view orientation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Move {
    /// First rotation, radians, anticlockwise.
    pub rotate_rad: f64,
    /// Straight drive after the rotation, metres (≥ 0).
    pub drive_m: f64,
    /// Final rotation to the view orientation, radians.
    pub turn_rad: f64,
}

impl Move {
    /// A rotation on the spot.
    pub fn rotate(rotate_rad: f64) -> Self {
        Self {
            rotate_rad,
            drive_m: 0.0,
            turn_rad: 0.0,
        }
    }

    /// The move from `from` that drives in world direction `direction_rad` for `drive_m` and
    /// ends facing world direction `view_rad`.
    pub fn towards(from: &Pose, direction_rad: f64, drive_m: f64, view_rad: f64) -> Self {
        use vantage_geometry::angle_between;
        if drive_m <= 0.0 {
            return Self::rotate(angle_between(from.heading_rad, view_rad));
        }
        Self {
            rotate_rad: angle_between(from.heading_rad, direction_rad),
            drive_m,
            turn_rad: angle_between(direction_rad, view_rad),
        }
    }

    /// Where the move ends if executed exactly.
    pub fn apply(&self, from: &Pose) -> Pose {
        let heading = from.heading_rad + self.rotate_rad;
        let position = from.position + Vec2::from_angle(heading) * self.drive_m;
        Pose {
            position,
            heading_rad: vantage_geometry::wrap_angle(heading + self.turn_rad),
        }
    }

    /// Total absolute rotation, radians.
    pub fn rotation_rad(&self) -> f64 {
        self.rotate_rad.abs() + self.turn_rad.abs()
    }

    /// True when every component is finite and the drive is not negative.
    pub fn is_valid(&self) -> bool {
        self.rotate_rad.is_finite()
            && self.turn_rad.is_finite()
            && self.drive_m.is_finite()
            && self.drive_m >= 0.0
    }
}

/// How unsure the robot is of its pose: since its last correction for the explorer
/// ([`crate::localisation`]), or when a view was taken for the world map (its
/// sight lines then count against a wall only well inside its ends,
/// [`crate::world_map::sight_margin_m`]). Zero for a robot that believes its odometry.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseUncertainty {
    /// Position standard deviation, metres.
    pub position_sigma_m: f64,
    /// Heading standard deviation, radians.
    pub heading_sigma_rad: f64,
}

impl PoseUncertainty {
    /// The smaller of each σ of `self` and `other`.
    pub fn least(self, other: Self) -> Self {
        Self {
            position_sigma_m: self.position_sigma_m.min(other.position_sigma_m),
            heading_sigma_rad: self.heading_sigma_rad.min(other.heading_sigma_rad),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn towards_then_apply_reaches_target() {
        let from = Pose::new(1.0, 2.0, 0.3);
        let m = Move::towards(&from, 2.0, 1.2, -1.0);
        let to = m.apply(&from);
        let expect = from.position + Vec2::from_angle(2.0) * 1.2;
        assert!((to.position - expect).length() < 1e-12);
        assert!((to.heading_rad + 1.0).abs() < 1e-12);
    }

    #[test]
    fn default_config_is_valid() {
        assert!(RobotConfig::default().validate().is_ok());
        let bad = RobotConfig {
            fov_rad: f64::NAN,
            ..Default::default()
        };
        assert!(bad.validate().unwrap_err().contains("fov_rad"));
    }
}
