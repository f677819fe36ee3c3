//! The one-opening case (thesis §3.3): the best view through the gap between two corners.
//!
//! Corners `C1` (anticlockwise, "left") and `C2` at ranges `R1`, `R2` and world bearings
//! `γ1 ≥ γ2`. After a move of `r` in direction `θ` the view angle through the opening is
//! `ν2 = (ψ1 − ψ2) + (γ1 − γ2)` (eq 3.11): only the gain `ψ1 − ψ2` depends on `θ`, and the
//! utility is `J2 = tan(ψ1 − ψ2)` (eq 3.12). Its stationary points satisfy eq 3.19, which with
//! `μ = (γ1 − γ2)/2`, `ω = (γ1 + γ2)/2 − θ` becomes `1 = p cos ω + q sin ω` with (eq 3.31)
//!
//! ```text
//!     p = (R1 R2 + r²) / (r (R1 + R2)) · cos μ,     q = (R1 R2 − r²) / (r (R1 − R2)) · sin μ
//! ```
//!
//! so `cos(ω − δ) = 1/√λ`, `δ = atan2(q, p)`, `λ = p² + q²`, and (eq 3.32)
//!
//! ```text
//!     θ = (γ1 + γ2)/2 − atan(q/p) − acos(1/√λ).
//! ```
//!
//! For equidistant corners (`R1 = R2`) the optimum is the bisector, `θ = (γ1 + γ2)/2` (eq 3.26).
//!
//! # Our reading
//!
//! - **p and q (erratum E2)**: eq 3.34 / A.1 swap the two fractions. Eq 3.31 is the one that
//!   follows from eq 3.28, and the only one that matches the numerical maximum (test
//!   `e2_closed_form_matches_numeric_maximum`). We use eq 3.31.
//! - **which root**: `cos(ω − δ) = 1/√λ` has two roots, the maximum and the minimum of the gain.
//!   The printed minus sign picks the maximum on one side of `R1 = R2` only (`q` changes sign
//!   with `R1 − R2`, so `δ` jumps by π): this is the "instability when R1 ≈ R2" of §3.6.4. We
//!   evaluate the gain at both roots and keep the larger (two extra `atan2`s).
//! - **conditioning**: with both roots evaluated, eq 3.32 stays accurate as `R1 → R2` (q → ±∞
//!   is harmless for `atan2` and `acos(1/√λ) → π/2`); below a relative range difference of
//!   [`EQUAL_RANGE_REL_TOL`] we use eq 3.26, which is then exact to that tolerance. Near `λ = 1`
//!   (`acos` has an infinite slope) and `r → R` (the gain becomes a spike) we use the numerical
//!   maximum; for `r ≥ min(R1, R2)` eq 3.26, as §3.5 advises.

use super::numeric::{Maximum, maximise_periodic};
use super::{
    Method, Opening, Viewpoint, corner_angle_psi, corner_angle_psi_derivative,
    corner_angle_psi_unit, corner_tan_psi_unit, range_bearing, saturated_tan, valid_move,
};
use std::f64::consts::PI;
use vantage_geometry::{Vec2, wrap_angle_positive};

/// Relative range difference `|R1 − R2| / (R1 + R2)` below which the corners count as
/// equidistant and eq 3.26 is used (its error in θ is of the same order, radians).
pub const EQUAL_RANGE_REL_TOL: f64 = 1e-12;

/// `λ` must exceed `1 + LAMBDA_MARGIN` for eq 3.32: near 1, `acos(1/√λ)` amplifies rounding.
pub const LAMBDA_MARGIN: f64 = 1e-6;

/// `r` must be below `(1 − R_MARGIN)·min(R1, R2)` for eq 3.32: closer, the gain is a narrow
/// spike and we take the numerical maximum instead.
pub const R_MARGIN: f64 = 1e-3;

