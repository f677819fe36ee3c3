//! Robust rigid fits: the correction a rich view (three corners or more) agrees on.
//!
//! Every pair of observations paired with two features as far apart proposes a rigid motion;
//! the one that brings most observations onto distinct features wins ([`hypothesis_fit`],
//! two-point RANSAC, exhaustive and so deterministic), and is refined by least squares on its
//! inliers ([`rigid_fit`], the 2-D Kabsch solution, with outlier rejection in
//! [`robust_fit`]). Nearest-neighbour matching fails at a heading error of a few degrees,
//! which moves a corner 3 m away past its neighbours.

use super::matching::match_points;
use vantage_geometry::Vec2;

/// Fewest matched corners for a rigid fit ([`robust_fit`], [`hypothesis_fit`]).
pub const MIN_MATCHES: usize = 3;

/// Largest rotation [`robust_fit`] may apply, radians (a larger one means wrong matches).
pub const MAX_CORRECTION_RAD: f64 = 0.1;

/// Largest rotation a [`hypothesis_fit`] may apply, radians (45°): several unobserved
/// half-turns in a row (a robot in a corner looking back and forth) leave a heading error of
/// 20° and more, and a correction capped below that can never catch up.
pub const MAX_HYPOTHESIS_ROTATION_RAD: f64 = std::f64::consts::FRAC_PI_4;

/// Largest gate for matching observations to features, metres.
pub const MAX_GATE_M: f64 = 0.5;

/// A rigid correction: rotate by `rotation_rad` about `pivot`, then translate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidFit {
    /// Rotation, radians, anticlockwise.
    pub rotation_rad: f64,
    /// Translation after the rotation, metres.
    pub translation: Vec2,
    /// The pivot of the rotation (the camera position).
    pub pivot: Vec2,
    /// RMS residual of the fit, metres.
    pub rms_m: f64,
    /// Pairs used.
    pub used: usize,
}

impl RigidFit {
    /// Applies the correction to a point.
    pub fn apply(&self, p: Vec2) -> Vec2 {
        self.pivot + Vec2::from_angle(self.rotation_rad).rotate(p - self.pivot) + self.translation
    }
}

/// The least-squares rigid motion (rotation about `pivot`, translation) taking each `from`
/// point onto its `to` point (the 2-D Kabsch solution). `None` for fewer than two pairs
/// or a degenerate spread.
pub fn rigid_fit(pairs: &[(Vec2, Vec2)], pivot: Vec2) -> Option<RigidFit> {
    if pairs.len() < 2 {
        return None;
    }
    let n = pairs.len() as f64;
    let q_mean = pairs.iter().map(|(q, _)| *q - pivot).sum::<Vec2>() / n;
    let f_mean = pairs.iter().map(|(_, f)| *f - pivot).sum::<Vec2>() / n;
    let (mut cross, mut dot) = (0.0, 0.0);
    for (q, f) in pairs {
        let a = *q - pivot - q_mean;
        let b = *f - pivot - f_mean;
        cross += a.perp_dot(b);
        dot += a.dot(b);
    }
    if !(cross.is_finite() && dot.is_finite()) || (cross.abs() + dot.abs()) < 1e-12 {
        return None;
    }
    let rotation_rad = cross.atan2(dot);
    let translation = f_mean - Vec2::from_angle(rotation_rad).rotate(q_mean);
    let mut fit = RigidFit {
        rotation_rad,
        translation,
        pivot,
        rms_m: 0.0,
        used: pairs.len(),
    };
    let sq: f64 = pairs
        .iter()
        .map(|(q, f)| (fit.apply(*q) - *f).length_squared())
        .sum();
    fit.rms_m = (sq / n).sqrt();
    (fit.rms_m.is_finite() && translation.is_finite()).then_some(fit)
}

