//! Hypotheses: obstacle lines nothing has tested. A construction line with Co ≥ 0.7 that no
//! line of sight has crossed may be a wall or an opening with nothing seen behind it; the
//! planner predicts views as if it could see through it, so the views that would test it
//! score the unseen area behind it.

use crate::exploration::strategy::StrategyContext;
use crate::measures::importance::INITIAL_IMPORTANCE;
use crate::view_memory::{OcclusionGrid, Side, SideKey, ViewMemory};
use crate::world_map::ConstructionLine;

/// True when `line` is a hypothesis: no line of sight has crossed it (Co = 1) and neither
/// side has been viewed well from a target (`importance` of both sides, relative to the
/// initial 100, not divided yet; §5.2.1 divides a side's importance by 10 when a view
/// chosen for it sees more than 70 % of it).
pub fn is_hypothesis(line: &ConstructionLine, importance: &dyn Fn(&SideKey) -> f64) -> bool {
    line.co >= 1.0 - 1e-9
        && [Side::Left, Side::Right]
            .iter()
            .all(|&s| importance(&(line.a, line.b, s)) >= 1.0)
}

/// The occlusion raster of the map's obstacle lines and wall faces without the hypotheses: a
/// view is predicted to see through a line nothing has tested, since it may be an opening.
pub fn optimistic_occlusion(
    ctx: &StrategyContext<'_>,
    memory: &ViewMemory,
    importance: &dyn Fn(&SideKey) -> f64,
) -> OcclusionGrid {
    let (lo, hi) = ctx.region.bounds();
    let faces: Vec<vantage_geometry::Segment> =
        ctx.map.wall_faces().iter().map(|f| f.segment).collect();
    OcclusionGrid::new(
        lo,
        hi,
        memory.config().occlusion_cell_m,
        ctx.map
            .obstacles()
            .filter(|l| !is_hypothesis(l, importance)),
        &faces,
    )
}

/// Relative importance for [`super::viewpoints::Scoring::importance`]: Oi / 100.
pub fn relative_importance(oi: f64) -> f64 {
    oi / INITIAL_IMPORTANCE
}