/// An opening as the planner sees it from the robot, corners numbered clockwise (§3.3.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpeningGeometry {
    /// World bearing γ1 of the anticlockwise corner C1, radians; `γ1 − γ2 ∈ [0, π]`.
    pub gamma1_rad: f64,
    /// World bearing γ2 of the clockwise corner C2, radians.
    pub gamma2_rad: f64,
    /// Range R1 to C1, metres.
    pub range1_m: f64,
    /// Range R2 to C2, metres.
    pub range2_m: f64,
    /// True when C1 is the opening's `b` (the corners were given clockwise-last first).
    pub swapped: bool,
}

/// Which printed definition of p and q to use in eq 3.32 (erratum E2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PqDefinition {
    /// Eq 3.31: `p = (R1R2 + r²)/(r(R1 + R2))·cos μ`, `q = (R1R2 − r²)/(r(R1 − R2))·sin μ`.
    Eq3_31,
    /// Eq 3.34 / A.1: the fractions swapped, `p = l cos μ`, `l = (R1R2 − r²)/(r(R1 − R2))`.
    Eq3_34,
}

impl OpeningGeometry {
    /// The opening seen from `robot`, or `None` if a corner is on the robot or not finite.
    ///
    /// The corner whose bearing is anticlockwise of the other (by less than π) becomes C1. When
    /// the robot is on the line through both corners the given order (`a` = C1) is kept.
    pub fn new(robot: Vec2, opening: &Opening) -> Option<Self> {
        let (ra, ga) = range_bearing(robot, opening.a)?;
        let (rb, gb) = range_bearing(robot, opening.b)?;
        let cross = (opening.a - robot).perp_dot(opening.b - robot);
        // cross < 0: b is clockwise of a, so a = C1.
        let swapped = cross > 0.0;
        let (g1, r1, g2, r2) = if swapped {
            (gb, rb, ga, ra)
        } else {
            (ga, ra, gb, rb)
        };
        let width = wrap_angle_positive(g1 - g2).min(PI);
        Some(Self {
            gamma1_rad: g2 + width,
            gamma2_rad: g2,
            range1_m: r1,
            range2_m: r2,
            swapped,
        })
    }

    /// An opening given directly by bearings and ranges (no checks; `γ1 ≥ γ2` expected).
    pub fn from_bearings(gamma1_rad: f64, gamma2_rad: f64, range1_m: f64, range2_m: f64) -> Self {
        Self {
            gamma1_rad,
            gamma2_rad,
            range1_m,
            range2_m,
            swapped: false,
        }
    }

    /// `μ = (γ1 − γ2)/2`, half the opening's angular width, radians.
    pub fn mu_rad(&self) -> f64 {
        0.5 * (self.gamma1_rad - self.gamma2_rad)
    }

    /// The bisector `(γ1 + γ2)/2`: the equidistant optimum, eq 3.26.
    pub fn bisector_rad(&self) -> f64 {
        0.5 * (self.gamma1_rad + self.gamma2_rad)
    }

    /// The gain in view angle `ψ1 − ψ2` for a move of `r_m` in direction `theta_rad` (eq 3.11).
    pub fn gain_rad(&self, theta_rad: f64, r_m: f64) -> f64 {
        corner_angle_psi(self.gamma1_rad - theta_rad, self.range1_m, r_m)
            - corner_angle_psi(self.gamma2_rad - theta_rad, self.range2_m, r_m)
    }

    /// `d(ψ1 − ψ2)/dθ`; zero at the optimum (eq 3.18/3.19).
    pub fn gain_derivative(&self, theta_rad: f64, r_m: f64) -> f64 {
        -corner_angle_psi_derivative(self.gamma1_rad - theta_rad, self.range1_m, r_m)
            + corner_angle_psi_derivative(self.gamma2_rad - theta_rad, self.range2_m, r_m)
    }

    /// The utility `J2 = tan(ψ1 − ψ2)` (eq 3.12), saturated (see [`saturated_tan`]).
    pub fn utility(&self, theta_rad: f64, r_m: f64) -> f64 {
        saturated_tan(self.gain_rad(theta_rad, r_m))
    }