/// [`rigid_fit`] with outlier rejection: while the worst residual exceeds both `floor_m` and
/// 3 × the RMS of the other residuals, that pair is dropped and the fit repeated (one round
/// against the RMS of all residuals cannot reject a single outlier: it inflates the RMS
/// itself). Requires [`MIN_MATCHES`] inliers, a rotation within [`MAX_CORRECTION_RAD`] and a
/// translation within `max_shift_m`.
pub fn robust_fit(
    pairs: &[(Vec2, Vec2)],
    pivot: Vec2,
    floor_m: f64,
    max_shift_m: f64,
) -> Option<RigidFit> {
    robust_fit_within(pairs, pivot, floor_m, max_shift_m, MAX_CORRECTION_RAD)
}

/// [`robust_fit`] with the rotation bounded by `max_rotation_rad` instead of
/// [`MAX_CORRECTION_RAD`].
pub fn robust_fit_within(
    pairs: &[(Vec2, Vec2)],
    pivot: Vec2,
    floor_m: f64,
    max_shift_m: f64,
    max_rotation_rad: f64,
) -> Option<RigidFit> {
    let mut inliers: Vec<(Vec2, Vec2)> = pairs.to_vec();
    loop {
        if inliers.len() < MIN_MATCHES {
            return None;
        }
        let fit = rigid_fit(&inliers, pivot)?;
        let residuals: Vec<f64> = inliers
            .iter()
            .map(|(q, f)| (fit.apply(*q) - *f).length())
            .collect();
        let (worst, worst_m) = residuals
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        let others_sq: f64 = residuals.iter().map(|r| r * r).sum::<f64>() - worst_m * worst_m;
        let others_rms = (others_sq.max(0.0) / (residuals.len() - 1) as f64).sqrt();
        if worst_m > floor_m && worst_m > 3.0 * others_rms {
            inliers.remove(worst);
            continue;
        }
        return (fit.rotation_rad.abs() <= max_rotation_rad
            && fit.translation.length() <= max_shift_m)
            .then_some(fit);
    }
}

/// What [`hypothesis_fit`] needs to know about the view and the robot's doubt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatchGate {
    /// The camera position the observations were placed from (the rotation's pivot).
    pub pivot: Vec2,
    /// Position standard deviation of the pose estimate, metres.
    pub position_sigma_m: f64,
    /// Heading standard deviation of the pose estimate, radians.
    pub heading_sigma_rad: f64,
    /// Smallest gate around a prediction, metres (the map's merge radius).
    pub min_gate_m: f64,
    /// Largest distance between an observation placed by the corrected pose and its feature
    /// for the pair to count as an inlier, metres.
    pub inlier_m: f64,
}

impl MatchGate {
    /// The gate around an observation `range_m` from the camera: 3σ of where the pose error
    /// may have put it (position σ plus heading σ times the range), at least the merge radius,
    /// at most [`MAX_GATE_M`] plus the largest rotation at that range.
    fn gate_m(&self, range_m: f64) -> f64 {
        let spread = 3.0 * (self.position_sigma_m + self.heading_sigma_rad * range_m);
        spread
            .max(self.min_gate_m)
            .min(MAX_GATE_M + self.max_rotation_rad() * range_m)
    }

    /// The largest rotation a correction may apply: 3σ of the heading doubt, within
    /// [0.02, [`MAX_HYPOTHESIS_ROTATION_RAD`]] radians.
    fn max_rotation_rad(&self) -> f64 {
        (3.0 * self.heading_sigma_rad).clamp(0.02, MAX_HYPOTHESIS_ROTATION_RAD)
    }
}

