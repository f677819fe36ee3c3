//! The area histogram (thesis §4.3.2, Fig 4.6): the explorable region split into equal cells,
//! each storing the directions it was seen from.
//!
//! Area cells have no normal (docs/design.md, E3), so a cell stores the world-frame direction of the
//! viewline from the camera to the cell; two views of a cell differ by the angle between their
//! viewlines.

use super::occlusion::OcclusionGrid;
use crate::region::Region;
use fixedbitset::FixedBitSet;
use serde::{Deserialize, Serialize};
use vantage_geometry::{Grid, Pose, Vec2};

/// The seen-area histogram.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AreaHistogram {
    grid: Grid,
    inside: Vec<bool>,
    /// Per cell, the viewline directions (radians, world frame) it was seen from, until the
    /// cell is [saturated](saturated).
    directions: Vec<Vec<f32>>,
    /// Per cell, how many views saw it (every one, saturated or not).
    seen: Vec<u32>,
    /// Per cell, true once its directions make eq 4.3's product negligible for any new view.
    full: Vec<bool>,
    inside_count: usize,
}

/// True when the product of eq 4.3 over `directions` is below
/// [`NEGLIGIBLE_PRODUCT`](super::view_product::NEGLIGIBLE_PRODUCT) for every viewline direction a
/// candidate could have.
///
/// Then [`product_of_factors`](super::view_product::product_of_factors), which multiplies the
/// stored directions in order and stops below the cut, never reads past them: directions
/// recorded later change no decision, and need not be stored. Without this the histogram
/// grows with every view (6 kB a view on `complex`, 82 MB over 10,000 moves).
///
/// The test is a bound: the circle is cut into 360 arcs, and on each the factor
/// `|angle(θ, d)|/π` of a stored `d` is at most its value at one end of the arc, or 1 when the
/// arc holds `d`'s opposite direction; the product of these maxima must be below the cut on
/// every arc.
pub fn saturated(directions: &[f32]) -> bool {
    use super::view_product::{NEGLIGIBLE_PRODUCT, angle_difference_factor};
    use std::f64::consts::PI;
    const ARCS: usize = 360;
    let step = 2.0 * PI / ARCS as f64;
    (0..ARCS).all(|k| {
        let (a, b) = (-PI + step * k as f64, -PI + step * (k + 1) as f64);
        let mut bound = 1.0;
        for &d in directions {
            let d = f64::from(d);
            let opposite = vantage_geometry::wrap_angle(d + PI);
            let most = if (a..=b).contains(&opposite) {
                1.0
            } else {
                angle_difference_factor(a, d).max(angle_difference_factor(b, d))
            };
            bound *= most;
            if bound < NEGLIGIBLE_PRODUCT {
                return true;
            }
        }
        false
    })
}

impl AreaHistogram {
    /// An empty histogram of `cell_m` cells over the region.
    pub fn new(region: &Region, cell_m: f64) -> Self {
        let (lo, hi) = region.bounds();
        let grid = Grid::covering(lo, hi, cell_m.max(0.01), 0, 10_000);
        let n = grid.len();
        let mut h = Self {
            grid,
            inside: vec![false; n],
            directions: vec![Vec::new(); n],
            seen: vec![0; n],
            full: vec![false; n],
            inside_count: 0,
        };
        for i in 0..n {
            h.inside[i] = region.contains(h.centre(i));
        }
        h.inside_count = h.inside.iter().filter(|b| **b).count();
        h
    }

    /// Cell size, metres.
    pub fn cell_m(&self) -> f64 {
        self.grid.cell_m
    }

    /// The grid's layout.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Grid size in cells, (columns, rows); cell `i` is at column `i % nx`, row `i / nx`.
    pub fn dims(&self) -> (usize, usize) {
        (self.grid.nx, self.grid.ny)
    }

    /// Centre of cell `i`.
    pub fn centre(&self, i: usize) -> Vec2 {
        self.grid.centre(i)
    }

    /// The cell holding `p`, if inside the region.
    pub fn cell_of(&self, p: Vec2) -> Option<usize> {
        self.grid.index(p).filter(|&i| self.inside[i])
    }

