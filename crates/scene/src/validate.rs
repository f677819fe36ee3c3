//! What every scene must satisfy, whatever it was read from.
//!
//! A scene is usable by the simulator and the metrics when its coordinates are finite and within
//! [`MAX_COORDINATE_M`], its region is a simple polygon of positive area, every wall has at least
//! two points and no zero-length piece, and the start lies in the region, outside every solid
//! closed wall, at least the robot's radius from every wall. The TOML format, the importers and
//! the built-ins all go through [`validate`], so an accepted scene keeps these promises whatever
//! its source (the fuzz targets of [`crate::fuzzing`] check them).

use crate::error::SceneError;
use crate::scene::Scene;
use vantage_geometry::{
    Segment, Vec2, distance_point_segment, polygon_contains, segments_intersect_properly,
    signed_area,
};

impl Scene {
    /// Validates a scene against a robot radius ([`validate`]); `origin` names it in errors.
    pub fn validated(self, origin: &str, robot_radius_m: f64) -> Result<Self, SceneError> {
        validate(&self, origin, robot_radius_m)?;
        Ok(self)
    }
}

/// Largest coordinate magnitude a scene may use, metres (1000 km: far beyond any floor plan,
/// far inside the range where areas and distances stay finite).
pub const MAX_COORDINATE_M: f64 = 1e6;

/// Checks a scene's geometry; errors name `origin` and the field.
pub fn validate(scene: &Scene, origin: &str, robot_radius_m: f64) -> Result<(), SceneError> {
    let err = |field: String, reason: String| SceneError::new(origin, field, reason);
    // Coordinates first: beyond this range areas and distances overflow to ∞ and NaN, which
    // every later check would wave through (found by the `raw_image` fuzz target: an image at
    // 1e300 m per pixel became a scene whose region area was NaN).
    let far = |p: &Vec2| !(p.is_finite() && p.abs().max_element() <= MAX_COORDINATE_M);
    let too_far = |p: &Vec2| {
        format!(
            "({}, {}) is not within {MAX_COORDINATE_M} m of the origin (check the units)",
            p.x, p.y
        )
    };
    if let Some((i, p)) = scene.region.iter().enumerate().find(|(_, p)| far(p)) {
        return Err(err(format!("region[{i}]"), too_far(p)));
    }
    for (i, w) in scene.walls.iter().enumerate() {
        if let Some((k, p)) = w.points.iter().enumerate().find(|(_, p)| far(p)) {
            return Err(err(format!("wall[{i}].points[{k}]"), too_far(p)));
        }
    }
    if far(&scene.start.position) || !scene.start.heading_rad.is_finite() {
        return Err(err("start.position".into(), too_far(&scene.start.position)));
    }
    if scene.region.len() < 3 {
        return Err(err(
            "region".into(),
            format!("needs at least 3 points, got {}", scene.region.len()),
        ));
    }
    let n = scene.region.len();
    for i in 0..n {
        let a = Segment::new(scene.region[i], scene.region[(i + 1) % n]);
        if a.length() < 1e-9 {
            return Err(err(
                format!("region[{}]", (i + 1) % n),
                "repeats the previous point".into(),
            ));
        }
        for j in (i + 2)..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let b = Segment::new(scene.region[j], scene.region[(j + 1) % n]);
            if segments_intersect_properly(&a, &b, 0.0) {
                return Err(err(
                    "region".into(),
                    format!("is self-intersecting (edges {i} and {j} cross)"),
                ));
            }
        }
    }
    if signed_area(&scene.region).abs() < 1e-6 {
        return Err(err("region".into(), "has zero area".into()));
    }
    for (i, w) in scene.walls.iter().enumerate() {
        if w.points.len() < 2 {
            return Err(err(
                format!("wall[{i}].points"),
                format!("needs at least 2 points, got {}", w.points.len()),
            ));
        }
        if w.closed && w.points.len() < 3 {
            return Err(err(
                format!("wall[{i}].closed"),
                "a closed wall needs at least 3 points".into(),
            ));
        }
        for (k, s) in w.segments().enumerate() {
            if s.length() < 1e-6 {
                return Err(err(
                    format!("wall[{i}].points[{}]", (k + 1) % w.points.len()),
                    "zero-length wall piece (repeats the previous point)".into(),
                ));
            }
        }
    }
    let start = scene.start.position;
    if !scene.in_region(start) {
        return Err(err(
            "start.position".into(),
            format!("({}, {}) lies outside the region", start.x, start.y),
        ));
    }
    for (i, w) in scene.walls.iter().enumerate() {
        // A closed wall around the whole region is an enclosure; one that holds the start but
        // not the region is a solid obstacle the robot cannot stand in.
        let encloses_region = scene.region.iter().all(|&p| {
            polygon_contains(&w.points, p)
                || w.segments().any(|s| distance_point_segment(p, &s) < 1e-6)
        });
        if w.closed && !encloses_region && polygon_contains(&w.points, start) {
            return Err(err(
                "start.position".into(),
                format!("lies inside closed wall[{i}]"),
            ));
        }
    }
    let clearance = scene.clearance(start);
    if clearance < robot_radius_m {
        return Err(err(
            "start.position".into(),
            format!(
                "is {clearance:.3} m from a wall, closer than the robot's radius {robot_radius_m} m"
            ),
        ));
    }
    Ok(())
}
