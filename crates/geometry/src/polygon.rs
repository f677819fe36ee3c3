//! Simple polygons given as vertex lists.

use crate::Vec2;

/// Axis-aligned bounds (min, max) of some points; (+∞, −∞) for none.
pub fn bounding_box<'a>(points: impl IntoIterator<Item = &'a Vec2>) -> (Vec2, Vec2) {
    points.into_iter().fold(
        (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    )
}

/// True when no two non-adjacent sides of the closed polygon meet (touching counts; collinear
/// overlaps are not detected, see [`crate::segments_intersection`]).
pub fn polygon_is_simple(poly: &[Vec2]) -> bool {
    let k = poly.len();
    let side = |i: usize| crate::Segment::new(poly[i], poly[(i + 1) % k]);
    (0..k).all(|i| {
        (i + 2..k)
            .filter(|&j| (j + 1) % k != i)
            .all(|j| crate::segments_intersection(&side(i), &side(j), 1e-9).is_none())
    })
}

/// Signed area (positive when the vertices run anticlockwise), square metres.
pub fn signed_area(poly: &[Vec2]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| poly[i].perp_dot(poly[(i + 1) % n]))
        .sum::<f64>()
        * 0.5
}

/// Even–odd point-in-polygon test (points exactly on an edge may fall either way).
pub fn polygon_contains(poly: &[Vec2], p: Vec2) -> bool {
    let n = poly.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_contains_centre_and_has_area() {
        let sq = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        assert!(polygon_contains(&sq, Vec2::new(1.0, 1.0)));
        assert!(!polygon_contains(&sq, Vec2::new(3.0, 1.0)));
        assert!((signed_area(&sq) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn polygons_that_cross_themselves_are_not_simple() {
        let bow_tie = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ];
        assert!(!polygon_is_simple(&bow_tie));
        let square = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        assert!(polygon_is_simple(&square));
    }
}
