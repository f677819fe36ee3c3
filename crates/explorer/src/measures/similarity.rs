//! Position similarity Ip (thesis §4.3.3, eq 4.4).
//!
//! The thesis writes `Ip = Σ_p (|cos Δα_p| + d_p)` over previous poses within D of the
//! candidate, and says cos(π) = 0. Both conflict with the stated intent — more, closer,
//! same-facing previous poses make a candidate more similar; opposite-facing ones count little
//! (DESIGN.md E4). We implement the intent:
//!
//! ```text
//! Ip = Σ_{p : d_p < D} (1 + cos Δα_p)/2 · (1 − d_p / D)
//! ```
//!
//! Each previous view contributes at most 1 (same place, same direction), nothing when facing
//! the opposite way or at distance D. The thesis uses D = 3r; with the move set {0, 0.4,
//! 1.2 m}, r = 0 would give D = 0, so D is three times the largest move (3.6 m).

use vantage_geometry::Pose;

/// Eq 4.4 as E4 reads it: similarity of `candidate` to the `previous` camera poses within
/// `radius_m` (D).
pub fn position_similarity(candidate: &Pose, previous: &[Pose], radius_m: f64) -> f64 {
    if radius_m <= 0.0 {
        return 0.0;
    }
    previous
        .iter()
        .filter_map(|p| {
            let d = (p.position - candidate.position).length();
            (d < radius_m).then(|| {
                (1.0 + (p.heading_rad - candidate.heading_rad).cos()) / 2.0 * (1.0 - d / radius_m)
            })
        })
        .sum()
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "these tests pin exact values")]
mod tests {
    use super::*;

    #[test]
    fn closer_and_same_facing_is_more_similar() {
        let c = Pose::new(0.0, 0.0, 0.0);
        let same = position_similarity(&c, &[Pose::new(0.5, 0.0, 0.0)], 3.6);
        let far = position_similarity(&c, &[Pose::new(2.0, 0.0, 0.0)], 3.6);
        let opposite = position_similarity(&c, &[Pose::new(0.5, 0.0, std::f64::consts::PI)], 3.6);
        assert!(same > far && far > opposite);
        assert!(opposite.abs() < 1e-12);
        assert_eq!(
            position_similarity(&c, &[Pose::new(4.0, 0.0, 0.0)], 3.6),
            0.0
        );
    }
}
