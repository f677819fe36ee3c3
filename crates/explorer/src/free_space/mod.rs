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
//! **Panorama lemma.** The views of an in-place turn (a *station*: every view taken while the
//! robot's centre o stays put) merge into one panorama. Let corners a and b be adjacent in
//! bearing about o among all the station's corners, seen from cameras c_i and c_j, and let the
//! fields of view of the station's views together cover the whole triangle (o, a, b). Then no
//! wall crosses the polygon (o, c_i, a, b, c_j): its sides c_i–a and b–c_j are lines of sight,
//! o–c_i and c_j–o lie inside the robot's body, so a wall entering it must enter through a–b
//! and end inside — at a corner some view had in its field of view, and would have reported
//! between a and b. The cameras sit off the centre, so bearing order about o is not quite
//! what each camera saw: the coverage test keeps a margin inside each field of view, and a
//! polygon with any station corner inside it is not certified (on `tb3_sandbox` one such
//! polygon, built on a corner seen past a pillar's edge from one camera, held the pillar).
//! This is what lets the robot trust the floor in front of a long wall whose two ends no
//! single 60° view holds.
//!
//! The union of these polygons, with the robot's own swept path, is space the robot knows to
//! be free. A cell of the fine grid counts as free when all four of its lattice points lie in
//! that union; a convex wall corner can still poke into such a cell, so
//! [`FreeSpace::path_is_free`] keeps a cell's diagonal of extra clearance. With sensor noise
//! the certificate holds up to the noise: the polygons are shrunk by `shrink_m`.

mod fan;
mod floor;
mod panorama;

pub use floor::FLOOR_SIGMAS;

use panorama::Station;
pub use panorama::StationView;

use crate::region::Region;
use vantage_geometry::{Grid, Vec2};

/// Around the start of a path, samples this many radii from the robot's centre are trusted.
pub const START_SLACK: f64 = 1.25;

/// The margin a point `p` keeps from a side that is a line of sight from `origin`: a corner
/// seen a little off swings that line about the camera by up to 2σ of its bearing
/// (`per_m`), so the margin grows with the distance from the camera, a wedge (`basic`, 5 cm
/// and 0.8°, seed 4 at 2 %: a line grazing the long wall's end let the robot into it twice).
fn sight_wedge_m(per_m: f64, origin: Vec2, p: Vec2) -> f64 {
    non_negative(per_m * (p - origin).length())
}

/// `v` if it is a finite non-negative number, else 0: settings and doubts from outside.
fn non_negative(v: f64) -> f64 {
    if v.is_finite() { v.max(0.0) } else { 0.0 }
}

/// Extra margins for the pose doubt of the views a polygon comes from (see
/// [`StationView::doubt_m`]): metres on every side, and radians (metres per metre) on the
/// range-growing part. Zero for the single-view lemma called directly ([`FreeSpace::add_view`]).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Doubt {
    margin_m: f64,
    per_m: f64,
}

impl Doubt {
    pub(super) fn of(views: &[&StationView]) -> Self {
        Self {
            margin_m: views
                .iter()
                .map(|v| non_negative(v.doubt_m))
                .fold(0.0, f64::max),
            per_m: views
                .iter()
                .map(|v| non_negative(v.doubt_rad))
                .fold(0.0, f64::max),
        }
    }
}

/// The band around lines of sight stops this short of the corner seen, metres.
pub const SIGHT_END_CLEARANCE_M: f64 = 0.2;

/// Free-space certificate on a grid.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FreeSpace {
    /// Lattice points (cell corners) certified free, one per cell of the grid.
    grid: Grid,
    free: Vec<bool>,
    shrink_m: f64,
    /// Extra margin kept from the corner-to-corner sides of fans and panorama polygons,
    /// metres (see [`FreeSpace::with_corner_side_margin`]). Default 0.
    #[serde(default)]
    corner_side_margin_m: f64,
    /// Growth of that margin per metre from the camera to the side's farther end (see
    /// [`FreeSpace::with_corner_side_margin_per_m`]). Default 0.
    #[serde(default)]
    corner_side_margin_per_m: f64,
    /// Share of its range by which every corner is pulled towards the camera before it
    /// certifies anything (see [`FreeSpace::with_depth_shrink`]). Default 0.
    #[serde(default)]
    depth_shrink_fraction: f64,
    /// Bearings closer than this are one bearing to the fans (see
    /// [`FreeSpace::with_bearing_ties`]). Default 0.
    #[serde(default)]
    bearing_tie_rad: f64,
    /// The views of the current in-place turn (see the panorama lemma).
    #[serde(default)]
    station: Station,
    /// Whether lines of sight certify a band of one cell around them (see
    /// [`FreeSpace::without_sight_band`]). Default true.
    #[serde(default = "yes")]
    sight_band: bool,
    /// Lattice points some floor ray has seen, without the certificate's margins (see
    /// [`FreeSpace::path_is_seen`]); empty until a view reports the floor.
    #[serde(default)]
    seen: Vec<bool>,
}

