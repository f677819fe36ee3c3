//! How stable is the chosen direction? σθ from pose and corner errors (thesis §3.6, Appendix A).
//!
//! The direction θ depends on `S = (γ1, γ2, R1, R2)`, which depend on the robot pose and the
//! corner positions `M = (Px, Py, Ph, C1x, C1y, C2x, C2y)`. With independent zero-mean Gaussian
//! errors on `M` the linearised variance is (eq 3.36–3.41)
//!
//! ```text
//!     σθ² = ∂θ/∂S · cov(S) · ∂θ/∂Sᵀ,   cov(S) = ∂S/∂M · cov(M) · ∂S/∂Mᵀ
//!         = σh² + Vx (∂θ/∂Px)² + Vy (∂θ/∂Py)² + Σ_i [VCix (∂θ/∂Cix)² + VCiy (∂θ/∂Ciy)²]
//! ```
//!
//! with `X = Cx − Px`, `Y = Cy − Py` (Fig 3.20), `Ga, Gb, Ra, Rb = ∂θ/∂(γ1, γ2, R1, R2)` and
//!
//! ```text
//!     ∂θ/∂Px  =  Ga Y1/R1² + Gb Y2/R2² − Ra X1/R1 − Rb X2/R2            (eq 3.38, as printed)
//!     ∂θ/∂Py  = −Ga X1/R1² − Gb X2/R2² − Ra Y1/R1 − Rb Y2/R2            (see below)
//!     ∂θ/∂C1x = −Ga Y1/R1² + Ra X1/R1,   ∂θ/∂C1y = Ga X1/R1² + Ra Y1/R1  (eq 3.41, as printed)
//! ```
//!
//! # Where we differ from the thesis, and why
//!
//! - **Ga … Rb by implicit differentiation.** Appendix A differentiates eq 3.32 term by term with
//!   the p, q of eq 3.34 — the swapped definition (erratum E2) — and its `(R1 − R2)²`
//!   denominators blow up at `R1 = R2` although θ itself is smooth there. We differentiate the
//!   optimality condition `F(θ, S) = d(ψ1 − ψ2)/dθ = 0` instead: `∂θ/∂s = −(∂F/∂s)/(∂F/∂θ)`.
//!   That is the exact derivative of the true optimum, for the closed form and the numeric
//!   fallback alike, and it is regular at `R1 = R2`. (A.10 also states `Ra = Rb = 0` at
//!   `R1 = R2`; that holds only if both ranges change together.)
//! - **The sign in the Py term.** With `∂γ/∂Py = −X/R²` and `∂R/∂Py = −Y/R` (both as in
//!   Appendix A) the chain rule gives `−(Ga X1/R1² + … + Ra Y1/R1 + …)`; eq 3.38 and A.8 print
//!   `+Ga X1/R1² … − Ra Y1/R1 …`, which mixes the signs of the γ and R terms. The as-printed form
//!   is kept in [`opening_sigma_theta_as_printed`] so the difference can be measured; the Monte
//!   Carlo test agrees with ours.
//! - **Heading.** The plan is made in the world frame, so a heading error does not change the
//!   planned θ but rotates the executed move by the same amount: `σh²` adds (eq 3.38's first term).
//!
//! Its checks, central differences and Monte Carlo, are in [`super::sigma_check`].

use super::one_corner::CornerGeometry;
use super::opening::OpeningGeometry;
use super::{Corner, Method, Opening, opening_viewpoint, valid_move};
use serde::{Deserialize, Serialize};
use vantage_geometry::Vec2;

/// Standard deviations of the robot pose estimate (§3.6.1): metres, metres, radians.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseErrors {
    /// σ of the x position, metres.
    pub sigma_x_m: f64,
    /// σ of the y position, metres.
    pub sigma_y_m: f64,
    /// σ of the heading, radians.
    pub sigma_heading_rad: f64,
}

/// Standard deviations of a corner position (§3.6.3), metres.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CornerErrors {
    /// σ of the x position, metres.
    pub sigma_x_m: f64,
    /// σ of the y position, metres.
    pub sigma_y_m: f64,
}