    /// Eq 3.12 exactly as printed, `tan(ψ1 − ψ2)`, with its poles (the spikes of Fig 3.7).
    /// For plots only: it is not monotone in the gain.
    pub fn utility_as_printed(&self, theta_rad: f64, r_m: f64) -> f64 {
        self.gain_rad(theta_rad, r_m).tan()
    }

    /// `p` and `q` of eq 3.31 or eq 3.34 (not finite when `R1 = R2`).
    pub fn pq(&self, r_m: f64, definition: PqDefinition) -> (f64, f64) {
        let (r1, r2, r) = (self.range1_m, self.range2_m, r_m);
        let plus = (r1 * r2 + r * r) / (r * (r1 + r2));
        let minus = (r1 * r2 - r * r) / (r * (r1 - r2));
        let (sm, cm) = self.mu_rad().sin_cos();
        match definition {
            PqDefinition::Eq3_31 => (plus * cm, minus * sm),
            PqDefinition::Eq3_34 => (minus * cm, plus * sm),
        }
    }

    /// Both roots of `1 = p cos ω + q sin ω` as world directions,
    /// `θ = (γ1 + γ2)/2 − atan2(q, p) ∓ acos(1/√λ)` (eq 3.32 and its other sign), or `None`
    /// when `λ ≤ 1` or the numbers are not finite.
    pub fn closed_form_roots(&self, r_m: f64, definition: PqDefinition) -> Option<[f64; 2]> {
        let (p, q) = self.pq(r_m, definition);
        let lambda = p * p + q * q;
        if lambda.is_nan() || lambda <= 1.0 {
            return None;
        }
        let delta = if lambda.is_finite() {
            q.atan2(p)
        } else {
            // q = ±∞ (R1 = R2 exactly): the limit of atan2.
            if q.is_nan() {
                return None;
            }
            (q.signum() * f64::INFINITY).atan2(p)
        };
        let spread = (1.0 / lambda.sqrt()).acos();
        let roots = [
            self.bisector_rad() - delta - spread,
            self.bisector_rad() - delta + spread,
        ];
        roots.iter().all(|t| t.is_finite()).then_some(roots)
    }

    /// Eq 3.32 literally: `(γ1 + γ2)/2 − atan(q/p) − acos(1/√λ)`, one root, no conditioning
    /// checks. For the E2 comparison and the docs; use [`OpeningGeometry::optimum`].
    pub fn closed_form_as_printed(&self, r_m: f64, definition: PqDefinition) -> Option<f64> {
        let (p, q) = self.pq(r_m, definition);
        let lambda = p * p + q * q;
        let theta = self.bisector_rad() - (q / p).atan() - (1.0 / lambda.sqrt()).acos();
        theta.is_finite().then_some(theta)
    }

    /// The closed-form optimum: eq 3.32 with p, q of eq 3.31, the root with the larger gain.
    /// `None` where it is ill-conditioned (see the module doc): `R1 ≈ R2` within
    /// [`EQUAL_RANGE_REL_TOL`], `λ < 1 +` [`LAMBDA_MARGIN`], `r ≥ (1 −` [`R_MARGIN`]`)·min R`.
    pub fn closed_form_optimum(&self, r_m: f64) -> Option<f64> {
        let (r1, r2) = (self.range1_m, self.range2_m);
        if !valid_move(r_m)
            || r_m >= (1.0 - R_MARGIN) * r1.min(r2)
            || (r1 - r2).abs() <= EQUAL_RANGE_REL_TOL * (r1 + r2)
        {
            return None;
        }
        let (p, q) = self.pq(r_m, PqDefinition::Eq3_31);
        let lambda = p * p + q * q;
        if lambda.is_nan() || lambda <= 1.0 + LAMBDA_MARGIN {
            return None;
        }
        let [a, b] = self.closed_form_roots(r_m, PqDefinition::Eq3_31)?;
        Some(if self.gain_rad(a, r_m) >= self.gain_rad(b, r_m) {
            a
        } else {
            b
        })
    }

