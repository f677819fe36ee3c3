//! The path layer's anchors over known floor, kept from one decision to the next so that only
//! the cells whose inputs changed are tested again.
//!
//! A cell's anchor (where the robot stands in it, see [`super::path_layer::PathLayer`]) over
//! known floor depends on three things only: the region (fixed for a run), the occupancy
//! states of the cells its disc covers, and the map's safety geometry near it (obstacle
//! lines, never-crossed pairs, wall faces: [`crate::world_map::WorldMap::safety_geometry`]).
//! A view changes a few of each, near the robot, so a decision on a large map re-tests a
//! small share of the cells and reads the rest from here, with the result a test of every
//! cell gives.

use super::occupancy_grid::{CellState, OccupancyGrid, cells_near};
use vantage_geometry::{Grid, Segment, Vec2};

/// One cell's anchor test: the point the robot stands at in the cell, whether that point is
/// shifted off the centre, and whether the cell is traversable.
pub type Anchor = (Vec2, bool, bool);

/// One item of the safety geometry as exact bits: a segment's ends and the clearance it adds,
/// so that two lists compare item for item, and any move of an item shows.
type Item = [u64; 5];

/// How far off a cell's centre its anchor test looks, in cells: the shifted points (at most
/// 0.4 of a cell on an axis) with room to spare.
const SHIFT_REACH_CELLS: f64 = 0.5;

/// The anchors found at the last decision and what they were found from.
#[derive(Debug, Clone, Default)]
pub struct AnchorCache {
    grid: Option<Grid>,
    radius_m: f64,
    robot_radius_m: f64,
    occupancy: Vec<CellState>,
    items: Vec<Item>,
    anchors: Vec<Anchor>,
}

/// The exact bits of `safety`, sorted.
fn items(safety: impl Iterator<Item = (Segment, f64)>) -> Vec<Item> {
    let mut items: Vec<Item> = safety
        .map(|(s, extra)| {
            [
                s.a.x.to_bits(),
                s.a.y.to_bits(),
                s.b.x.to_bits(),
                s.b.y.to_bits(),
                extra.to_bits(),
            ]
        })
        .collect();
    items.sort_unstable();
    items
}

/// The items of one sorted list missing from the other, both ways.
fn changed(old: &[Item], new: &[Item]) -> Vec<(Segment, f64)> {
    let (mut i, mut j) = (0, 0);
    let mut out = Vec::new();
    let segment = |t: &Item| {
        (
            Segment::new(
                Vec2::new(f64::from_bits(t[0]), f64::from_bits(t[1])),
                Vec2::new(f64::from_bits(t[2]), f64::from_bits(t[3])),
            ),
            f64::from_bits(t[4]),
        )
    };
    while i < old.len() || j < new.len() {
        match (old.get(i), new.get(j)) {
            (Some(a), Some(b)) if a == b => {
                i += 1;
                j += 1;
            }
            (Some(a), Some(b)) if a < b => {
                out.push(segment(a));
                i += 1;
            }
            (Some(_), Some(b)) | (None, Some(b)) => {
                out.push(segment(b));
                j += 1;
            }
            (Some(a), None) => {
                out.push(segment(a));
                i += 1;
            }
            (None, None) => break,
        }
    }
    out
}

impl AnchorCache {
    /// The anchors for `occupancy` and the map's `safety` geometry (as
    /// [`crate::world_map::WorldMap::safety_geometry`] lists it), with `test` giving one cell's
    /// anchor for a disc of `radius_m` whose known-floor test reaches `robot_radius_m` round
    /// it: the stored anchor where none of the cell's inputs changed since the last call,
    /// `test`'s everywhere else. They are stored, and read from the store.
    pub fn anchors(
        &mut self,
        occupancy: &OccupancyGrid,
        safety: impl Iterator<Item = (Segment, f64)>,
        radius_m: f64,
        robot_radius_m: f64,
        test: impl Fn(usize) -> Anchor + Sync,
    ) -> &[Anchor] {
        use rayon::prelude::*;
        let items = items(safety);
        let n = occupancy.cells.len();
        let comparable = self.grid == Some(occupancy.grid)
            && self.radius_m.to_bits() == radius_m.to_bits()
            && self.robot_radius_m.to_bits() == robot_radius_m.to_bits();
        let anchors: Vec<Anchor> = if comparable {
            let dirty = self.dirty(occupancy, &items, radius_m, robot_radius_m);
            (0..n)
                .into_par_iter()
                .map(|i| if dirty[i] { test(i) } else { self.anchors[i] })
                .collect()
        } else {
            (0..n).into_par_iter().map(&test).collect()
        };
        *self = Self {
            grid: Some(occupancy.grid),
            radius_m,
            robot_radius_m,
            occupancy: occupancy.cells.clone(),
            items,
            anchors,
        };
        &self.anchors
    }

    /// Per cell, true when an input of its anchor test may differ from the stored one's: an
    /// occupancy cell its disc's known-floor test may read changed state, or an item of the
    /// safety geometry within its disc's reach appeared, moved or went.
    fn dirty(
        &self,
        occupancy: &OccupancyGrid,
        items: &[Item],
        radius_m: f64,
        robot_radius_m: f64,
    ) -> Vec<bool> {
        let grid = occupancy.grid;
        let moved = changed(&self.items, items);
        let widest = moved.iter().map(|&(_, e)| e).fold(0.0, f64::max);
        let segments: Vec<Segment> = moved.iter().map(|&(s, _)| s).collect();
        let band = radius_m + widest + SHIFT_REACH_CELLS * grid.cell_m + grid.cell_m;
        let mut dirty = if segments.is_empty() {
            vec![false; grid.len()]
        } else {
            cells_near(&grid, &segments, band)
        };
        // A test reads the cells under its point and four points a robot radius off it.
        let k = ((robot_radius_m / grid.cell_m) + SHIFT_REACH_CELLS).ceil() as i64 + 1;
        for (j, (old, new)) in self.occupancy.iter().zip(&occupancy.cells).enumerate() {
            if old == new {
                continue;
            }
            let (x, y) = grid.xy(j);
            for dy in -k..=k {
                for dx in -k..=k {
                    if let Some(i) = grid.at(x as i64 + dx, y as i64 + dy) {
                        dirty[i] = true;
                    }
                }
            }
        }
        dirty
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn item(c: [f64; 4], e: f64) -> Item {
        items(std::iter::once((
            Segment::new(Vec2::new(c[0], c[1]), Vec2::new(c[2], c[3])),
            e,
        )))[0]
    }

    #[test]
    fn the_changed_items_are_those_in_one_list_only() {
        let a = item([0.0, 0.0, 1.0, 0.0], 0.0);
        let b = item([0.0, 1.0, 1.0, 1.0], 0.0);
        let c = item([0.0, 2.0, 1.0, 2.0], 0.1);
        let mut old = vec![a, b];
        let mut new = vec![b, c];
        old.sort_unstable();
        new.sort_unstable();
        let mut moved = items(changed(&old, &new).into_iter());
        moved.sort_unstable();
        let mut expected = vec![a, c];
        expected.sort_unstable();
        assert_eq!(moved, expected, "the bits of each item round-trip");
        assert!(changed(&new, &new).is_empty());
        assert_eq!(changed(&[], &new).len(), 2);
        assert_eq!(changed(&old, &[]).len(), 2);
    }
}
