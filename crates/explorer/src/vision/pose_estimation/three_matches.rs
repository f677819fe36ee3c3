//! The closed forms of §2.7 (see the parent module's docs): the heading from three world–image
//! matches (eq 2.17–2.33) and, given the heading, the position from two (eq 2.34–2.40); a
//! triple's pose combines both.

use crate::geometry::{Pose, Vec2, wrap_angle};
use crate::vision::camera::CameraIntrinsics;
use serde::{Deserialize, Serialize};

/// One world–image match: a map feature and the pixel of the edge it was matched to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WorldImageMatch {
    /// The feature's world position.
    pub point_in_world: Vec2,
    /// The matched edge's pixel coordinate.
    pub pixel_x: f64,
    /// The feature's id.
    pub feature_id: u32,
    /// Index of the matched edge in the frame's edge list.
    pub edge_index: usize,
}

/// Eq 2.31–2.33: the camera heading from three matches; `None` when degenerate.
pub fn heading_from_three(k: [f64; 3], p: [Vec2; 3]) -> Option<f64> {
    let (d2, d3) = (p[1] - p[0], p[2] - p[0]);
    let s1 = k[0] - k[1];
    let s2 = k[0] - k[2];
    let q11 = k[1] * d2.y - d2.x;
    let q12 = k[1] * d2.x + d2.y;
    let q21 = k[2] * d3.y - d3.x;
    let q22 = k[2] * d3.x + d3.y;
    let y = s1 * q22 - s2 * q12;
    let x = s2 * q11 - s1 * q21;
    if x.hypot(y) < 1e-12 {
        return None;
    }
    let alpha = y.atan2(x);
    // w1 from the better-conditioned row of eq 2.32.
    let (s, c) = alpha.sin_cos();
    let w1 = if s1.abs() >= s2.abs() {
        (q11 * s + q12 * c) / s1
    } else {
        (q21 * s + q22 * c) / s2
    };
    if !w1.is_finite() || (s1.abs() < 1e-12 && s2.abs() < 1e-12) {
        return None;
    }
    Some(if w1 > 0.0 {
        alpha
    } else {
        wrap_angle(alpha + std::f64::consts::PI)
    })
}

/// Eq 2.38/2.40: the camera position from two matches given the heading; `None` when singular.
pub fn position_from_two(alpha: f64, k: [f64; 2], p: [Vec2; 2]) -> Option<Vec2> {
    let (s, c) = alpha.sin_cos();
    // Row i of eq 2.38: (k_i c − s) tx + (k_i s + c) ty = k_i (x_i c + y_i s) − x_i s + y_i c.
    let row = |ki: f64, pi: Vec2| {
        (
            ki * c - s,
            ki * s + c,
            ki * (pi.x * c + pi.y * s) - pi.x * s + pi.y * c,
        )
    };
    let (a11, a12, b1) = row(k[0], p[0]);
    let (a21, a22, b2) = row(k[1], p[1]);
    let d = a11 * a22 - a12 * a21;
    if d.abs() < 1e-9 {
        return None;
    }
    let t = Vec2::new((b1 * a22 - a12 * b2) / d, (a11 * b2 - a21 * b1) / d);
    t.is_finite().then_some(t)
}

/// The camera pose from three matches: heading by eq 2.33, position by eq 2.40.
pub fn pose_from_three(intrinsics: &CameraIntrinsics, m: [&WorldImageMatch; 3]) -> Option<Pose> {
    let k = m.map(|x| intrinsics.normalised(x.pixel_x));
    let p = m.map(|x| x.point_in_world);
    let alpha = heading_from_three(k, p)?;
    let pairs = [(0, 1), (0, 2), (1, 2)];
    let &(i, j) = pairs
        .iter()
        .max_by(|a, b| (k[a.0] - k[a.1]).abs().total_cmp(&(k[b.0] - k[b.1]).abs()))?;
    let t = position_from_two(alpha, [k[i], k[j]], [p[i], p[j]])?;
    Some(Pose {
        position: t,
        heading_rad: alpha,
    })
}
