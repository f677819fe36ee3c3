//! Certified free space: the floor a view proves empty, so a path can be trusted.
//!
//! The corner sensor reports vertical edges only; a long wall whose two ends lie outside the
//! field of view is invisible, and the world map may then lack it (§5.5.1 meets this: "moving
//! through the scene an obstacle is initially not detected"). Lines of sight alone prove only
//! the lines themselves free. But together they prove more:
//!
//! **Fan lemma.** Let a view see corners f_i and f_j, adjacent in bearing (no corner reported
//! between them). Then no wall crosses the triangle (camera, f_i, f_j). A wall entering it must
//! cross one of its sides: a side through the camera would hide f_i or f_j; entering through
//! f_i–f_j, the wall must end inside (it cannot leave through the same side), and that end is a
//! corner inside the view, nearer than f_i or f_j, which the sensor would have reported.
//!
//! The union of these fan triangles, with the robot's own swept path, is space the robot knows
//! to be free. Cells of a fine grid are marked free only when they lie wholly inside one
//! the union of fans at all four corners, so the certificate is conservative up to gaps
//! narrower than a cell. With sensor noise it holds up to the noise: the triangles are shrunk by
//! `shrink_m`.

use crate::region::Region;
use vantage_geometry::Vec2;

/// Around the start of a path, samples this many radii from the robot's centre are trusted.
pub const START_SLACK: f64 = 1.25;

/// The band around lines of sight stops this short of the corner seen, metres.
pub const SIGHT_END_CLEARANCE_M: f64 = 0.2;

/// Free-space certificate on a grid.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FreeSpace {
    origin: Vec2,
    cell_m: f64,
    nx: usize,
    ny: usize,
    free: Vec<bool>,
    shrink_m: f64,
}

impl FreeSpace {
    /// An empty certificate over the region's bounds with cells of `cell_m`.
    pub fn new(region: &Region, cell_m: f64, shrink_m: f64) -> Self {
        let (lo, hi) = region.bounds();
        let cell_m = cell_m.max(0.01);
        let origin = lo - Vec2::splat(cell_m);
        let nx = (((hi.x - lo.x) / cell_m).ceil() as usize + 3).clamp(1, 20_000);
        let ny = (((hi.y - lo.y) / cell_m).ceil() as usize + 3).clamp(1, 20_000);
        Self {
            origin,
            cell_m,
            nx,
            ny,
            free: vec![false; nx * ny],
            shrink_m,
        }
    }

    /// Adds the fan triangles of one view: the camera position and every corner it reported,
    /// in world coordinates (all of them, also those outside the region).
    pub fn add_view(&mut self, camera: Vec2, corners: &[Vec2]) {
        let mut by_bearing: Vec<(f64, Vec2)> = corners
            .iter()
            .filter(|c| c.is_finite() && (**c - camera).length() > 1e-6)
            .map(|c| ((*c - camera).y.atan2((*c - camera).x), *c))
            .collect();
        by_bearing.sort_by(|a, b| a.0.total_cmp(&b.0));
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
        self.add_fan(camera, &fan);
    }

    /// Marks the cells wholly inside the fan polygon (camera, f_1, …, f_k): the union of the
    /// fan triangles of adjacent corners, so cells straddling the lines of sight inside it
    /// count too.
    fn add_fan(&mut self, camera: Vec2, fan: &[Vec2]) {
        let mut poly = Vec::with_capacity(fan.len() + 1);
        poly.push(camera);
        poly.extend_from_slice(fan);
        let margin = self.shrink_m;
        let lo = poly
            .iter()
            .fold(Vec2::splat(f64::INFINITY), |m, p| m.min(*p));
        let hi = poly
            .iter()
            .fold(Vec2::splat(f64::NEG_INFINITY), |m, p| m.max(*p));
        let region = Region::new(poly.clone());
        let k = poly.len();
        let band = self.cell_m;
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
        self.for_cells_in_box(lo - Vec2::splat(band), hi + Vec2::splat(band), |c| {
            let in_fan = region.contains(c)
                && (0..k).all(|i| {
                    let s = vantage_geometry::Segment::new(poly[i], poly[(i + 1) % k]);
                    vantage_geometry::distance_point_segment(c, &s) >= margin
                });
            // A line of sight is free itself; the band of one cell around it closes the
            // slivers between the fans of consecutive views (their cameras differ by the
            // offset camera's sweep), short of the corner at its end.
            in_fan
                || (margin == 0.0
                    && sights
                        .iter()
                        .any(|s| vantage_geometry::distance_point_segment(c, s) <= band))
        });
    }

    /// Marks the robot's own footprint along a path as free (it has been there).
    pub fn add_disc_path(&mut self, from: Vec2, to: Vec2, radius_m: f64) {
        let lo = from.min(to) - Vec2::splat(radius_m);
        let hi = from.max(to) + Vec2::splat(radius_m);
        let seg = vantage_geometry::Segment::new(from, to);
        self.for_cells_in_box(lo, hi, |c| {
            vantage_geometry::distance_point_segment(c, &seg) <= radius_m
        });
    }

