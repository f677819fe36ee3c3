//! Calibration of `Ku·f` and `U0` from a known chart (thesis §2.4.1, eq 2.7).
//!
//! Each match of a known chart point `(X, Y)` to its detected pixel `X'`, seen from a known
//! camera pose, gives one row of the linear system of eq 2.7:
//!
//! ```text
//! [1  A_i] [U0*, K*]ᵀ = X'_i,    A_i = A1_i / A2_i   (eq 2.6)
//! ```
//!
//! Least squares over all rows is ruined by a few wrong matches (the thesis' "outliers": a wrong
//! chart square, a tape-measure slip). As in §2.4.1 we solve the system exactly for every pair of
//! matches, normalise the `(U0*, K*)` solutions to the same range (÷ image width, so the same
//! bandwidth serves both), and take their robust mean by mean shift ([`super::mean_shift`]).
//! A final least-squares fit over the matches that agree with the robust estimate (residual
//! below `inlier_px`) polishes it; this last step is ours (the thesis stops at the mean shift) —
//! it uses every inlier row rather than the noisier pairwise solutions.

use super::camera::{CameraIntrinsics, camera_rows};
use super::mean_shift::robust_mode;
use crate::geometry::{Pose, Vec2};
use serde::{Deserialize, Serialize};

/// One chart observation: a known world point, the pose it was seen from, and its pixel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChartMatch {
    /// The camera pose in the world (chart frame) when the image was taken.
    pub camera_in_world: Pose,
    /// The chart feature's known position, metres.
    pub point_in_world: Vec2,
    /// The detected pixel coordinate along the scan line.
    pub pixel_x: f64,
}

/// Settings for [`calibrate`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CalibrationConfig {
    /// Image width used to normalise both parameters to one range, pixels.
    pub width_px: usize,
    /// Mean-shift bandwidth in normalised units (fraction of the width). Default 0.01.
    pub bandwidth: f64,
    /// Pairs whose `A_i` differ by less than this are skipped (ill-conditioned). Default 0.05.
    pub min_pair_spread: f64,
    /// A match is an inlier of the robust estimate when its residual is below this, pixels.
    pub inlier_px: f64,
}

impl Default for CalibrationConfig {
    fn default() -> Self {
        Self {
            width_px: 320,
            bandwidth: 0.01,
            min_pair_spread: 0.05,
            inlier_px: 3.0,
        }
    }
}

/// The estimated intrinsics and how they were found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    /// `Ku·f`, pixels.
    pub ku_f_px: f64,
    /// `U0`, pixels.
    pub u0_px: f64,
    /// Pairwise solutions inside the winning mean-shift window.
    pub support: usize,
    /// Matches within `inlier_px` of the final model.
    pub inliers: usize,
    /// RMS residual of the inliers, pixels.
    pub rms_residual_px: f64,
}

impl Calibration {
    /// The intrinsics for an image `width_px` wide.
    pub fn intrinsics(&self, width_px: usize) -> CameraIntrinsics {
        CameraIntrinsics {
            ku_f_px: self.ku_f_px,
            u0_px: self.u0_px,
            width_px,
        }
    }
}

/// Why a calibration failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibrationError {
    /// Fewer than two usable matches.
    #[error("calibration needs at least two chart matches in front of the camera, got {0}")]
    TooFewMatches(usize),
    /// No pair of matches was well enough conditioned.
    #[error("no pair of chart matches is spread enough across the image to solve eq 2.7")]
    Degenerate,
}

/// `A_i = A1_i / A2_i` (eq 2.6) for a match, or `None` behind the camera.
fn ratio(m: &ChartMatch) -> Option<f64> {
    let (a1, a2) = camera_rows(&m.camera_in_world, m.point_in_world);
    (a2 > 1e-9 && m.pixel_x.is_finite()).then(|| a1 / a2)
}

/// Least squares `X' = U0 + K·A` over `(A, X')` rows; `None` when degenerate.
fn least_squares(rows: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = rows.len() as f64;
    let (sa, sx) = rows.iter().fold((0.0, 0.0), |(a, x), r| (a + r.0, x + r.1));
    let (ma, mx) = (sa / n, sx / n);
    let (saa, sax) = rows.iter().fold((0.0, 0.0), |(aa, ax), r| {
        (aa + (r.0 - ma).powi(2), ax + (r.0 - ma) * (r.1 - mx))
    });
    if saa <= 1e-12 {
        return None;
    }
    let k = sax / saa;
    Some((mx - k * ma, k))
}

