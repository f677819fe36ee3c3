//! Simulated sensors: what the camera reports, computed from ground truth.
//!
//! [`corner`] is the thesis' look-up table (§1.4, §4.4); [`floor`] the floor boundary the
//! same camera would report; [`vision`] renders the images of Chapter 2. Both emit what a real sensor would — corner observations or pixels — and
//! [`crate::robot_io`] hands them to the explorer through its [`Sensor`] trait.
//!
//! [`Sensor`]: vantage_explorer::robot_io::Sensor

pub mod corner;
pub mod floor;
pub mod visibility;
pub mod vision;

pub use corner::{CornerNoise, CornerSensor};
pub use floor::{DEFAULT_FLOOR_RAYS, FloorSensor};
pub use vision::FrameCamera;
