//! The panorama lemma (see the parent module): the views of an in-place turn, a *station*,
//! merged into one panorama that certifies the polygon (o, c_i, a, b, c_j) of every pair of
//! bearing-adjacent corners whose triangle (o, a, b) the station's fields of view cover.

use super::{Doubt, FreeSpace};
use vantage_geometry::Vec2;

/// Station corners this close to a polygon's corner are taken for noisy copies of it,
/// metres.
const COPY_M: f64 = 0.25;

/// Two corners closer than this are one corner seen twice from a station, metres.
const SAME_CORNER_M: f64 = 1e-3;

/// The station moves on when the robot's centre moves further than this between views,
/// metres (pose correction nudges the estimate a little during an in-place turn).
const STATION_TOLERANCE_M: f64 = 0.05;

/// A point counts as in a view's field of view only this far inside its edge, radians: the
/// margin for the parallax of the camera's offset and for bearing noise.
const FOV_MARGIN_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// Samples per side of the barycentric grid on which a panorama triangle's coverage is tested.
const COVERAGE_SAMPLES: usize = 12;

/// What a view of a station contributes: where its camera was and where it looked.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct StationView {
    /// The robot's centre, world frame.
    pub robot: Vec2,
    /// The camera's position, world frame.
    pub camera: Vec2,
    /// The camera's heading, radians.
    pub heading_rad: f64,
    /// Full field of view, radians.
    pub fov_rad: f64,
    /// Range of the corner detector, metres.
    pub range_m: f64,
    /// Radius of the robot's body, metres (the body's own disc is free).
    pub body_radius_m: f64,
    /// How far the pose the view was taken from may be off: 2σ of position, metres, and 2σ
    /// of heading, radians (zero for a pose the robot believes exact; the localiser's
    /// [`doubt_margin`](crate::localisation::doubt_margin) at
    /// [`VIEW_DOUBT_SIGMAS`](crate::localisation::VIEW_DOUBT_SIGMAS)). Every corner is
    /// placed through that pose, so the certificate keeps these margins on top of the
    /// sensor's: a heading 2° off places a corner 6.5 m away 0.23 m sideways, and a
    /// station whose pose had drifted at 5 % certified the floor across `basic`'s long wall
    /// (seed 2).
    #[serde(default)]
    pub doubt_m: f64,
    /// See [`StationView::doubt_m`].
    #[serde(default)]
    pub doubt_rad: f64,
}

/// The views taken from one robot position and the corners they reported.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub(super) struct Station {
    views: Vec<StationView>,
    /// Each corner once, with the index of the first view that reported it.
    corners: Vec<(Vec2, usize)>,
    /// Pairs of corner indices whose polygon has been certified already.
    done: std::collections::BTreeSet<(usize, usize)>,
}

impl StationView {
    fn sees(&self, p: Vec2) -> bool {
        let d = p - self.camera;
        let range = d.length();
        range <= self.range_m
            && range > 1e-9
            && vantage_geometry::angle_between(self.heading_rad, d.y.atan2(d.x)).abs()
                <= self.fov_rad / 2.0 - FOV_MARGIN_RAD
    }
}

impl FreeSpace {
    /// Adds one view as [`FreeSpace::add_view`] does, and merges it into the panorama of the
    /// current station (the views since the robot's centre last moved): see the panorama
    /// lemma in the module docs.
    pub fn add_station_view(&mut self, view: StationView, corners: &[Vec2]) {
        self.add_station_view_cut(view, corners, &[]);
    }

    /// [`FreeSpace::add_station_view`], leaving out of the view's fan every triangle that holds
    /// one of the `mapped` corners (corners the map knows within the view that the view did
    /// not report).
    ///
    /// Why: the fan lemma needs every wall end inside a triangle reported. A detector that
    /// misses corners (the vision sensor confirms few, and a view may miss one the map holds)
    /// makes a triangle to a far corner span the face of a wall whose end it missed
    /// (`basic:2` with vision, move 220). A corner the map holds inside the triangle is such
    /// an end, or something in front of the far corner: either way the triangle is not
    /// proven empty.
    pub fn add_station_view_cut(&mut self, view: StationView, corners: &[Vec2], mapped: &[Vec2]) {
        let keep = 1.0 - self.depth_shrink_fraction;
        let shrunk: Vec<Vec2> = corners
            .iter()
            .map(|c| view.camera + (*c - view.camera) * keep)
            .collect();
        let corners = &shrunk[..];
        self.add_view_doubted(view.camera, corners, mapped, Doubt::of(&[&view]));
        if !view.robot.is_finite() || !view.camera.is_finite() || !view.heading_rad.is_finite() {
            return;
        }
        let moved = self
            .station
            .views
            .first()
            .is_none_or(|v| (v.robot - view.robot).length() > STATION_TOLERANCE_M);
        if moved {
            self.station = Station::default();
        }
        let index = self.station.views.len();
        self.station.views.push(view);
        for c in corners.iter().filter(|c| c.is_finite()) {
            if self
                .station
                .corners
                .iter()
                .all(|(k, _)| (*k - *c).length() > SAME_CORNER_M)
            {
                self.station.corners.push((*c, index));
            }
        }
        self.add_panorama();
    }

