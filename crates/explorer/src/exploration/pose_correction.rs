//! The explorer's own pose uncertainty: how far odometry may have carried it from the truth,
//! how it corrects the drift against the world map, and how much clearance the planner keeps
//! for what is left.
//!
//! **Drift.** The thesis' corner experiments (Ch 4–5) assume perfect odometry. A real robot's
//! wheels report each drive with an error proportional to its length and each rotation with an
//! error proportional to its angle ([`OdometryModel`], the same model the simulator draws
//! from). Integrated move after move, the heading error grows with the square root of the
//! rotations, and every metre driven with a wrong heading moves the position sideways:
//!
//! ```text
//! σθ² ← σθ² + (σr·|rotate|)² + (σr·|turn|)²
//! σp² ← σp² + (σd·L)² + (L·σθ)²          (L: the drive, σθ: heading σ at the drive)
//! ```
//!
//! **Correction (our addition: Chapter 2's pose estimation, in the corner sensor's terms).**
//! The camera re-observes corners that are already in the map (established: seen at least
//! twice). Placed with the odometry pose, each lies a little away from its feature; the pose
//! correction is the maximum a posteriori estimate given the odometry prediction and those
//! residuals ([`map_update`]: one iterated extended-Kalman update of the pose, the map held
//! fixed). Matching comes first, and is where a naive corrector goes wrong:
//!
//! * **Rich views** (three or more corners): every pair of observations paired with two
//!   features as far apart proposes a rigid motion; the one that brings most observations
//!   onto distinct features wins ([`hypothesis_fit`], two-point RANSAC, exhaustive and so
//!   deterministic). Nearest-neighbour matching fails at a heading error of a few degrees,
//!   which moves a corner 3 m away past its neighbours.
//! * **Poor views** (one or two corners, most views of a 60° camera in `basic`): each
//!   observation is matched when exactly one feature lies within the 99 % Mahalanobis gate of
//!   its predicted residual, and no other observation claims it ([`compatible_matches`]). A
//!   single corner then still fixes what it can — its own position — and leaves the rest to
//!   the prior. Before, with corrections only from three corners, 60 % of views went
//!   uncorrected and the heading error reached 20° after a few unobserved half-turns.
//!
//! A correction is refused when it is one the prior does not allow (χ² of 3 degrees of
//! freedom, 99.9 %) or when a match disagrees with the corrected pose beyond its own gate.
//! The posterior covariance becomes the new uncertainty. The residual covariance holds the
//! feature's own covariance, and a feature placed from a doubted pose carries that doubt
//! (`Explorer::observe`: the position σ in every direction and the heading σ times the range
//! across the ray), so a correction against a feature mapped late in a drift does not claim
//! the accuracy of one mapped at the start. The map is not re-optimised (no SLAM back end):
//! drift accumulated before a corner was first seen stays in that corner.
//!
//! With a perfect odometry model (σd = σr = 0, the thesis setting and the default) the
//! explorer believes its odometry and never corrects: its results are those of the thesis
//! experiments, bit for bit.
//!
//! **Clearance.** A path is checked with the robot's radius, the fixed safety margin, and
//! `k` standard deviations of where the robot may really be at the end of the move: the pose
//! uncertainty so far plus the move's own execution error — the rotation's error times the
//! drive (sideways) and the drive's error (along). See [`clearance_margin_m`].

use crate::robot::Move;
use serde::{Deserialize, Serialize};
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

/// What the explorer believes about its odometry (a robot's data sheet). Default: perfect.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OdometryModel {
    /// Standard deviation of a drive, as a fraction of its length.
    pub distance_sigma_fraction: f64,
    /// Standard deviation of a rotation, radians per radian rotated.
    pub rotation_sigma_rad_per_rad: f64,
}

impl OdometryModel {
    /// True when the odometry is taken as exact (no drift, no correction).
    pub fn is_perfect(&self) -> bool {
        !(self.distance_sigma_fraction > 0.0 || self.rotation_sigma_rad_per_rad > 0.0)
    }
}

pub use crate::robot::PoseUncertainty;