/// `∂θ/∂(γ1, γ2, R1, R2)`: the `Ga, Gb, Ra, Rb` of eq 3.38 (radians per radian, radians per
/// metre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThetaSensitivity {
    /// Ga = ∂θ/∂γ1.
    pub d_gamma1: f64,
    /// Gb = ∂θ/∂γ2.
    pub d_gamma2: f64,
    /// Ra = ∂θ/∂R1, rad/m.
    pub d_range1: f64,
    /// Rb = ∂θ/∂R2, rad/m.
    pub d_range2: f64,
}

/// `∂(dψ/dφ)/∂φ` and `∂(dψ/dφ)/∂R` at `(φ, R)`: the pieces of the implicit derivative.
fn psi_derivative_partials(phi_rad: f64, range_m: f64, r_m: f64) -> (f64, f64) {
    let (s, c) = phi_rad.sin_cos();
    let (rr, r) = (range_m, r_m);
    let d = rr * rr + r * r - 2.0 * rr * r * c;
    let d2 = d * d;
    let g_phi = -rr * r * s * (rr * rr - r * r) / d2;
    let g_range = r * (2.0 * rr * r - (rr * rr + r * r) * c) / d2;
    (g_phi, g_range)
}

/// Ga, Gb, Ra, Rb at the optimum `theta_rad` chosen by `method`, by implicit differentiation of
/// `d(ψ1 − ψ2)/dθ = 0` (module doc). For the `r ≥ min R` bisector fallback, `(½, ½, 0, 0)`.
/// `None` if the optimum is degenerate (`∂F/∂θ ≈ 0`).
pub fn theta_sensitivity(
    geometry: &OpeningGeometry,
    theta_rad: f64,
    r_m: f64,
    method: Method,
) -> Option<ThetaSensitivity> {
    if method == Method::Equidistant && r_m >= geometry.range1_m.min(geometry.range2_m) {
        return Some(ThetaSensitivity {
            d_gamma1: 0.5,
            d_gamma2: 0.5,
            d_range1: 0.0,
            d_range2: 0.0,
        });
    }
    let (g_phi1, g_r1) =
        psi_derivative_partials(geometry.gamma1_rad - theta_rad, geometry.range1_m, r_m);
    let (g_phi2, g_r2) =
        psi_derivative_partials(geometry.gamma2_rad - theta_rad, geometry.range2_m, r_m);
    let h = g_phi1 - g_phi2;
    let scale = g_phi1.abs() + g_phi2.abs();
    if !(h.is_finite() && h.abs() > 1e-12 * scale.max(1e-300)) {
        return None;
    }
    let s = ThetaSensitivity {
        d_gamma1: g_phi1 / h,
        d_gamma2: -g_phi2 / h,
        d_range1: g_r1 / h,
        d_range2: -g_r2 / h,
    };
    [s.d_gamma1, s.d_gamma2, s.d_range1, s.d_range2]
        .iter()
        .all(|v| v.is_finite())
        .then_some(s)
}

/// `∂θ/∂(Px, Py)` and `∂θ/∂(Cx, Cy)` of one corner's contribution, from `∂θ/∂γ` and `∂θ/∂R`.
fn corner_chain(
    robot: Vec2,
    corner: Vec2,
    d_gamma: f64,
    d_range: f64,
    printed: bool,
) -> ([f64; 2], [f64; 2]) {
    let x = corner.x - robot.x;
    let y = corner.y - robot.y;
    let r2 = x * x + y * y;
    let r = r2.sqrt();
    let d_px = d_gamma * y / r2 - d_range * x / r;
    let d_py = if printed {
        // eq 3.38 / A.8 as printed.
        d_gamma * x / r2 - d_range * y / r
    } else {
        -d_gamma * x / r2 - d_range * y / r
    };
    let d_cx = -d_gamma * y / r2 + d_range * x / r;
    let d_cy = d_gamma * x / r2 + d_range * y / r;
    ([d_px, d_py], [d_cx, d_cy])
}

