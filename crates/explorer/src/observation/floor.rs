//! The floor boundary: where the floor meets the walls, column by column, in the same camera
//! that sees the vertical edges.
//!
//! The thesis' camera reports wall *ends* only (§2.3). But a calibrated camera at a known
//! height looking horizontally sees more: in every image column the lowest row that is not
//! floor is where the floor meets the nearest wall, and the ground-plane constraint (Lorigo
//! et al. 1997, which the thesis cites in §1.1.2) turns that row into the distance to the wall.
//! This module holds that observation, the [`FloorProfile`] of one view, and its geometry, the
//! [`GroundPlane`]. It is not in the thesis; it is what lets the robot see wall faces and
//! prove the floor in front of them free without a range sensor.
//!
//! # The ground-plane constraint and its error
//!
//! A pinhole of focal length `f` (pixels, the thesis' `Ku·f`) at height `h` above a flat
//! floor, optical axis horizontal. A floor point at horizontal range `r` on the ray of bearing
//! `β` lies at depth `z = r·cos β` along the axis and `h` below it, so it is imaged
//!
//! ```text
//! v = f·h / (r·cos β)          rows below the principal row (the horizon)      (F.1)
//! r = f·h / (v·cos β)                                                          (F.2)
//! ```
//!
//! A boundary row found with error σ_v moves the range by `|∂r/∂v|·σ_v`:
//!
//! ```text
//! σ_r = f·h·σ_v / (v²·cos β) = r²·cos β·σ_v / (f·h)                            (F.3)
//! ```
//!
//! so the range's σ grows with the square of the range (at 320 px and 60°, h = 0.4 m and
//! σ_v = 0.5 px: 1.8 cm at 2 m, 7.2 cm at 4 m, 16 cm at 6 m). The bottom image row bounds the
//! nearest floor the camera sees (0.92 m straight ahead with 240 rows): a wall nearer than that
//! fills the column to the bottom and is reported as [`FloorReach::Near`]. Past
//! [`GroundPlane::max_range_m`] the range is too coarse to use and the ray reports only that
//! the floor is open that far ([`FloorReach::Open`]).
//!
//! Walls are taller than the camera, so a wall anywhere between the camera and a floor point
//! hides that point: seeing floor at range `r` in a column proves that no wall crosses the
//! column's ray in plan view up to `r`. That is what makes a floor ray a line of sight.

use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2};

/// The camera's geometry over the floor: what turns a boundary row into a range (F.2) and
/// gives its σ (F.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GroundPlane {
    /// Focal length in pixels (`Ku·f`, square pixels). Default: 320 px over 60° (277.1 px).
    pub focal_px: f64,
    /// Height of the optical centre above the floor, metres. Default 0.4.
    pub camera_height_m: f64,
    /// Rows from the principal row (the horizon) down to the bottom row, pixels. Default
    /// 119.5 (240 rows, principal row in the middle).
    pub rows_below_horizon: f64,
    /// σ of a detected boundary row, pixels (quantisation and detector error). Default 0.5.
    pub row_sigma_px: f64,
    /// Farthest range reported as a wall, metres; beyond it a ray only says the floor is
    /// open that far. Default 6.
    pub max_range_m: f64,
}

impl Default for GroundPlane {
    fn default() -> Self {
        Self {
            focal_px: 160.0 / 30f64.to_radians().tan(),
            camera_height_m: 0.4,
            rows_below_horizon: 119.5,
            row_sigma_px: 0.5,
            max_range_m: 6.0,
        }
    }
}

/// A ground plane that cannot be used, naming the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("ground plane: {field} must be {expected}, got {got}")]
pub struct GroundPlaneError {
    /// The field.
    pub field: &'static str,
    /// What it must be.
    pub expected: &'static str,
    /// What it was.
    pub got: f64,
}

