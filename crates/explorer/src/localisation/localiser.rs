//! The localiser: what the explorer knows about its own pose error, and the correction of
//! that error against the world map.
//!
//! It owns the pose uncertainty since the last correction (grown by every move,
//! [`super::odometry`]), the anchor doubt of every feature (the least pose doubt it was ever
//! observed from), and the count of corrections made. A view's corners correct the pose
//! before they enter the map: a rich view through [`hypothesis_fit`], a poor one through
//! [`compatible_matches`], then [`map_update`].
//!
//! The map's features are not independent of each other or of the pose: every corner placed
//! from one pose shares that pose's error, and a feature fused from many views corrected
//! against the map claims an accuracy the map never had (the pose's own doubt came back to
//! it through the correction). Treated as independent, the posterior shrank far below the
//! truth: 1.29 m of true error believed as 1.5 cm (hidden-room, 1 cm corner noise, 2 %
//! odometry, seed 1), and the clearance kept for that doubt was useless. So a match never
//! counts its feature as better placed than its anchor doubt, and the corrected pose is never
//! believed better than its best-anchored match: the shared error cannot be averaged away, as
//! covariance intersection would have it for unknown correlations.

use super::matching::{compatible_matches, match_indices};
use super::odometry::OdometryModel;
use super::robust_fit::{MatchGate, hypothesis_fit};
use super::update::{CornerMatch, map_update};
use crate::linalg::floor_covariance;
use crate::robot::{Move, PoseUncertainty};
use crate::world_map::{Covariance, FeatureId, WorldMap};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vantage_geometry::{Pose, Vec2};

/// The explorer's belief about its own pose error, and its correction against the map.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Localiser {
    /// Pose uncertainty since the last correction.
    uncertainty: PoseUncertainty,
    /// Pose corrections made against the map.
    corrections: usize,
    /// For every feature, the least pose doubt it was ever observed from.
    #[serde(with = "crate::serde_pairs")]
    anchor_doubt: BTreeMap<FeatureId, PoseUncertainty>,
}

impl Localiser {
    /// A robot sure of its start pose.
    pub fn new() -> Self {
        Self::default()
    }

    /// The pose uncertainty since the last correction.
    pub fn uncertainty(&self) -> PoseUncertainty {
        self.uncertainty
    }

    /// Pose corrections made against the map so far.
    pub fn corrections(&self) -> usize {
        self.corrections
    }

    /// The least pose doubt feature `id` was ever observed from (zero for a feature observed
    /// by a robot sure of its pose, or never).
    pub fn anchor_doubt(&self, id: FeatureId) -> PoseUncertainty {
        self.anchor_doubt.get(&id).copied().unwrap_or_default()
    }

    /// The pose doubt a view is taken with: `None` for a robot that believes its odometry
    /// (`odometry` perfect), which neither grows nor corrects a doubt.
    pub fn doubt(&self, odometry: &OdometryModel) -> Option<PoseUncertainty> {
        (!odometry.is_perfect()).then_some(self.uncertainty)
    }

    /// Grows the uncertainty by a move the odometry measured (see [`super::odometry`]).
    pub fn moved(&mut self, measured: &Move, odometry: &OdometryModel) {
        self.uncertainty = self.uncertainty.after_move(measured, odometry);
    }

    /// Remembers, for every feature of `observed`, the pose doubt `doubt` it was just
    /// observed with, if that is the least so far. Nothing without a doubt.
    pub fn observed(&mut self, observed: &[FeatureId], doubt: Option<PoseUncertainty>) {
        let Some(now) = doubt else {
            return;
        };
        for id in observed {
            let a = self.anchor_doubt.entry(*id).or_insert(now);
            *a = a.least(now);
        }
    }

