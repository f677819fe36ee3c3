//! The maximum a posteriori pose correction from re-observed corners (our addition: Chapter
//! 2's pose estimation, in the corner sensor's terms).
//!
//! Placed with the odometry pose, each re-observed corner lies a little away from its
//! feature; the correction is the maximum a posteriori estimate given the odometry prediction
//! and those residuals ([`map_update`]: one iterated extended-Kalman update of the pose, the
//! map held fixed). A correction is refused when it is one the prior does not allow (χ² of 3
//! degrees of freedom, 99.9 %) or when a match disagrees with the corrected pose beyond its
//! own gate. The posterior covariance becomes the new uncertainty.

use super::robust_fit::MAX_HYPOTHESIS_ROTATION_RAD;
use crate::linalg::{Covariance, Mat3, eigenvalues2, inverse2, inverse3, quadratic_form2};
use crate::robot::PoseUncertainty;
use vantage_geometry::Vec2;

/// A re-observed corner: where the view placed it from the estimated pose, and the map
/// feature it was matched to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerMatch {
    /// The observation placed in the map frame with the pose estimate.
    pub placed: Vec2,
    /// The matched feature's position.
    pub feature: Vec2,
    /// The matched feature's covariance (its own doubt, part of the residual's).
    pub feature_covariance: Covariance,
}

/// The pose correction `δ = (dx, dy, dθ)` of the robot: rotate by `dθ` about the robot's
/// position, then move it by `(dx, dy)`, and its posterior uncertainty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseUpdate {
    /// Translation of the robot's position, metres.
    pub translation: Vec2,
    /// Rotation about the robot's position, radians.
    pub rotation_rad: f64,
    /// The uncertainty after the update.
    pub posterior: PoseUncertainty,
}

impl PoseUpdate {
    /// Where the update moves a point that was placed from the old pose of a robot at `robot`.
    pub fn apply(&self, robot: Vec2, p: Vec2) -> Vec2 {
        robot + self.translation + Vec2::from_angle(self.rotation_rad).rotate(p - robot)
    }
}

/// Chi-square of 2 degrees of freedom at 99 %: the individual-compatibility gate.
const CHI2_2DOF_99: f64 = 9.21;

/// Chi-square of 3 degrees of freedom at 99.9 %: how far from the prediction a correction may
/// move the pose.
const CHI2_3DOF_999: f64 = 16.27;

/// Smallest variance used for the prior, so a robot that believes itself certain still has
/// an invertible prior (m², rad²).
const MIN_PRIOR_VARIANCE: f64 = 1e-8;

/// The prior covariance of `δ`: position doubt in every direction, heading doubt.
pub(super) fn prior_covariance(prior: &PoseUncertainty) -> Mat3 {
    let p = prior.position_sigma_m.powi(2).max(MIN_PRIOR_VARIANCE);
    let h = prior.heading_sigma_rad.powi(2).max(MIN_PRIOR_VARIANCE);
    [[p, 0.0, 0.0], [0.0, p, 0.0], [0.0, 0.0, h]]
}

/// The 2 × 3 Jacobian of a placed point `p` with respect to `δ` at rotation `rotation_rad`
/// about `robot`: `[I | perp(R(dθ)(p − robot))]`.
pub(super) fn jacobian(robot: Vec2, p: Vec2, rotation_rad: f64) -> [[f64; 3]; 2] {
    let arm = Vec2::from_angle(rotation_rad).rotate(p - robot);
    [[1.0, 0.0, -arm.y], [0.0, 1.0, arm.x]]
}

/// True when the residual `r` lies within the 99 % gate of the covariance whose inverse is
/// `information`: `rᵀ Σ⁻¹ r < χ²₂(99 %)`.
pub(super) fn within_gate(r: Vec2, information: &Covariance) -> bool {
    let d2 = quadratic_form2(information, r);
    d2.is_finite() && d2 < CHI2_2DOF_99
}

pub(super) fn residual_covariance(observation_var: f64, c: &Covariance) -> Covariance {
    [
        [observation_var + c[0][0].max(0.0), c[0][1]],
        [c[1][0], observation_var + c[1][1].max(0.0)],
    ]
}