    /// The region cells a camera pose sees (field of view, range, occlusion by the world map),
    /// each once, in index order.
    pub fn visible_cells(
        &self,
        camera: &Pose,
        fov_rad: f64,
        range_m: f64,
        occlusion: &OcclusionGrid,
    ) -> Vec<usize> {
        self.visible_cells_along(camera, fov_rad, range_m, occlusion, |_| {
            Some((0.0, f64::INFINITY))
        })
    }

    /// The cells [`Self::visible_cells`] finds along the rays whose direction (radians, world
    /// frame) `ray` accepts, at the distances it gives for each (metres, `near..far`; cells
    /// a ray passes nearer or farther may be included): the cells a camera sees in some
    /// directions and at some distances only.
    pub fn visible_cells_along(
        &self,
        camera: &Pose,
        fov_rad: f64,
        range_m: f64,
        occlusion: &OcclusionGrid,
        ray: impl Fn(f64) -> Option<(f64, f64)>,
    ) -> Vec<usize> {
        // Rays close enough that neighbouring rays are at most half a cell apart at full range.
        let rays = ((fov_rad * range_m / (self.grid.cell_m * 0.5)).ceil() as usize).clamp(4, 2048);
        // One bit per cell: the cells a ray samples again (every ray does near the camera)
        // cost a bit set, and the bits read out in order are the answer, sorted and unique.
        let mut hit = FixedBitSet::with_capacity(self.len());
        for r in 0..=rays {
            let a = camera.heading_rad - fov_rad / 2.0 + fov_rad * r as f64 / rays as f64;
            let Some((near_m, far_m)) = ray(a) else {
                continue;
            };
            let dir = Vec2::from_angle(a);
            occlusion.march_between(camera.position, dir, range_m, near_m, far_m, |p| {
                if let Some(i) = self.cell_of(p) {
                    hit.insert(i);
                }
            });
        }
        hit.ones().collect()
    }

    /// Records that `camera` saw `cells`.
    pub fn record(&mut self, camera: Vec2, cells: &[usize]) {
        for &i in cells {
            self.seen[i] = self.seen[i].saturating_add(1);
            if self.full[i] {
                continue;
            }
            let w = self.centre(i) - camera;
            let dirs = &mut self.directions[i];
            dirs.push(w.y.atan2(w.x) as f32);
            // Tested at 64, 128, 256, … directions: the test costs a few hundred factors per
            // direction, spread over the directions since the last one.
            if dirs.len() >= 64 && dirs.len().is_power_of_two() && saturated(dirs) {
                dirs.shrink_to_fit();
                self.full[i] = true;
            }
        }
    }

    /// Number of cells, inside the region or not.
    pub fn len(&self) -> usize {
        self.seen.len()
    }

    /// True when the grid has no cell (never: a histogram has at least one).
    pub fn is_empty(&self) -> bool {
        self.seen.is_empty()
    }

    /// Forgets every view of `cells`.
    pub fn clear_cells(&mut self, cells: &[usize]) {
        for &i in cells {
            self.directions[i] = Vec::new();
            self.seen[i] = 0;
            self.full[i] = false;
        }
    }

    /// The box spanned by the centres of `cells` (an empty box, lower corner above the upper,
    /// when there are none).
    pub fn bounds_of_cells(&self, cells: &[usize]) -> (Vec2, Vec2) {
        let mut lo = Vec2::splat(f64::INFINITY);
        let mut hi = Vec2::splat(f64::NEG_INFINITY);
        for &i in cells {
            let c = self.centre(i);
            lo = lo.min(c);
            hi = hi.max(c);
        }
        (lo, hi)
    }

    /// How many views saw cell `i`.
    pub fn times_seen(&self, i: usize) -> usize {
        self.seen[i] as usize
    }

    /// The directions cell `i` was seen from (all of them until the cell is saturated, see
    /// [`saturated`]).
    pub fn directions(&self, i: usize) -> &[f32] {
        &self.directions[i]
    }

