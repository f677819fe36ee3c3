//! The one-corner case (thesis §3.2, §3.5.2).
//!
//! A single corner `C` at range `R` and world bearing `γ`. Moving `r` in direction `θ` turns the
//! line of sight past the corner by `ψ`, with `tan ψ = r sin φ/(R − r cos φ)`, `φ = γ − θ`
//! (eq 3.3). Setting `dψ/dφ = 0` (eq 3.6) gives the optimum
//!
//! ```text
//!     cos(γ − θ) = r / R          (eq 3.1, eq 3.7)
//!     J1* = tan ψ* = r / √(R² − r²)   (eq 3.8)
//! ```
//!
//! — the end point is where the line from `C` is tangent to the motion circle (Fig 3.2(b)).
//! There are two tangents, `φ = ±acos(r/R)`: one is the maximum of `ψ`, the other its minimum.
//! Eq 3.1 alone cannot tell them apart; the wall decides (§3.5.2). With the wall on the left of
//! the corner the unseen space is behind it on the left and the robot moves right of the corner,
//! `φ = +acos(r/R)`; with the wall on the right the utility is inverted and `φ = −acos(r/R)`.
//! We write both as maximising `s·ψ`, `s = ` [`WallSide::sign`].
//!
//! In narrow places a single corner's tangent can lead into the enclosing wall; §3.5.2 suggests
//! adding a dummy corner `D` so the corner becomes an opening, which keeps the move closer to the
//! gap: [`dummy_opening`].

use super::{
    Corner, MAX_GAIN_RAD, Method, Opening, Viewpoint, WallSide, corner_angle_psi, range_bearing,
    saturated_tan, valid_move,
};
use vantage_geometry::Vec2;

/// A single corner as the planner sees it from the robot: world bearing, range and wall sign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerGeometry {
    /// World bearing γ of the corner from the robot, radians.
    pub gamma_rad: f64,
    /// Range R to the corner, metres.
    pub range_m: f64,
    /// +1 wall on the left, −1 wall on the right (§3.5.2).
    pub sign: f64,
}

impl CornerGeometry {
    /// The geometry of `corner` seen from `robot`; `None` without a wall side or if the corner
    /// is on the robot.
    pub fn new(robot: Vec2, corner: &Corner) -> Option<Self> {
        let wall = corner.wall?;
        let (range_m, gamma_rad) = range_bearing(robot, corner.position)?;
        Some(Self {
            gamma_rad,
            range_m,
            sign: wall.sign(),
        })
    }

    /// The gain of view round the corner, `s·ψ`, for a move of `r_m` in world direction
    /// `theta_rad` (eq 3.2/3.3).
    pub fn gain_rad(&self, theta_rad: f64, r_m: f64) -> f64 {
        self.sign * corner_angle_psi(self.gamma_rad - theta_rad, self.range_m, r_m)
    }

    /// The utility `J1 = tan(s·ψ)` (eq 3.3), saturated.
    pub fn utility(&self, theta_rad: f64, r_m: f64) -> f64 {
        saturated_tan(self.gain_rad(theta_rad, r_m))
    }

    /// The optimal world direction, eq 3.1: `θ = γ − s·acos(r/R)`, or `None` if `r ≥ R`.
    pub fn optimum_rad(&self, r_m: f64) -> Option<f64> {
        if r_m >= self.range_m {
            return None;
        }
        Some(self.gamma_rad - self.sign * (r_m / self.range_m).acos())
    }
}

/// The next-best viewpoint round a single corner (eq 3.1, eq 3.3, §3.5.2).
///
/// - `None` if `r_m ≤ 0` or not finite (no move to plan), the corner has no wall side, or it
///   coincides with the robot.
/// - `r < R`: the tangent of eq 3.1 on the side away from the wall, [`Method::ClosedForm`];
///   utility `r/√(R² − r²)` (eq 3.8), saturated.
/// - `r ≥ R`: the move could pass the corner, which the thesis excludes. We return the `r → R`
///   limit of eq 3.1, straight at the corner, as [`Method::RangeBeyondCorner`] with the saturated
///   utility; the caller must check the path.
pub fn corner_viewpoint(robot: Vec2, corner: &Corner, r_m: f64) -> Option<Viewpoint> {
    if !valid_move(r_m) || !robot.is_finite() {
        return None;
    }
    let geometry = CornerGeometry::new(robot, corner)?;
    match geometry.optimum_rad(r_m) {
        Some(theta) => Some(Viewpoint::new(
            robot,
            theta,
            r_m,
            geometry.utility(theta, r_m),
            Method::ClosedForm,
        )),
        None => Some(Viewpoint::new(
            robot,
            geometry.gamma_rad,
            r_m,
            MAX_GAIN_RAD.tan(),
            Method::RangeBeyondCorner,
        )),
    }
}

