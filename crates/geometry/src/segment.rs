//! Line segments and their intersections.

use crate::Vec2;
use serde::{Deserialize, Serialize};

/// A straight segment from `a` to `b`, metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// First end point.
    pub a: Vec2,
    /// Second end point.
    pub b: Vec2,
}

impl Segment {
    /// A segment between two points.
    pub fn new(a: Vec2, b: Vec2) -> Self {
        Self { a, b }
    }

    /// Length in metres.
    pub fn length(&self) -> f64 {
        (self.b - self.a).length()
    }

    /// `b − a`.
    pub fn delta(&self) -> Vec2 {
        self.b - self.a
    }

    /// The point at parameter `t` (0 at `a`, 1 at `b`).
    pub fn point_at(&self, t: f64) -> Vec2 {
        self.a + self.delta() * t
    }

    /// Midpoint.
    pub fn midpoint(&self) -> Vec2 {
        (self.a + self.b) * 0.5
    }

    /// Unit normal pointing to the left of `a → b` (zero for a degenerate segment).
    pub fn left_normal(&self) -> Vec2 {
        self.delta().perp().normalize_or_zero()
    }

    /// Which side of the infinite line `a → b` a point lies on: > 0 left, < 0 right.
    pub fn side_of(&self, p: Vec2) -> f64 {
        self.delta().perp_dot(p - self.a)
    }
}

/// Where two segments meet: the parameters along each and the point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentHit {
    /// Parameter along the first segment, in [0, 1].
    pub t: f64,
    /// Parameter along the second segment, in [0, 1].
    pub u: f64,
    /// The intersection point.
    pub point: Vec2,
}

/// The intersection of two segments, if they cross or touch at a single point.
///
/// Parallel (including collinear) segments report no hit: every caller in Vantage asks "does a
/// line of sight or a path cross a wall", and a collinear overlap is handled by the callers'
/// clearance checks instead. `epsilon` widens the accepted parameter range at both ends.
pub fn segments_intersection(s: &Segment, o: &Segment, epsilon: f64) -> Option<SegmentHit> {
    let r = s.delta();
    let q = o.delta();
    let denom = r.perp_dot(q);
    let scale = r.length() * q.length();
    if scale == 0.0 || denom.abs() <= 1e-12 * scale {
        return None;
    }
    let w = o.a - s.a;
    let t = w.perp_dot(q) / denom;
    let u = w.perp_dot(r) / denom;
    let et = epsilon / r.length();
    let eu = epsilon / q.length();
    if t >= -et && t <= 1.0 + et && u >= -eu && u <= 1.0 + eu {
        Some(SegmentHit {
            t,
            u,
            point: s.point_at(t),
        })
    } else {
        None
    }
}

/// True when the two segments cross at a point strictly inside both, at least `margin_m`
/// (metres) away from every end point.
///
/// This is the test for a visibility line crossing a construction line (thesis §4.2.1): a line
/// of sight that merely ends on, or passes through the end of, a line does not violate it.
pub fn segments_intersect_properly(s: &Segment, o: &Segment, margin_m: f64) -> bool {
    match segments_intersection(s, o, 0.0) {
        Some(hit) => {
            let ls = s.length();
            let lo = o.length();
            hit.t * ls > margin_m
                && (1.0 - hit.t) * ls > margin_m
                && hit.u * lo > margin_m
                && (1.0 - hit.u) * lo > margin_m
        }
        None => false,
    }
}

/// Distance along a ray `origin + t·direction` (t ≥ 0, `direction` need not be unit) to the first
/// point of the segment, as the ray parameter `t`; `None` if the ray misses.
pub fn ray_segment_hit(origin: Vec2, direction: Vec2, seg: &Segment) -> Option<f64> {
    let q = seg.delta();
    let denom = direction.perp_dot(q);
    if denom.abs() <= 1e-15 * direction.length() * q.length().max(1e-300) {
        return None;
    }
    let w = seg.a - origin;
    let t = w.perp_dot(q) / denom;
    let u = w.perp_dot(direction) / denom;
    if t >= 0.0 && (0.0..=1.0).contains(&u) {
        Some(t)
    } else {
        None
    }
}

/// Shortest distance from a point to a segment, metres.
pub fn distance_point_segment(p: Vec2, seg: &Segment) -> f64 {
    let d = seg.delta();
    let len2 = d.length_squared();
    if len2 == 0.0 {
        return (p - seg.a).length();
    }
    let t = ((p - seg.a).dot(d) / len2).clamp(0.0, 1.0);
    (p - seg.point_at(t)).length()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn seg(ax: f64, ay: f64, bx: f64, by: f64) -> Segment {
        Segment::new(Vec2::new(ax, ay), Vec2::new(bx, by))
    }

    #[test]
    fn crossing_segments_meet_at_centre() {
        let hit = segments_intersection(&seg(0., 0., 2., 2.), &seg(0., 2., 2., 0.), 0.0).unwrap();
        assert!((hit.point - Vec2::new(1.0, 1.0)).length() < 1e-12);
        assert!(segments_intersect_properly(
            &seg(0., 0., 2., 2.),
            &seg(0., 2., 2., 0.),
            1e-6
        ));
    }

    #[test]
    fn touching_at_an_end_is_not_proper() {
        let a = seg(0., 0., 1., 0.);
        let b = seg(1., 0., 1., 1.);
        assert!(segments_intersection(&a, &b, 1e-9).is_some());
        assert!(!segments_intersect_properly(&a, &b, 1e-6));
    }

    #[test]
    fn parallel_segments_do_not_hit() {
        assert!(segments_intersection(&seg(0., 0., 1., 0.), &seg(0., 1., 1., 1.), 0.0).is_none());
        assert!(segments_intersection(&seg(0., 0., 1., 0.), &seg(0.5, 0., 2., 0.), 0.0).is_none());
    }

    #[test]
    fn ray_hits_wall_ahead_only() {
        let wall = seg(2., -1., 2., 1.);
        let t = ray_segment_hit(Vec2::ZERO, Vec2::X, &wall).unwrap();
        assert!((t - 2.0).abs() < 1e-12);
        assert!(ray_segment_hit(Vec2::ZERO, -Vec2::X, &wall).is_none());
    }

    proptest! {
        #[test]
        fn intersection_is_symmetric(c in proptest::collection::vec(-10.0f64..10.0, 8)) {
            let s = seg(c[0], c[1], c[2], c[3]);
            let o = seg(c[4], c[5], c[6], c[7]);
            let a = segments_intersect_properly(&s, &o, 1e-6);
            let b = segments_intersect_properly(&o, &s, 1e-6);
            prop_assert_eq!(a, b);
            if let Some(h) = segments_intersection(&s, &o, 0.0) {
                prop_assert!(distance_point_segment(h.point, &s) < 1e-6);
                prop_assert!(distance_point_segment(h.point, &o) < 1e-6);
            }
        }
    }
}
