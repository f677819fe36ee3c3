//! The 1D linear camera model (thesis §2.4, eq 2.1–2.6) and its inverse for one pixel (eq 2.26).
//!
//! The camera sees the floor plane in plan view: a world point `p = (x, y)` maps to one pixel
//! coordinate `X'` along the horizontal scan line,
//!
//! ```text
//! [u, w]ᵀ = K [R | T] [x, y, 1]ᵀ,   K = [[Ku·f, U0], [0, 1]],   R = [[sin α, −cos α], [cos α, sin α]]
//! X' = u / w = U0 + Ku·f · A1 / A2                                         (eq 2.5, 2.6)
//! ```
//!
//! `A2` is the depth of the point along the optical axis `(cos α, sin α)` and `A1` its offset
//! along `(sin α, −cos α)`, the camera's *right*: pixel coordinates grow to the right, as on a
//! screen. The thesis writes `A1 = X sin α − Y cos α + tx`, i.e. `T` added after the rotation, but
//! eq 2.36 uses `(x − tx)`, i.e. `(tx, ty)` is the camera *position*. We keep the second reading
//! throughout (`T = −R·c` for a camera at `c`), which is what a round trip through eq 2.36–2.40
//! needs; the unit tests check it.
//!
//! Pixel convention: `X'` is continuous; the centre of pixel column `i` is at `X' = i`, so a
//! `W`-pixel image with its principal point in the middle has `U0 = (W − 1) / 2`.

use crate::geometry::{Pose, Vec2};
use serde::{Deserialize, Serialize};

/// The two intrinsic parameters of eq 2.4 plus the image width.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CameraIntrinsics {
    /// `Ku·f`: focal length in pixels (pixel size × focal length, eq 2.4).
    pub ku_f_px: f64,
    /// `U0`: principal point along the scan line, pixels.
    pub u0_px: f64,
    /// Width of the scan line, pixels.
    pub width_px: usize,
}

impl Default for CameraIntrinsics {
    /// 320 pixels wide with a 60° horizontal field of view, matching
    /// `RobotConfig::default().fov_rad`.
    fn default() -> Self {
        Self::from_fov(320, 60f64.to_radians())
    }
}

impl CameraIntrinsics {
    /// An ideal camera `width_px` wide whose image spans `fov_rad` horizontally, principal point
    /// in the middle: `Ku·f = (W / 2) / tan(fov / 2)`.
    pub fn from_fov(width_px: usize, fov_rad: f64) -> Self {
        let half = width_px as f64 / 2.0;
        Self {
            ku_f_px: half / (fov_rad / 2.0).tan(),
            u0_px: (width_px as f64 - 1.0) / 2.0,
            width_px,
        }
    }

    /// `k = (X' − U0) / Ku·f` (eq 2.26): the normalised image coordinate of a pixel.
    pub fn normalised(&self, pixel_x: f64) -> f64 {
        (pixel_x - self.u0_px) / self.ku_f_px
    }

    /// The pixel of a normalised coordinate (inverse of [`Self::normalised`]).
    pub fn pixel_of_normalised(&self, k: f64) -> f64 {
        self.u0_px + self.ku_f_px * k
    }

    /// Bearing of a pixel in the camera frame, radians, anticlockwise from the optical axis
    /// (pixels right of `U0` have negative bearings).
    pub fn bearing_of_pixel(&self, pixel_x: f64) -> f64 {
        -self.normalised(pixel_x).atan()
    }

    /// The pixel at which a camera-frame bearing appears (`None` behind the camera).
    pub fn pixel_of_bearing(&self, bearing_in_camera_rad: f64) -> Option<f64> {
        let c = bearing_in_camera_rad.cos();
        if c <= 1e-9 {
            return None;
        }
        Some(self.pixel_of_normalised(-bearing_in_camera_rad.sin() / c))
    }

    /// The angle one pixel spans at the image centre, `atan(1 / Ku·f)`: the thesis' σβ (§2.5.1).
    pub fn pixel_angle_rad(&self) -> f64 {
        (1.0 / self.ku_f_px).atan()
    }

    /// Half the horizontal field of view of the pixels `[border, W − 1 − border]`, radians.
    pub fn half_fov_rad(&self, border_px: usize) -> f64 {
        let left = self.bearing_of_pixel(border_px as f64);
        let right = -self.bearing_of_pixel((self.width_px - 1).saturating_sub(border_px) as f64);
        left.min(right).max(0.0)
    }

