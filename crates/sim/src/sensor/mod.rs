//! Simulated sensors: what the camera reports, computed from ground truth.
//!
//! [`corner`] is the thesis' look-up table (§1.4, §4.4); the vision renderer produces images.

pub mod corner;
pub mod visibility;
pub mod vision;

pub use corner::{CornerNoise, CornerSensor};
