//! The N-corner case (thesis §3.4): several openings and single corners at once.
//!
//! With `N/2` openings in view the utility is the sum (eq 3.33)
//!
//! ```text
//!     JN = Σ tan(ψ2i−1 − ψ2i),
//! ```
//!
//! and, as in §3.5.3 (moves 13–14 "use the second and third corners with views around both
//! corners") and Fig 3.11 (the summed curve of two corners), single corners add their own
//! `J1 = tan(s·ψ)`. The sum has no closed-form maximum and may have several local maxima (Figs
//! 3.17–3.19), so it is maximised numerically ([`numeric`](super::numeric)): a 128-point grid
//! plus a refinement from each term's own optimum (which catches a term's sharp peak when `r` is
//! close to a corner's range, and halves the grid cost). Each term is
//! saturated ([`saturated_tan`]) so a corner almost within reach cannot make
//! the sum infinite. A saturated term is a plateau with kinks at its edges; where two such kinks
//! fall within one grid step (3°) the maximiser may return either — both are views at the
//! saturation, i.e. well past what the utility can rank.

use super::numeric::{DEFAULT_TOLERANCE_RAD, SEEDED_SAMPLES, maximise_periodic_seeded};
use super::one_corner::CornerGeometry;
use super::opening::OpeningGeometry;
use super::{
    Corner, MAX_GAIN_RAD, Method, Opening, Viewpoint, corner_angle_psi_unit as psi,
    corner_tan_psi_unit as tan_psi, corner_viewpoint, opening_viewpoint, saturated_tan, valid_move,
};
use std::f64::consts::TAU;
use vantage_geometry::Vec2;

/// One term of the summed utility: a single corner (with its wall side) or an opening.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViewTarget {
    /// A single corner; its `wall` must be set.
    Corner(Corner),
    /// An opening between two corners.
    Opening(Opening),
}

/// One prepared term. The corners' unit bearings are computed once, so evaluating the sum at a
/// direction costs one `sin_cos` for the direction plus one `atan2` per corner (the grid of the
/// numerical maximiser evaluates it hundreds of times).
enum Term {
    Corner {
        unit: Vec2,
        range_m: f64,
        sign: f64,
    },
    Opening {
        unit1: Vec2,
        range1_m: f64,
        unit2: Vec2,
        range2_m: f64,
    },
}

impl Term {
    /// The saturated utility of the term. Fast path: eq 3.3 and `tan(ψ1 − ψ2) = (t1 − t2)/(1 +
    /// t1 t2)` in plain arithmetic, used when every angle is inside (−π/2, π/2) and below the
    /// saturation, where it equals the slow path up to rounding; otherwise `atan2` and
    /// [`saturated_tan`] (the definition).
    fn utility(&self, direction: Vec2, r_m: f64) -> f64 {
        let limit = MAX_GAIN_RAD.tan();
        match *self {
            Term::Corner {
                unit,
                range_m,
                sign,
            } => match tan_psi(direction, unit, range_m, r_m) {
                Some(t) if t.abs() < limit => sign * t,
                _ => saturated_tan(sign * psi(direction, unit, range_m, r_m)),
            },
            Term::Opening {
                unit1,
                range1_m,
                unit2,
                range2_m,
            } => {
                let fast = match (
                    tan_psi(direction, unit1, range1_m, r_m),
                    tan_psi(direction, unit2, range2_m, r_m),
                ) {
                    (Some(t1), Some(t2)) => {
                        let (num, den) = (t1 - t2, 1.0 + t1 * t2);
                        (den > 0.0 && num.abs() < limit * den).then(|| num / den)
                    }
                    _ => None,
                };
                fast.unwrap_or_else(|| {
                    saturated_tan(
                        psi(direction, unit1, range1_m, r_m) - psi(direction, unit2, range2_m, r_m),
                    )
                })
            }
        }
    }

    /// The definition, always through `atan2` (for the test of the fast path).
    #[cfg(test)]
    fn utility_slow(&self, direction: Vec2, r_m: f64) -> f64 {
        match *self {
            Term::Corner {
                unit,
                range_m,
                sign,
            } => saturated_tan(sign * psi(direction, unit, range_m, r_m)),
            Term::Opening {
                unit1,
                range1_m,
                unit2,
                range2_m,
            } => saturated_tan(
                psi(direction, unit1, range1_m, r_m) - psi(direction, unit2, range2_m, r_m),
            ),
        }
    }
}

fn sum(terms: &[Term], theta_rad: f64, r_m: f64) -> f64 {
    let direction = Vec2::from_angle(theta_rad);
    terms.iter().map(|t| t.utility(direction, r_m)).sum()
}

