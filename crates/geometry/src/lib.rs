//! Planar geometry for Vantage.
//!
//! Everything in Vantage happens on the floor plane, in metres and radians. This crate holds the
//! few primitives every other part needs — poses, segments, ray and segment intersections, the
//! swept disc used for the robot's bumper — as pure functions with explicit tolerances (after
//! parry's convention: `operation_shape_shape(a, b, epsilon)`).
//!
//! Conventions used throughout the project:
//! - World frame: x to the right, y up, angles anticlockwise from the x axis, in radians.
//! - Names carry frames: `point_in_world`, `bearing_in_camera_rad`.
//! - `Vec2` is `glam::DVec2` (f64): the thesis works at millimetre accuracy over tens of metres.

pub mod angle;
pub mod grid;
pub mod polygon;
pub mod pose;
pub mod segment;
pub mod sweep;

pub use angle::{angle_between, wrap_angle, wrap_angle_positive};
pub use glam::DVec2 as Vec2;
pub use grid::Grid;
pub use polygon::{bounding_box, polygon_contains, polygon_is_simple, signed_area};
pub use pose::Pose;
pub use segment::{
    Segment, SegmentHit, distance_point_segment, ray_segment_hit, segments_intersect_properly,
    segments_intersection,
};
pub use sweep::{disc_sweep_time_of_impact, segment_capsule_clearance};

/// Default tolerance, in metres, for "the same point" in geometric predicates.
pub const EPSILON_M: f64 = 1e-9;
