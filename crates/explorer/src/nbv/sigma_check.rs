//! Checks of the linearised σθ of [`super::error_analysis`] (thesis §3.6): the same variance by
//! central differences of any planner (eq 3.41's sum of squared sensitivities, for the N-corner
//! planner whose optimum has no closed form to differentiate), and by Monte Carlo.
//!
//! The Monte Carlo check [`monte_carlo_sigma_theta`] perturbs pose and corners, re-plans with
//! [`opening_viewpoint`] (whatever rule it picks), and takes the standard deviation of the
//! executed direction.

use super::error_analysis::{CornerErrors, PoseErrors};
use super::{Opening, opening_viewpoint};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};
use vantage_geometry::{Vec2, angle_between};

/// Linearised σθ of any planner by central differences, radians: for the N-corner case, whose
/// optimum has no closed form to differentiate.
///
/// `plan(robot, corners)` returns the planned world direction. Each coordinate of the robot and
/// of every corner is moved by ±`step_m` (a pose error of a few centimetres is the scale of
/// interest; 1 mm works well), and the variances combine as in eq 3.41, plus `σh²`.
/// `corner_errors[i]` belongs to `corners[i]` (missing entries count as zero). `None` if any
/// plan fails.
pub fn finite_difference_sigma_theta(
    plan: impl Fn(Vec2, &[Vec2]) -> Option<f64>,
    robot: Vec2,
    corners: &[Vec2],
    pose: &PoseErrors,
    corner_errors: &[CornerErrors],
    step_m: f64,
) -> Option<f64> {
    if !(step_m.is_finite() && step_m > 0.0) {
        return None;
    }
    let derivative = |moved: &dyn Fn(f64) -> (Vec2, Vec<Vec2>)| -> Option<f64> {
        let (rp, cp) = moved(step_m);
        let (rm, cm) = moved(-step_m);
        let plus = plan(rp, &cp)?;
        let minus = plan(rm, &cm)?;
        Some(angle_between(minus, plus) / (2.0 * step_m))
    };
    let mut var = pose.sigma_heading_rad.powi(2);
    for (axis, sigma) in [(Vec2::X, pose.sigma_x_m), (Vec2::Y, pose.sigma_y_m)] {
        if sigma > 0.0 {
            let d = derivative(&|h| (robot + axis * h, corners.to_vec()))?;
            var += sigma * sigma * d * d;
        }
    }
    for (i, e) in corner_errors.iter().enumerate().take(corners.len()) {
        for (axis, sigma) in [(Vec2::X, e.sigma_x_m), (Vec2::Y, e.sigma_y_m)] {
            if sigma > 0.0 {
                let d = derivative(&|h| {
                    let mut c = corners.to_vec();
                    c[i] += axis * h;
                    (robot, c)
                })?;
                var += sigma * sigma * d * d;
            }
        }
    }
    let sigma = var.sqrt();
    sigma.is_finite().then_some(sigma)
}

/// The outcome of a Monte Carlo estimate of σθ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloSigma {
    /// Sample standard deviation of the executed direction, radians.
    pub sigma_rad: f64,
    /// Mean of `θ_sample − θ_noise_free`, radians (the bias a non-linearity causes).
    pub mean_offset_rad: f64,
    /// Samples used.
    pub samples: usize,
    /// Samples for which no viewpoint existed (e.g. a perturbed corner on the robot); skipped.
    pub failures: usize,
}

/// Monte Carlo σθ: `samples` draws of pose and corner errors (Gaussian, seeded ChaCha8), each
/// re-planned with [`opening_viewpoint`]; the executed direction is the planned world direction
/// minus the heading error. `None` if the noise-free plan does not exist or every draw failed.
pub fn monte_carlo_sigma_theta(
    robot: Vec2,
    opening: &Opening,
    r_m: f64,
    pose: &PoseErrors,
    corners: &[CornerErrors; 2],
    samples: usize,
    seed: u64,
) -> Option<MonteCarloSigma> {
    let nominal = opening_viewpoint(robot, opening, r_m)?.direction_rad;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut normal = move || -> f64 { rng.sample(StandardNormal) };
    let (mut sum, mut sum2, mut used, mut failures) = (0.0, 0.0, 0usize, 0usize);
    for _ in 0..samples {
        let robot_est = robot + Vec2::new(pose.sigma_x_m * normal(), pose.sigma_y_m * normal());
        let heading_error = pose.sigma_heading_rad * normal();
        let a = opening.a
            + Vec2::new(
                corners[0].sigma_x_m * normal(),
                corners[0].sigma_y_m * normal(),
            );
        let b = opening.b
            + Vec2::new(
                corners[1].sigma_x_m * normal(),
                corners[1].sigma_y_m * normal(),
            );
        match opening_viewpoint(robot_est, &Opening { a, b }, r_m) {
            Some(v) => {
                let dev = angle_between(nominal, v.direction_rad - heading_error);
                sum += dev;
                sum2 += dev * dev;
                used += 1;
            }
            None => failures += 1,
        }
    }
    if used < 2 {
        return None;
    }
    let n = used as f64;
    let mean = sum / n;
    let var = ((sum2 - n * mean * mean) / (n - 1.0)).max(0.0);
    Some(MonteCarloSigma {
        sigma_rad: var.sqrt(),
        mean_offset_rad: mean,
        samples: used,
        failures,
    })
}