    /// Certifies the polygon (o, c_i, a, b, c_j) of every pair of bearing-adjacent station
    /// corners seen from different views whose triangle (o, a, b) the views cover.
    fn add_panorama(&mut self) {
        let Some(o) = self.station.views.first().map(|v| v.robot) else {
            return;
        };
        let mut order: Vec<(f64, usize)> = self
            .station
            .corners
            .iter()
            .enumerate()
            .filter(|(_, (c, _))| (*c - o).length() > 1e-6)
            .map(|(k, (c, _))| ((*c - o).y.atan2((*c - o).x), k))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let n = order.len();
        if n < 2 {
            return;
        }
        let mut polygons = Vec::new();
        for k in 0..n {
            let (ta, ia) = order[k];
            let (tb, ib) = order[(k + 1) % n];
            let gap = vantage_geometry::wrap_angle_positive(tb - ta);
            let key = (ia, ib);
            let (a, va) = self.station.corners[ia];
            let (b, vb) = self.station.corners[ib];
            if va == vb
                || gap <= 0.0
                || gap >= std::f64::consts::PI
                || self.station.done.contains(&key)
            {
                continue;
            }
            if !self.station_covers(o, a, b) {
                continue;
            }
            let poly = vec![
                o,
                self.station.views[va].camera,
                a,
                b,
                self.station.views[vb].camera,
            ];
            if !vantage_geometry::polygon_is_simple(&poly) {
                continue;
            }
            // The cameras sit off the centre, so bearing order about o is not what each
            // camera saw: a corner of the station inside the polygon means something stands
            // in it.
            let holds_a_corner = self.station.corners.iter().enumerate().any(|(k, (c, _))| {
                k != ia && k != ib && vantage_geometry::polygon_contains(&poly, *c)
            });
            if holds_a_corner || self.near_corner_at_the_edge(o, a, b, ta, gap) {
                continue;
            }
            self.station.done.insert(key);
            let doubt = Doubt::of(&[&self.station.views[va], &self.station.views[vb]]);
            polygons.push((poly, doubt));
        }
        for (poly, doubt) in polygons {
            self.add_polygon(&poly, doubt);
        }
    }

    /// With noisy bearings, true when a station corner nearer than the farther of `a` and `b`
    /// lies within 3σ of bearing outside the wedge from `a` (bearing `ta` about `o`) over
    /// `gap` to `b`, and is no copy of either.
    ///
    /// Why: two corners at nearly one bearing — a wall's end and a room corner seen just past
    /// it — can swap their order under bearing noise; the far one is then paired with the next
    /// corner round, and the triangle spans the wall the near one ends (`basic`, 5 cm and
    /// 0.8°, 1 %, seed 2: a station 3.2 m from the long wall certified the floor across it,
    /// and a later drive met it). The exact test of the polygon misses the near corner, which
    /// lies just outside. Only the sensor's bearing σ counts: a heading error of the station
    /// turns all its corners together and keeps their order.
    fn near_corner_at_the_edge(&self, o: Vec2, a: Vec2, b: Vec2, ta: f64, gap: f64) -> bool {
        let slack = 1.5 * self.corner_side_margin_per_m;
        if slack.is_nan() || slack <= 0.0 {
            return false;
        }
        let far_m = (a - o).length().max((b - o).length());
        self.station.corners.iter().any(|(c, _)| {
            let d = *c - o;
            let off = vantage_geometry::wrap_angle_positive(d.y.atan2(d.x) - ta + slack);
            (*c - a).length() > COPY_M
                && (*c - b).length() > COPY_M
                && d.length() < far_m
                && off <= gap + 2.0 * slack
        })
    }

    /// True when every sample of the triangle (o, a, b) outside the robot's body lies in the
    /// field of view and range of some view of the station.
    fn station_covers(&self, o: Vec2, a: Vec2, b: Vec2) -> bool {
        let views = &self.station.views;
        let body = views.iter().map(|v| v.body_radius_m).fold(0.0, f64::max);
        let n = COVERAGE_SAMPLES;
        (0..=n).all(|u| {
            (0..=n - u).all(|v| {
                let p = o + (a - o) * (u as f64 / n as f64) + (b - o) * (v as f64 / n as f64);
                (p - o).length() < body || views.iter().any(|w| w.sees(p))
            })
        })
    }
}