/// Each target's own optimum (eq 3.1, eq 3.32 or its fallbacks): where the sum's maxima start.
fn seeds(robot: Vec2, targets: &[ViewTarget], r_m: f64) -> Vec<f64> {
    targets
        .iter()
        .filter_map(|t| match t {
            ViewTarget::Corner(c) => corner_viewpoint(robot, c, r_m),
            ViewTarget::Opening(o) => opening_viewpoint(robot, o, r_m),
        })
        .map(|v| v.direction_rad)
        .collect()
}

fn terms(robot: Vec2, targets: &[ViewTarget]) -> Option<Vec<Term>> {
    targets
        .iter()
        .map(|t| match t {
            ViewTarget::Corner(c) => CornerGeometry::new(robot, c).map(|g| Term::Corner {
                unit: Vec2::from_angle(g.gamma_rad),
                range_m: g.range_m,
                sign: g.sign,
            }),
            ViewTarget::Opening(o) => OpeningGeometry::new(robot, o).map(|g| Term::Opening {
                unit1: Vec2::from_angle(g.gamma1_rad),
                range1_m: g.range1_m,
                unit2: Vec2::from_angle(g.gamma2_rad),
                range2_m: g.range2_m,
            }),
        })
        .collect()
}

/// The summed utility `JN(θ)` of eq 3.33 for a move of `r_m` in world direction `theta_rad`, or
/// `None` if a target is unusable (a corner without wall side or on the robot).
pub fn summed_utility(
    robot: Vec2,
    targets: &[ViewTarget],
    theta_rad: f64,
    r_m: f64,
) -> Option<f64> {
    let terms = terms(robot, targets)?;
    Some(sum(&terms, theta_rad, r_m))
}

/// The next-best viewpoint maximising the summed utility of eq 3.33 over all `targets`,
/// numerically ([`Method::Numeric`]).
///
/// `None` for no targets, `r_m ≤ 0` or not finite, a non-finite robot, or an unusable target
/// (a single corner without a wall side, or any corner on the robot). With one target it
/// agrees with [`corner_viewpoint`] /
/// [`opening_viewpoint`] to the numeric tolerance.
pub fn targets_viewpoint(robot: Vec2, targets: &[ViewTarget], r_m: f64) -> Option<Viewpoint> {
    if targets.is_empty() || !valid_move(r_m) || !robot.is_finite() {
        return None;
    }
    let terms = terms(robot, targets)?;
    let seeds = seeds(robot, targets, r_m);
    let m = maximise_periodic_seeded(
        |t| sum(&terms, t, r_m),
        SEEDED_SAMPLES,
        DEFAULT_TOLERANCE_RAD,
        &seeds,
    )?;
    Some(Viewpoint::new(
        robot,
        m.arg_rad,
        r_m,
        m.value,
        Method::Numeric,
    ))
}

/// The next-best viewpoint through several openings at once (eq 3.33). See
/// [`targets_viewpoint`].
pub fn openings_viewpoint(robot: Vec2, openings: &[Opening], r_m: f64) -> Option<Viewpoint> {
    let targets: Vec<ViewTarget> = openings.iter().copied().map(ViewTarget::Opening).collect();
    targets_viewpoint(robot, &targets, r_m)
}

