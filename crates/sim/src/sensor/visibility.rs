//! Line of sight in a scene.

use crate::Scene;
use vantage_geometry::{Segment, Vec2, segments_intersect_properly};

/// Crossings closer than this to a segment's end do not block a line of sight, metres: a
/// line of sight that ends on a wall, or grazes a wall's end, still sees.
pub const GRAZE_M: f64 = 1e-6;

/// True when nothing in the scene blocks the straight line from `from` to `to`.
///
/// Symmetric in its two points.
pub fn line_of_sight(scene: &Scene, from: Vec2, to: Vec2) -> bool {
    let sight = Segment::new(from, to);
    scene
        .segments()
        .iter()
        .all(|w| !segments_intersect_properly(&sight, &w.segment, GRAZE_M))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn visibility_is_symmetric(ax in 0.1f64..8.9, ay in 0.1f64..9.9, bx in 0.1f64..8.9, by in 0.1f64..9.9) {
            let scene = builtin::basic(builtin::BASIC_SEED);
            let (a, b) = (Vec2::new(ax, ay), Vec2::new(bx, by));
            prop_assert_eq!(line_of_sight(&scene, a, b), line_of_sight(&scene, b, a));
        }
    }
}
