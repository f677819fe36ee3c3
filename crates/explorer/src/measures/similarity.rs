//! Position similarity Ip (thesis §4.3.3, eq 4.4).
//!
//! The thesis writes `Ip = Σ_p (|cos Δα_p| + d_p)` over previous poses within D of the
//! candidate, and says cos(π) = 0. Both conflict with the stated intent — more, closer,
//! same-facing previous poses make a candidate more similar; opposite-facing ones count little
//! (docs/design.md, E4). We implement the intent:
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

/// Previous camera poses grouped by position, for [`grouped_similarity`]: each distinct
/// position once, with how many views were taken there and the sums of their headings'
/// cosines and sines.
///
/// Eq 4.4's sum runs over every previous view, so a decision late in a long run costs the
/// whole history per candidate (10,000 views × every candidate on `complex`). The heading
/// term separates — `(1 + cos(αp − αc))/2 = (1 + cos αc·cos αp + sin αc·sin αp)/2` — and the
/// distance term is the same for views taken at one position, which is how most views are
/// taken (the initial scan, every in-place turn). So one term per distinct position gives
/// the same sum up to rounding.
#[derive(Debug, Clone, Default)]
pub struct ViewPositions {
    groups: Vec<(vantage_geometry::Vec2, f64, f64, f64)>,
}

impl ViewPositions {
    /// Groups `views` by exact position, in the order positions first appear.
    pub fn new<'a>(views: impl IntoIterator<Item = &'a Pose>) -> Self {
        let mut index: std::collections::BTreeMap<(u64, u64), usize> = Default::default();
        let mut groups: Vec<(vantage_geometry::Vec2, f64, f64, f64)> = Vec::new();
        for v in views {
            let key = (v.position.x.to_bits(), v.position.y.to_bits());
            let i = *index.entry(key).or_insert_with(|| {
                groups.push((v.position, 0.0, 0.0, 0.0));
                groups.len() - 1
            });
            let g = &mut groups[i];
            g.1 += 1.0;
            g.2 += v.heading_rad.cos();
            g.3 += v.heading_rad.sin();
        }
        Self { groups }
    }

    /// Distinct positions held.
    pub fn len(&self) -> usize {
        self.groups.len()
    }

    /// True when no view is held.
    pub fn is_empty(&self) -> bool {
        self.groups.is_empty()
    }
}

/// [`position_similarity`] over grouped views (eq 4.4 as E4 reads it, one term per distinct
/// position; equal to the per-view sum up to rounding).
pub fn grouped_similarity(candidate: &Pose, previous: &ViewPositions, radius_m: f64) -> f64 {
    if radius_m <= 0.0 {
        return 0.0;
    }
    let (c, s) = (candidate.heading_rad.cos(), candidate.heading_rad.sin());
    previous
        .groups
        .iter()
        .filter_map(|&(p, n, sum_cos, sum_sin)| {
            let d = (p - candidate.position).length();
            (d < radius_m).then(|| (n + c * sum_cos + s * sum_sin) / 2.0 * (1.0 - d / radius_m))
        })
        .sum()
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "these tests pin exact values")]
mod tests {
    use super::*;

    #[test]
    fn grouped_similarity_is_the_per_view_sum() {
        let views: Vec<Pose> = (0..200)
            .map(|i| {
                let station = (i / 8) as f64;
                Pose::new(0.3 * station, 0.1 * (station * 1.7).sin(), 0.785 * i as f64)
            })
            .collect();
        let grouped = ViewPositions::new(&views);
        assert_eq!(grouped.len(), 25);
        for k in 0..20 {
            let c = Pose::new(0.4 * k as f64 - 1.0, 0.2, 0.3 * k as f64);
            let plain = position_similarity(&c, &views, 3.6);
            let fast = grouped_similarity(&c, &grouped, 3.6);
            assert!(
                (plain - fast).abs() <= 1e-9 * plain.abs().max(1.0),
                "{plain} {fast}"
            );
        }
        assert_eq!(
            grouped_similarity(&views[0], &ViewPositions::default(), 3.6),
            0.0
        );
    }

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
