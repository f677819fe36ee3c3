//! World features (thesis glossary, §1.6: "world element"): a reconstructed vertical edge with
//! an estimate of its position error, a confidence that it exists, and the views it was seen from.

use crate::linalg;
use serde::{Deserialize, Serialize};
use vantage_geometry::Vec2;

/// Identifier of a world feature: its index in the world map, stable for the map's lifetime.
pub type FeatureId = u32;

pub use crate::linalg::Covariance;

/// A world feature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldFeature {
    /// Stable identifier.
    pub id: FeatureId,
    /// Estimated position in the world, metres.
    pub position: Vec2,
    /// Covariance of the position estimate, m².
    pub covariance: Covariance,
    /// V: how many times the feature was observed (votes).
    pub votes: u32,
    /// S: how many times the place of the feature was in view, observed or not (S ≥ V).
    pub seen: u32,
    /// Indices of the views (in the map's view list) the feature was observed from.
    pub seen_from: Vec<u32>,
    /// A confidence imposed by the sensor (the vision accumulator computes Cf itself); `None`
    /// means eq 2.13 from `seen` and `votes`.
    pub confidence_override: Option<f64>,
}

impl WorldFeature {
    /// Feature confidence Cf (eq 2.13): `Cf = 1 − S / V²`, clamped to [0, 1].
    ///
    /// With S = V (seen every time it was in view) this is `1 − 1/V`: 0 after one sighting, 0.5
    /// after two, 0.67 after three. A feature in view more often than it was detected loses
    /// confidence quadratically in its missed detections.
    pub fn confidence(&self) -> f64 {
        if let Some(c) = self.confidence_override {
            return if c.is_finite() {
                c.clamp(0.0, 1.0)
            } else {
                0.0
            };
        }
        feature_confidence(self.seen, self.votes)
    }
}

/// Eq 2.13: `Cf = 1 − S/V²` for S sightings of the area and V votes, clamped to [0, 1]; 0 when
/// there are no votes.
pub fn feature_confidence(seen: u32, votes: u32) -> f64 {
    if votes == 0 {
        return 0.0;
    }
    let v = f64::from(votes);
    (1.0 - f64::from(seen.max(votes)) / (v * v)).clamp(0.0, 1.0)
}

/// Fuses two Gaussian estimates by multiplying them (§2.5.2, after the Bhattacharyya test of
/// eq 2.16): the information-weighted mean and the combined covariance
/// ([`linalg::fuse_gaussians`]).
///
/// Both covariances are regularised by 1 mm² first, so a degenerate (singular) one still
/// fuses; should the product still be singular, the result is the midpoint of the means with
/// the first covariance.
pub fn fuse_gaussians(m1: Vec2, c1: &Covariance, m2: Vec2, c2: &Covariance) -> (Vec2, Covariance) {
    let reg = 1e-6;
    let widened = |c: &Covariance| linalg::add2(c, &[[reg, 0.0], [0.0, reg]]);
    linalg::fuse_gaussians(m1, &widened(c1), m2, &widened(c2)).unwrap_or(((m1 + m2) * 0.5, *c1))
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "these tests pin exact values")]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn confidence_follows_eq_2_13() {
        assert_eq!(feature_confidence(1, 1), 0.0);
        assert!((feature_confidence(2, 2) - 0.5).abs() < 1e-12);
        assert!((feature_confidence(4, 2) - 0.0).abs() < 1e-12);
        assert!((feature_confidence(3, 2) - 0.25).abs() < 1e-12);
        assert_eq!(feature_confidence(5, 0), 0.0);
    }

    #[test]
    fn fusing_equal_gaussians_halves_covariance() {
        let c = [[0.01, 0.0], [0.0, 0.04]];
        let (m, f) = fuse_gaussians(Vec2::new(0.0, 0.0), &c, Vec2::new(1.0, 2.0), &c);
        assert!((m - Vec2::new(0.5, 1.0)).length() < 1e-9);
        assert!((f[0][0] - 0.005).abs() < 1e-6 && (f[1][1] - 0.02).abs() < 1e-6);
    }

    proptest! {
        #[test]
        fn confidence_in_range(s in 0u32..1000, v in 0u32..1000) {
            let c = feature_confidence(s, v);
            prop_assert!((0.0..=1.0).contains(&c));
        }
    }
}