impl GroundPlane {
    /// Checks every field: positive finite numbers (σ may be zero).
    pub fn validate(&self) -> Result<(), GroundPlaneError> {
        let positive = [
            ("focal_px", self.focal_px),
            ("camera_height_m", self.camera_height_m),
            ("rows_below_horizon", self.rows_below_horizon),
            ("max_range_m", self.max_range_m),
        ];
        for (field, got) in positive {
            if !(got.is_finite() && got > 0.0) {
                return Err(GroundPlaneError {
                    field,
                    expected: "a positive number",
                    got,
                });
            }
        }
        if !(self.row_sigma_px.is_finite() && self.row_sigma_px >= 0.0) {
            return Err(GroundPlaneError {
                field: "row_sigma_px",
                expected: "a non-negative number",
                got: self.row_sigma_px,
            });
        }
        Ok(())
    }

    /// `f·h`, the constant of (F.1)–(F.3), pixel-metres.
    fn fh(&self) -> f64 {
        self.focal_px * self.camera_height_m
    }

    /// (F.1): rows below the horizon at which the floor at `range_m` along `bearing_rad` is
    /// imaged; `+∞` at range 0.
    pub fn row_of_range(&self, range_m: f64, bearing_rad: f64) -> f64 {
        self.fh() / (range_m * bearing_rad.cos())
    }

    /// (F.2): the range of the floor imaged `rows_below` rows below the horizon along
    /// `bearing_rad`; `+∞` at the horizon.
    pub fn range_of_row(&self, rows_below: f64, bearing_rad: f64) -> f64 {
        self.fh() / (rows_below * bearing_rad.cos())
    }

    /// (F.3): σ of a range found from a boundary row, metres.
    pub fn range_sigma_m(&self, range_m: f64, bearing_rad: f64) -> f64 {
        range_m * range_m * bearing_rad.cos() * self.row_sigma_px / self.fh()
    }

    /// The nearest floor the bottom row shows along `bearing_rad`, metres.
    pub fn nearest_range_m(&self, bearing_rad: f64) -> f64 {
        self.range_of_row(self.rows_below_horizon, bearing_rad)
    }

    /// What a boundary found `rows_below` rows below the horizon says along `bearing_rad`:
    /// at or below the bottom row a wall nearer than the nearest floor seen, above the row of
    /// [`Self::max_range_m`] open floor that far, otherwise a wall at the range of (F.2) with
    /// the σ of (F.3). `None` (no boundary: floor up to the horizon) is open floor.
    pub fn reach_of_row(&self, rows_below: Option<f64>, bearing_rad: f64) -> FloorReach {
        let nearest = self.nearest_range_m(bearing_rad);
        match rows_below {
            Some(v) if v.is_nan() || v >= self.rows_below_horizon => {
                FloorReach::Near { range_m: nearest }
            }
            Some(v) if v > self.row_of_range(self.max_range_m, bearing_rad) => {
                let range_m = self.range_of_row(v, bearing_rad);
                FloorReach::Wall {
                    range_m,
                    sigma_m: self.range_sigma_m(range_m, bearing_rad),
                }
            }
            _ => FloorReach::Open {
                range_m: self.max_range_m,
                sigma_m: self.range_sigma_m(self.max_range_m, bearing_rad),
            },
        }
    }
}

/// The bearings of `rays` columns spread evenly over an image of horizontal field of view
/// `fov_rad`, at the centres of equal column bands, ascending (right to left in the image):
/// `β_k = atan((2(k + ½)/n − 1)·tan(fov/2))`.
pub fn column_bearings(fov_rad: f64, rays: usize) -> Vec<f64> {
    let t = (fov_rad / 2.0).tan();
    (0..rays)
        .map(|k| ((2.0 * (k as f64 + 0.5) / rays as f64 - 1.0) * t).atan())
        .collect()
}

/// What one column's floor boundary says about its ray.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum FloorReach {
    /// The floor meets a wall at `range_m` (σ `sigma_m`, eq F.3).
    Wall {
        /// Range from the camera, metres.
        range_m: f64,
        /// Its σ, metres.
        sigma_m: f64,
    },
    /// No wall nearer than `range_m`, up to the error of a boundary row there: the boundary
    /// lies above the row of `range_m`, so a wall just past it may be imaged there too.
    Open {
        /// How far the floor is seen open, metres.
        range_m: f64,
        /// σ of a range found at `range_m` (eq F.3), metres.
        sigma_m: f64,
    },
    /// A wall stands nearer than `range_m`, the nearest floor the image shows.
    Near {
        /// The nearest range the column could have shown floor at, metres.
        range_m: f64,
    },
}