fn opening_sigma(
    robot: Vec2,
    opening: &Opening,
    r_m: f64,
    pose: &PoseErrors,
    corners: &[CornerErrors; 2],
    printed: bool,
) -> Option<f64> {
    let viewpoint = opening_viewpoint(robot, opening, r_m)?;
    let geometry = OpeningGeometry::new(robot, opening)?;
    let s = theta_sensitivity(&geometry, viewpoint.direction_rad, r_m, viewpoint.method)?;
    let (c1, c2, e1, e2) = if geometry.swapped {
        (opening.b, opening.a, corners[1], corners[0])
    } else {
        (opening.a, opening.b, corners[0], corners[1])
    };
    let (p1, k1) = corner_chain(robot, c1, s.d_gamma1, s.d_range1, printed);
    let (p2, k2) = corner_chain(robot, c2, s.d_gamma2, s.d_range2, printed);
    let d_px = p1[0] + p2[0];
    let d_py = p1[1] + p2[1];
    let var = pose.sigma_heading_rad.powi(2)
        + pose.sigma_x_m.powi(2) * d_px * d_px
        + pose.sigma_y_m.powi(2) * d_py * d_py
        + e1.sigma_x_m.powi(2) * k1[0] * k1[0]
        + e1.sigma_y_m.powi(2) * k1[1] * k1[1]
        + e2.sigma_x_m.powi(2) * k2[0] * k2[0]
        + e2.sigma_y_m.powi(2) * k2[1] * k2[1];
    let sigma = var.sqrt();
    sigma.is_finite().then_some(sigma)
}

/// Linearised σθ of the opening viewpoint's direction, radians: eq 3.41 (eq 3.38 when the corner
/// errors are zero), with Ga … Rb by implicit differentiation and the Py sign corrected (module
/// doc). `corners[0]` belongs to `opening.a`, `corners[1]` to `opening.b`. `None` when
/// [`opening_viewpoint`] is `None` or the optimum is degenerate.
pub fn opening_sigma_theta(
    robot: Vec2,
    opening: &Opening,
    r_m: f64,
    pose: &PoseErrors,
    corners: &[CornerErrors; 2],
) -> Option<f64> {
    opening_sigma(robot, opening, r_m, pose, corners, false)
}

/// σθ with the Py term exactly as eq 3.38 / eq 3.41 print it (for comparison only).
pub fn opening_sigma_theta_as_printed(
    robot: Vec2,
    opening: &Opening,
    r_m: f64,
    pose: &PoseErrors,
    corners: &[CornerErrors; 2],
) -> Option<f64> {
    opening_sigma(robot, opening, r_m, pose, corners, true)
}

/// Linearised σθ of a single corner's viewpoint (eq 3.1 differentiated the same way:
/// `∂θ/∂γ = 1`, `∂θ/∂R = −s·r/(R√(R² − r²))`; 0 for the `r ≥ R` fallback), radians.
pub fn corner_sigma_theta(
    robot: Vec2,
    corner: &Corner,
    r_m: f64,
    pose: &PoseErrors,
    corner_errors: &CornerErrors,
) -> Option<f64> {
    if !valid_move(r_m) {
        return None;
    }
    let g = CornerGeometry::new(robot, corner)?;
    let d_range = if r_m < g.range_m {
        -g.sign * r_m / (g.range_m * (g.range_m * g.range_m - r_m * r_m).sqrt())
    } else {
        0.0
    };
    let (p, k) = corner_chain(robot, corner.position, 1.0, d_range, false);
    let var = pose.sigma_heading_rad.powi(2)
        + pose.sigma_x_m.powi(2) * p[0] * p[0]
        + pose.sigma_y_m.powi(2) * p[1] * p[1]
        + corner_errors.sigma_x_m.powi(2) * k[0] * k[0]
        + corner_errors.sigma_y_m.powi(2) * k[1] * k[1];
    let sigma = var.sqrt();
    sigma.is_finite().then_some(sigma)
}

/// The test area of Fig 3.21 / Fig 3.23: corners C1 = (−2, 13) m and C2 = (6, 13) m.
pub const FIG_3_21_OPENING: Opening = Opening {
    a: Vec2::new(-2.0, 13.0),
    b: Vec2::new(6.0, 13.0),
};