impl PoseUncertainty {
    /// The uncertainty after executing `mv` with odometry `model` (the propagation above).
    pub fn after_move(self, mv: &Move, model: &OdometryModel) -> Self {
        let sr = model.rotation_sigma_rad_per_rad.max(0.0);
        let sd = model.distance_sigma_fraction.max(0.0);
        let rotate = sr * mv.rotate_rad.abs();
        let heading_at_drive = (self.heading_sigma_rad.powi(2) + rotate.powi(2)).sqrt();
        let drive = mv.drive_m.max(0.0);
        let position = (self.position_sigma_m.powi(2)
            + (sd * drive).powi(2)
            + (drive * heading_at_drive).powi(2))
        .sqrt();
        let heading = (heading_at_drive.powi(2) + (sr * mv.turn_rad.abs()).powi(2)).sqrt();
        let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
        Self {
            position_sigma_m: finite(position),
            heading_sigma_rad: finite(heading),
        }
    }
}

/// Extra clearance for uncertainty on a straight path from `from` to `to`, metres:
/// `k · √(σp² + (L·√(σθ² + (σr·|ρ|)²))² + (σd·L)²)` with `L` the drive, `ρ` the rotation
/// before it (from `heading_rad` to the drive direction; π when `from` is not the robot's
/// position, `robot_at_from` false, as for a later leg of a multi-leg path). Zero with a
/// perfect odometry model and no uncertainty.
pub fn clearance_margin_m(
    uncertainty: &PoseUncertainty,
    model: &OdometryModel,
    k_sigma: f64,
    from: Vec2,
    to: Vec2,
    heading_rad: f64,
    robot_at_from: bool,
) -> f64 {
    let d = to - from;
    let drive = d.length();
    let rotation = if !robot_at_from {
        std::f64::consts::PI
    } else if drive > 1e-9 {
        vantage_geometry::angle_between(heading_rad, d.y.atan2(d.x)).abs()
    } else {
        0.0
    };
    let after = uncertainty.after_move(
        &Move {
            rotate_rad: rotation,
            drive_m: drive,
            turn_rad: 0.0,
        },
        model,
    );
    let margin = k_sigma.max(0.0) * after.position_sigma_m;
    if margin.is_finite() { margin } else { 0.0 }
}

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
/// point onto its `to` point (the 2-D Kabsch solution above). `None` for fewer than two pairs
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

/// A re-observed corner: where the view placed it from the estimated pose, and the map
/// feature it was matched to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerMatch {
    /// The observation placed in the map frame with the pose estimate.
    pub placed: Vec2,
    /// The matched feature's position.
    pub feature: Vec2,
    /// The matched feature's covariance (its own doubt, part of the residual's).
    pub feature_covariance: [[f64; 2]; 2],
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

