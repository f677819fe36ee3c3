//! Observations: what a sensor reports from one camera view.
//!
//! In the thesis' Chapters 4 and 5 the scene acts as a look-up table returning the obstacle
//! corners visible from the camera (§1.4, §4.4): a bearing and a range per vertical edge. With
//! the vision sensor of Chapter 2 the same information comes out of back-projection and the
//! evidence accumulator. Either way the explorer receives a [`View`]: the camera pose *as the
//! robot believes it* (odometry or corrected estimate) and the edges, in the camera's frame.
//!
//! The same camera can also report where the floor meets the walls in every column
//! ([`floor`]): wall faces and free floor, from the ground-plane constraint.

pub mod floor;

pub use floor::{
    FloorProfile, FloorProfileError, FloorRay, FloorReach, GroundPlane, column_bearings,
};

use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2};

/// One vertical edge (obstacle corner) seen by the camera.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CornerObservation {
    /// Bearing of the edge in the camera frame, radians, anticlockwise from the optical axis.
    pub bearing_in_camera_rad: f64,
    /// Range from the camera centre, metres.
    pub range_m: f64,
}

impl CornerObservation {
    /// The observed point in the camera frame.
    pub fn point_in_camera(&self) -> Vec2 {
        Vec2::from_angle(self.bearing_in_camera_rad) * self.range_m
    }
}

/// Everything seen from one camera pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct View {
    /// The camera pose in the world, as estimated by the robot (not the true pose).
    pub camera_in_world: Pose,
    /// The vertical edges seen, in the camera frame.
    pub corners: Vec<CornerObservation>,
}

impl View {
    /// The observed corners mapped into the world frame through the estimated camera pose.
    pub fn corners_in_world(&self) -> impl Iterator<Item = Vec2> + '_ {
        self.corners
            .iter()
            .map(|c| self.camera_in_world.transform_point(c.point_in_camera()))
    }
}