fn yes() -> bool {
    true
}

impl FreeSpace {
    /// An empty certificate over the region's bounds with cells of `cell_m`.
    pub fn new(region: &Region, cell_m: f64, shrink_m: f64) -> Self {
        let (lo, hi) = region.bounds();
        let grid = Grid::covering(lo, hi, cell_m.max(0.01), 1, 20_000);
        Self {
            grid,
            free: vec![false; grid.len()],
            shrink_m,
            corner_side_margin_m: 0.0,
            corner_side_margin_per_m: 0.0,
            depth_shrink_fraction: 0.0,
            bearing_tie_rad: 0.0,
            station: Station::default(),
            sight_band: true,
            seen: Vec::new(),
        }
    }

    /// Stops lines of sight from certifying the band of one cell around them.
    ///
    /// Why: the band closes the slivers between the fans of consecutive views, but a line of
    /// sight to a wall's end that runs along the wall passes within a cell of it, and its
    /// band then certifies lattice points on the wall's far side; with the far side free as
    /// well, the cells the wall crosses are certified (`generated:32` with the floor
    /// boundary: 252 certified cells on walls, and a drive into a wall's end under the
    /// certified rule). A camera that reports the floor certifies those slivers with the
    /// floor lemma instead ([`FreeSpace::add_floor_view`]).
    pub fn without_sight_band(mut self) -> Self {
        self.sight_band = false;
        self
    }

    /// Keeps lattice points `margin_m` away from the sides that join two corners (f_i–f_j of a
    /// fan, a–b of a panorama polygon), besides the shrink margin.
    ///
    /// Why: such a side may be a wall itself (both its ends seen). Each lemma proves the open
    /// polygon empty, not the side; two polygons on either side of one wall, each holding
    /// lattice points arbitrarily close to it, leave the cells the wall crosses with all four
    /// points certified, and a path over them crosses the wall. The corner sensor's map holds
    /// that wall as an obstacle line, which every path also avoids; a map that lacks it (the
    /// vision map, where a corner placed at the wrong depth can rule the line out) does not,
    /// and `basic` met such a wall (1 collision at move 222). A margin of a cell's diagonal
    /// leaves every cell the side touches uncertified (any point of a cell is within its
    /// diagonal of any other).
    pub fn with_corner_side_margin(mut self, margin_m: f64) -> Self {
        self.corner_side_margin_m = non_negative(margin_m);
        self
    }

    /// Makes the corner-side margin grow by `per_m` for every metre between the camera and the
    /// side's farther end.
    ///
    /// Why: a corner seen with a bearing error σ_b at range d is σ_b·d off sideways, so a side
    /// joining two far corners can lie well past the wall it stands for; with 5 cm and 0.8°
    /// of corner noise a fixed margin let the certificates of the two sides of `basic`'s long
    /// wall meet on it (a collision at move 143 of seed 2 at 2 % odometry noise, with the pose
    /// right to 4 cm). With `2 σ_b`, the margin covers two such σ at every distance.
    pub fn with_corner_side_margin_per_m(mut self, per_m: f64) -> Self {
        self.corner_side_margin_per_m = non_negative(per_m);
        self
    }

    /// Pulls every corner a view reports towards its camera by `fraction` of its range before
    /// it certifies anything.
    ///
    /// Why: a sensor that triangulates its corners (the vision sensor) places them with a
    /// depth error that grows with the range, and a corner placed too deep carries the
    /// certificate past the wall it ends.
    pub fn with_depth_shrink(mut self, fraction: f64) -> Self {
        self.depth_shrink_fraction = non_negative(fraction).min(0.5);
        self
    }

    /// Treats corners of one view whose bearings differ by less than `tie_rad` as one
    /// bearing: only the nearest of them enters the view's fan.
    ///
    /// Why: the fan lemma takes corners adjacent in bearing as adjacent in the view. A far
    /// corner seen just past the end of a near wall can swap order with that end under a
    /// bearing error, and the fan triangle from the wall's other end to the far corner then
    /// spans the wall's face. Leaving out a corner that another lies nearer than, at nearly
    /// its bearing, keeps the lemma sound: the corner left out lies outside the triangles of
    /// the rest, so no reported corner falls inside any of them.
    pub fn with_bearing_ties(mut self, tie_rad: f64) -> Self {
        self.bearing_tie_rad = non_negative(tie_rad);
        self
    }