    /// Share of the region's cells seen at least once, in [0, 1] (the explorer's own estimate).
    pub fn seen_fraction(&self) -> f64 {
        let seen = self
            .directions
            .iter()
            .zip(&self.inside)
            .filter(|(d, i)| **i && !d.is_empty())
            .count();
        if self.inside_count == 0 {
            0.0
        } else {
            seen as f64 / self.inside_count as f64
        }
    }

    /// Number of region cells seen at least once.
    pub fn seen_cells(&self) -> usize {
        self.directions
            .iter()
            .zip(&self.inside)
            .filter(|(d, i)| **i && !d.is_empty())
            .count()
    }

    /// True when cell `i` has been seen at least once.
    pub fn is_seen(&self, i: usize) -> bool {
        !self.directions[i].is_empty()
    }

    /// Unseen region area (m²) in the band of `depth_m` behind a segment, on the side opposite
    /// to `front_normal` (a unit normal pointing to the viewer's side): the area the segment may
    /// hide.
    pub fn unseen_behind(
        &self,
        segment: &vantage_geometry::Segment,
        front_normal: Vec2,
        depth_m: f64,
    ) -> f64 {
        let d = segment.delta();
        let len2 = d.length_squared();
        if len2 < 1e-12 {
            return 0.0;
        }
        let back = -front_normal;
        let corners = [
            segment.a,
            segment.b,
            segment.a + back * depth_m,
            segment.b + back * depth_m,
        ];
        let lo = corners
            .iter()
            .fold(Vec2::splat(f64::INFINITY), |m, p| m.min(*p));
        let hi = corners
            .iter()
            .fold(Vec2::splat(f64::NEG_INFINITY), |m, p| m.max(*p));
        let q0 = ((lo - self.grid.origin) / self.grid.cell_m)
            .floor()
            .max(Vec2::ZERO);
        let q1 = ((hi - self.grid.origin) / self.grid.cell_m).ceil();
        let (x0, y0) = (q0.x as usize, q0.y as usize);
        let (x1, y1) = (
            (q1.x as usize).min(self.grid.nx),
            (q1.y as usize).min(self.grid.ny),
        );
        let mut count = 0usize;
        for y in y0..y1 {
            for x in x0..x1 {
                let i = y * self.grid.nx + x;
                if !self.inside[i] || !self.directions[i].is_empty() {
                    continue;
                }
                let c = self.centre(i);
                let t = (c - segment.a).dot(d) / len2;
                let depth = (c - segment.a).dot(back);
                if (0.0..=1.0).contains(&t) && depth > 0.0 && depth <= depth_m {
                    count += 1;
                }
            }
        }
        count as f64 * self.grid.cell_m * self.grid.cell_m
    }

    /// Every region cell with its centre and how often it was seen, for pictures.
    pub fn cells(&self) -> impl Iterator<Item = (Vec2, usize)> + '_ {
        (0..self.inside.len())
            .filter(|&i| self.inside[i])
            .map(|i| (self.centre(i), self.seen[i] as usize))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view_memory::view_product::{
        NEGLIGIBLE_PRODUCT, angle_difference_factor, product_of_factors,
    };
    use proptest::prelude::*;

    #[test]
    fn few_or_one_sided_directions_are_not_saturated() {
        assert!(!saturated(&[]));
        assert!(
            !saturated(&[0.3; 500]),
            "the opposite direction still scores 1"
        );
        let around: Vec<f32> = (0..200).map(|i| (i as f32 * 0.7).sin() * 3.0).collect();
        assert!(saturated(&around));
    }

    proptest! {
        /// The bound is sound: whatever `saturated` accepts gives a product below the cut for
        /// every direction, so directions added afterwards are never read.
        #[test]
        fn saturated_means_negligible_for_every_direction(
            dirs in proptest::collection::vec(-std::f32::consts::PI..std::f32::consts::PI, 40..160),
            probes in proptest::collection::vec(-std::f64::consts::PI..=std::f64::consts::PI, 50),
        ) {
            if saturated(&dirs) {
                for t in probes {
                    let p = product_of_factors(
                        dirs.iter().map(|&d| angle_difference_factor(t, f64::from(d))),
                    );
                    prop_assert!(p < NEGLIGIBLE_PRODUCT, "{t}: {p}");
                }
            }
        }
    }
}
