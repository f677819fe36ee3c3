//! The fan lemma: the floor one view proves free between the corners it reports, the
//! triangles (camera, f_i, f_{i+1}) of corners adjacent in bearing (see the module docs of
//! [`super`]).

use super::{Doubt, FreeSpace, SIGHT_END_CLEARANCE_M, sight_wedge_m};
use crate::region::Region;
use vantage_geometry::Vec2;

/// How near a reported corner a mapped corner counts as that corner, metres, plus
/// [`SAME_CORNER_PER_M`] of its range: the vision sensor's corners are placed with a depth
/// error that grows with the range.
const SAME_CORNER_NEAR_M: f64 = 0.15;
/// See [`SAME_CORNER_NEAR_M`].
const SAME_CORNER_PER_M: f64 = 0.15;

/// True when one of `mapped` lies inside the triangle (camera, a, b) and is not a or b.
fn holds_mapped_corner(camera: Vec2, a: Vec2, b: Vec2, mapped: &[Vec2]) -> bool {
    let triangle = [camera, a, b];
    mapped.iter().any(|&m| {
        let tol = |c: Vec2| SAME_CORNER_NEAR_M + SAME_CORNER_PER_M * (c - camera).length();
        (m - a).length() > tol(a)
            && (m - b).length() > tol(b)
            && vantage_geometry::polygon_contains(&triangle, m)
    })
}

impl FreeSpace {
    /// Adds the fan triangles of one view: the camera position and every corner it reported,
    /// in world coordinates (all of them, also those outside the region).
    pub fn add_view(&mut self, camera: Vec2, corners: &[Vec2]) {
        self.add_view_doubted(camera, corners, &[], Doubt::default());
    }

    /// [`FreeSpace::add_view`] from a pose doubted by `doubt`, without the fan triangles that
    /// hold one of the `mapped` corners (see [`FreeSpace::add_station_view_cut`]).
    pub(super) fn add_view_doubted(
        &mut self,
        camera: Vec2,
        corners: &[Vec2],
        mapped: &[Vec2],
        doubt: Doubt,
    ) {
        let mut by_bearing: Vec<(f64, Vec2)> = corners
            .iter()
            .filter(|c| c.is_finite() && (**c - camera).length() > 1e-6)
            .map(|c| ((*c - camera).y.atan2((*c - camera).x), *c))
            .collect();
        by_bearing.sort_by(|a, b| a.0.total_cmp(&b.0));
        if self.bearing_tie_rad > 0.0 {
            let tie = self.bearing_tie_rad;
            let all = by_bearing.clone();
            by_bearing.retain(|&(b, c)| {
                let range = (c - camera).length();
                !all.iter().any(|&(b2, c2)| {
                    vantage_geometry::wrap_angle(b2 - b).abs() < tie
                        && (c2 - camera).length() < range
                })
            });
        }
        // Bearings are within one field of view (< 2π); adjacent pairs in sorted order are
        // adjacent in the view unless the view straddles ±π, where the wrap pair is adjacent.
        let n = by_bearing.len();
        if n < 2 {
            return;
        }
        // Order the corners around the view: sorted by bearing, rotated so that the largest
        // angular gap (outside the view) comes last.
        let mut gaps: Vec<f64> = by_bearing.windows(2).map(|w| w[1].0 - w[0].0).collect();
        gaps.push(by_bearing[0].0 + std::f64::consts::TAU - by_bearing[n - 1].0);
        let widest = gaps
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, _)| i)
            .unwrap_or(n - 1);
        let fan: Vec<Vec2> = (0..n).map(|k| by_bearing[(widest + 1 + k) % n].1).collect();
        // Runs of consecutive triangles that hold no mapped corner.
        let mut run: Vec<Vec2> = vec![fan[0]];
        for w in fan.windows(2) {
            if holds_mapped_corner(camera, w[0], w[1], mapped) {
                if run.len() >= 2 {
                    self.add_fan(camera, &run, doubt);
                }
                run.clear();
            }
            run.push(w[1]);
        }
        if run.len() >= 2 {
            self.add_fan(camera, &run, doubt);
        }
    }

    /// Marks the cells wholly inside the fan polygon (camera, f_1, …, f_k): the union of the
    /// fan triangles of adjacent corners, so cells straddling the lines of sight inside it
    /// count too.
    fn add_fan(&mut self, camera: Vec2, fan: &[Vec2], doubt: Doubt) {
        let mut poly = Vec::with_capacity(fan.len() + 1);
        poly.push(camera);
        poly.extend_from_slice(fan);
        let margin = self.shrink_m;
        let (lo, hi) = vantage_geometry::bounding_box(poly.iter());
        let region = Region::new(poly.clone());
        let k = poly.len();
        // Sides 1..k-1 join two corners (the camera is poly[0]).
        let corner_margins: Vec<Option<f64>> = (0..k)
            .map(|i| {
                (i >= 1 && i + 1 < k).then(|| {
                    margin + self.corner_margin_m(doubt, camera, poly[i], poly[(i + 1) % k])
                })
            })
            .collect();
        let per_m = self.per_m(doubt);
        let band = self.grid.cell_m;
        let sights: Vec<vantage_geometry::Segment> = fan
            .iter()
            .filter_map(|f| {
                let len = (*f - camera).length();
                (len > SIGHT_END_CLEARANCE_M).then(|| {
                    vantage_geometry::Segment::new(
                        camera,
                        camera + (*f - camera) * (1.0 - SIGHT_END_CLEARANCE_M / len),
                    )
                })
            })
            .collect();
        let exact_bearings = per_m == 0.0;
        let sight_side_m = self.sight_side_m();
        let sight_band = self.sight_band;
        self.for_cells_in_box(lo - Vec2::splat(band), hi + Vec2::splat(band), |c| {
            let in_fan = region.contains(c)
                && (0..k).all(|i| {
                    let s = vantage_geometry::Segment::new(poly[i], poly[(i + 1) % k]);
                    let m = corner_margins[i]
                        .unwrap_or_else(|| margin + sight_side_m + sight_wedge_m(per_m, camera, c));
                    vantage_geometry::distance_point_segment(c, &s) >= m
                });
            // A line of sight is free itself; the band of one cell around it closes the
            // slivers between the fans of consecutive views (their cameras differ by the
            // offset camera's sweep), short of the corner at its end. Not with bearing noise:
            // a line drawn to a corner seen a little off may cut the end of the wall it
            // grazed (`basic`, 5 cm and 0.8° of corner noise, exact odometry, seed 2: a
            // collision at the long wall's end, move 169).
            in_fan
                || (margin == 0.0
                    && exact_bearings
                    && sight_band
                    && sights
                        .iter()
                        .any(|s| vantage_geometry::distance_point_segment(c, s) <= band))
        });
    }
}
