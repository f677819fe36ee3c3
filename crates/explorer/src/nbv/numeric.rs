//! Robust 1-D maximisation of a periodic function of the direction θ.
//!
//! The utilities of Chapter 3 are smooth and 2π-periodic in θ but can be sharply peaked (a
//! corner almost within reach, §3.5) and, for several openings (eq 3.33), have several local
//! maxima. The method is the plainest one that is hard to fool:
//!
//! 1. sample `f` at `samples` equally spaced directions (non-finite values count as −∞);
//! 2. around **every** sample that is a local maximum of the samples, run Brent's method
//!    (golden section with parabolic steps) on the bracket formed by its two neighbours;
//! 3. keep the best refined point; ties go to the smallest direction (deterministic).
//!
//! A peak narrower than the sample spacing can still be missed; [`DEFAULT_SAMPLES`] (256, a
//! spacing of 1.4°) caught every peak in the property tests (corners at `r ≤ 0.99 R`, openings at
//! `r ≤ 0.999 min R`); callers with sharper peaks can pass more samples.

use std::f64::consts::TAU;

/// Default number of grid samples on the circle.
pub const DEFAULT_SAMPLES: usize = 256;

/// Grid samples for a sum of terms when each term's own optimum is passed as a seed
/// ([`maximise_periodic_seeded`]): the seeds catch the sharp peaks, the grid the rest.
pub const SEEDED_SAMPLES: usize = 128;

/// Default refinement tolerance on θ, radians.
pub const DEFAULT_TOLERANCE_RAD: f64 = 1e-9;

/// The result of a maximisation: the maximising direction (radians, in [0, 2π)) and the value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Maximum {
    /// Arg max, radians, in [0, 2π).
    pub arg_rad: f64,
    /// The function's value there.
    pub value: f64,
}

fn finite_or_neg_inf(v: f64) -> f64 {
    if v.is_finite() { v } else { f64::NEG_INFINITY }
}

/// Maximises a 2π-periodic function over θ with the default grid and tolerance.
pub fn maximise_periodic(f: impl Fn(f64) -> f64) -> Option<Maximum> {
    maximise_periodic_with(f, DEFAULT_SAMPLES, DEFAULT_TOLERANCE_RAD)
}

/// Maximises a 2π-periodic function over θ: grid of `samples` points, then Brent
/// refinement of every local maximum of the grid to `tolerance_rad`.
///
/// Returns `None` when `f` is not finite anywhere on the grid. `samples` is raised to at least 8.
pub fn maximise_periodic_with(
    f: impl Fn(f64) -> f64,
    samples: usize,
    tolerance_rad: f64,
) -> Option<Maximum> {
    maximise_periodic_seeded(f, samples, tolerance_rad, &[])
}

/// [`maximise_periodic_with`], plus a refinement started at each of `seeds_rad` (directions
/// where a maximum is expected, e.g. each term's own optimum in a sum), bracketed by one grid
/// step either side. Seeds let a coarser grid find peaks narrower than its spacing.
pub fn maximise_periodic_seeded(
    f: impl Fn(f64) -> f64,
    samples: usize,
    tolerance_rad: f64,
    seeds_rad: &[f64],
) -> Option<Maximum> {
    let n = samples.max(8);
    let step = TAU / n as f64;
    let values: Vec<f64> = (0..n)
        .map(|i| finite_or_neg_inf(f(i as f64 * step)))
        .collect();
    let tol = if tolerance_rad.is_finite() && tolerance_rad > 0.0 {
        tolerance_rad
    } else {
        DEFAULT_TOLERANCE_RAD
    };
    let mut best: Option<Maximum> = None;
    for i in 0..n {
        let v = values[i];
        if v == f64::NEG_INFINITY {
            continue;
        }
        let prev = values[(i + n - 1) % n];
        let next = values[(i + 1) % n];
        // Every sample at least as high as both neighbours is refined (a plateau refines
        // several; only the cost grows).
        if v < prev || v < next {
            continue;
        }
        let centre = i as f64 * step;
        let refined = brent_maximum(&f, centre - step, centre + step, centre, v, tol);
        if best.is_none_or(|b| refined.value > b.value) {
            best = Some(refined);
        }
    }
    for &seed in seeds_rad.iter().filter(|s| s.is_finite()) {
        let v = finite_or_neg_inf(f(seed));
        if v == f64::NEG_INFINITY {
            continue;
        }
        let refined = brent_maximum(&f, seed - step, seed + step, seed, v, tol);
        if best.is_none_or(|b| refined.value > b.value) {
            best = Some(refined);
        }
    }
    best.map(|m| Maximum {
        arg_rad: m.arg_rad.rem_euclid(TAU),
        value: m.value,
    })
}

