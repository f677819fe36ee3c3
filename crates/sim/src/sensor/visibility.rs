//! Line of sight in a scene.

use vantage_geometry::{Segment, Vec2, segments_intersection};
use vantage_scene::Scene;

/// Crossings closer than this to a segment's end do not block a line of sight, metres: a
/// line of sight that ends on a wall, or grazes a wall's end, still sees.
pub const GRAZE_M: f64 = 1e-6;

/// True when nothing in the scene blocks the straight line from `from` to `to`.
///
/// A line of sight through a wall's vertex is blocked when the walls meeting there lie on
/// both sides of it: it enters the corner of a solid obstacle rather than grazing it. (Map
/// outlines traced from a raster put many vertices exactly in line with others, so a rule
/// that let every line through a vertex see would see into pillars.) Symmetric in its two
/// points.
pub fn line_of_sight(scene: &Scene, from: Vec2, to: Vec2) -> bool {
    let sight = Segment::new(from, to);
    let ls = sight.length();
    // Vertices the sight passes through, with the sides of their walls' other ends.
    let mut through: Vec<(Vec2, bool, bool)> = Vec::new();
    for w in scene.segments() {
        let Some(hit) = segments_intersection(&sight, &w.segment, 0.0) else {
            continue;
        };
        if hit.t * ls <= GRAZE_M || (1.0 - hit.t) * ls <= GRAZE_M {
            continue; // the sight ends on this wall
        }
        let lo = w.segment.length();
        let (vertex, other) = if hit.u * lo <= GRAZE_M {
            (w.segment.a, w.segment.b)
        } else if (1.0 - hit.u) * lo <= GRAZE_M {
            (w.segment.b, w.segment.a)
        } else {
            return false; // a proper crossing
        };
        let side = sight.side_of(other);
        let (left, right) = (side > 0.0, side < 0.0);
        match through
            .iter_mut()
            .find(|(v, _, _)| (*v - vertex).length() <= GRAZE_M)
        {
            Some(entry) => {
                entry.1 |= left;
                entry.2 |= right;
            }
            None => through.push((vertex, left, right)),
        }
    }
    !through.iter().any(|(_, left, right)| *left && *right)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use vantage_scene::builtin;

    fn pillar() -> Scene {
        use vantage_geometry::Pose;
        use vantage_scene::Wall;
        let square = |lo: f64, hi: f64| {
            vec![
                Vec2::new(lo, lo),
                Vec2::new(hi, lo),
                Vec2::new(hi, hi),
                Vec2::new(lo, hi),
            ]
        };
        Scene::new(
            "pillar",
            "",
            vec![
                Wall::polygon(square(-5.0, 5.0)),
                Wall::polygon(square(0.0, 1.0)),
            ],
            square(-5.0, 5.0),
            Pose::new(-2.0, -2.0, 0.0),
        )
    }

    #[test]
    fn a_sight_through_a_pillar_corner_is_blocked_and_one_grazing_it_is_not() {
        let scene = pillar();
        // Along the diagonal: in at (0, 0), out at (1, 1).
        assert!(!line_of_sight(
            &scene,
            Vec2::new(-1.0, -1.0),
            Vec2::new(2.0, 2.0)
        ));
        assert!(!line_of_sight(
            &scene,
            Vec2::new(-1.0, -1.0),
            Vec2::new(0.5, 0.5)
        ));
        // Touching the corner (0, 0) from outside: both walls there lie on one side.
        assert!(line_of_sight(
            &scene,
            Vec2::new(-1.0, 1.0),
            Vec2::new(1.0, -1.0)
        ));
        // Ending on the corner sees it.
        assert!(line_of_sight(
            &scene,
            Vec2::new(-1.0, -1.0),
            Vec2::new(0.0, 0.0)
        ));
    }

    proptest! {
        #[test]
        fn visibility_is_symmetric(ax in 0.1f64..8.9, ay in 0.1f64..9.9, bx in 0.1f64..8.9, by in 0.1f64..9.9) {
            let scene = builtin::basic(builtin::BASIC_SEED);
            let (a, b) = (Vec2::new(ax, ay), Vec2::new(bx, by));
            prop_assert_eq!(line_of_sight(&scene, a, b), line_of_sight(&scene, b, a));
        }
    }
}