/// The maximum a posteriori pose correction from re-observed corners: the odometry prior
/// (`δ ~ N(0, diag(σp², σp², σθ²))`) times one Gaussian likelihood per match (residual
/// `feature − placed(δ)`, covariance the sensor's variance plus the feature's), solved by
/// Gauss–Newton from `start` (a rigid fit's correction, or zero). The posterior covariance is
/// the inverse of the final normal matrix; its position part's larger eigenvalue and its
/// heading variance become the new [`PoseUncertainty`]. This is one step of an extended
/// Kalman filter, iterated (the heading enters non-linearly), without a map in the state: the
/// map is not re-estimated, only the pose (see the module docs).
///
/// Unlike a rigid fit, which needs [`MIN_MATCHES`](super::robust_fit::MIN_MATCHES) corners, one or two matches give an
/// update: what they do not determine (with one corner, the rotation about it) stays at the
/// prior. `None` when the system is degenerate or the result not finite.
pub fn map_update(
    robot: Vec2,
    prior: &PoseUncertainty,
    matches: &[CornerMatch],
    observation_var: f64,
    start: Option<(Vec2, f64)>,
) -> Option<PoseUpdate> {
    if matches.is_empty() {
        return None;
    }
    let p0 = prior_covariance(prior);
    let p0i = inverse3(&p0)?;
    let weights: Vec<Covariance> = matches
        .iter()
        .map(|m| inverse2(&residual_covariance(observation_var, &m.feature_covariance)))
        .collect::<Option<_>>()?;
    let (mut d, mut th) = start.unwrap_or((Vec2::ZERO, 0.0));
    let mut normal = p0i;
    for _ in 0..4 {
        let state = [d.x, d.y, th];
        normal = p0i;
        let mut rhs = [0.0; 3];
        for k in 0..3 {
            for l in 0..3 {
                rhs[k] -= p0i[k][l] * state[l];
            }
        }
        for (m, w) in matches.iter().zip(&weights) {
            let moved = robot + d + Vec2::from_angle(th).rotate(m.placed - robot);
            let r = m.feature - moved;
            let j = jacobian(robot, m.placed, th);
            // Jᵀ W
            let mut jtw = [[0.0; 2]; 3];
            for k in 0..3 {
                for a in 0..2 {
                    jtw[k][a] = j[0][k] * w[0][a] + j[1][k] * w[1][a];
                }
            }
            for k in 0..3 {
                for l in 0..3 {
                    normal[k][l] += jtw[k][0] * j[0][l] + jtw[k][1] * j[1][l];
                }
                rhs[k] += jtw[k][0] * r.x + jtw[k][1] * r.y;
            }
        }
        let cov = inverse3(&normal)?;
        let mut step = [0.0; 3];
        for k in 0..3 {
            for l in 0..3 {
                step[k] += cov[k][l] * rhs[l];
            }
        }
        d += Vec2::new(step[0], step[1]);
        th += step[2];
        if step.iter().map(|v| v.abs()).fold(0.0, f64::max) < 1e-9 {
            break;
        }
    }
    let cov = inverse3(&normal)?;
    let (a, b, c) = (cov[0][0], cov[0][1], cov[1][1]);
    let (larger, _) = eigenvalues2(&[[a, b], [b, c]]);
    let posterior = PoseUncertainty {
        position_sigma_m: larger.max(0.0).sqrt(),
        heading_sigma_rad: cov[2][2].max(0.0).sqrt(),
    };
    // Consistency: the correction must be one the prior allows (99.9 % of a χ² of 3
    // degrees of freedom), and every match must agree with the corrected pose within its own
    // 99 % gate. A wrong association that slipped through pulls the pose metres away (seen
    // in `hidden-room` at 2 % odometry noise before this check: a 3.3 m jump) or leaves a
    // residual the sensor cannot explain.
    let state = [d.x, d.y, th];
    let mut prior_d2 = 0.0;
    for k in 0..3 {
        for l in 0..3 {
            prior_d2 += state[k] * p0i[k][l] * state[l];
        }
    }
    let residuals_agree = matches.iter().zip(&weights).all(|(m, w)| {
        within_gate(
            m.feature - (robot + d + Vec2::from_angle(th).rotate(m.placed - robot)),
            w,
        )
    });
    let ok = d.is_finite()
        && th.is_finite()
        && th.abs() <= MAX_HYPOTHESIS_ROTATION_RAD
        && prior_d2 < CHI2_3DOF_999
        && residuals_agree
        && posterior.position_sigma_m.is_finite()
        && posterior.heading_sigma_rad.is_finite();
    ok.then_some(PoseUpdate {
        translation: d,
        rotation_rad: th,
        posterior,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_update_recovers_a_known_error_and_shrinks_the_uncertainty() {
        let robot = Vec2::new(1.0, 1.0);
        let truth = PoseUpdate {
            translation: Vec2::new(0.04, -0.03),
            rotation_rad: 0.02,
            posterior: PoseUncertainty::default(),
        };
        let features = [
            Vec2::new(4.0, 1.5),
            Vec2::new(3.0, 3.5),
            Vec2::new(1.5, 4.0),
        ];
        // Placed by the wrong pose: the inverse of the correction applied to the truth.
        let placed: Vec<Vec2> = features
            .iter()
            .map(|f| {
                let back = *f - truth.translation - robot;
                robot + Vec2::from_angle(-truth.rotation_rad).rotate(back)
            })
            .collect();
        let prior = PoseUncertainty {
            position_sigma_m: 0.1,
            heading_sigma_rad: 0.05,
        };
        let matches: Vec<CornerMatch> = placed
            .iter()
            .zip(&features)
            .map(|(p, f)| CornerMatch {
                placed: *p,
                feature: *f,
                feature_covariance: [[1e-6, 0.0], [0.0, 1e-6]],
            })
            .collect();
        let u = map_update(robot, &prior, &matches, 1e-6, None).expect("an update");
        assert!((u.rotation_rad - truth.rotation_rad).abs() < 1e-3, "{u:?}");
        assert!((u.translation - truth.translation).length() < 2e-3, "{u:?}");
        for (p, f) in placed.iter().zip(&features) {
            assert!((u.apply(robot, *p) - *f).length() < 3e-3);
        }
        assert!(u.posterior.position_sigma_m < prior.position_sigma_m / 5.0);
        assert!(u.posterior.heading_sigma_rad < prior.heading_sigma_rad / 5.0);

        // One corner: its own position is fixed, the heading stays as unsure as it was.
        let one = map_update(robot, &prior, &matches[..1], 1e-6, None).expect("an update");
        assert!((one.apply(robot, placed[0]) - features[0]).length() < 5e-3);
        assert!(one.posterior.heading_sigma_rad > 0.5 * prior.heading_sigma_rad);

        // A match a metre away is not an error this prior allows.
        let mut wrong = matches[0];
        wrong.feature += Vec2::new(1.0, 0.0);
        assert!(map_update(robot, &prior, &[wrong], 1e-6, None).is_none());
    }
}