/// Brent's method (golden section with parabolic steps; Brent 1973, "Algorithms for
/// Minimization without Derivatives", ch. 5) for a maximum of `f` in `[lo, hi]`, started from
/// the known good point `(x0, f0)` inside the bracket. The returned point is never worse than
/// `x0`, so a bracket that is not unimodal cannot make the answer worse than the grid's.
#[allow(
    clippy::float_cmp,
    reason = "Brent's bookkeeping asks whether two iterates are the very same point"
)]
fn brent_maximum(
    f: &impl Fn(f64) -> f64,
    lo: f64,
    hi: f64,
    x0: f64,
    f0: f64,
    tolerance_rad: f64,
) -> Maximum {
    // Minimise g = −f; non-finite values of f count as −∞ (g = +∞).
    let g = |x: f64| -finite_or_neg_inf(f(x));
    const GOLDEN: f64 = 0.381_966_011_250_105_1;
    let (mut a, mut b) = (lo, hi);
    let (mut x, mut w, mut v) = (x0, x0, x0);
    let (mut gx, mut gw, mut gv) = (-f0, -f0, -f0);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    let tol = tolerance_rad;
    // At most 100 iterations; typically about 10 for a smooth peak.
    for _ in 0..100 {
        let xm = 0.5 * (a + b);
        if (x - xm).abs() <= 2.0 * tol - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            let r = (x - w) * (gx - gv);
            let mut q = (x - v) * (gx - gw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_prev = e;
            e = d;
            let acceptable = p.is_finite()
                && q.is_finite()
                && p.abs() < (0.5 * q * e_prev).abs()
                && p > q * (a - x)
                && p < q * (b - x);
            if acceptable {
                d = p / q;
                let u = x + d;
                if u - a < 2.0 * tol || b - u < 2.0 * tol {
                    d = tol.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else {
            x + tol.copysign(d)
        };
        let gu = g(u);
        if gu <= gx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, gv, w, gw, x, gx) = (w, gw, x, gx, u, gu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if gu <= gw || w == x {
                (v, gv, w, gw) = (w, gw, u, gu);
            } else if gu <= gv || v == x || v == w {
                (v, gv) = (u, gu);
            }
        }
    }
    Maximum {
        arg_rad: x,
        value: -gx,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_cosine_peak() {
        let m = maximise_periodic(|t| (t - 1.234).cos()).unwrap();
        assert!((m.arg_rad - 1.234).abs() < 1e-7, "{m:?}");
        assert!((m.value - 1.0).abs() < 1e-12);
    }

    #[test]
    fn finds_global_of_two_peaks() {
        // Two bumps: the one at 4 rad is higher.
        let f =
            |t: f64| (-(t - 1.0).powi(2) * 50.0).exp() + 1.5 * (-(t - 4.0).powi(2) * 50.0).exp();
        let m = maximise_periodic(f).unwrap();
        assert!((m.arg_rad - 4.0).abs() < 1e-6, "{m:?}");
    }

    #[test]
    fn wraps_peak_at_zero() {
        let m = maximise_periodic(|t| (t + 0.001).cos()).unwrap();
        assert!((m.arg_rad - (TAU - 0.001)).abs() < 1e-7, "{m:?}");
    }

    #[test]
    fn nowhere_finite_is_none() {
        assert!(maximise_periodic(|_| f64::NAN).is_none());
    }

    #[test]
    fn constant_function_has_a_maximum() {
        let m = maximise_periodic(|_| 2.0).unwrap();
        assert!((m.value - 2.0).abs() < 1e-15);
    }

    #[test]
    fn a_seed_finds_a_peak_between_grid_samples() {
        // A broad hump at 0 and a peak 0.002 rad wide at 1, between two samples of a 16-point grid.
        let f = |t: f64| 0.1 * t.cos() + (-((t - 1.0) / 0.002).powi(2)).exp();
        let without = maximise_periodic_with(f, 16, 1e-9).unwrap();
        let with = maximise_periodic_seeded(f, 16, 1e-9, &[1.0005]).unwrap();
        assert!(without.value < 0.5);
        assert!(
            (with.arg_rad - 1.0).abs() < 1e-5 && with.value > 1.0,
            "{with:?}"
        );
    }

    #[test]
    fn skips_nan_samples() {
        let m = maximise_periodic(|t| {
            if t < 1.0 {
                f64::NAN
            } else {
                -(t - 2.0).powi(2)
            }
        })
        .unwrap();
        assert!((m.arg_rad - 2.0).abs() < 1e-6);
    }
}

#[cfg(test)]
mod evaluation_count {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn refinement_is_cheap() {
        let g = crate::nbv::opening::OpeningGeometry::from_bearings(1.4, 0.87, 10.0, 15.0);
        let n = Cell::new(0usize);
        let m = maximise_periodic(|t| {
            n.set(n.get() + 1);
            g.gain_rad(t, 3.0)
        })
        .unwrap();
        println!(
            "evaluations: {} (grid {DEFAULT_SAMPLES}), arg {}",
            n.get(),
            m.arg_rad
        );
        assert!(n.get() < DEFAULT_SAMPLES + 60);
    }
}
