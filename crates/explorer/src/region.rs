//! The explorable region (thesis §4.1): the one restriction placed on the explorer — "only a
//! limited area can be explored. If the vision system detects features outside of this area
//! they are ignored." It is part of the mission, not of the ground truth.

use serde::{Deserialize, Serialize};
use vantage_geometry::{Segment, Vec2, distance_point_segment};

/// A simple polygon, metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Region {
    /// Vertices in order.
    pub polygon: Vec<Vec2>,
}

/// Features this close outside the region still count (walls lie on its boundary), metres.
pub const BOUNDARY_TOLERANCE_M: f64 = 0.3;

impl Region {
    /// A region from its polygon.
    pub fn new(polygon: Vec<Vec2>) -> Self {
        Self { polygon }
    }

    /// Even–odd point-in-polygon.
    pub fn contains(&self, p: Vec2) -> bool {
        vantage_geometry::polygon_contains(&self.polygon, p)
    }

    /// Distance to the region's boundary, metres.
    pub fn boundary_distance(&self, p: Vec2) -> f64 {
        let n = self.polygon.len();
        (0..n)
            .map(|i| {
                distance_point_segment(p, &Segment::new(self.polygon[i], self.polygon[(i + 1) % n]))
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// True for points inside, or outside but within [`BOUNDARY_TOLERANCE_M`] of the boundary.
    pub fn accepts_feature(&self, p: Vec2) -> bool {
        self.contains(p) || self.boundary_distance(p) <= BOUNDARY_TOLERANCE_M
    }

    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> (Vec2, Vec2) {
        vantage_geometry::bounding_box(&self.polygon)
    }
}