/// The opening a single corner becomes with a dummy corner `gap_m` away on its open side
/// (§3.5.2, Fig 3.12), for narrow places.
///
/// The thesis does not say where `D` goes; we put it at `C + gap·n`, `n` the unit normal to the
/// line of sight `P → C` pointing away from the wall (to the right for a wall on the left). The
/// returned opening has the corners in the thesis' clockwise order (`a` = C1). `None` for a
/// corner without a wall side, on the robot, or a gap that is not positive and finite.
pub fn dummy_opening(robot: Vec2, corner: &Corner, gap_m: f64) -> Option<Opening> {
    if !(gap_m.is_finite() && gap_m > 0.0) {
        return None;
    }
    let wall = corner.wall?;
    range_bearing(robot, corner.position)?;
    let sight = (corner.position - robot).normalize_or_zero();
    let right = Vec2::new(sight.y, -sight.x);
    match wall {
        WallSide::Left => Some(Opening {
            a: corner.position,
            b: corner.position + right * gap_m,
        }),
        WallSide::Right => Some(Opening {
            a: corner.position - right * gap_m,
            b: corner.position,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nbv::numeric::maximise_periodic;
    use proptest::prelude::*;
    use vantage_geometry::angle_between;

    fn corner(x: f64, y: f64, wall: WallSide) -> Corner {
        Corner {
            position: Vec2::new(x, y),
            wall: Some(wall),
        }
    }

    #[test]
    fn tangent_solution_eq_3_1() {
        let robot = Vec2::ZERO;
        let c = corner(0.0, 5.0, WallSide::Left);
        let v = corner_viewpoint(robot, &c, 3.0).unwrap();
        // γ = 90°, cos(γ − θ) = 3/5.
        let phi = std::f64::consts::FRAC_PI_2 - v.direction_rad;
        assert!((phi.cos() - 0.6).abs() < 1e-12);
        assert!(
            phi > 0.0,
            "wall on the left: move to the right of the corner"
        );
        // eq 3.8: J1 = r / sqrt(R² − r²) = 3/4.
        assert!((v.utility - 0.75).abs() < 1e-12);
        // The end point is the tangent point: P'C ⟂ PP'.
        assert!((v.target.dot(c.position - v.target)).abs() < 1e-9);
    }

    #[test]
    fn wall_side_mirrors_the_solution() {
        let robot = Vec2::new(1.0, 2.0);
        let l = corner_viewpoint(robot, &corner(4.0, 6.0, WallSide::Left), 1.5).unwrap();
        let r = corner_viewpoint(robot, &corner(4.0, 6.0, WallSide::Right), 1.5).unwrap();
        let gamma = (4.0f64).atan2(3.0);
        assert!(
            (angle_between(gamma, l.direction_rad) + angle_between(gamma, r.direction_rad)).abs()
                < 1e-12
        );
        assert!((l.utility - r.utility).abs() < 1e-12);
    }

    #[test]
    fn none_without_move_or_wall() {
        let c = corner(3.0, 0.0, WallSide::Left);
        assert!(corner_viewpoint(Vec2::ZERO, &c, 0.0).is_none());
        assert!(corner_viewpoint(Vec2::ZERO, &c, f64::NAN).is_none());
        let no_wall = Corner {
            position: Vec2::new(3.0, 0.0),
            wall: None,
        };
        assert!(corner_viewpoint(Vec2::ZERO, &no_wall, 1.0).is_none());
        assert!(corner_viewpoint(Vec2::new(3.0, 0.0), &c, 1.0).is_none());
    }

    #[test]
    fn range_beyond_corner_heads_for_it() {
        let v = corner_viewpoint(Vec2::ZERO, &corner(2.0, 0.0, WallSide::Right), 3.0).unwrap();
        assert_eq!(v.method, Method::RangeBeyondCorner);
        assert!(v.direction_rad.abs() < 1e-15 && v.utility.is_finite());
    }

    #[test]
    fn dummy_corner_is_on_the_open_side() {
        let robot = Vec2::ZERO;
        let o = dummy_opening(robot, &corner(0.0, 4.0, WallSide::Left), 1.0).unwrap();
        assert_eq!(o.a, Vec2::new(0.0, 4.0));
        assert!((o.b - Vec2::new(1.0, 4.0)).length() < 1e-12);
        let o = dummy_opening(robot, &corner(0.0, 4.0, WallSide::Right), 1.0).unwrap();
        assert!((o.a - Vec2::new(-1.0, 4.0)).length() < 1e-12);
        assert!(dummy_opening(robot, &corner(0.0, 4.0, WallSide::Right), 0.0).is_none());
    }

    proptest! {
        /// No input gives NaN or an infinite direction, target or utility.
        #[test]
        fn never_nan(
            px in -1e3f64..1e3, py in -1e3f64..1e3, cx in -1e3f64..1e3, cy in -1e3f64..1e3,
            r in prop_oneof![Just(0.0), Just(f64::INFINITY), Just(f64::NAN), 0.0f64..1e4],
            left in any::<bool>(), on_robot in any::<bool>(),
        ) {
            let robot = Vec2::new(px, py);
            let position = if on_robot { robot } else { Vec2::new(cx, cy) };
            let c = Corner { position, wall: Some(if left { WallSide::Left } else { WallSide::Right }) };
            if let Some(v) = corner_viewpoint(robot, &c, r) {
                prop_assert!(v.direction_rad.is_finite() && v.utility.is_finite() && v.target.is_finite());
            }
            if let Some(o) = dummy_opening(robot, &c, 1.0) {
                prop_assert!(o.a.is_finite() && o.b.is_finite());
            }
        }

        /// Eq 3.1 is the maximum of s·ψ over θ (checked against the numerical maximiser).
        #[test]
        fn closed_form_is_the_numeric_maximum(
            cx in -20.0f64..20.0, cy in -20.0f64..20.0, frac in 0.01f64..0.99, left in any::<bool>()
        ) {
            let robot = Vec2::ZERO;
            let c = corner(cx, cy, if left { WallSide::Left } else { WallSide::Right });
            let range = Vec2::new(cx, cy).length();
            prop_assume!(range > 0.1);
            let r = frac * range;
            let v = corner_viewpoint(robot, &c, r).unwrap();
            let g = CornerGeometry::new(robot, &c).unwrap();
            let m = maximise_periodic(|t| g.gain_rad(t, r)).unwrap();
            prop_assert!(angle_between(m.arg_rad, v.direction_rad).abs() < 1e-6);
            prop_assert!(v.utility.is_finite());
        }
    }
}
