//! Where the robot's disc may stand: the test a cell's anchor must pass, and the points off a
//! cell's centre ([`ANCHOR_SHIFTS`]) tried when its centre fails it (see the module doc of
//! [`super`]).

use super::PlanOver;
use crate::exploration::safety::FloorTrust;
use crate::exploration::strategy::StrategyContext;
use crate::planning::occupancy_grid::{CellState, OccupancyGrid};
use crate::view_memory::AreaHistogram;
use vantage_geometry::{Segment, Vec2};

/// True when a disc of `radius_m` at `p` clears the region boundary and the map, and covers
/// only known cells (and, planning over proven floor under the certified rule, lies on it).
pub fn traversable(
    ctx: &StrategyContext<'_>,
    area: &AreaHistogram,
    grid: &OccupancyGrid,
    p: Vec2,
    radius_m: f64,
    over: PlanOver,
) -> bool {
    let clears_boundary = ctx.region.boundary_distance(p) >= radius_m;
    clears_boundary && traversable_within(ctx, area, grid, p, radius_m, over)
}

/// [`traversable`] for a point whose disc is known to clear the region's boundary.
pub(super) fn traversable_within(
    ctx: &StrategyContext<'_>,
    area: &AreaHistogram,
    grid: &OccupancyGrid,
    p: Vec2,
    radius_m: f64,
    over: PlanOver,
) -> bool {
    // A cell's centre was tested against the region when the histogram was built, by the
    // same polygon test on the same point: its answer stands (the test costs the polygon's
    // edges, and every cell of the map asks it).
    let centre_inside = area.cell_of(p).is_some_and(|i| area.centre(i) == p);
    if !centre_inside && !ctx.region.contains(p) {
        return false;
    }
    // Known, not necessarily free: clearance from obstacle lines is the map's test below.
    let known = |q: Vec2| {
        area.cell_of(q).is_some_and(|i| {
            matches!(
                grid.cells[i],
                CellState::Free | CellState::Occupied | CellState::Wall
            )
        })
    };
    let r = ctx.config.robot.radius_m;
    if ![
        p,
        p + Vec2::X * r,
        p - Vec2::X * r,
        p + Vec2::Y * r,
        p - Vec2::Y * r,
    ]
    .into_iter()
    .all(known)
    {
        return false;
    }
    // Discs of r + d²/8r at two cell centres d ≤ √2 cells apart cover the capsule of radius r
    // between them, so the drive between adjacent proven cells is proven too.
    let d = std::f64::consts::SQRT_2 * area.cell_m();
    if over == PlanOver::ProvenFloor
        && !FloorTrust::of(ctx).disc_is_trusted(ctx.free, p, r + d * d / (8.0 * r.max(1e-3)))
    {
        return false;
    }
    ctx.map.disc_is_safe(p, radius_m)
}

/// The edges of the region's polygon, as [`crate::region::Region::boundary_distance`] measures
/// them.
pub(super) fn region_edges(ctx: &StrategyContext<'_>) -> Vec<Segment> {
    let poly = &ctx.region.polygon;
    let n = poly.len();
    (0..n)
        .map(|i| Segment::new(poly[i], poly[(i + 1) % n]))
        .collect()
}

/// Shifts off a cell's centre, in cells, tried in order when the disc at the centre is not
/// traversable: a door of 0.8 m leaves a robot of 0.25 m radius plus its margins a band of a
/// few centimetres to stand in, which the centres of 0.25 m cells miss more often than not.
/// Each shift keeps the point inside its cell (|shift| < ½ on each axis).
pub const ANCHOR_SHIFTS: [(f64, f64); 12] = [
    (0.25, 0.0),
    (-0.25, 0.0),
    (0.0, 0.25),
    (0.0, -0.25),
    (0.25, 0.25),
    (-0.25, 0.25),
    (0.25, -0.25),
    (-0.25, -0.25),
    (0.4, 0.0),
    (-0.4, 0.0),
    (0.0, 0.4),
    (0.0, -0.4),
];

/// The points of [`ANCHOR_SHIFTS`] off the centre `c` of a cell of `cell_m` metres.
pub(super) fn shifted_points(c: Vec2, cell_m: f64) -> impl Iterator<Item = Vec2> {
    ANCHOR_SHIFTS
        .iter()
        .map(move |&(x, y)| c + Vec2::new(x, y) * cell_m)
}