    /// Corrects the robot pose `robot` against `map` from the corners of the coming view,
    /// `observed` (placed in the map frame from the camera pose `camera`); the corrected
    /// robot pose when it did. Only with an imperfect `odometry` model. `observation_sigma_m`
    /// is the sensor's σ of a corner's position.
    ///
    /// Matching uses only established features (seen at least twice), each with its
    /// covariance floored at its anchor doubt. Rich views (three corners or more): the rigid
    /// motion most corners agree on, robust to a large heading error. Poor views (one or two
    /// corners) or no agreement: unambiguous matches within the Mahalanobis gate of the
    /// prior. The posterior is then bounded below by the best-anchored match (module docs).
    pub fn correct(
        &mut self,
        odometry: &OdometryModel,
        observation_sigma_m: f64,
        map: &WorldMap,
        robot: Pose,
        camera: Pose,
        observed: &[Vec2],
    ) -> Option<Pose> {
        if odometry.is_perfect() {
            return None;
        }
        let (established_ids, established): (Vec<FeatureId>, Vec<_>) = map
            .features()
            .iter()
            .filter(|f| f.seen >= 2)
            .map(|f| {
                let floor = self.anchor_doubt(f.id).position_sigma_m.powi(2);
                (f.id, (f.position, floor_covariance(&f.covariance, floor)))
            })
            .unzip();
        if observed.is_empty() || established.is_empty() {
            return None;
        }
        let positions: Vec<Vec2> = established.iter().map(|(p, _)| *p).collect();
        let u = self.uncertainty;
        let observation_var = observation_sigma_m.powi(2).max(1e-6);
        let gate = MatchGate {
            pivot: camera.position,
            position_sigma_m: u.position_sigma_m,
            heading_sigma_rad: u.heading_sigma_rad,
            min_gate_m: map.config().merge_radius_m,
            inlier_m: (3.0 * std::f64::consts::SQRT_2 * observation_sigma_m).max(0.05),
        };
        let fit = hypothesis_fit(observed, &positions, &gate);
        let (pairs, start) = match fit {
            Some(fit) => {
                let placed: Vec<Vec2> = observed.iter().map(|o| fit.apply(*o)).collect();
                let pairs = match_indices(&placed, &positions, gate.inlier_m);
                let start = (fit.apply(robot.position) - robot.position, fit.rotation_rad);
                (pairs, Some(start))
            }
            None => (
                compatible_matches(robot.position, &u, observed, &established, observation_var),
                None,
            ),
        };
        let matches: Vec<CornerMatch> = pairs
            .iter()
            .map(|&(i, j)| CornerMatch {
                placed: observed[i],
                feature: established[j].0,
                feature_covariance: established[j].1,
            })
            .collect();
        let update = map_update(robot.position, &u, &matches, observation_var, start)?;
        let best_anchor = pairs
            .iter()
            .map(|&(_, j)| self.anchor_doubt(established_ids[j]))
            .reduce(PoseUncertainty::least)
            .unwrap_or_default();
        self.uncertainty = PoseUncertainty {
            position_sigma_m: update
                .posterior
                .position_sigma_m
                .max(best_anchor.position_sigma_m)
                .min(u.position_sigma_m),
            heading_sigma_rad: update
                .posterior
                .heading_sigma_rad
                .max(best_anchor.heading_sigma_rad)
                .min(u.heading_sigma_rad),
        };
        self.corrections += 1;
        Some(Pose {
            position: robot.position + update.translation,
            heading_rad: vantage_geometry::wrap_angle(robot.heading_rad + update.rotation_rad),
        })
    }
}

/// The covariance of a corner at `point` placed from a camera at `camera` whose pose the
/// robot doubts by `doubt`: the sensor's own variance `sigma2`, plus the position doubt in
/// every direction, plus the heading doubt times the range across the ray. Without it a
/// corner mapped from a drifted pose would look as certain as one mapped from the start,
/// fusion would weigh them alike, and a later correction against it would claim an accuracy
/// the map does not have.
pub fn observation_covariance(
    sigma2: f64,
    doubt: &PoseUncertainty,
    camera: Vec2,
    point: Vec2,
) -> Covariance {
    let ray = point - camera;
    let range = ray.length();
    let across = if range > 1e-9 {
        ray.perp() / range
    } else {
        Vec2::ZERO
    };
    let iso = sigma2 + doubt.position_sigma_m.powi(2);
    let side = (doubt.heading_sigma_rad * range).powi(2);
    let c = [
        [iso + side * across.x * across.x, side * across.x * across.y],
        [side * across.x * across.y, iso + side * across.y * across.y],
    ];
    if c.iter().flatten().all(|v| v.is_finite()) {
        c
    } else {
        [[sigma2, 0.0], [0.0, sigma2]]
    }
}

#[cfg(test)]
mod tests {
    use crate::linalg::eigenvalues2;
    use crate::linalg::floor_covariance;

    #[test]
    fn an_anchor_floor_lifts_only_the_smallest_variance() {
        // An ellipse long across a ray (heading doubt), thin along it.
        let c = [[0.04, 0.015], [0.015, 0.01]];
        let (large, small) = eigenvalues2(&c);
        let lifted = floor_covariance(&c, 0.02);
        let (large2, small2) = eigenvalues2(&lifted);
        assert!((small2 - 0.02).abs() < 1e-12, "{small} → {small2}");
        assert!(large2 >= large - 1e-12, "{large} → {large2}");
        // Already wide enough: unchanged.
        assert_eq!(floor_covariance(&c, small * 0.5), c);
    }
}
