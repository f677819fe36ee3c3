//! Hypotheses: obstacle lines no view has confirmed. A construction line with Co ≥ 0.7 whose
//! sides no view chosen for them has seen well may be a wall or an opening with nothing seen
//! behind it; the planner predicts views as if it could see through it, so the views that
//! would test it score the unseen area behind it.
//!
//! With the floor boundary the test is the floor's own ([`is_untested_by_the_floor`]): a
//! line is confirmed once wall faces lie along most of it, and opened once free floor rays
//! cross it (eq 4.1); until one of those happens it stays a hypothesis, however well its
//! sides have been viewed.

use crate::exploration::strategy::StrategyContext;
use crate::measures::importance::INITIAL_IMPORTANCE;
use crate::view_memory::{OcclusionGrid, Side, SideKey, ViewMemory};
use crate::world_map::{ConstructionLine, WorldMap};

/// True when `line` is a hypothesis: neither side has been viewed well from a target
/// (`importance` of both sides, relative to the initial 100, not divided yet; §5.2.1 divides
/// a side's importance by 10 when a view chosen for it sees more than 70 % of it).
///
/// Whatever its Co: a line some line of sight has crossed (Co < 1 by eq 4.1: a corner's sight
/// line of low Cf, or one free floor ray of weight [`crate::world_map::FLOOR_RAY_WEIGHT`]) is
/// more likely an opening than one nothing has crossed, not less. A view predicted as blocked
/// by it is never taken, and the opening never tested: a corridor's 2 m mouth that one floor
/// ray crossed (Co 0.75) closes off the corridor.
pub fn is_hypothesis(line: &ConstructionLine, importance: &dyn Fn(&SideKey) -> f64) -> bool {
    [Side::Left, Side::Right]
        .iter()
        .all(|&s| importance(&(line.a, line.b, s)) >= 1.0)
}

/// Share of a line's length along which wall faces must lie for the floor boundary to have
/// confirmed it a wall.
pub const CONFIRMING_COVER: f64 = 0.5;

/// With the floor boundary, true when `line` is a hypothesis: the floor boundary has seen
/// wall faces along less than [`CONFIRMING_COVER`] of it. The corner camera's test, a side
/// viewed well from a target ([`is_hypothesis`]), proves nothing about the floor: a view
/// from beyond the floor's range sees the line's bins while no floor ray reaches the line,
/// neither opening it nor fitting a face along it. The room corners the construction lines
/// from a cross's arms to the corners closed off stayed unseen that way (Explore-Bench
/// `corner`, with frontiers weighted first; docs/planning.md).
pub fn is_untested_by_the_floor(line: &ConstructionLine, map: &WorldMap) -> bool {
    map.wall_face_cover(&line.segment) < CONFIRMING_COVER
}

/// The occlusion raster of the map's obstacle lines and wall faces without the hypotheses: a
/// view is predicted to see through a line nothing has tested, since it may be an opening.
/// With the floor boundary a hypothesis is a line it has not confirmed
/// ([`is_untested_by_the_floor`]), without it one whose sides no target view saw well
/// ([`is_hypothesis`]).
pub fn optimistic_occlusion(
    ctx: &StrategyContext<'_>,
    memory: &ViewMemory,
    importance: &dyn Fn(&SideKey) -> f64,
) -> OcclusionGrid {
    let floor = ctx.config.sensing.floor.is_some();
    let (lo, hi) = ctx.region.bounds();
    let faces: Vec<vantage_geometry::Segment> =
        ctx.map.wall_faces().iter().map(|f| f.segment).collect();
    OcclusionGrid::new(
        lo,
        hi,
        memory.config().occlusion_cell_m,
        ctx.map.obstacles().filter(|l| {
            !if floor {
                is_untested_by_the_floor(l, ctx.map)
            } else {
                is_hypothesis(l, importance)
            }
        }),
        &faces,
    )
}

/// Relative importance for [`super::viewpoints::Scoring::importance`]: Oi / 100.
pub fn relative_importance(oi: f64) -> f64 {
    oi / INITIAL_IMPORTANCE
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_geometry::{Segment, Vec2};

    fn line(co: f64) -> ConstructionLine {
        ConstructionLine {
            a: 0,
            b: 1,
            segment: Segment::new(Vec2::ZERO, Vec2::new(2.0, 0.0)),
            co,
        }
    }

    #[test]
    fn a_line_a_sight_line_crossed_stays_a_hypothesis_until_a_side_is_viewed_well() {
        let untouched = |_: &SideKey| 1.0;
        assert!(is_hypothesis(&line(1.0), &untouched));
        // One free floor ray across it: evidence of an opening, not of a wall.
        assert!(is_hypothesis(
            &line(1.0 - crate::world_map::FLOOR_RAY_WEIGHT),
            &untouched
        ));
        // A view chosen for its left side saw it well (§5.2.1 divides Oi by 10).
        let left_seen = |k: &SideKey| if k.2 == Side::Left { 0.1 } else { 1.0 };
        assert!(!is_hypothesis(&line(1.0), &left_seen));
        assert!(!is_hypothesis(&line(0.75), &left_seen));
    }
}