    /// True when both parameters are finite and `Ku·f` positive.
    pub fn is_valid(&self) -> bool {
        self.ku_f_px.is_finite()
            && self.ku_f_px > 0.0
            && self.u0_px.is_finite()
            && self.width_px > 0
    }
}

/// The rows `A1`, `A2` of eq 2.6 for a world point seen by a camera at `camera_in_world`
/// (position `c`, heading `α`): `A1 = (p − c)·(sin α, −cos α)`, `A2 = (p − c)·(cos α, sin α)`.
pub fn camera_rows(camera_in_world: &Pose, point_in_world: Vec2) -> (f64, f64) {
    let (s, c) = camera_in_world.heading_rad.sin_cos();
    let d = point_in_world - camera_in_world.position;
    (d.x * s - d.y * c, d.x * c + d.y * s)
}

/// Eq 2.6: the pixel `X' = U0 + Ku·f · A1 / A2` of a world point, or `None` when the point is
/// not in front of the camera (depth `A2` below `min_depth_m`).
pub fn project(
    intrinsics: &CameraIntrinsics,
    camera_in_world: &Pose,
    point_in_world: Vec2,
    min_depth_m: f64,
) -> Option<f64> {
    let (a1, a2) = camera_rows(camera_in_world, point_in_world);
    if a2 <= min_depth_m.max(1e-12) {
        return None;
    }
    Some(intrinsics.pixel_of_normalised(a1 / a2))
}

/// The unit direction in the world of the ray through pixel `pixel_x` (eq 2.9–2.10):
/// `Rᵀ [k, 1]ᵀ = (cos α, sin α) + k (sin α, −cos α)`, normalised.
pub fn ray_direction_in_world(
    intrinsics: &CameraIntrinsics,
    camera_in_world: &Pose,
    pixel_x: f64,
) -> Vec2 {
    let k = intrinsics.normalised(pixel_x);
    let (s, c) = camera_in_world.heading_rad.sin_cos();
    Vec2::new(c + k * s, s - k * c).normalize()
}

/// A camera pose in the world from a robot pose, the camera's offset in the robot frame and a
/// pan angle (thesis §2.2: pan only). The camera centre does not move when it pans.
pub fn camera_pose_with_pan(robot_in_world: &Pose, camera_in_robot: Vec2, pan_rad: f64) -> Pose {
    Pose {
        position: robot_in_world.transform_point(camera_in_robot),
        heading_rad: crate::geometry::wrap_angle(robot_in_world.heading_rad + pan_rad),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn default_matches_sixty_degrees() {
        let k = CameraIntrinsics::default();
        assert!((k.ku_f_px - 160.0 / 30f64.to_radians().tan()).abs() < 1e-9);
        assert!((k.u0_px - 159.5).abs() < 1e-12);
        // The outer pixel edges are ±30°.
        assert!((k.bearing_of_pixel(-0.5) - 30f64.to_radians()).abs() < 1e-9);
    }

    #[test]
    fn point_left_of_axis_has_smaller_pixel() {
        let k = CameraIntrinsics::default();
        let cam = Pose::new(0.0, 0.0, 0.0);
        let left = project(&k, &cam, Vec2::new(3.0, 1.0), 0.01).unwrap();
        assert!(left < k.u0_px);
        assert!(project(&k, &cam, Vec2::new(-3.0, 0.0), 0.01).is_none());
    }

    proptest! {
        #[test]
        fn projection_and_ray_round_trip(x in -5.0f64..5.0, y in -5.0f64..5.0, h in -3.1f64..3.1,
                                         b in -0.5f64..0.5, r in 0.5f64..6.0) {
            let k = CameraIntrinsics::default();
            let cam = Pose::new(x, y, h);
            let p = cam.transform_point(Vec2::from_angle(b) * r);
            let px = project(&k, &cam, p, 0.01).unwrap();
            prop_assert!((k.bearing_of_pixel(px) - b).abs() < 1e-9);
            let d = ray_direction_in_world(&k, &cam, px);
            let along = (p - cam.position).normalize();
            prop_assert!((d - along).length() < 1e-9);
            prop_assert!((k.pixel_of_bearing(b).unwrap() - px).abs() < 1e-6);
        }
    }
}