fn inverse3(m: [[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    // Only symmetric matrices are inverted here, so row/column order does not matter.
    let g = glam::DMat3::from_cols_array_2d(&m);
    let det = g.determinant();
    if !(det.is_finite() && det.abs() > 1e-300) {
        return None;
    }
    let inv = g.inverse().to_cols_array_2d();
    inv.iter().flatten().all(|v| v.is_finite()).then_some(inv)
}

fn inverse2(m: [[f64; 2]; 2]) -> Option<[[f64; 2]; 2]> {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if !(det.is_finite() && det.abs() > 1e-300) {
        return None;
    }
    Some([
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ])
}

/// The prior covariance of `δ`: position doubt in every direction, heading doubt.
fn prior_covariance(prior: &PoseUncertainty) -> [[f64; 3]; 3] {
    let p = prior.position_sigma_m.powi(2).max(MIN_PRIOR_VARIANCE);
    let h = prior.heading_sigma_rad.powi(2).max(MIN_PRIOR_VARIANCE);
    [[p, 0.0, 0.0], [0.0, p, 0.0], [0.0, 0.0, h]]
}

/// The 2 × 3 Jacobian of a placed point `p` with respect to `δ` at rotation `rotation_rad`
/// about `robot`: `[I | perp(R(dθ)(p − robot))]`.
fn jacobian(robot: Vec2, p: Vec2, rotation_rad: f64) -> [[f64; 3]; 2] {
    let arm = Vec2::from_angle(rotation_rad).rotate(p - robot);
    [[1.0, 0.0, -arm.y], [0.0, 1.0, arm.x]]
}

/// The residual covariance `J P Jᵀ + Rᵢ` of one match at the prior.
fn innovation_covariance(p: &[[f64; 3]; 3], j: &[[f64; 3]; 2], r: &[[f64; 2]; 2]) -> [[f64; 2]; 2] {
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

/// True when the residual `r` lies within the 99 % gate of the covariance whose inverse is
/// `information`: `rᵀ Σ⁻¹ r < χ²₂(99 %)`.
fn within_gate(r: Vec2, information: &[[f64; 2]; 2]) -> bool {
    let d2 = r.x * (information[0][0] * r.x + information[0][1] * r.y)
        + r.y * (information[1][0] * r.x + information[1][1] * r.y);
    d2.is_finite() && d2 < CHI2_2DOF_99
}

fn residual_covariance(observation_var: f64, c: &[[f64; 2]; 2]) -> [[f64; 2]; 2] {
    [
        [observation_var + c[0][0].max(0.0), c[0][1]],
        [c[1][0], observation_var + c[1][1].max(0.0)],
    ]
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
    features: &[(Vec2, [[f64; 2]; 2])],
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
                    let Some(si) = inverse2(s) else {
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

/// The maximum a posteriori pose correction from re-observed corners: the odometry prior
/// (`δ ~ N(0, diag(σp², σp², σθ²))`) times one Gaussian likelihood per match (residual
/// `feature − placed(δ)`, covariance the sensor's variance plus the feature's), solved by
/// Gauss–Newton from `start` (a rigid fit's correction, or zero). The posterior covariance is
/// the inverse of the final normal matrix; its position part's larger eigenvalue and its
/// heading variance become the new [`PoseUncertainty`]. This is one step of an extended
/// Kalman filter, iterated (the heading enters non-linearly), without a map in the state: the
/// map is not re-estimated, only the pose (see the module docs).
///
/// Unlike a rigid fit, which needs [`MIN_MATCHES`] corners, one or two matches give an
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
    let p0i = inverse3(p0)?;
    let weights: Vec<[[f64; 2]; 2]> = matches
        .iter()
        .map(|m| inverse2(residual_covariance(observation_var, &m.feature_covariance)))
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
        let cov = inverse3(normal)?;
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
    let cov = inverse3(normal)?;
    let (a, b, c) = (cov[0][0], cov[0][1], cov[1][1]);
    let larger = 0.5 * (a + c) + (0.25 * (a - c).powi(2) + b * b).sqrt();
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

    #[test]
    fn uncertainty_grows_with_moves_and_not_without_noise() {
        let mv = Move {
            rotate_rad: 1.0,
            drive_m: 1.0,
            turn_rad: 0.5,
        };
        let model = OdometryModel {
            distance_sigma_fraction: 0.02,
            rotation_sigma_rad_per_rad: 0.02,
        };
        let a = PoseUncertainty::default().after_move(&mv, &model);
        let b = a.after_move(&mv, &model);
        assert!(a.position_sigma_m > 0.0 && b.position_sigma_m > a.position_sigma_m);
        assert!(b.heading_sigma_rad > a.heading_sigma_rad);
        let none = PoseUncertainty::default().after_move(&mv, &OdometryModel::default());
        assert_eq!(none, PoseUncertainty::default());
        let m = clearance_margin_m(&a, &model, 2.0, Vec2::ZERO, Vec2::X, 0.0, true);
        assert!(m >= 2.0 * a.position_sigma_m);
        let none_m = clearance_margin_m(
            &PoseUncertainty::default(),
            &OdometryModel::default(),
            2.0,
            Vec2::ZERO,
            Vec2::X,
            1.0,
            true,
        );
        assert!(none_m.abs() < 1e-15, "{none_m}");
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