    /// The margin lattice points keep from a polygon's sides that are lines of sight: none
    /// while lines of sight certify a band round themselves, else a cell's diagonal.
    ///
    /// Why: a line of sight to a wall's end may run along the wall (a thin wall seen edge on
    /// hides nothing), and two polygons on either side of it, each holding lattice points
    /// arbitrarily near it, leave the cells the wall crosses certified (`generated:32` and,
    /// with 2.5 cm cells, `generated:20` with the floor boundary: frontier drove past the end
    /// of an L-shaped wall at move 283).
    fn sight_side_m(&self) -> f64 {
        if self.sight_band {
            0.0
        } else {
            self.grid.cell_m * std::f64::consts::SQRT_2
        }
    }

    /// The per-metre margin: the sensor's bearing and the views' heading doubt.
    pub(super) fn per_m(&self, doubt: Doubt) -> f64 {
        self.corner_side_margin_per_m + doubt.per_m
    }

    /// The corner-side margin of the side `a`–`b` seen from `origin`, metres.
    fn corner_margin_m(&self, doubt: Doubt, origin: Vec2, a: Vec2, b: Vec2) -> f64 {
        let far_m = (a - origin).length().max((b - origin).length());
        non_negative(self.corner_side_margin_m + doubt.margin_m + self.per_m(doubt) * far_m)
    }