/// Estimates `Ku·f` and `U0` from chart matches (eq 2.7 + mean shift, see the module doc).
pub fn calibrate(
    matches: &[ChartMatch],
    config: &CalibrationConfig,
) -> Result<Calibration, CalibrationError> {
    let rows: Vec<(f64, f64)> = matches
        .iter()
        .filter_map(|m| ratio(m).map(|a| (a, m.pixel_x)))
        .collect();
    if rows.len() < 2 {
        return Err(CalibrationError::TooFewMatches(rows.len()));
    }
    let scale = config.width_px.max(1) as f64;
    let mut solutions: Vec<[f64; 2]> = Vec::new();
    for i in 0..rows.len() {
        for j in (i + 1)..rows.len() {
            let (ai, xi) = rows[i];
            let (aj, xj) = rows[j];
            if (ai - aj).abs() < config.min_pair_spread {
                continue;
            }
            // The 2×2 system of eq 2.7 for rows i and j, solved exactly.
            let k = (xi - xj) / (ai - aj);
            let u0 = xi - k * ai;
            solutions.push([u0 / scale, k / scale]);
        }
    }
    let mode =
        robust_mode(&solutions, config.bandwidth, 400).ok_or(CalibrationError::Degenerate)?;
    let (mut u0, mut k) = (mode.mean[0] * scale, mode.mean[1] * scale);
    // Polish on the inliers (twice: the inlier set can change once).
    let mut inliers: Vec<(f64, f64)> = Vec::new();
    for _ in 0..2 {
        inliers = rows
            .iter()
            .copied()
            .filter(|(a, x)| (u0 + k * a - x).abs() <= config.inlier_px)
            .collect();
        if inliers.len() >= 2
            && let Some((u, kk)) = least_squares(&inliers)
        {
            u0 = u;
            k = kk;
        }
    }
    let rms = if inliers.is_empty() {
        0.0
    } else {
        (inliers
            .iter()
            .map(|(a, x)| (u0 + k * a - x).powi(2))
            .sum::<f64>()
            / inliers.len() as f64)
            .sqrt()
    };
    Ok(Calibration {
        ku_f_px: k,
        u0_px: u0,
        support: mode.support,
        inliers: inliers.len(),
        rms_residual_px: rms,
    })
}

/// A synthetic dual-plane chart observation set: `count` chart points on two planes in front of
/// the camera, seen from a few poses, with Gaussian pixel noise of `noise_px` and a fraction
/// `outlier_fraction` of matches replaced by wrong pixels (uniform across the image). For tests
/// and for `vantage calibrate --synthesize`.
pub fn synthetic_chart<R: rand::Rng>(
    intrinsics: &CameraIntrinsics,
    count: usize,
    noise_px: f64,
    outlier_fraction: f64,
    rng: &mut R,
) -> Vec<ChartMatch> {
    use rand_distr::{Distribution, Normal};
    let noise = Normal::new(0.0, noise_px.max(0.0)).ok();
    let poses = [
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(0.0, 0.3, -0.1),
        Pose::new(-0.4, -0.2, 0.15),
    ];
    let half = intrinsics.half_fov_rad(8) * 0.95;
    let mut out = Vec::with_capacity(count);
    for i in 0..count {
        let pose = poses[i % poses.len()];
        // Two chart planes at 1.5 m and 2.5 m depth, points spread across the field of view.
        let depth = if i % 2 == 0 { 1.5 } else { 2.5 };
        let bearing = rng.random_range(-half..half);
        let point = pose.transform_point(Vec2::new(depth, depth * bearing.tan()));
        let mut pixel =
            super::camera::project(intrinsics, &pose, point, 0.01).unwrap_or(intrinsics.u0_px);
        if rng.random_bool(outlier_fraction.clamp(0.0, 1.0)) {
            pixel = rng.random_range(8.0..(intrinsics.width_px as f64 - 8.0));
        } else {
            pixel += noise.map_or(0.0, |n| n.sample(rng));
        }
        out.push(ChartMatch {
            camera_in_world: pose,
            point_in_world: point,
            pixel_x: pixel,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn recovers_intrinsics_within_one_percent_with_twenty_percent_outliers() {
        let truth = CameraIntrinsics {
            ku_f_px: 290.0,
            u0_px: 152.0,
            width_px: 320,
        };
        for seed in 0..5 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let matches = synthetic_chart(&truth, 60, 0.5, 0.2, &mut rng);
            let cal = calibrate(&matches, &CalibrationConfig::default()).unwrap();
            let ek = (cal.ku_f_px - truth.ku_f_px).abs() / truth.ku_f_px;
            let eu = (cal.u0_px - truth.u0_px).abs() / truth.u0_px;
            assert!(ek < 0.01 && eu < 0.01, "seed {seed}: {cal:?}");
        }
    }

    #[test]
    fn plain_least_squares_is_ruined_by_the_same_outliers() {
        // Pins why the robust mean is needed: with the outliers in, least squares is off.
        let truth = CameraIntrinsics::default();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let matches = synthetic_chart(&truth, 60, 0.5, 0.2, &mut rng);
        let rows: Vec<(f64, f64)> = matches
            .iter()
            .filter_map(|m| ratio(m).map(|a| (a, m.pixel_x)))
            .collect();
        let (_, k) = least_squares(&rows).unwrap();
        assert!((k - truth.ku_f_px).abs() / truth.ku_f_px > 0.01);
    }

    #[test]
    fn too_few_matches_is_an_error() {
        assert_eq!(
            calibrate(&[], &CalibrationConfig::default()),
            Err(CalibrationError::TooFewMatches(0))
        );
    }
}