/// Is `robot` in the region where the linearisation is asked to hold (R1, R2 > r + 0.5 m and
/// |R1 − R2| > 0.5 m)?
pub fn in_regular_region(robot: Vec2, opening: &Opening, r_m: f64) -> bool {
    let r1 = (opening.a - robot).length();
    let r2 = (opening.b - robot).length();
    r1 > r_m + 0.5 && r2 > r_m + 0.5 && (r1 - r2).abs() > 0.5
}

/// The robot errors of the stability tests of §3.6.2 and §3.6.4: 30 mm in x and y.
pub const THESIS_POSE_ERRORS: PoseErrors = PoseErrors {
    sigma_x_m: 0.03,
    sigma_y_m: 0.03,
    sigma_heading_rad: 0.0,
};

/// No corner errors (§3.6.2).
pub const NO_CORNER_ERRORS: [CornerErrors; 2] = [CornerErrors {
    sigma_x_m: 0.0,
    sigma_y_m: 0.0,
}; 2];

/// The corner errors of §3.6.4: 30 mm on the second corner only.
pub const THESIS_C2_ERRORS: [CornerErrors; 2] = [
    CornerErrors {
        sigma_x_m: 0.0,
        sigma_y_m: 0.0,
    },
    CornerErrors {
        sigma_x_m: 0.03,
        sigma_y_m: 0.03,
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nbv::WallSide;
    use crate::nbv::sigma_check::{finite_difference_sigma_theta, monte_carlo_sigma_theta};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use rand_distr::StandardNormal;
    use vantage_geometry::angle_between;

    const POSE: PoseErrors = THESIS_POSE_ERRORS;
    const NO_CORNER: [CornerErrors; 2] = NO_CORNER_ERRORS;
    const C2_ONLY: [CornerErrors; 2] = THESIS_C2_ERRORS;

    #[test]
    fn sensitivities_match_finite_differences() {
        let g = OpeningGeometry::from_bearings(1.4, 0.9, 10.0, 15.0);
        let r = 3.0;
        let (theta, method) = g.optimum(r).unwrap();
        let s = theta_sensitivity(&g, theta, r, method).unwrap();
        let h = 1e-6;
        let fd = |f: &dyn Fn(&mut OpeningGeometry)| {
            let mut plus = g;
            f(&mut plus);
            (plus.optimum(r).unwrap().0 - theta) / h
        };
        assert!((fd(&|g| g.gamma1_rad += h) - s.d_gamma1).abs() < 1e-4);
        assert!((fd(&|g| g.gamma2_rad += h) - s.d_gamma2).abs() < 1e-4);
        assert!((fd(&|g| g.range1_m += h) - s.d_range1).abs() < 1e-4);
        assert!((fd(&|g| g.range2_m += h) - s.d_range2).abs() < 1e-4);
        assert!(
            (s.d_gamma1 + s.d_gamma2 - 1.0).abs() < 1e-12,
            "rotating both corners rotates θ"
        );
    }

    #[test]
    fn heading_error_adds_in_quadrature() {
        let robot = Vec2::new(1.0, 3.0);
        let base = opening_sigma_theta(robot, &FIG_3_21_OPENING, 2.0, &POSE, &NO_CORNER).unwrap();
        let with_h = PoseErrors {
            sigma_heading_rad: 0.01,
            ..POSE
        };
        let s = opening_sigma_theta(robot, &FIG_3_21_OPENING, 2.0, &with_h, &NO_CORNER).unwrap();
        assert!((s * s - base * base - 1e-4).abs() < 1e-12);
    }

    fn compare_on_grid(corners: &[CornerErrors; 2], samples: usize) -> (f64, usize) {
        let r = 2.0;
        let mut worst: f64 = 0.0;
        let mut checked = 0;
        for ix in 0..6 {
            for iy in 0..4 {
                let robot = Vec2::new(-7.0 + 3.5 * ix as f64, 1.0 + 3.0 * iy as f64);
                if !in_regular_region(robot, &FIG_3_21_OPENING, r) {
                    continue;
                }
                let lin = opening_sigma_theta(robot, &FIG_3_21_OPENING, r, &POSE, corners).unwrap();
                let mc = monte_carlo_sigma_theta(
                    robot,
                    &FIG_3_21_OPENING,
                    r,
                    &POSE,
                    corners,
                    samples,
                    7,
                )
                .unwrap();
                let rel = (lin / mc.sigma_rad - 1.0).abs();
                worst = worst.max(rel);
                checked += 1;
                assert!(
                    rel < 0.10,
                    "at {robot}: linear {lin}, Monte Carlo {}",
                    mc.sigma_rad
                );
            }
        }
        (worst, checked)
    }

    /// Eq 3.38 against Monte Carlo over a coarse grid of the Fig 3.21 test area (§3.6.2 errors).
    #[test]
    fn pose_errors_agree_with_monte_carlo() {
        let (worst, n) = compare_on_grid(&NO_CORNER, 20_000);
        println!("eq 3.38 vs Monte Carlo: worst relative difference {worst:.4} over {n} positions");
        assert!(n >= 10);
    }

    /// Eq 3.41 against Monte Carlo (§3.6.4: 30 mm on the robot and on C2).
    #[test]
    fn pose_and_corner_errors_agree_with_monte_carlo() {
        let (worst, n) = compare_on_grid(&C2_ONLY, 20_000);
        println!("eq 3.41 vs Monte Carlo: worst relative difference {worst:.4} over {n} positions");
        assert!(n >= 10);
    }

    proptest::proptest! {
        /// σθ is finite or `None`, never NaN, for any opening and move.
        #[test]
        fn sigma_never_nan(
            px in -50.0f64..50.0, py in -50.0f64..50.0,
            ax in -50.0f64..50.0, ay in -50.0f64..50.0, bx in -50.0f64..50.0, by in -50.0f64..50.0,
            r in 0.0f64..60.0,
        ) {
            let o = Opening { a: Vec2::new(ax, ay), b: Vec2::new(bx, by) };
            if let Some(s) = opening_sigma_theta(Vec2::new(px, py), &o, r, &POSE, &C2_ONLY) {
                proptest::prop_assert!(s.is_finite() && s >= 0.0);
            }
        }
    }

    #[test]
    fn finite_differences_agree_with_eq_3_41() {
        let robot = Vec2::new(3.0, 4.0);
        let lin = opening_sigma_theta(robot, &FIG_3_21_OPENING, 2.0, &POSE, &C2_ONLY).unwrap();
        let plan = |p: Vec2, c: &[Vec2]| {
            opening_viewpoint(p, &Opening { a: c[0], b: c[1] }, 2.0).map(|v| v.direction_rad)
        };
        let corners = [FIG_3_21_OPENING.a, FIG_3_21_OPENING.b];
        let fd =
            finite_difference_sigma_theta(plan, robot, &corners, &POSE, &C2_ONLY, 1e-3).unwrap();
        assert!((fd / lin - 1.0).abs() < 1e-3, "{fd} vs {lin}");
    }

    #[test]
    fn single_corner_sigma_matches_monte_carlo_by_hand() {
        let robot = Vec2::ZERO;
        let c = Corner {
            position: Vec2::new(1.0, 6.0),
            wall: Some(WallSide::Left),
        };
        let r = 2.0;
        let lin = corner_sigma_theta(robot, &c, r, &POSE, &C2_ONLY[1]).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let nominal = crate::nbv::corner_viewpoint(robot, &c, r)
            .unwrap()
            .direction_rad;
        let n = 20_000;
        let mut s2 = 0.0;
        for _ in 0..n {
            let mut g = || -> f64 { rng.sample::<f64, _>(StandardNormal) * 0.03 };
            let p = Vec2::new(g(), g());
            let q = Corner {
                position: c.position + Vec2::new(g(), g()),
                ..c
            };
            let v = crate::nbv::corner_viewpoint(p, &q, r).unwrap();
            s2 += angle_between(nominal, v.direction_rad).powi(2);
        }
        let mc = (s2 / n as f64).sqrt();
        assert!(
            (lin / mc - 1.0).abs() < 0.05,
            "linear {lin}, Monte Carlo {mc}"
        );
    }
}
