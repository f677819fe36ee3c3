//! A path of the layer as the straight legs the robot drives: each leg to the farthest cell
//! of the path a safe drive reaches, the first leg to another point of a cell when no anchor
//! is reachable.

use super::PathLayer;
use super::footing::shifted_points;
use crate::exploration::safety::path_is_safe;
use crate::exploration::strategy::StrategyContext;
use vantage_geometry::Vec2;

/// True when a leg from `from` to `to` is one [`PathLayer::smoothed`] may drive: longer than a
/// millimetre, at most `max_leg_m`, and safe ([`path_is_safe`]).
fn is_leg(ctx: &StrategyContext<'_>, from: Vec2, to: Vec2, max_leg_m: f64) -> bool {
    let d = (to - from).length();
    d > 1e-3 && d <= max_leg_m && path_is_safe(ctx, from, to)
}

impl PathLayer {
    /// The path to `goal` smoothed to straight legs: from `from`, each leg ends at the farthest
    /// cell of the path that a drive of at most `max_leg_m` reaches safely
    /// ([`path_is_safe`]). The points exclude `from`. The first leg is the one the robot
    /// drives now, and `None` means it has no safe drive, to an anchor or to another point of
    /// a cell of the path ([`Self::shifted_first_leg`]); a later leg with none (the map's
    /// checks there are judged again when the robot gets there) keeps the path's next cell.
    pub fn smoothed(
        &self,
        ctx: &StrategyContext<'_>,
        from: Vec2,
        goal: usize,
        max_leg_m: f64,
    ) -> Option<Vec<Vec2>> {
        let cells = self.cells_to(goal);
        let mut legs = Vec::new();
        let mut at = from;
        let mut next = 0;
        while next < cells.len() {
            let safe = (next..cells.len())
                .rev()
                .find(|&k| is_leg(ctx, at, self.centre(cells[k]), max_leg_m));
            let (k, w) = match safe {
                Some(k) => (k, self.centre(cells[k])),
                None if legs.is_empty() => self.shifted_first_leg(ctx, at, &cells, max_leg_m)?,
                None => (next, self.centre(cells[next])),
            };
            at = w;
            legs.push(at);
            next = k + 1;
        }
        Some(legs)
    }

    /// The first leg of [`Self::smoothed`] when no drive to a cell's anchor is safe: a drive
    /// to another point of a cell of the path (its centre or [`ANCHOR_SHIFTS`], the anchor
    /// itself, already tried, left out), the farthest cell first.
    /// A door a few centimetres wider than the robot's swept band passes only along its
    /// middle, and the anchors of the cells in it, at their centres when those are
    /// traversable, may lie off that line by up to half a cell.
    fn shifted_first_leg(
        &self,
        ctx: &StrategyContext<'_>,
        from: Vec2,
        cells: &[usize],
        max_leg_m: f64,
    ) -> Option<(usize, Vec2)> {
        let cell_m = self.grid.cell_m;
        (0..cells.len()).rev().find_map(|k| {
            let c = self.grid.centre(cells[k]);
            let anchor = self.centre(cells[k]);
            std::iter::once(c)
                .chain(shifted_points(c, cell_m))
                .filter(|&w| w != anchor)
                .find(|&w| is_leg(ctx, from, w, max_leg_m))
                .map(|w| (k, w))
        })
    }
}
