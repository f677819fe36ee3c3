//! World features from accumulator peaks (thesis §2.5.2, eq 2.13, eq 2.16).
//!
//! A peak becomes a world feature only when its confidence `Cf = 1 − S/V²` (eq 2.13) is
//! positive: a corner seen once, or seen rarely for the times its area was in view, stays in the
//! accumulator. A peak that describes a feature already in the map is recognised by the
//! Bhattacharyya distance between the two Gaussians (eq 2.16),
//!
//! ```text
//! DB = ⅛ (μ2 − μ1)ᵀ Σ⁻¹ (μ2 − μ1) + ½ ln( |Σ| / √(|Σ1| |Σ2|) ),   Σ = (Σ1 + Σ2) / 2
//! ```
//!
//! and the two are fused by multiplying the densities:
//! `Σ = (Σ1⁻¹ + Σ2⁻¹)⁻¹`, `μ = Σ (Σ1⁻¹ μ1 + Σ2⁻¹ μ2)`.
//!
//! Erratum: the thesis updates the stored feature when "the maximum Bhattacharyya distance ... is
//! greater than a set threshold"; the Bhattacharyya *distance* is small for alike Gaussians, so
//! we merge into the feature of *smallest* distance when it is *below* the threshold.
//!
//! Fusing a new peak each frame treats successive peaks as independent although the accumulator
//! already holds the earlier evidence, so the fused covariance shrinks faster than the truth; we
//! keep the thesis' product and floor each eigenvalue of the fused covariance at the variance of
//! a uniform cell (`cell²/12`) so it never collapses below the grid's resolution.

use crate::geometry::Vec2;
use crate::linalg::{Covariance, add2, det2, inverse2, quadratic_form2};
use serde::{Deserialize, Serialize};

/// A feature of the vision map (Ch 2): its position, covariance and confidence Cf, which the
/// explorer integrates into its world map like a corner observation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MappedFeature {
    /// Stable identifier (increasing in order of creation).
    pub id: u32,
    /// Estimated position, world frame, metres.
    pub position: Vec2,
    /// Position covariance, m².
    pub covariance: Covariance,
    /// Confidence `Cf = 1 − S/V²` (eq 2.13).
    pub cf: f64,
    /// `V`: votes at the feature's accumulator cell.
    pub votes: u32,
    /// `S`: times the feature's cell was in view of a pair of views.
    pub seen: u32,
    /// The RGB edge gradient the feature shows in images (grey levels), for matching (§2.7).
    pub gradient: [f64; 3],
    /// The accumulator cell the feature was last updated from.
    pub cell: (i32, i32),
}

/// Eq 2.16: the Bhattacharyya distance between two Gaussians; `+∞` when a covariance is not
/// positive definite.
pub fn bhattacharyya_distance(
    mean_a: Vec2,
    cov_a: &Covariance,
    mean_b: Vec2,
    cov_b: &Covariance,
) -> f64 {
    let avg = add2(cov_a, cov_b).map(|r| r.map(|v| v / 2.0));
    let (Some(inv), da, db) = (inverse2(&avg), det2(cov_a), det2(cov_b)) else {
        return f64::INFINITY;
    };
    if !(da > 0.0 && db > 0.0) {
        return f64::INFINITY;
    }
    let d = mean_b - mean_a;
    let mahalanobis = quadratic_form2(&inv, d);
    mahalanobis / 8.0 + 0.5 * (det2(&avg) / (da * db).sqrt()).ln()
}

/// The area of the 2.5σ error ellipse, m² (Fig 2.10): `π · 2.5² · √|Σ|`.
pub fn ellipse_area_m2(cov: &Covariance, sigmas: f64) -> f64 {
    std::f64::consts::PI * sigmas * sigmas * det2(cov).max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{eigenvalues2, floor_covariance};
    use proptest::prelude::*;

    #[test]
    fn alike_gaussians_are_close_and_distant_ones_are_far() {
        let c = [[1e-4, 0.0], [0.0, 1e-4]];
        let p = Vec2::new(1.0, 1.0);
        assert!(bhattacharyya_distance(p, &c, p, &c).abs() < 1e-12);
        let near = bhattacharyya_distance(p, &c, p + Vec2::new(0.01, 0.0), &c);
        let far = bhattacharyya_distance(p, &c, p + Vec2::new(0.3, 0.0), &c);
        assert!(near < 0.2 && far > 50.0, "{near} {far}");
    }

    proptest! {
        #[test]
        fn floor_keeps_matrix_and_raises_small_axis(a in 1e-6f64..1e-2, b in 1e-6f64..1e-2, t in 0.0f64..3.1) {
            let (s, c) = t.sin_cos();
            let m = [[a * c * c + b * s * s, (a - b) * c * s], [(a - b) * c * s, a * s * s + b * c * c]];
            let f = floor_covariance(&m, 5e-5);
            let (l1, l2) = eigenvalues2(&f);
            prop_assert!(l2 >= 5e-5 * (1.0 - 1e-9));
            prop_assert!((l1 - a.max(b).max(5e-5)).abs() < 1e-9);
            prop_assert!(bhattacharyya_distance(Vec2::ZERO, &m, Vec2::ZERO, &m).abs() < 1e-9);
        }
    }
}
