//! Matching observed corners to map features.
//!
//! Two rules, for two kinds of view. Nearest first ([`match_points`], [`match_indices`]):
//! each observation to the nearest feature within a gate, one to one, for observations
//! already placed by a rigid fit. Individual compatibility ([`compatible_matches`]), for
//! views of one or two corners (most views of a 60° camera in `basic`): an observation is
//! matched when exactly one feature lies within the 99 % Mahalanobis gate of its predicted
//! residual, and no other observation claims it. A single corner then still fixes what it can
//! — its own position — and leaves the rest to the prior.

use super::update::{jacobian, prior_covariance, residual_covariance, within_gate};
use crate::linalg::{Covariance, Mat3, inverse2};
use crate::robot::PoseUncertainty;
use vantage_geometry::Vec2;

/// Matches observed points to map features: each observation to the nearest feature within
/// `gate_m`, each feature taken once, nearest pairs first. Returns (observation, feature
/// position) pairs in observation order.
pub fn match_points(observed: &[Vec2], features: &[Vec2], gate_m: f64) -> Vec<(usize, Vec2)> {
    match_indices(observed, features, gate_m)
        .into_iter()
        .map(|(i, j)| (i, features[j]))
        .collect()
}

/// [`match_points`] returning (observation, feature) index pairs.
pub fn match_indices(observed: &[Vec2], features: &[Vec2], gate_m: f64) -> Vec<(usize, usize)> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, o) in observed.iter().enumerate() {
        for (j, f) in features.iter().enumerate() {
            let d = (*o - *f).length();
            if d < gate_m {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut obs_taken = vec![false; observed.len()];
    let mut feat_taken = vec![false; features.len()];
    let mut out = Vec::new();
    for (_, i, j) in pairs {
        if !obs_taken[i] && !feat_taken[j] {
            obs_taken[i] = true;
            feat_taken[j] = true;
            out.push((i, j));
        }
    }
    out.sort_by_key(|(i, _)| *i);
    out
}

/// The residual covariance `J P Jᵀ + Rᵢ` of one match at the prior.
fn innovation_covariance(p: &Mat3, j: &[[f64; 3]; 2], r: &Covariance) -> Covariance {
    let mut s = *r;
    for a in 0..2 {
        for b in 0..2 {
            for k in 0..3 {
                for l in 0..3 {
                    s[a][b] += j[a][k] * p[k][l] * j[b][l];
                }
            }
        }
    }
    s
}

/// Matches by individual compatibility, for views too poor in corners for
/// [`hypothesis_fit`]: an observation is paired with a feature when their distance is within
/// the 99 % Mahalanobis gate of the predicted residual covariance (the pose prior carried
/// through the observation's Jacobian, plus the sensor's and the feature's own variance), and
/// only when the pairing is unambiguous — exactly one feature in the observation's gate, and
/// no other observation gating that feature. A wrong pairing from a single corner is the one
/// error this correction cannot detect afterwards, so ambiguity drops the observation.
pub fn compatible_matches(
    robot: Vec2,
    prior: &PoseUncertainty,
    observed: &[Vec2],
    features: &[(Vec2, Covariance)],
    observation_var: f64,
) -> Vec<(usize, usize)> {
    let p = prior_covariance(prior);
    let gated: Vec<Vec<usize>> = observed
        .iter()
        .map(|o| {
            let j = jacobian(robot, *o, 0.0);
            (0..features.len())
                .filter(|&k| {
                    let (f, c) = &features[k];
                    let s = innovation_covariance(&p, &j, &residual_covariance(observation_var, c));
                    let Some(si) = inverse2(&s) else {
                        return false;
                    };
                    within_gate(*f - *o, &si)
                })
                .collect()
        })
        .collect();
    let mut out = Vec::new();
    for (i, g) in gated.iter().enumerate() {
        if let [k] = g[..]
            && gated
                .iter()
                .enumerate()
                .all(|(other, h)| other == i || !h.contains(&k))
        {
            out.push((i, k));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compatible_matches_take_only_unambiguous_pairs() {
        let robot = Vec2::ZERO;
        let prior = PoseUncertainty {
            position_sigma_m: 0.03,
            heading_sigma_rad: 0.01,
        };
        let c = [[1e-4, 0.0], [0.0, 1e-4]];
        let lone = (Vec2::new(2.0, 0.0), c);
        let twins = [(Vec2::new(0.0, 2.0), c), (Vec2::new(0.05, 2.0), c)];
        let features = [lone, twins[0], twins[1]];
        let observed = [
            Vec2::new(2.03, 0.01),
            Vec2::new(0.02, 2.01),
            Vec2::new(5.0, 5.0),
        ];
        let m = compatible_matches(robot, &prior, &observed, &features, 1e-4);
        assert_eq!(
            m,
            vec![(0, 0)],
            "the twins are ambiguous, the far one matches nothing"
        );
    }

    #[test]
    fn matching_is_one_to_one_nearest_first() {
        let obs = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.05, 0.0),
            Vec2::new(5.0, 5.0),
        ];
        let feats = [Vec2::new(0.04, 0.0)];
        let m = match_points(&obs, &feats, 0.2);
        assert_eq!(m, vec![(1, feats[0])]);
    }
}