/// Samples the summed utility at `samples` world directions `θ_k = 2πk/samples`, for plots
/// (Figs 3.7, 3.10, 3.11, 3.17–3.19). Each pair is `(θ_rad, J)`. Empty if a target is unusable or
/// `samples` is 0.
pub fn utility_curve(
    robot: Vec2,
    targets: &[ViewTarget],
    r_m: f64,
    samples: usize,
) -> Vec<(f64, f64)> {
    let Some(terms) = terms(robot, targets) else {
        return Vec::new();
    };
    (0..samples)
        .map(|k| {
            let theta = TAU * k as f64 / samples as f64;
            (theta, sum(&terms, theta, r_m))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nbv::{WallSide, corner_viewpoint, opening_viewpoint};
    use proptest::prelude::*;
    use vantage_geometry::angle_between;

    #[test]
    fn one_opening_agrees_with_the_closed_form() {
        let robot = Vec2::new(0.5, -1.0);
        let o = Opening {
            a: Vec2::new(-2.0, 6.0),
            b: Vec2::new(3.0, 9.0),
        };
        let n = openings_viewpoint(robot, &[o], 2.0).unwrap();
        let c = opening_viewpoint(robot, &o, 2.0).unwrap();
        assert!(angle_between(n.direction_rad, c.direction_rad).abs() < 1e-6);
        assert!((n.utility - c.utility).abs() < 1e-9);
    }

    #[test]
    fn one_corner_agrees_with_eq_3_1() {
        let robot = Vec2::ZERO;
        let c = Corner {
            position: Vec2::new(4.0, 3.0),
            wall: Some(WallSide::Right),
        };
        let n = targets_viewpoint(robot, &[ViewTarget::Corner(c)], 1.0).unwrap();
        let one = corner_viewpoint(robot, &c, 1.0).unwrap();
        assert!(angle_between(n.direction_rad, one.direction_rad).abs() < 1e-6);
    }

    #[test]
    fn a_wide_near_opening_dominates_the_sum() {
        // Move 12 of Fig 3.16 in spirit: the summed utility follows the dominant opening.
        let robot = Vec2::ZERO;
        let wide = Opening {
            a: Vec2::new(-1.0, 3.0),
            b: Vec2::new(1.5, 3.2),
        };
        let far = Opening {
            a: Vec2::new(-10.0, -5.0),
            b: Vec2::new(-10.0, -5.5),
        };
        let both = openings_viewpoint(robot, &[wide, far], 1.0).unwrap();
        let alone = opening_viewpoint(robot, &wide, 1.0).unwrap();
        assert!(angle_between(both.direction_rad, alone.direction_rad).abs() < 0.2);
    }

    #[test]
    fn unusable_targets_are_none() {
        let no_wall = Corner {
            position: Vec2::new(1.0, 1.0),
            wall: None,
        };
        assert!(targets_viewpoint(Vec2::ZERO, &[ViewTarget::Corner(no_wall)], 1.0).is_none());
        assert!(openings_viewpoint(Vec2::ZERO, &[], 1.0).is_none());
        assert!(utility_curve(Vec2::ZERO, &[ViewTarget::Corner(no_wall)], 1.0, 10).is_empty());
    }

    proptest! {
        /// The arithmetic fast path equals the atan2 definition.
        #[test]
        fn fast_utility_is_the_definition(
            g1 in -4.0f64..4.0, w in 0.0f64..3.1, r1 in 0.1f64..30.0, r2 in 0.1f64..30.0,
            r in 0.0f64..40.0, theta in -4.0f64..4.0, sign in prop_oneof![Just(1.0), Just(-1.0)],
        ) {
            let d = Vec2::from_angle(theta);
            let opening = Term::Opening {
                unit1: Vec2::from_angle(g1 + w),
                range1_m: r1,
                unit2: Vec2::from_angle(g1),
                range2_m: r2,
            };
            let corner = Term::Corner { unit: Vec2::from_angle(g1), range_m: r1, sign };
            for t in [opening, corner] {
                let (fast, slow) = (t.utility(d, r), t.utility_slow(d, r));
                prop_assert!((fast - slow).abs() <= 1e-9 * (1.0 + slow.abs()), "{fast} vs {slow}");
            }
        }

        /// The seeded coarse grid finds the global maximum: never below a dense brute-force scan.
        /// Only where no term saturates: a saturated term is a plateau with kinks at its edges,
        /// and there the maximiser may return the other of two kinked peaks one grid step apart
        /// (both "saturated" views; see the module doc).
        #[test]
        fn matches_dense_scan(
            pts in proptest::collection::vec((-20.0f64..20.0, -20.0f64..20.0), 4..7),
            frac in 0.05f64..0.99,
        ) {
            let robot = Vec2::ZERO;
            let openings: Vec<Opening> = pts
                .chunks_exact(2)
                .map(|c| Opening { a: Vec2::new(c[0].0, c[0].1), b: Vec2::new(c[1].0, c[1].1) })
                .collect();
            let min_range = pts.iter().map(|p| p.0.hypot(p.1)).fold(f64::INFINITY, f64::min);
            prop_assume!(min_range > 0.5);
            let r = frac * min_range;
            let targets: Vec<ViewTarget> = openings.iter().copied().map(ViewTarget::Opening).collect();
            let saturates = targets.iter().any(|t| {
                utility_curve(robot, std::slice::from_ref(t), r, 20_000)
                    .iter()
                    .any(|&(_, j)| j >= 0.999 * MAX_GAIN_RAD.tan())
            });
            prop_assume!(!saturates);
            let v = openings_viewpoint(robot, &openings, r).unwrap();
            let dense = utility_curve(robot, &targets, r, 20_000)
                .into_iter()
                .map(|(_, j)| j)
                .fold(f64::NEG_INFINITY, f64::max);
            prop_assert!(v.utility >= dense - 1e-9, "found {} < dense {}", v.utility, dense);
        }

        #[test]
        fn never_nan(
            pts in proptest::collection::vec((-50.0f64..50.0, -50.0f64..50.0), 2..9),
            r in prop_oneof![Just(0.0), 0.0f64..100.0],
        ) {
            let openings: Vec<Opening> = pts
                .chunks_exact(2)
                .map(|c| Opening { a: Vec2::new(c[0].0, c[0].1), b: Vec2::new(c[1].0, c[1].1) })
                .collect();
            if let Some(v) = openings_viewpoint(Vec2::new(0.3, 0.1), &openings, r) {
                prop_assert!(v.direction_rad.is_finite() && v.utility.is_finite() && v.target.is_finite());
            }
        }
    }
}