/// The rigid correction that the most observations agree on (two-point RANSAC, exhaustive
/// and deterministic), refined by [`robust_fit`] on its inliers.
///
/// Nearest-neighbour matching ([`match_points`]) fails exactly when a correction is needed
/// most: a heading error of a few degrees moves a corner 3 m away by more than the distance
/// between neighbouring corners, so the nearest feature is often the wrong one, and a fit to
/// wrong pairs is refused or, worse, accepted (in `basic` at 2 % odometry noise the heading
/// error ran away to 50°). Here every pair of observations `(i, j)` paired with two features
/// `(a, b)`, each within the gate of its observation ([`MatchGate`]) and as far apart as the
/// observations are (within `2·inlier_m`), proposes the rigid motion that carries `i → a`,
/// `j → b`; the proposal is scored by how many observations it then puts within `inlier_m`
/// of a distinct feature. The best proposal (most inliers, then the smallest summed
/// residual, then the first in order) is refitted by least squares on its inliers. Needs
/// [`MIN_MATCHES`] inliers; pairs closer than 0.3 m are not used to propose (their rotation
/// is ill-conditioned).
pub fn hypothesis_fit(observed: &[Vec2], features: &[Vec2], gate: &MatchGate) -> Option<RigidFit> {
    if observed.len() < MIN_MATCHES || features.len() < MIN_MATCHES {
        return None;
    }
    let candidates: Vec<Vec<usize>> = observed
        .iter()
        .map(|o| {
            let g = gate.gate_m((*o - gate.pivot).length());
            (0..features.len())
                .filter(|&k| (features[k] - *o).length() < g)
                .collect()
        })
        .collect();
    let max_rotation = gate.max_rotation_rad();
    let max_shift = gate.gate_m(0.0);
    let mut best: Option<(usize, f64, RigidFit)> = None;
    // Every proposal's support, to tell a unique answer from one of several (below).
    let mut proposals: Vec<(usize, RigidFit)> = Vec::new();
    for i in 0..observed.len() {
        for j in (i + 1)..observed.len() {
            let dq = observed[j] - observed[i];
            if dq.length() < 0.3 {
                continue;
            }
            for &a in &candidates[i] {
                for &b in &candidates[j] {
                    if a == b {
                        continue;
                    }
                    let df = features[b] - features[a];
                    if (df.length() - dq.length()).abs() > 2.0 * gate.inlier_m {
                        continue;
                    }
                    let Some(fit) = rigid_fit(
                        &[(observed[i], features[a]), (observed[j], features[b])],
                        gate.pivot,
                    ) else {
                        continue;
                    };
                    if fit.rotation_rad.abs() > max_rotation || fit.translation.length() > max_shift
                    {
                        continue;
                    }
                    let placed: Vec<Vec2> = observed.iter().map(|o| fit.apply(*o)).collect();
                    let matched = match_points(&placed, features, gate.inlier_m);
                    let residual: f64 = matched
                        .iter()
                        .map(|(k, f)| (placed[*k] - *f).length())
                        .sum();
                    proposals.push((matched.len(), fit));
                    let better = match &best {
                        None => true,
                        Some((n, r, _)) => {
                            matched.len() > *n || (matched.len() == *n && residual < *r - 1e-12)
                        }
                    };
                    if better {
                        best = Some((matched.len(), residual, fit));
                    }
                }
            }
        }
    }
    let (count, _, proposal) = best?;
    if count < MIN_MATCHES {
        return None;
    }
    // Distinctness: a different motion (another rotation by more than 1°, or a shift by more
    // than the inlier radius) that explains as many observations means the view fits the map
    // in two ways — a row of equally spaced corners, a symmetric room corner — and picking
    // one is a guess. A wrong guess is the worst outcome: it is accepted with a confident
    // posterior, and the corners mapped next cement it (seen in `basic`, 5 cm corner noise,
    // 2 % odometry: a 14° error believed to 0.8°).
    let distinct = |f: &RigidFit| {
        (f.rotation_rad - proposal.rotation_rad).abs() > 1f64.to_radians()
            || (f.apply(gate.pivot) - proposal.apply(gate.pivot)).length() > gate.inlier_m
    };
    if proposals.iter().any(|(n, f)| *n >= count && distinct(f)) {
        return None;
    }

    let placed: Vec<Vec2> = observed.iter().map(|o| proposal.apply(*o)).collect();
    let pairs: Vec<(Vec2, Vec2)> = match_points(&placed, features, gate.inlier_m)
        .into_iter()
        .map(|(k, f)| (observed[k], f))
        .collect();
    robust_fit_within(&pairs, gate.pivot, gate.inlier_m, max_shift, max_rotation)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rigid_fit_recovers_a_known_motion() {
        let pivot = Vec2::new(1.0, 2.0);
        let truth = RigidFit {
            rotation_rad: 0.03,
            translation: Vec2::new(0.05, -0.02),
            pivot,
            rms_m: 0.0,
            used: 0,
        };
        let pts = [
            Vec2::new(3.0, 2.0),
            Vec2::new(2.0, 5.0),
            Vec2::new(-1.0, 4.0),
            Vec2::new(0.0, 0.0),
        ];
        let pairs: Vec<_> = pts.iter().map(|p| (*p, truth.apply(*p))).collect();
        let fit = rigid_fit(&pairs, pivot).unwrap();
        assert!((fit.rotation_rad - 0.03).abs() < 1e-12);
        assert!((fit.translation - truth.translation).length() < 1e-12);
        assert!(fit.rms_m < 1e-12);
    }

    #[test]
    fn robust_fit_rejects_an_outlier_and_too_few_matches() {
        let pivot = Vec2::ZERO;
        let shift = Vec2::new(0.04, 0.0);
        let mut pairs: Vec<_> = [(2.0, 0.0), (0.0, 3.0), (-2.0, 1.0), (1.0, -2.0), (3.0, 3.0)]
            .iter()
            .map(|&(x, y)| (Vec2::new(x, y), Vec2::new(x, y) + shift))
            .collect();
        pairs[4].1 += Vec2::new(0.3, 0.3);
        let fit = robust_fit(&pairs, pivot, 0.02, 0.5).unwrap();
        assert_eq!(fit.used, 4);
        assert!((fit.translation - shift).length() < 1e-9);
        assert!(robust_fit(&pairs[..2], pivot, 0.02, 0.5).is_none());
    }

    /// A heading error of 8° seen from 3 m moves every corner of a row 0.5 m apart past its
    /// neighbour: nearest-neighbour matching pairs them wrongly, the hypotheses do not.
    #[test]
    fn hypothesis_fit_recovers_a_large_heading_error_that_fools_nearest_matching() {
        let camera = Vec2::new(0.0, 0.0);
        let features: Vec<Vec2> = (0..9)
            .map(|i| Vec2::new(3.0, -2.0 + 0.5 * i as f64))
            .chain([Vec2::new(1.0, 2.5), Vec2::new(-1.5, 2.0)])
            .collect();
        // The odometry pose is off by 8° and 5 cm: the observations land rotated by −8°.
        let error = RigidFit {
            rotation_rad: -8f64.to_radians(),
            translation: Vec2::new(0.05, 0.0),
            pivot: camera,
            rms_m: 0.0,
            used: 0,
        };
        let observed: Vec<Vec2> = features[2..9].iter().map(|f| error.apply(*f)).collect();
        let naive = match_points(&observed, &features, 0.5);
        assert!(
            naive
                .iter()
                .any(|(i, f)| (*f - features[2 + i]).length() > 1e-9),
            "the setup must fool nearest matching: {naive:?}"
        );
        let gate = MatchGate {
            pivot: camera,
            position_sigma_m: 0.05,
            heading_sigma_rad: 5f64.to_radians(),
            min_gate_m: 0.2,
            inlier_m: 0.05,
        };
        let fit = hypothesis_fit(&observed, &features, &gate).expect("a fit");
        assert_eq!(fit.used, 7);
        assert!(
            (fit.rotation_rad - 8f64.to_radians()).abs() < 1e-9,
            "{fit:?}"
        );
        for (o, f) in observed.iter().zip(&features[2..9]) {
            assert!((fit.apply(*o) - *f).length() < 1e-9);
        }
        // A prior that rules out 8° rules the fit out too.
        let sure = MatchGate {
            heading_sigma_rad: 0.5f64.to_radians(),
            ..gate
        };
        assert!(hypothesis_fit(&observed, &features, &sure).is_none_or(|f| f.used < 7));
    }
}
