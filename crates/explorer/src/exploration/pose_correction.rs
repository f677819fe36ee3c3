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
//! The camera re-observes corners that are already in the map. Each observation, placed with
//! the odometry pose, lies a little away from its map feature; the rigid motion (rotation θ
//! about the camera, translation t) that best moves the observed points onto their features in
//! the least-squares sense is the pose error (2-D Kabsch/Umeyama: centroids q̄, f̄,
//! θ = atan2(Σ (qᵢ − q̄) × (fᵢ − f̄), Σ (qᵢ − q̄)·(fᵢ − f̄)), t = f̄ − R(θ) q̄). Matches are the
//! nearest established features (seen at least twice) within a gate that widens with σp; one
//! iterative outlier rejection follows (the worst residual is dropped while it is above 2 cm
//! and 3 × the RMS of the others), and the
//! estimate needs [`MIN_MATCHES`] matches, a bounded size and a rotation within
//! [`MAX_CORRECTION_RAD`]. It is applied to the pose before the view enters the map, so the
//! re-observed corners merge with their features instead of becoming duplicates, and the
//! uncertainty restarts from the fit's standard error. The map is not re-optimised (no SLAM
//! back end): drift accumulated before a corner was first seen stays in that corner.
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

/// Fewest matched corners for a pose correction.
pub const MIN_MATCHES: usize = 3;

/// Largest rotation a correction may apply, radians (a larger one means wrong matches).
pub const MAX_CORRECTION_RAD: f64 = 0.1;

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

/// The explorer's pose uncertainty since its last correction.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseUncertainty {
    /// Position standard deviation, metres.
    pub position_sigma_m: f64,
    /// Heading standard deviation, radians.
    pub heading_sigma_rad: f64,
}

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
            out.push((i, features[j]));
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
        return (fit.rotation_rad.abs() <= MAX_CORRECTION_RAD
            && fit.translation.length() <= max_shift_m)
            .then_some(fit);
    }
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
