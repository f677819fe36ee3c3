//! Legs the robot drove, as steps of the path layer where its grid's steps do not join their
//! ends ([`Driving::driven`]).

use super::{Step, step_cost};
use crate::exploration::strategy::StrategyContext;
use crate::view_memory::AreaHistogram;
use rayon::prelude::*;
use std::collections::HashMap;
use vantage_geometry::Vec2;

/// What the robot has learned by driving, for [`super::PathLayer::build_cached`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Driving<'a> {
    /// Steps between traversable cells that the planner found it cannot drive (a leg still
    /// unsafe after a view facing it): left out of the graph.
    pub closed: &'a [Step],
    /// Straight legs the robot drove, from and to (map frame): each is a step between the
    /// cells at its ends where no chain of the grid's steps joins them, while the map finds
    /// the drive between their anchors safe. The 8-neighbour steps between anchors a quarter
    /// metre apart cannot follow every straight drive: between a jamb on one side and a post
    /// on the other a corridor leaves a diagonal band a few centimetres wider than the
    /// robot's, which a leg drove through and no chain of anchors fits, and the robot was
    /// shut out of the building behind it (`yujin_rnd_office`, docs/planning.md).
    pub driven: &'a [(Vec2, Vec2)],
}

/// The grid a layer is built on, as [`bridge`] reads it.
pub(super) struct Graph<'a> {
    /// Per cell, its anchor.
    pub(super) anchors: &'a [Vec2],
    /// Per cell, whether its anchor is traversable.
    pub(super) trav: &'a [bool],
    /// The robot's cell.
    pub(super) start: usize,
    /// The closed steps, sorted.
    pub(super) closed: &'a [Step],
    /// The disc's radius with the margin, metres.
    pub(super) radius: f64,
}

/// Shortest paths per reached cell (parent, cost), as Dijkstra gives them.
pub(super) type Reached = HashMap<usize, (usize, u64)>;

/// Adds to `steps` the `driven` legs that join a cell `reached` holds to one it does not,
/// and searches again with `search` until no leg does; returns the last search.
pub(super) fn bridge(
    ctx: &StrategyContext<'_>,
    area: &AreaHistogram,
    driven: &[(Vec2, Vec2)],
    g: Graph<'_>,
    steps: &mut [Vec<(usize, u64)>],
    mut reached: Reached,
    search: impl Fn(&[Vec<(usize, u64)>]) -> Reached,
) -> Reached {
    // The legs driven, between the anchors of the cells at their ends: a leg joins cells
    // the steps do not, while the map finds the drive between the anchors safe. Only
    // there: elsewhere a leg's straight length would undercut the grid's path costs along
    // the robot's trail, and draw it back to where it has been.
    let mut legs: Vec<Step> = driven
        .iter()
        .filter_map(|&(p, q)| {
            let (i, j) = (area.cell_of(p)?, area.cell_of(q)?);
            Some((i.min(j), i.max(j)))
        })
        .filter(|&(i, j)| {
            i != j
                && (g.trav[i] || i == g.start)
                && (g.trav[j] || j == g.start)
                && g.closed.binary_search(&(i, j)).is_err()
                && g.closed.binary_search(&(j, i)).is_err()
        })
        .collect();
    legs.sort_unstable();
    legs.dedup();
    loop {
        let is_reached = |i: usize| i == g.start || reached.contains_key(&i);
        let (bridging, rest): (Vec<Step>, Vec<Step>) = legs
            .into_iter()
            .partition(|&(i, j)| is_reached(i) != is_reached(j));
        legs = rest;
        let bridges: Vec<Step> = bridging
            .into_par_iter()
            .filter(|&(i, j)| ctx.map.path_is_safe(g.anchors[i], g.anchors[j], g.radius))
            .collect();
        if bridges.is_empty() {
            break;
        }
        for (i, j) in bridges {
            let c = step_cost(g.anchors[i], g.anchors[j]);
            steps[i].push((j, c));
            steps[j].push((i, c));
        }
        reached = search(steps);
    }
    reached
}