/// One column of the profile: its bearing and what its floor boundary says.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FloorRay {
    /// Bearing in the camera frame, radians, anticlockwise from the optical axis.
    pub bearing_in_camera_rad: f64,
    /// Where the floor ends along it.
    pub reach: FloorReach,
}

impl FloorRay {
    /// How far along the ray the floor is proven free, keeping `sigmas` σ of the range (and
    /// `margin_m`) short of the wall or of the open range; 0 for a wall nearer than the image
    /// shows.
    pub fn free_range_m(&self, sigmas: f64, margin_m: f64) -> f64 {
        let r = match self.reach {
            FloorReach::Wall { range_m, sigma_m } | FloorReach::Open { range_m, sigma_m } => {
                range_m - sigmas.max(0.0) * sigma_m
            }
            FloorReach::Near { .. } => 0.0,
        } - margin_m.max(0.0);
        if r.is_finite() { r.max(0.0) } else { 0.0 }
    }

    /// The point where the floor meets the wall, in the camera frame, with its range σ.
    pub fn wall_point_in_camera(&self) -> Option<(Vec2, f64)> {
        match self.reach {
            FloorReach::Wall { range_m, sigma_m } => Some((
                Vec2::from_angle(self.bearing_in_camera_rad) * range_m,
                sigma_m,
            )),
            _ => None,
        }
    }
}

/// A profile that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FloorProfileError {
    /// A bearing, range or σ is not a finite number (σ and range must also be ≥ 0).
    #[error("floor profile: ray {0} has a non-finite or negative bearing, range or σ")]
    NotFinite(usize),
    /// Bearings must increase strictly from ray to ray.
    #[error("floor profile: ray {0}'s bearing does not follow the previous ray's")]
    NotAscending(usize),
}

/// The floor boundary of one view: one ray per (sampled) image column, by ascending bearing.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FloorProfile {
    rays: Vec<FloorRay>,
}

impl FloorProfile {
    /// A profile of `rays`: finite, non-negative ranges and σ, strictly ascending bearings.
    pub fn new(rays: Vec<FloorRay>) -> Result<Self, FloorProfileError> {
        for (i, ray) in rays.iter().enumerate() {
            let (r, s) = match ray.reach {
                FloorReach::Wall { range_m, sigma_m } | FloorReach::Open { range_m, sigma_m } => {
                    (range_m, sigma_m)
                }
                FloorReach::Near { range_m } => (range_m, 0.0),
            };
            if !(ray.bearing_in_camera_rad.is_finite()
                && r.is_finite()
                && r >= 0.0
                && s.is_finite()
                && s >= 0.0)
            {
                return Err(FloorProfileError::NotFinite(i));
            }
            if i > 0 && ray.bearing_in_camera_rad <= rays[i - 1].bearing_in_camera_rad {
                return Err(FloorProfileError::NotAscending(i));
            }
        }
        Ok(Self { rays })
    }

    /// The rays, by ascending bearing.
    pub fn rays(&self) -> &[FloorRay] {
        &self.rays
    }

    /// True when the profile has no rays.
    pub fn is_empty(&self) -> bool {
        self.rays.is_empty()
    }

