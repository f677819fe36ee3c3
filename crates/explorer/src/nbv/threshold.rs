//! Which openings are still candidates: the threshold rule of §3.5.3.
//!
//! "Once the robot's position is past the opening, i.e. the path of the robot would intersect the
//! threshold of the opening, the opening is no longer considered for use." The threshold is the
//! segment between the opening's two corners; the path is the robot's straight moves so far. A
//! path that touches the threshold counts as crossing it (a move that ends on the threshold has
//! reached the opening). A move *along* the threshold line (collinear) does not count: it has not
//! gone through.
//!
//! The other half of the rule, "only corners visible from the current pose are used", needs the
//! world map and is decided by the caller; these functions are pure.

use super::Opening;
use vantage_geometry::{Segment, segments_intersection};

/// True when any segment of the robot's path meets the opening's threshold (§3.5.3).
pub fn path_crossed_opening(path_segments: &[Segment], opening: &Opening) -> bool {
    let threshold = Segment::new(opening.a, opening.b);
    path_segments
        .iter()
        .any(|s| segments_intersection(s, &threshold, 0.0).is_some())
}

/// The openings whose threshold the path has not crossed, in their given order.
pub fn candidate_openings(openings: &[Opening], path_segments: &[Segment]) -> Vec<Opening> {
    openings
        .iter()
        .filter(|o| !path_crossed_opening(path_segments, o))
        .copied()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_geometry::Vec2;

    fn seg(ax: f64, ay: f64, bx: f64, by: f64) -> Segment {
        Segment::new(Vec2::new(ax, ay), Vec2::new(bx, by))
    }

    #[test]
    fn crossing_removes_the_opening() {
        let o = Opening {
            a: Vec2::new(-1.0, 2.0),
            b: Vec2::new(1.0, 2.0),
        };
        let before = [seg(0.0, 0.0, 0.0, 1.5)];
        assert!(!path_crossed_opening(&before, &o));
        let through = [seg(0.0, 0.0, 0.0, 1.5), seg(0.0, 1.5, 0.2, 2.5)];
        assert!(path_crossed_opening(&through, &o));
        let onto = [seg(0.0, 0.0, 0.0, 2.0)];
        assert!(path_crossed_opening(&onto, &o));
        let beside = [seg(2.0, 0.0, 2.0, 5.0)];
        assert!(!path_crossed_opening(&beside, &o));
        assert!(!path_crossed_opening(&[], &o));
    }

    #[test]
    fn candidates_keep_order() {
        let a = Opening {
            a: Vec2::new(-1.0, 2.0),
            b: Vec2::new(1.0, 2.0),
        };
        let b = Opening {
            a: Vec2::new(5.0, 2.0),
            b: Vec2::new(6.0, 2.0),
        };
        let path = [seg(0.0, 0.0, 0.0, 3.0)];
        assert_eq!(candidate_openings(&[a, b], &path), vec![b]);
    }
}