    /// Marks the lattice points inside `poly` (at least the shrink margin from its sides; the
    /// corner side a–b of a panorama polygon (o, c_i, a, b, c_j), its third side, also keeps the
    /// corner-side margin).
    pub(super) fn add_polygon(&mut self, poly: &[Vec2], doubt: Doubt) {
        let margin = self.shrink_m;
        let corner_margin = match poly {
            [o, _, a, b, ..] => margin + self.corner_margin_m(doubt, *o, *a, *b),
            _ => margin + self.corner_side_margin_m,
        };
        let (lo, hi) = vantage_geometry::bounding_box(poly.iter());
        let k = poly.len();
        let sides: Vec<vantage_geometry::Segment> = (0..k)
            .map(|i| vantage_geometry::Segment::new(poly[i], poly[(i + 1) % k]))
            .collect();
        let per_m = self.per_m(doubt);
        let origin = poly[0];
        let sight_side_m = self.sight_side_m();
        self.for_cells_in_box(lo, hi, |c| {
            vantage_geometry::polygon_contains(poly, c)
                && sides.iter().enumerate().all(|(i, s)| {
                    let m = if i == 2 {
                        corner_margin
                    } else {
                        margin + sight_side_m + sight_wedge_m(per_m, origin, c)
                    };
                    vantage_geometry::distance_point_segment(c, s) >= m
                })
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
        mark_in_box(&self.grid, &mut self.free, lo, hi, inside);
    }

    /// Marks as seen the lattice points in the box for which `inside` holds.
    pub(super) fn mark_seen_in_box(&mut self, lo: Vec2, hi: Vec2, inside: impl Fn(Vec2) -> bool) {
        if self.seen.len() != self.free.len() {
            self.seen = vec![false; self.free.len()];
        }
        mark_in_box(&self.grid, &mut self.seen, lo, hi, inside);
    }

    /// True when `p` lies in a certified free cell: all four corners of its lattice cell lie
    /// in certified space (in the union of fans; a gap between fans narrower than a cell
    /// leaves its cells uncertified).
    pub fn is_free(&self, p: Vec2) -> bool {
        let Some((x, y)) = self.grid.coords(p) else {
            return false;
        };
        let nx = self.grid.nx;
        if x + 1 >= nx || y + 1 >= self.grid.ny {
            return false;
        }
        let i = y * nx + x;
        self.free[i] && self.free[i + 1] && self.free[i + nx] && self.free[i + nx + 1]
    }

    /// True when a disc of `radius_m` driven from `from` to `to` stays in certified free space
    /// (checked on samples no further apart than a cell): the band the disc sweeps and the
    /// half disc ahead of it where it stops. Samples within [`START_SLACK`] × the radius of
    /// `from` are not checked: the robot stands there, and its bumper ring reaches a little
    /// beyond the disc the certificate records.
    pub fn path_is_free(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        self.path_samples(from, to, radius_m)
            .all(|q| self.is_free(q))
    }

    /// True when a disc of `radius_m` driven from `from` to `to` stays on floor that is
    /// certified free or that a floor ray has seen, on the samples of [`Self::path_is_free`].
    ///
    /// This is [`crate::exploration::PathRule::CertifiedOrSeen`] for a camera that reports
    /// the floor boundary: a floor ray sees the floor up to the wall it meets, so floor
    /// behind a wall whose face is not in the map, or along a ray whose wall stood nearer
    /// than the image shows ([`crate::observation::FloorReach::Near`]), is not seen, however
    /// deep it lies in a field of view. False everywhere before a floor view.
    pub fn path_is_seen(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        self.path_samples(from, to, radius_m)
            .all(|q| self.is_seen(q))
    }

    /// The first point, in driving order, where [`Self::path_is_seen`] finds the floor
    /// neither certified nor seen by a floor ray.
    pub fn first_unseen(&self, from: Vec2, to: Vec2, radius_m: f64) -> Option<Vec2> {
        self.path_samples(from, to, radius_m)
            .find(|&q| !self.is_seen(q))
    }

    /// True when all four lattice points of `p`'s cell are certified free or seen by a floor
    /// ray (see [`Self::path_is_seen`]).
    pub fn is_seen(&self, p: Vec2) -> bool {
        let Some((x, y)) = self.grid.coords(p) else {
            return false;
        };
        let nx = self.grid.nx;
        if x + 1 >= nx || y + 1 >= self.grid.ny || self.seen.len() != self.free.len() {
            return false;
        }
        let i = y * nx + x;
        [i, i + 1, i + nx, i + nx + 1]
            .iter()
            .all(|&k| self.free[k] || self.seen[k])
    }

    /// The first point, in driving order, where [`Self::path_is_free`] finds the floor not
    /// certified: where a view must look to prove the path.
    pub fn first_unproven(&self, from: Vec2, to: Vec2, radius_m: f64) -> Option<Vec2> {
        self.path_samples(from, to, radius_m)
            .find(|&q| !self.is_free(q))
    }

    /// The samples [`Self::path_is_free`] checks, in driving order: the band the disc sweeps,
    /// then the half disc ahead of where it stops (a wall corner beside the path's end, ahead
    /// of the band, meets the disc there although every sample of the band clears it).
    fn path_samples(&self, from: Vec2, to: Vec2, radius_m: f64) -> impl Iterator<Item = Vec2> {
        // A convex wall corner can poke into a cell whose four lattice points are certified:
        // the certificate is exact only up to a cell's diagonal, so the disc is widened by it.
        let body_m = radius_m;
        let radius_m = radius_m + self.grid.cell_m * std::f64::consts::SQRT_2;
        let d = to - from;
        let len = d.length();
        let dir = if len > 1e-9 { d / len } else { Vec2::X };
        let side = dir.perp();
        let step = self.grid.cell_m * 0.7;
        let n_along = (len / step).ceil() as usize;
        let n_across = ((2.0 * radius_m) / step).ceil() as usize;
        let band = (0..=n_along).flat_map(move |i| {
            let c = from + dir * (len * i as f64 / n_along.max(1) as f64);
            (0..=n_across).map(move |j| {
                let off = -radius_m + 2.0 * radius_m * j as f64 / n_across.max(1) as f64;
                c + side * off
            })
        });
        band.chain(half_disc_samples(to, dir, radius_m, step))
            .filter(move |&q| (q - from).length() > body_m * START_SLACK)
    }

    /// True when a disc of `radius_m` at `p` lies in certified free space (widened by a
    /// cell's diagonal, as [`Self::path_is_free`] is, and with no slack: nobody stands there).
    pub fn disc_is_free(&self, p: Vec2, radius_m: f64) -> bool {
        self.disc_holds(p, radius_m, |q| self.is_free(q))
    }

    /// True when a disc of `radius_m` at `p` lies on floor certified or seen by a floor ray
    /// (as [`Self::disc_is_free`] tests the certificate; see [`Self::path_is_seen`]).
    pub fn disc_is_seen(&self, p: Vec2, radius_m: f64) -> bool {
        self.disc_holds(p, radius_m, |q| self.is_seen(q))
    }

    /// True when `holds` is true on the samples of a disc of `radius_m` at `p`, widened by a
    /// cell's diagonal, and on its rim.
    fn disc_holds(&self, p: Vec2, radius_m: f64, holds: impl Fn(Vec2) -> bool) -> bool {
        let radius_m = radius_m + self.grid.cell_m * std::f64::consts::SQRT_2;
        let step = self.grid.cell_m * 0.7;
        let n = (radius_m / step).ceil() as i64;
        for j in -n..=n {
            for i in -n..=n {
                let off = Vec2::new(i as f64, j as f64) * step;
                if off.length() <= radius_m && !holds(p + off) {
                    return false;
                }
            }
        }
        // The rim, which the lattice of samples can miss by up to a step.
        let rim = (std::f64::consts::TAU * radius_m / step).ceil().max(8.0) as usize;
        (0..rim).all(|k| {
            let a = std::f64::consts::TAU * k as f64 / rim as f64;
            holds(p + Vec2::from_angle(a) * radius_m)
        })
    }

    /// Every free cell's lower-left corner, for pictures.
    pub fn cells(&self) -> impl Iterator<Item = Vec2> + '_ {
        (0..self.free.len())
            .map(|i| {
                let (x, y) = self.grid.xy(i);
                self.grid.corner(x, y)
            })
            .filter(|c| self.is_free(*c + Vec2::splat(self.grid.cell_m * 0.5)))
    }

    /// Cell size, metres.
    pub fn cell_m(&self) -> f64 {
        self.grid.cell_m
    }
}

/// Sets `cells[i]` for the lattice points (cell corners) of `grid` in the box for which
/// `inside` holds.
fn mark_in_box(grid: &Grid, cells: &mut [bool], lo: Vec2, hi: Vec2, inside: impl Fn(Vec2) -> bool) {
    let g = grid;
    let q0 = ((lo - g.origin) / g.cell_m).floor().max(Vec2::ZERO);
    let q1 = ((hi - g.origin) / g.cell_m).ceil();
    let (x0, y0) = (q0.x as usize, q0.y as usize);
    let (x1, y1) = (
        (q1.x.max(0.0) as usize).min(g.nx - 1),
        (q1.y.max(0.0) as usize).min(g.ny - 1),
    );
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * g.nx + x;
            if !cells[i] && inside(g.corner(x, y)) {
                cells[i] = true;
            }
        }
    }
}

