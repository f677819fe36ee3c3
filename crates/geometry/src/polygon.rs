//! Simple polygons given as vertex lists.

use crate::Vec2;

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
}