    /// The numerical maximum of the gain over θ ([`maximise_periodic`]).
    pub fn numeric_optimum(&self, r_m: f64) -> Option<Maximum> {
        let u1 = Vec2::from_angle(self.gamma1_rad);
        let u2 = Vec2::from_angle(self.gamma2_rad);
        let (r1, r2) = (self.range1_m, self.range2_m);
        // With both ψ in (−π/2, π/2), ψ1 − ψ2 = atan2(t1 − t2, 1 + t1 t2) exactly (ti = tan ψi,
        // and dividing sin and cos of the difference by cos ψ1 cos ψ2 > 0): one atan2, not two.
        maximise_periodic(|t| {
            let d = Vec2::from_angle(t);
            match (
                corner_tan_psi_unit(d, u1, r1, r_m),
                corner_tan_psi_unit(d, u2, r2, r_m),
            ) {
                (Some(t1), Some(t2)) => (t1 - t2).atan2(1.0 + t1 * t2),
                _ => corner_angle_psi_unit(d, u1, r1, r_m) - corner_angle_psi_unit(d, u2, r2, r_m),
            }
        })
    }

    /// The optimal direction and the rule used (the dispatch of [`opening_viewpoint`]).
    pub fn optimum(&self, r_m: f64) -> Option<(f64, Method)> {
        if !valid_move(r_m) {
            return None;
        }
        let (r1, r2) = (self.range1_m, self.range2_m);
        if r_m >= r1.min(r2) || (r1 - r2).abs() <= EQUAL_RANGE_REL_TOL * (r1 + r2) {
            return Some((self.bisector_rad(), Method::Equidistant));
        }
        if let Some(theta) = self.closed_form_optimum(r_m) {
            return Some((theta, Method::ClosedForm));
        }
        match self.numeric_optimum(r_m) {
            Some(m) => Some((m.arg_rad, Method::Numeric)),
            None => Some((self.bisector_rad(), Method::Equidistant)),
        }
    }
}

