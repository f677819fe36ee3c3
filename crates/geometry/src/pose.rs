//! A pose on the floor plane: position and heading.

use crate::{Vec2, wrap_angle};
use serde::{Deserialize, Serialize};

/// A rigid transform in the plane: `position` in metres, `heading_rad` anticlockwise from +x.
///
/// Read as a transform it maps points from the pose's local frame into its parent frame, so
/// `world_from_robot.transform_point(point_in_robot)` gives a point in the world.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Pose {
    /// Position of the frame's origin in the parent frame, metres.
    pub position: Vec2,
    /// Rotation of the frame in the parent frame, radians, anticlockwise from +x.
    pub heading_rad: f64,
}

impl Pose {
    /// A pose at `(x, y)` with the given heading.
    pub fn new(x: f64, y: f64, heading_rad: f64) -> Self {
        Self {
            position: Vec2::new(x, y),
            heading_rad,
        }
    }

    /// The unit vector the pose faces.
    pub fn direction(&self) -> Vec2 {
        Vec2::from_angle(self.heading_rad)
    }

    /// Maps a point from this pose's local frame into the parent frame.
    pub fn transform_point(&self, local: Vec2) -> Vec2 {
        self.position + Vec2::from_angle(self.heading_rad).rotate(local)
    }

    /// Maps a point from the parent frame into this pose's local frame.
    pub fn inverse_transform_point(&self, parent: Vec2) -> Vec2 {
        Vec2::from_angle(-self.heading_rad).rotate(parent - self.position)
    }

    /// Composition `self ∘ other`: `other` is expressed in this pose's frame.
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose {
            position: self.transform_point(other.position),
            heading_rad: wrap_angle(self.heading_rad + other.heading_rad),
        }
    }

    /// Bearing of a parent-frame point seen from this pose, relative to its heading, in (−π, π].
    pub fn bearing_to(&self, parent: Vec2) -> f64 {
        let d = parent - self.position;
        wrap_angle(d.y.atan2(d.x) - self.heading_rad)
    }

    /// True when both coordinates and the heading are finite.
    pub fn is_finite(&self) -> bool {
        self.position.is_finite() && self.heading_rad.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn transform_round_trips(x in -50.0f64..50.0, y in -50.0f64..50.0, h in -7.0f64..7.0,
                                 px in -50.0f64..50.0, py in -50.0f64..50.0) {
            let pose = Pose::new(x, y, h);
            let p = Vec2::new(px, py);
            let back = pose.transform_point(pose.inverse_transform_point(p));
            prop_assert!((back - p).length() < 1e-9);
        }

        #[test]
        fn bearing_matches_local_angle(h in -3.0f64..3.0, px in -5.0f64..5.0, py in -5.0f64..5.0) {
            prop_assume!(px.hypot(py) > 1e-3);
            let pose = Pose::new(1.0, -2.0, h);
            let world = pose.transform_point(Vec2::new(px, py));
            let b = pose.bearing_to(world);
            prop_assert!((b - py.atan2(px)).abs() < 1e-9);
        }
    }
}