    /// Marks the lattice points (cell corners) in the box for which `inside` holds.
    fn for_cells_in_box(&mut self, lo: Vec2, hi: Vec2, inside: impl Fn(Vec2) -> bool) {
        let q0 = ((lo - self.origin) / self.cell_m).floor().max(Vec2::ZERO);
        let q1 = ((hi - self.origin) / self.cell_m).ceil();
        let (x0, y0) = (q0.x as usize, q0.y as usize);
        let (x1, y1) = (
            (q1.x.max(0.0) as usize).min(self.nx - 1),
            (q1.y.max(0.0) as usize).min(self.ny - 1),
        );
        for y in y0..=y1 {
            for x in x0..=x1 {
                let i = y * self.nx + x;
                if !self.free[i] {
                    let c = self.origin + Vec2::new(x as f64, y as f64) * self.cell_m;
                    if inside(c) {
                        self.free[i] = true;
                    }
                }
            }
        }
    }

    /// True when `p` lies in a certified free cell: all four corners of its lattice cell lie
    /// in certified space (in the union of fans; a gap between fans narrower than a cell
    /// leaves its cells uncertified).
    pub fn is_free(&self, p: Vec2) -> bool {
        let q = (p - self.origin) / self.cell_m;
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return false;
        }
        let (x, y) = (q.x as usize, q.y as usize);
        if x + 1 >= self.nx || y + 1 >= self.ny {
            return false;
        }
        let i = y * self.nx + x;
        self.free[i] && self.free[i + 1] && self.free[i + self.nx] && self.free[i + self.nx + 1]
    }

    /// True when a disc of `radius_m` driven from `from` to `to` stays in certified free space
    /// (checked on samples no further apart than a cell). Samples within [`START_SLACK`] × the
    /// radius of `from` are not checked: the robot stands there, and its bumper ring reaches a
    /// little beyond the disc the certificate records.
    pub fn path_is_free(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        let d = to - from;
        let len = d.length();
        let dir = if len > 1e-9 { d / len } else { Vec2::X };
        let side = dir.perp();
        let step = self.cell_m * 0.7;
        let n_along = (len / step).ceil() as usize;
        let n_across = ((2.0 * radius_m) / step).ceil() as usize;
        for i in 0..=n_along {
            let c = from + dir * (len * i as f64 / n_along.max(1) as f64);
            for j in 0..=n_across {
                let off = -radius_m + 2.0 * radius_m * j as f64 / n_across.max(1) as f64;
                let q = c + side * off;
                if (q - from).length() > radius_m * START_SLACK && !self.is_free(q) {
                    return false;
                }
            }
            // The front cap.
            if i == n_along && !self.is_free(c + dir * radius_m) {
                return false;
            }
        }
        true
    }

    /// Every free cell's lower-left corner, for pictures.
    pub fn cells(&self) -> impl Iterator<Item = Vec2> + '_ {
        (0..self.free.len())
            .map(|i| {
                self.origin + Vec2::new((i % self.nx) as f64, (i / self.nx) as f64) * self.cell_m
            })
            .filter(|c| self.is_free(*c + Vec2::splat(self.cell_m * 0.5)))
    }

    /// Cell size, metres.
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn region() -> Region {
        Region::new(vec![
            Vec2::new(-5.0, -5.0),
            Vec2::new(5.0, -5.0),
            Vec2::new(5.0, 5.0),
            Vec2::new(-5.0, 5.0),
        ])
    }

    #[test]
    fn fan_between_adjacent_corners_is_free() {
        let mut f = FreeSpace::new(&region(), 0.05, 0.0);
        f.add_view(Vec2::ZERO, &[Vec2::new(4.0, -1.0), Vec2::new(4.0, 1.0)]);
        assert!(f.is_free(Vec2::new(2.0, 0.0)));
        assert!(!f.is_free(Vec2::new(2.0, 1.5)));
        assert!(!f.is_free(Vec2::new(4.5, 0.0)));
        assert!(f.path_is_free(Vec2::new(1.5, 0.0), Vec2::new(3.0, 0.0), 0.25));
        assert!(!f.path_is_free(Vec2::new(1.5, 0.0), Vec2::new(3.0, 1.0), 0.25));
    }

    #[test]
    fn view_across_the_back_is_handled() {
        let mut f = FreeSpace::new(&region(), 0.05, 0.0);
        // Corners at bearings just either side of ±π: the fan between them faces −x.
        f.add_view(Vec2::ZERO, &[Vec2::new(-4.0, 1.0), Vec2::new(-4.0, -1.0)]);
        assert!(f.is_free(Vec2::new(-2.0, 0.0)));
        assert!(!f.is_free(Vec2::new(2.0, 0.0)));
    }
}