    /// The wall points in the world through the camera pose `camera_in_world`, with each
    /// one's range σ, by ascending bearing.
    pub fn wall_points_in_world(
        &self,
        camera_in_world: Pose,
    ) -> impl Iterator<Item = (Vec2, f64)> + '_ {
        self.rays.iter().filter_map(move |r| {
            r.wall_point_in_camera()
                .map(|(p, s)| (camera_in_world.transform_point(p), s))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_and_ranges_invert_each_other() {
        let g = GroundPlane::default();
        for &(r, b) in &[(1.0, 0.0), (3.7, 0.3), (5.9, -0.5)] {
            let v = g.row_of_range(r, b);
            assert!((g.range_of_row(v, b) - r).abs() < 1e-12);
        }
        // Straight ahead at 240 rows the bottom row shows the floor 0.93 m away.
        assert!((g.nearest_range_m(0.0) - 0.9276).abs() < 1e-3);
    }

    #[test]
    fn sigma_grows_with_range_squared_and_matches_a_finite_difference() {
        let g = GroundPlane::default();
        let (r, b) = (4.0, 0.2);
        let v = g.row_of_range(r, b);
        let dv = 1e-4;
        let slope = (g.range_of_row(v - dv, b) - g.range_of_row(v + dv, b)) / (2.0 * dv);
        assert!((g.range_sigma_m(r, b) - slope * g.row_sigma_px).abs() < 1e-6);
        let ratio = g.range_sigma_m(2.0 * r, b) / g.range_sigma_m(r, b);
        assert!((ratio - 4.0).abs() < 1e-12);
        // The figures of the module doc: 7.2 cm at 4 m straight ahead.
        assert!((g.range_sigma_m(4.0, 0.0) - 0.0722).abs() < 1e-3);
    }

    #[test]
    fn rows_classify_into_near_wall_and_open() {
        let g = GroundPlane::default();
        assert!(matches!(
            g.reach_of_row(Some(200.0), 0.0),
            FloorReach::Near { .. }
        ));
        match g.reach_of_row(Some(g.row_of_range(3.0, 0.1)), 0.1) {
            FloorReach::Wall { range_m, sigma_m } => {
                assert!((range_m - 3.0).abs() < 1e-9);
                assert!(sigma_m > 0.0);
            }
            other => panic!("expected a wall, got {other:?}"),
        }
        let open = FloorReach::Open {
            range_m: 6.0,
            sigma_m: g.range_sigma_m(6.0, 0.0),
        };
        assert_eq!(g.reach_of_row(Some(g.row_of_range(7.0, 0.0)), 0.0), open);
        assert_eq!(g.reach_of_row(None, 0.0), open);
    }

    #[test]
    fn free_range_keeps_short_of_the_wall_and_is_never_negative() {
        let wall = FloorRay {
            bearing_in_camera_rad: 0.0,
            reach: FloorReach::Wall {
                range_m: 3.0,
                sigma_m: 0.1,
            },
        };
        assert!((wall.free_range_m(2.0, 0.05) - 2.75).abs() < 1e-12);
        let near = FloorRay {
            bearing_in_camera_rad: 0.0,
            reach: FloorReach::Near { range_m: 0.9 },
        };
        assert!(near.free_range_m(2.0, 0.0).abs() < 1e-12);
        assert!(wall.free_range_m(f64::NAN, f64::INFINITY).abs() < 1e-12);
    }

    #[test]
    fn column_bearings_are_ascending_and_symmetric_inside_the_view() {
        let b = column_bearings(60f64.to_radians(), 64);
        assert_eq!(b.len(), 64);
        assert!(b.windows(2).all(|w| w[0] < w[1]));
        assert!((b[0] + b[63]).abs() < 1e-12);
        assert!(b[63] < 30f64.to_radians());
    }

    #[test]
    fn profiles_reject_bad_rays() {
        let ray = |b: f64, r: f64| FloorRay {
            bearing_in_camera_rad: b,
            reach: FloorReach::Open {
                range_m: r,
                sigma_m: 0.0,
            },
        };
        assert!(FloorProfile::new(vec![ray(-0.1, 1.0), ray(0.1, 1.0)]).is_ok());
        assert_eq!(
            FloorProfile::new(vec![ray(0.1, 1.0), ray(0.1, 1.0)]),
            Err(FloorProfileError::NotAscending(1))
        );
        assert_eq!(
            FloorProfile::new(vec![ray(0.0, f64::NAN)]),
            Err(FloorProfileError::NotFinite(0))
        );
        let bad = GroundPlane {
            camera_height_m: 0.0,
            ..GroundPlane::default()
        };
        assert_eq!(bad.validate().unwrap_err().field, "camera_height_m");
    }
}
