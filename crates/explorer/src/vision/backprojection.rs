//! Back-projection (thesis §2.4.2, eq 2.8–2.11) and the line error model (§2.5.1, eq 2.12–2.15).
//!
//! Each image edge constrains its world feature to a half-line from the camera centre through
//! the pixel: inverting eq 2.1 gives `p ∝ [Rᵀ | −T] K⁻¹ p'` (eq 2.8–2.9). With
//! `k = (X' − U0)/Ku·f` the direction is `Rᵀ [k, 1]ᵀ` and a point on the line is
//! `c + 3·Rᵀ[k, 1]ᵀ` (eq 2.11 with scale 3); we keep the unit direction instead of a
//! point at 3 m, which is the same line.
//!
//! Two lines from consecutive views meet where the feature might be. Perpendicular to a line the
//! feature's position is taken as Gaussian with spread
//!
//! ```text
//! σ_i² = (d2 · tan σβ)² + σP²                 (eq 2.14)
//! P(p) = exp(−d1² / 2σ_i²) / (σ_i √(2π))      (eq 2.15)
//! ```
//!
//! where `d1` is the distance of `p` from the line and `d2` the distance from the camera to the
//! foot of that perpendicular, `σβ` one pixel's angle plus the camera heading uncertainty and
//! `σP` the camera position uncertainty. How alike the two edges look gives the match confidence
//! `Cm = 1 / (1 + |g_i − g_{i−1}|)` (eq 2.12), with `g` in grey levels ([`super::edges`]).

use super::camera::{CameraIntrinsics, ray_direction_in_world};
use super::edges::ImageEdge;
use crate::geometry::{Pose, Vec2};
use serde::{Deserialize, Serialize};

/// A back-projected edge: a half-line in the world plus what the edge looked like.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BackProjectedLine {
    /// The camera centre, world frame.
    pub origin_in_world: Vec2,
    /// Unit direction of the line, world frame.
    pub direction_in_world: Vec2,
    /// The edge's RGB gradient (grey levels).
    pub gradient: [f64; 3],
    /// The edge's pixel coordinate.
    pub pixel_x: f64,
}

impl BackProjectedLine {
    /// Eq 2.8–2.11: the line through the camera centre and the edge's pixel.
    pub fn new(intrinsics: &CameraIntrinsics, camera_in_world: &Pose, edge: &ImageEdge) -> Self {
        Self {
            origin_in_world: camera_in_world.position,
            direction_in_world: ray_direction_in_world(intrinsics, camera_in_world, edge.pixel_x),
            gradient: edge.gradient,
            pixel_x: edge.pixel_x,
        }
    }

    /// `(d1, d2)` of Fig 2.8 for a point: its distance from the line and the distance along the
    /// line from the camera to the foot of the perpendicular (negative behind the camera).
    pub fn offsets(&self, point_in_world: Vec2) -> (f64, f64) {
        let d = point_in_world - self.origin_in_world;
        let along = d.dot(self.direction_in_world);
        let across = self.direction_in_world.perp_dot(d);
        (across.abs(), along)
    }
}

/// Eq 2.12: `Cm = 1 / (1 + |g_i − g_{i−1}|)`.
pub fn match_confidence(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let d2: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    1.0 / (1.0 + d2.sqrt())
}

/// The uncertainties of eq 2.14.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LineErrorModel {
    /// σβ: angular uncertainty of a line, radians (one pixel's angle plus the heading error).
    pub sigma_beta_rad: f64,
    /// σP: camera position uncertainty, metres.
    pub sigma_position_m: f64,
}

impl LineErrorModel {
    /// Eq 2.14: `σ² = (d2 tan σβ)² + σP²` at distance `d2` along the line.
    pub fn sigma_m(&self, d2_m: f64) -> f64 {
        ((d2_m.max(0.0) * self.sigma_beta_rad.tan()).powi(2) + self.sigma_position_m.powi(2)).sqrt()
    }
}

/// Eq 2.15: the Gaussian density `exp(−d1²/2σ²)/(σ√2π)`.
pub fn gaussian_density(d1_m: f64, sigma_m: f64) -> f64 {
    let s = sigma_m.max(1e-9);
    (-(d1_m * d1_m) / (2.0 * s * s)).exp() / (s * (2.0 * std::f64::consts::PI).sqrt())
}

/// Where two lines cross, and how far along each: `None` when they are parallel within
/// `min_sin_angle` (sine of the angle between them) or do not meet in front of both cameras.
pub fn intersect(
    a: &BackProjectedLine,
    b: &BackProjectedLine,
    min_sin_angle: f64,
) -> Option<(Vec2, f64, f64)> {
    let denom = a.direction_in_world.perp_dot(b.direction_in_world);
    if denom.abs() < min_sin_angle.max(1e-12) {
        return None;
    }
    let w = b.origin_in_world - a.origin_in_world;
    let ta = w.perp_dot(b.direction_in_world) / denom;
    let tb = w.perp_dot(a.direction_in_world) / denom;
    if ta <= 0.0 || tb <= 0.0 {
        return None;
    }
    Some((a.origin_in_world + a.direction_in_world * ta, ta, tb))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_views_of_a_point_intersect_at_it() {
        let k = CameraIntrinsics::default();
        let p = Vec2::new(3.0, 1.0);
        let cams = [Pose::new(0.0, 0.0, 0.2), Pose::new(0.0, 0.5, -0.1)];
        let lines: Vec<BackProjectedLine> = cams
            .iter()
            .map(|c| {
                let px = super::super::camera::project(&k, c, p, 0.01).unwrap();
                let edge = ImageEdge {
                    pixel_x: px,
                    gradient: [10.0, 0.0, 0.0],
                    strength: 10.0,
                };
                BackProjectedLine::new(&k, c, &edge)
            })
            .collect();
        let (x, ta, tb) = intersect(&lines[0], &lines[1], 1e-6).unwrap();
        assert!((x - p).length() < 1e-9);
        assert!((ta - p.length()).abs() < 1e-9);
        assert!(tb > 0.0);
        let (d1, d2) = lines[0].offsets(p + Vec2::new(0.0, 0.0));
        assert!(d1 < 1e-9 && (d2 - ta).abs() < 1e-9);
    }

    #[test]
    fn confidence_and_density_behave() {
        assert!((match_confidence(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0]) - 1.0).abs() < 1e-12);
        assert!((match_confidence(&[3.0, 0.0, 0.0], &[0.0, 4.0, 0.0]) - 1.0 / 6.0).abs() < 1e-12);
        let m = LineErrorModel {
            sigma_beta_rad: 0.01,
            sigma_position_m: 0.02,
        };
        assert!((m.sigma_m(0.0) - 0.02).abs() < 1e-12);
        assert!(m.sigma_m(5.0) > m.sigma_m(1.0));
        assert!(gaussian_density(0.0, 0.1) > gaussian_density(0.1, 0.1));
    }
}