/// Samples of the half disc of `radius_m` at `centre` on the side `dir` points to: rings no
/// further apart than `step`, each sampled no further apart along its arc.
fn half_disc_samples(
    centre: Vec2,
    dir: Vec2,
    radius_m: f64,
    step: f64,
) -> impl Iterator<Item = Vec2> {
    let rings = (radius_m / step).ceil().max(1.0) as usize;
    (1..=rings).flat_map(move |k| {
        let rho = radius_m * k as f64 / rings as f64;
        let n = (std::f64::consts::PI * rho / step).ceil().max(2.0) as usize;
        (0..=n).map(move |j| {
            let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * j as f64 / n as f64;
            centre + dir.rotate(Vec2::from_angle(a)) * rho
        })
    })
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
    fn corner_side_margin_keeps_a_wall_between_two_corners_uncertified() {
        // A wall from (1, -1) to (1, 1), its two ends seen from cameras on either side: each
        // fan triangle is empty, but the wall is their common side.
        let wall_a = Vec2::new(1.0, -1.0);
        let wall_b = Vec2::new(1.0, 1.0);
        let crossing = |margin_m: f64| {
            let mut f = FreeSpace::new(&region(), 0.05, 0.0).with_corner_side_margin(margin_m);
            f.add_view(Vec2::new(-1.0, 0.0), &[wall_a, wall_b]);
            f.add_view(Vec2::new(3.0, 0.0), &[wall_a, wall_b]);
            f.path_is_free(Vec2::new(0.2, 0.0), Vec2::new(1.8, 0.0), 0.1)
        };
        assert!(
            crossing(0.0),
            "without the margin the union closes over the wall"
        );
        assert!(!crossing(0.05 * std::f64::consts::SQRT_2));
        // Each side on its own stays certified up to the margin.
        let mut f = FreeSpace::new(&region(), 0.05, 0.0).with_corner_side_margin(0.071);
        f.add_view(Vec2::new(-1.0, 0.0), &[wall_a, wall_b]);
        assert!(f.is_free(Vec2::new(0.8, 0.0)));
        assert!(!f.is_free(Vec2::new(0.98, 0.0)));
    }

    #[test]
    fn corner_side_margin_grows_with_range_for_bearing_noise() {
        // A wall from (0, -1) to (0, 1), its ends seen from 4 m on either side with a bearing
        // error of 2° (2 σ of a 1° sensor) that shifts both towards the far side (14 cm at
        // 4 m): each side's fan then reaches past the true wall. A fixed margin of a cell's
        // diagonal leaves the union across it; the per-metre margin of 2 σ_b does not.
        let shift = 4.0 * 2f64.to_radians();
        let diagonal = 0.05 * std::f64::consts::SQRT_2;
        let crossing = |per_m: f64| {
            let mut f = FreeSpace::new(&region(), 0.05, 0.0)
                .with_corner_side_margin(diagonal)
                .with_corner_side_margin_per_m(per_m);
            let west = Vec2::new(-4.0, 0.0);
            let east = Vec2::new(4.0, 0.0);
            f.add_view(west, &[Vec2::new(shift, -1.0), Vec2::new(shift, 1.0)]);
            f.add_view(east, &[Vec2::new(-shift, -1.0), Vec2::new(-shift, 1.0)]);
            f.path_is_free(Vec2::new(-0.5, 0.0), Vec2::new(0.5, 0.0), 0.05)
        };
        assert!(crossing(0.0), "the fixed margin closes over the wall");
        assert!(!crossing(2.0 * 1f64.to_radians()));
        // The margin is finite and never negative whatever it is given.
        let f = FreeSpace::new(&region(), 0.05, 0.0).with_corner_side_margin_per_m(f64::NAN);
        assert!(f.corner_side_margin_per_m.abs() < 1e-15);
        let f = FreeSpace::new(&region(), 0.05, 0.0).with_corner_side_margin_per_m(-1.0);
        assert!(f.corner_side_margin_per_m.abs() < 1e-15);
    }

    #[test]
    fn lines_of_sight_keep_a_wedge_under_bearing_noise() {
        // A fan from a camera at (−4, 0) between a corner 4 m east and one up to the
        // north-east. Near the line of sight to the east corner, the floor far from the camera
        // is given up (the line may swing 2 σ_b · d about the camera) but the floor near it
        // is kept.
        let camera = Vec2::new(-4.0, 0.0);
        let (east, north_east) = (Vec2::new(0.0, 0.0), Vec2::new(2.0, 4.0));
        let inside = |d_m: f64| camera + Vec2::new(d_m, 0.12);
        let free = |per_m: f64, d_m: f64| {
            let mut f = FreeSpace::new(&region(), 0.05, 0.0).with_corner_side_margin_per_m(per_m);
            f.add_view(camera, &[east, north_east]);
            f.is_free(inside(d_m))
        };
        assert!(free(0.0, 3.0) && free(0.0, 1.0));
        assert!(!free(0.05, 3.0), "0.15 m of wedge at 3 m");
        assert!(free(0.05, 1.0), "0.05 m of wedge at 1 m");
    }

    #[test]
    fn depth_shrink_keeps_corners_placed_too_deep_from_closing_over_a_wall() {
        // A wall from (0, −1) to (0, 1) seen from 3 m on either side, its two ends placed
        // 10 % too deep by a triangulating sensor (behind the wall from each camera).
        let crossing = |fraction: f64| {
            let mut f = FreeSpace::new(&region(), 0.05, 0.0)
                .with_corner_side_margin(0.05 * std::f64::consts::SQRT_2)
                .with_depth_shrink(fraction);
            for camera in [Vec2::new(-3.0, 0.0), Vec2::new(3.0, 0.0)] {
                let deep = |c: Vec2| camera + (c - camera) * 1.1;
                let view = StationView {
                    robot: camera,
                    camera,
                    heading_rad: if camera.x < 0.0 {
                        0.0
                    } else {
                        std::f64::consts::PI
                    },
                    fov_rad: 1.0,
                    range_m: 8.0,
                    body_radius_m: 0.2,
                    doubt_m: 0.0,
                    doubt_rad: 0.0,
                };
                f.add_station_view(
                    view,
                    &[deep(Vec2::new(0.0, -1.0)), deep(Vec2::new(0.0, 1.0))],
                );
            }
            f.path_is_free(Vec2::new(-0.5, 0.0), Vec2::new(0.5, 0.0), 0.05)
        };
        assert!(
            crossing(0.0),
            "corners too deep close the union over the wall"
        );
        assert!(!crossing(0.1));
    }

    #[test]
    fn a_doubted_pose_widens_the_margins() {
        // The wall from (0, −1) to (0, 1) seen from 4 m on either side by poses 2° off in
        // heading, which places both ends 14 cm towards the far side: believed exact, the two
        // certificates meet on the wall; with the pose's 2σ of heading doubt, they do not.
        let crossing = |doubt_rad: f64| {
            let mut f = FreeSpace::new(&region(), 0.05, 0.0)
                .with_corner_side_margin(0.05 * std::f64::consts::SQRT_2);
            let shift = 4.0 * 2f64.to_radians();
            for (x, heading_rad, side) in [(-4.0, 0.0, 1.0), (4.0, std::f64::consts::PI, -1.0)] {
                let camera = Vec2::new(x, 0.0);
                let view = StationView {
                    robot: camera,
                    camera,
                    heading_rad,
                    fov_rad: 1.0,
                    range_m: 8.0,
                    body_radius_m: 0.2,
                    doubt_m: 0.0,
                    doubt_rad,
                };
                let ends = [Vec2::new(side * shift, -1.0), Vec2::new(side * shift, 1.0)];
                f.add_station_view(view, &ends);
            }
            f.path_is_free(Vec2::new(-0.5, 0.0), Vec2::new(0.5, 0.0), 0.05)
        };
        assert!(
            crossing(0.0),
            "believed exact, the union closes over the wall"
        );
        assert!(!crossing(2.0 * 1f64.to_radians()));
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

    /// A station at the origin turning in 24° steps (those listed) with a 60° field of view,
    /// its camera 0.15 m ahead of the centre, each view seeing the corners in its field.
    fn turn_in_place(f: &mut FreeSpace, steps: &[usize], corners: &[Vec2]) {
        f.add_disc_path(Vec2::ZERO, Vec2::ZERO, 0.25);
        for &k in steps {
            let heading_rad = (k as f64 * 24.0).to_radians();
            let camera = Vec2::from_angle(heading_rad) * 0.15;
            let view = StationView {
                robot: Vec2::ZERO,
                camera,
                heading_rad,
                fov_rad: 60f64.to_radians(),
                range_m: 6.0,
                body_radius_m: 0.25,
                doubt_m: 0.0,
                doubt_rad: 0.0,
            };
            f.add_station_view(view, &in_view(camera, heading_rad, corners));
        }
    }

    fn in_view(camera: Vec2, heading_rad: f64, corners: &[Vec2]) -> Vec<Vec2> {
        corners
            .iter()
            .copied()
            .filter(|c| {
                let d = *c - camera;
                angle_between(heading_rad, d.y.atan2(d.x)).abs() <= 30f64.to_radians()
            })
            .collect()
    }

    use vantage_geometry::angle_between;

    #[test]
    fn a_turn_certifies_the_floor_before_a_wall_no_single_view_spans() {
        // A wall from (−2, 3) to (2, 3): its ends are 67° apart, more than one view holds.
        let wall = [Vec2::new(-2.0, 3.0), Vec2::new(2.0, 3.0)];
        let mut f = FreeSpace::new(&region(), 0.05, 0.0);
        turn_in_place(&mut f, &(0..15).collect::<Vec<_>>(), &wall);
        assert!(f.is_free(Vec2::new(0.0, 2.0)));
        assert!(f.path_is_free(Vec2::new(0.0, 1.0), Vec2::new(0.0, 2.2), 0.25));
        assert!(!f.is_free(Vec2::new(0.0, 3.5)), "beyond the wall");
        // The single views alone prove nothing there.
        let mut single = FreeSpace::new(&region(), 0.05, 0.0);
        for k in 0..15 {
            let heading_rad = (k as f64 * 24.0).to_radians();
            let camera = Vec2::from_angle(heading_rad) * 0.15;
            single.add_view(camera, &in_view(camera, heading_rad, &wall));
        }
        assert!(!single.is_free(Vec2::new(0.0, 2.0)));
    }

    #[test]
    fn a_turn_with_a_blind_sector_certifies_nothing_across_it() {
        // The same wall, but the views facing it are missing: a wall end could hide there.
        let wall = [Vec2::new(-2.0, 3.0), Vec2::new(2.0, 3.0)];
        let mut f = FreeSpace::new(&region(), 0.05, 0.0);
        turn_in_place(&mut f, &[0, 1, 2, 6, 7, 8, 9, 10, 11, 12, 13, 14], &wall);
        assert!(!f.is_free(Vec2::new(0.0, 2.0)));
    }

    #[test]
    fn a_station_corner_inside_a_panorama_polygon_voids_it() {
        // a and b are adjacent in bearing about the centre; c lies at a smaller bearing than a
        // about the centre, but inside the polygon (o, c_i, a, b, c_j) that the camera offset
        // makes of them: something stands there, so the polygon proves nothing.
        let (a, b, c) = (
            Vec2::new(3.0, 1.0),
            Vec2::new(-1.0, 3.0),
            Vec2::new(1.0, 0.32),
        );
        let all_steps: Vec<usize> = (0..15).collect();
        let p = Vec2::new(0.5, 1.5);
        let mut without = FreeSpace::new(&region(), 0.05, 0.0);
        turn_in_place(&mut without, &all_steps, &[a, b]);
        assert!(without.is_free(p));
        let mut with = FreeSpace::new(&region(), 0.05, 0.0);
        turn_in_place(&mut with, &all_steps, &[a, b, c]);
        assert!(!with.is_free(p));
    }

    #[test]
    fn a_path_keeps_a_cell_diagonal_from_uncertified_floor() {
        let mut f = FreeSpace::new(&region(), 0.05, 0.0);
        // Certified: a corridor 0.8 m wide along y = 0.
        f.add_disc_path(Vec2::new(-3.0, 0.0), Vec2::new(3.0, 0.0), 0.4);
        assert!(f.path_is_free(Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0), 0.25));
        // Samples 0.33 m out lie in cells wholly inside the corridor, but a wall corner could
        // reach that far into a cell: a disc of 0.33 m is not trusted.
        assert!(f.is_free(Vec2::new(0.0, 0.33)));
        assert!(!f.path_is_free(Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0), 0.33));
    }

    /// Certified: a corridor ending at x = -0.3 (0.45 m round its axis), and a thin strip
    /// along the axis beyond it, so the point straight ahead of a path's end is free.
    fn corridor_with_a_strip_beyond() -> FreeSpace {
        let mut f = FreeSpace::new(&region(), 0.05, 0.0);
        f.add_disc_path(Vec2::new(-3.0, 0.0), Vec2::new(-0.3, 0.0), 0.45);
        f.add_disc_path(Vec2::new(-0.3, 0.0), Vec2::new(1.0, 0.0), 0.1);
        f
    }

    #[test]
    fn a_path_ends_clear_of_uncertified_floor_beside_its_end() {
        let f = corridor_with_a_strip_beyond();
        let from = Vec2::new(-1.0, 0.0);
        assert!(f.path_is_free(from, Vec2::new(-0.5, 0.0), 0.25));
        // Stopping at x = -0.1, the disc's front reaches uncertified floor 45° off the axis.
        assert!(f.is_free(Vec2::new(-0.1 + 0.32, 0.0)));
        assert!(!f.is_free(Vec2::new(0.13, 0.23)));
        assert!(!f.path_is_free(from, Vec2::new(-0.1, 0.0), 0.25));
    }

    #[test]
    fn the_first_unproven_point_of_a_path_is_where_its_certificate_fails() {
        let f = corridor_with_a_strip_beyond();
        let from = Vec2::new(-1.0, 0.0);
        assert_eq!(f.first_unproven(from, Vec2::new(-0.5, 0.0), 0.25), None);
        let to = Vec2::new(-0.1, 0.0);
        let spot = f
            .first_unproven(from, to, 0.25)
            .expect("the front cap is not certified");
        assert!(!f.is_free(spot));
        // It lies in the disc's reach at the path's end, off the path's axis: beyond the
        // corridor's end, to one side of the strip.
        assert!(spot.x > -0.3 && spot.y.abs() > 0.05, "{spot:?}");
        assert!((spot - to).length() <= 0.25 + 0.05 * std::f64::consts::SQRT_2 + 1e-9);
    }

    #[test]
    fn bearing_ties_keep_a_fan_off_a_wall_whose_end_swapped_order_with_a_far_corner() {
        // A wall x = 2 from A to B; a far corner F seen 0.3° past B's bearing; B reported
        // 0.5° off, past F. By bearing the fan runs A, F, B': the triangle (camera, A, F)
        // spans the wall's face.
        let at = |range: f64, deg: f64| Vec2::from_angle(deg.to_radians()) * range;
        let (a, b) = (Vec2::new(2.0, -1.0), Vec2::new(2.0, 1.0));
        let b_deg = b.y.atan2(b.x).to_degrees();
        let f = at(6.0, b_deg + 0.3);
        let b_seen = at(b.length(), b_deg + 0.5);
        let behind = Vec2::new(2.3, 0.0);
        let mut plain = FreeSpace::new(&region(), 0.05, 0.0);
        plain.add_view(Vec2::ZERO, &[a, f, b_seen]);
        assert!(plain.is_free(behind), "the flaw this guards against");
        let mut tied = FreeSpace::new(&region(), 0.05, 0.0).with_bearing_ties(1f64.to_radians());
        tied.add_view(Vec2::ZERO, &[a, f, b_seen]);
        assert!(!tied.is_free(behind));
        assert!(tied.is_free(Vec2::new(1.5, 0.0)));
    }

    #[test]
    fn a_mapped_corner_the_view_missed_cuts_its_triangle_from_the_fan() {
        // A wall from (2, -1) to (2, 1) whose end (2, 1) the view missed: the fan from its
        // other end to a far corner spans the wall's face.
        let (a, missed, far) = (
            Vec2::new(2.0, -1.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(5.0, 3.0),
        );
        let behind = Vec2::new(2.5, 0.3);
        let view = |f: &mut FreeSpace, mapped: &[Vec2]| {
            f.add_station_view_cut(
                StationView {
                    robot: Vec2::new(-0.15, 0.0),
                    camera: Vec2::ZERO,
                    heading_rad: 0.5,
                    fov_rad: 1.2,
                    range_m: 8.0,
                    body_radius_m: 0.25,
                    doubt_m: 0.0,
                    doubt_rad: 0.0,
                },
                &[a, far],
                mapped,
            )
        };
        let mut plain = FreeSpace::new(&region(), 0.05, 0.0);
        view(&mut plain, &[]);
        assert!(plain.is_free(behind), "the flaw this guards against");
        let mut cut = FreeSpace::new(&region(), 0.05, 0.0);
        view(&mut cut, &[missed]);
        assert!(!cut.is_free(behind));
        // A mapped corner that is a reported one, placed a little off, cuts nothing.
        let mut same = FreeSpace::new(&region(), 0.05, 0.0);
        view(&mut same, &[far + Vec2::new(0.1, 0.0)]);
        assert!(same.is_free(behind));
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