/// The next-best viewpoint through one opening (eq 3.12, 3.26, 3.32; fallbacks in the module
/// doc).
///
/// `None` if `r_m ≤ 0` or not finite (no move: the caller rotates in place), the robot is not
/// finite, or a corner is on the robot. Otherwise the direction is finite and the utility is
/// `J2` at the optimum, saturated.
pub fn opening_viewpoint(robot: Vec2, opening: &Opening, r_m: f64) -> Option<Viewpoint> {
    if !valid_move(r_m) || !robot.is_finite() {
        return None;
    }
    let geometry = OpeningGeometry::new(robot, opening)?;
    let (theta, method) = geometry.optimum(r_m)?;
    let utility = geometry.utility(theta, r_m);
    Some(Viewpoint::new(robot, theta, r_m, utility, method))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use vantage_geometry::angle_between;

    fn fig_3_7(r: f64) -> (OpeningGeometry, f64) {
        (
            OpeningGeometry::from_bearings(80f64.to_radians(), 50f64.to_radians(), 10.0, 15.0),
            r,
        )
    }

    #[test]
    fn corners_are_numbered_clockwise() {
        let robot = Vec2::ZERO;
        let left = Vec2::new(-1.0, 5.0);
        let right = Vec2::new(2.0, 5.0);
        for o in [Opening { a: left, b: right }, Opening { a: right, b: left }] {
            let g = OpeningGeometry::new(robot, &o).unwrap();
            assert!((g.range1_m - left.length()).abs() < 1e-12);
            assert!(g.gamma1_rad > g.gamma2_rad);
        }
        // Across the ±π cut.
        let g = OpeningGeometry::new(
            robot,
            &Opening {
                a: Vec2::new(-5.0, -0.5),
                b: Vec2::new(-5.0, 0.5),
            },
        )
        .unwrap();
        assert!((g.gamma1_rad - g.gamma2_rad - 2.0 * (0.1f64).atan()).abs() < 1e-12);
    }

    #[test]
    fn equidistant_corners_head_for_the_middle_eq_3_26() {
        let robot = Vec2::ZERO;
        let o = Opening {
            a: Vec2::new(-3.0, 4.0),
            b: Vec2::new(3.0, 4.0),
        };
        let v = opening_viewpoint(robot, &o, 2.0).unwrap();
        assert_eq!(v.method, Method::Equidistant);
        assert!(angle_between(v.direction_rad, std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let g = OpeningGeometry::new(robot, &o).unwrap();
        let m = g.numeric_optimum(2.0).unwrap();
        assert!(angle_between(m.arg_rad, v.direction_rad).abs() < 1e-6);
    }

    #[test]
    fn fig_3_7_optimum_is_the_numeric_maximum() {
        for r in [0.5, 2.0, 5.0, 8.0, 9.5] {
            let (g, r) = fig_3_7(r);
            let (theta, method) = g.optimum(r).unwrap();
            assert_eq!(method, Method::ClosedForm);
            let m = g.numeric_optimum(r).unwrap();
            assert!(angle_between(m.arg_rad, theta).abs() < 1e-6, "r = {r}");
        }
    }

    #[test]
    fn r_beyond_a_corner_falls_back_to_the_bisector() {
        let (g, _) = fig_3_7(0.0);
        let (theta, method) = g.optimum(12.0).unwrap();
        assert_eq!(method, Method::Equidistant);
        assert!((theta - 65f64.to_radians()).abs() < 1e-12);
        assert!(g.optimum(0.0).is_none());
    }

    struct E2Stats {
        max_error_rad: f64,
        no_solution: usize,
        wrong_by_1deg: usize,
    }

    fn error_vs_numeric(
        configs: &[(OpeningGeometry, f64, f64)],
        theta: impl Fn(&OpeningGeometry, f64) -> Option<f64>,
    ) -> E2Stats {
        let mut s = E2Stats {
            max_error_rad: 0.0,
            no_solution: 0,
            wrong_by_1deg: 0,
        };
        for (g, r, numeric) in configs {
            match theta(g, *r) {
                Some(t) => {
                    let e = angle_between(*numeric, t).abs();
                    s.max_error_rad = s.max_error_rad.max(e);
                    if e > 1f64.to_radians() {
                        s.wrong_by_1deg += 1;
                    }
                }
                None => s.no_solution += 1,
            }
        }
        s
    }

    /// Erratum E2: which of eq 3.31 / eq 3.34 gives the maximum of J2? 10 000 random openings
    /// with r < min(R1, R2), each compared with the numerical arg max of the gain.
    #[test]
    fn e2_closed_form_matches_numeric_maximum() {
        let mut rng = ChaCha8Rng::seed_from_u64(2005);
        let mut configs = Vec::new();
        while configs.len() < 10_000 {
            let gamma2 = rng.random_range(-PI..PI);
            let width = rng.random_range(0.01..PI - 0.01);
            let r1 = rng.random_range(0.5..30.0);
            let r2 = rng.random_range(0.5..30.0);
            let r = rng.random_range(0.01..0.99) * f64::min(r1, r2);
            let g = OpeningGeometry::from_bearings(gamma2 + width, gamma2, r1, r2);
            let m = g.numeric_optimum(r).unwrap();
            configs.push((g, r, m.arg_rad));
        }
        let best_root = |def| {
            move |g: &OpeningGeometry, r| {
                let [a, b] = g.closed_form_roots(r, def)?;
                Some(if g.gain_rad(a, r) >= g.gain_rad(b, r) {
                    a
                } else {
                    b
                })
            }
        };
        let eq31 = error_vs_numeric(&configs, best_root(PqDefinition::Eq3_31));
        let eq34 = error_vs_numeric(&configs, best_root(PqDefinition::Eq3_34));
        let printed31 = error_vs_numeric(&configs, |g, r| {
            g.closed_form_as_printed(r, PqDefinition::Eq3_31)
        });
        let printed34 = error_vs_numeric(&configs, |g, r| {
            g.closed_form_as_printed(r, PqDefinition::Eq3_34)
        });
        let used = error_vs_numeric(&configs, |g, r| g.optimum(r).map(|(t, _)| t));
        for (name, s) in [
            ("eq 3.31, better root", &eq31),
            ("eq 3.34, better root", &eq34),
            ("eq 3.31, printed sign", &printed31),
            ("eq 3.34, printed sign", &printed34),
            ("optimum() as used", &used),
        ] {
            println!(
                "E2 {name:24}: max |θ − θ_numeric| = {:.3e} rad ({:.4}°), > 1° in {} of {}, no solution in {}",
                s.max_error_rad,
                s.max_error_rad.to_degrees(),
                s.wrong_by_1deg,
                configs.len(),
                s.no_solution
            );
        }
        // The printed sign of eq 3.32 against the sign of R1 − R2 (the §3.6.4 instability).
        let printed_wrong = |closer_first: bool| {
            configs
                .iter()
                .filter(|(g, _, _)| (g.range1_m < g.range2_m) == closer_first)
                .filter(|(g, r, numeric)| {
                    g.closed_form_as_printed(*r, PqDefinition::Eq3_31)
                        .is_none_or(|t| angle_between(*numeric, t).abs() > 1e-6)
                })
                .count()
        };
        let wrong_r1_closer = printed_wrong(true);
        let wrong_r1_farther = printed_wrong(false);
        println!(
            "E2 eq 3.31, printed sign: wrong in {wrong_r1_closer} configurations with R1 < R2 and {wrong_r1_farther} with R1 > R2"
        );
        assert_eq!(eq31.no_solution, 0);
        assert!(
            eq31.max_error_rad < 1e-6,
            "eq 3.31 max error {}",
            eq31.max_error_rad
        );
        assert!(
            used.max_error_rad < 1e-6,
            "optimum max error {}",
            used.max_error_rad
        );
        assert!(
            eq34.wrong_by_1deg + eq34.no_solution > configs.len() / 2,
            "eq 3.34 should be wrong: {} wrong, {} unsolved",
            eq34.wrong_by_1deg,
            eq34.no_solution
        );
    }

    proptest! {
        /// No input gives NaN or an infinite direction or utility.
        #[test]
        fn never_nan(
            px in -1e3f64..1e3, py in -1e3f64..1e3,
            ax in -1e3f64..1e3, ay in -1e3f64..1e3,
            bx in -1e3f64..1e3, by in -1e3f64..1e3,
            r in prop_oneof![Just(0.0), Just(1e-12), 0.0f64..1e4, Just(f64::INFINITY), Just(-1.0)],
            same in 0u8..4,
        ) {
            let robot = Vec2::new(px, py);
            let a = Vec2::new(ax, ay);
            let b = match same { 0 => a, 1 => robot, 2 => 2.0 * robot - a, _ => Vec2::new(bx, by) };
            if let Some(v) = opening_viewpoint(robot, &Opening { a, b }, r) {
                prop_assert!(v.direction_rad.is_finite());
                prop_assert!(v.utility.is_finite());
                prop_assert!(v.target.is_finite());
            }
        }

        /// Wherever it is used, the optimum is the numeric maximum.
        #[test]
        fn optimum_is_the_maximum(
            gamma2 in -PI..PI, width in 0.0f64..PI, r1 in 0.1f64..50.0, r2 in 0.1f64..50.0,
            frac in 0.0f64..0.999,
        ) {
            let g = OpeningGeometry::from_bearings(gamma2 + width, gamma2, r1, r2);
            let r = frac * r1.min(r2);
            prop_assume!(r > 1e-6);
            let (theta, _) = g.optimum(r).unwrap();
            let m = g.numeric_optimum(r).unwrap();
            prop_assert!(g.gain_rad(theta, r) >= m.value - 1e-9);
        }
    }
}
