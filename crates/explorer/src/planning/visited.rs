//! Where the robot has looked from at a target, so that no viewpoint is chosen twice.

use serde::{Deserialize, Serialize};
use vantage_geometry::{Vec2, angle_between};

/// Where the robot has looked from at a target: (position, heading). A viewpoint within
/// [`VISITED_RADIUS_M`] and [`VISITED_HEADING_RAD`] of one is not chosen again.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Visited(pub Vec<(Vec2, f64)>);

/// A viewpoint within this distance of a place the robot looked from is not chosen again
/// (with a heading within [`VISITED_HEADING_RAD`]), metres.
pub const VISITED_RADIUS_M: f64 = 0.5;
/// ... radians (45°).
pub const VISITED_HEADING_RAD: f64 = std::f64::consts::FRAC_PI_4;

impl Visited {
    /// True when the robot has looked from near `p` in a heading near `heading_rad`.
    pub fn excludes(&self, p: Vec2, heading_rad: f64) -> bool {
        self.0.iter().any(|(q, h)| {
            (*q - p).length() < VISITED_RADIUS_M
                && angle_between(*h, heading_rad).abs() < VISITED_HEADING_RAD
        })
    }

    /// True when the robot has looked from near `p`, in any heading.
    pub fn near(&self, p: Vec2) -> bool {
        self.0
            .iter()
            .any(|(q, _)| (*q - p).length() < VISITED_RADIUS_M)
    }

    /// Records a look from `p` in `heading_rad`.
    pub fn push(&mut self, p: Vec2, heading_rad: f64) {
        self.0.push((p, heading_rad));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_look_excludes_nearby_viewpoints_facing_the_same_way_only() {
        let mut v = Visited::default();
        v.push(Vec2::new(1.0, 1.0), 0.0);
        assert!(v.excludes(Vec2::new(1.2, 1.0), 0.3));
        assert!(!v.excludes(Vec2::new(1.2, 1.0), 1.0), "another heading");
        assert!(
            !v.excludes(Vec2::new(1.6, 1.0), 0.0),
            "farther than the radius"
        );
        assert!(v.near(Vec2::new(1.2, 1.0)));
        assert!(!v.near(Vec2::new(2.0, 1.0)));
        // Headings wrap: −179° and 179° are 2° apart.
        v.push(Vec2::ZERO, -179f64.to_radians());
        assert!(v.excludes(Vec2::ZERO, 179f64.to_radians()));
    }
}
