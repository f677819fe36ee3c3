//! The motion model: how long a move takes. Exploration is judged by time as well as distance
//! (the thesis counts moves and metres; a robot's battery counts seconds), and the whole-map
//! planner weighs a viewpoint's gain against the time it takes to reach it.
//!
//! A move (rotate, drive, turn, then a view; [`crate::robot::Move`]) takes
//! `(|rotate| + |turn|) / turn_rate + drive / drive_speed + view_time`. The defaults are those
//! of a small indoor research base (a Pioneer-class robot driven gently indoors): 0.3 m/s,
//! 45°/s, and one second to take and process a view.

use crate::robot::Move;
use serde::{Deserialize, Serialize};

/// Speeds and the time a view takes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotionModel {
    /// Straight-line speed, metres per second (default 0.3).
    pub drive_mps: f64,
    /// Rotation rate on the spot, radians per second (default 45°/s).
    pub turn_radps: f64,
    /// Time to take and process one view, seconds (default 1.0).
    pub view_s: f64,
}

impl Default for MotionModel {
    fn default() -> Self {
        Self {
            drive_mps: 0.3,
            turn_radps: 45f64.to_radians(),
            view_s: 1.0,
        }
    }
}

/// A motion model with a speed that is not a positive finite number, or a negative view time.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("motion model: {field} must be {requirement}, got {value}")]
pub struct InvalidMotionModel {
    /// The field at fault.
    pub field: &'static str,
    /// What it must be.
    pub requirement: &'static str,
    /// What it is.
    pub value: f64,
}

impl MotionModel {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), InvalidMotionModel> {
        let positive = |field, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(InvalidMotionModel {
                    field,
                    requirement: "a positive number",
                    value,
                })
            }
        };
        positive("drive_mps", self.drive_mps)?;
        positive("turn_radps", self.turn_radps)?;
        if !(self.view_s.is_finite() && self.view_s >= 0.0) {
            return Err(InvalidMotionModel {
                field: "view_s",
                requirement: "a non-negative number of seconds",
                value: self.view_s,
            });
        }
        Ok(())
    }

    /// Seconds a drive of `drive_m` takes.
    pub fn drive_s(&self, drive_m: f64) -> f64 {
        drive_m.abs() / self.drive_mps
    }

    /// Seconds a rotation of `angle_rad` takes.
    pub fn turn_s(&self, angle_rad: f64) -> f64 {
        angle_rad.abs() / self.turn_radps
    }

    /// Seconds `mv` takes, its view included.
    pub fn move_s(&self, mv: &Move) -> f64 {
        self.turn_s(mv.rotate_rad)
            + self.drive_s(mv.drive_m)
            + self.turn_s(mv.turn_rad)
            + self.view_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_move_takes_its_turns_its_drive_and_a_view() {
        let m = MotionModel::default();
        let mv = Move {
            rotate_rad: std::f64::consts::FRAC_PI_2,
            drive_m: 0.6,
            turn_rad: -std::f64::consts::FRAC_PI_4,
        };
        // 90° and 45° at 45°/s, 0.6 m at 0.3 m/s, one view.
        assert!((m.move_s(&mv) - (2.0 + 1.0 + 2.0 + 1.0)).abs() < 1e-12);
        assert!((m.move_s(&Move::default()) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn invalid_fields_are_named() {
        let bad = MotionModel {
            turn_radps: 0.0,
            ..MotionModel::default()
        };
        let e = bad.validate().unwrap_err();
        assert_eq!(e.field, "turn_radps");
        assert!(e.to_string().contains("turn_radps"), "{e}");
        let bad = MotionModel {
            view_s: f64::NAN,
            ..MotionModel::default()
        };
        assert_eq!(bad.validate().unwrap_err().field, "view_s");
        assert!(MotionModel::default().validate().is_ok());
    }
}
