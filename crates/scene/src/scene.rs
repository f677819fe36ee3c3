//! The scene: the ground truth a simulated robot explores.
//!
//! A scene is a set of walls (polylines, metres), the explorable region (the thesis restricts
//! exploration to a limited area, §4.1: "if the vision system detects features outside of this
//! area they are ignored") and the robot's start pose. Every polyline vertex is a vertical edge a
//! camera can see: the thesis' look-up table returns exactly these (§1.4, §4.4).
//!
//! This module holds the type and what is derived from it (segments, vertices, clearance,
//! bounds); the rules a scene must satisfy are [`crate::validate`], and scenes come from
//! [`crate::load()`].

use serde::Serialize;
use vantage_geometry::{
    Pose, Segment, Vec2, distance_point_segment, polygon_contains, signed_area,
};

/// One wall: a polyline of at least two points, optionally closed into a polygon.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Wall {
    /// The vertices in order, metres.
    pub points: Vec<Vec2>,
    /// When true the last point joins the first (a box-like obstacle).
    pub closed: bool,
}

impl Wall {
    /// An open polyline.
    pub fn polyline(points: Vec<Vec2>) -> Self {
        Self {
            points,
            closed: false,
        }
    }

    /// A closed polygon.
    pub fn polygon(points: Vec<Vec2>) -> Self {
        Self {
            points,
            closed: true,
        }
    }

    /// The wall's straight pieces, in order.
    pub fn segments(&self) -> impl Iterator<Item = Segment> + '_ {
        let n = self.points.len();
        let count = if self.closed && n > 2 {
            n
        } else {
            n.saturating_sub(1)
        };
        (0..count).map(move |i| Segment::new(self.points[i], self.points[(i + 1) % n]))
    }
}

/// A wall segment with the index of the wall it belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallSegment {
    /// The segment itself.
    pub segment: Segment,
    /// Index into [`Scene::walls`].
    pub wall: usize,
}

/// Ground truth: walls, explorable region and start pose. Built validated (see
/// [`crate::validate`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Short name (built-in name or file stem).
    pub name: String,
    /// One line on what the scene is for.
    pub description: String,
    /// The walls.
    pub walls: Vec<Wall>,
    /// The explorable region, a simple polygon (metres), anticlockwise.
    pub region: Vec<Vec2>,
    /// The robot's start pose (rotation centre and heading).
    pub start: Pose,
    segments: Vec<WallSegment>,
    vertices: Vec<Vec2>,
}

/// Two vertices closer than this are one vertical edge, metres.
pub const SAME_VERTEX_M: f64 = 1e-3;

impl Scene {
    /// Assembles a scene and derives its segment and vertex lists. Does not validate: use
    /// [`Scene::validated`] or load through [`crate::load()`].
    pub fn new(
        name: impl Into<String>,
        description: impl Into<String>,
        walls: Vec<Wall>,
        region: Vec<Vec2>,
        start: Pose,
    ) -> Self {
        let segments: Vec<WallSegment> = walls
            .iter()
            .enumerate()
            .flat_map(|(i, w)| {
                w.segments()
                    .map(move |segment| WallSegment { segment, wall: i })
            })
            .collect();
        let mut vertices: Vec<Vec2> = Vec::new();
        for w in &walls {
            for &p in &w.points {
                if !vertices.iter().any(|v| (*v - p).length() < SAME_VERTEX_M) {
                    vertices.push(p);
                }
            }
        }
        let mut region = region;
        if signed_area(&region) < 0.0 {
            region.reverse();
        }
        Self {
            name: name.into(),
            description: description.into(),
            walls,
            region,
            start,
            segments,
            vertices,
        }
    }

    /// Every wall segment.
    pub fn segments(&self) -> &[WallSegment] {
        &self.segments
    }

    /// Every distinct wall vertex: the vertical edges a camera can see.
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }

    /// Distance from a point to the nearest wall, metres (infinite in a scene with no walls).
    pub fn clearance(&self, p: Vec2) -> f64 {
        self.segments
            .iter()
            .map(|s| distance_point_segment(p, &s.segment))
            .fold(f64::INFINITY, f64::min)
    }

    /// True when `p` lies inside the explorable region.
    pub fn in_region(&self, p: Vec2) -> bool {
        polygon_contains(&self.region, p)
    }

    /// Axis-aligned bounds of the walls and the region: (min, max).
    pub fn bounds(&self) -> (Vec2, Vec2) {
        vantage_geometry::bounding_box(
            self.region
                .iter()
                .chain(self.walls.iter().flat_map(|w| w.points.iter())),
        )
    }

    /// Area of the explorable region, square metres.
    pub fn region_area_m2(&self) -> f64 {
        signed_area(&self.region).abs()
    }
}
