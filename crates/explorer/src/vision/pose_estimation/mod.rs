//! Camera pose from world–image matches (thesis §2.7, eq 2.17–2.40).
//!
//! Odometry drifts: its error grows with the distance driven and the angle turned. Once the map
//! holds confident features, the camera pose can be measured instead: project the features into
//! the image from the odometry pose, match them to detected edges (by pixel distance and edge
//! gradient), and solve for the pose.
//!
//! **Heading from three matches.** With `k_i = (X'_i − U0)/Ku·f` (eq 2.26) and
//! `Δx_j = x_j − x_1`, `Δy_j = y_j − y_1`, subtracting the first projection from the other two
//! removes the translation (eq 2.20–2.30) and leaves
//!
//! ```text
//! w1 [k1 − k2, k1 − k3]ᵀ = [[k2Δy2 − Δx2, k2Δx2 + Δy2], [k3Δy3 − Δx3, k3Δx3 + Δy3]] [sin α, cos α]ᵀ   (eq 2.31)
//! α = atan((Q12 − H·Q22) / (H·Q21 − Q11)),   H = S1/S2                                       (eq 2.33)
//! ```
//!
//! We evaluate eq 2.33 multiplied through by `S2` — `α = atan2(S1·Q22 − S2·Q12, S2·Q11 − S1·Q21)`
//! — so `S2 = 0` is not a division by zero, and pick between `α` and `α + π` (the arctangent
//! cannot tell them apart) the one that puts the first point in front of the camera (`w1 > 0`).
//!
//! **Position from two matches.** With `α` known, each match gives one linear equation in the
//! camera position `(tx, ty)` (eq 2.36–2.38); two give the 2×2 system whose solution eq 2.40
//! writes out. Of the three pairs in a triple we use the pair with the largest `|k_i − k_j|`
//! (the determinant of eq 2.40's `[[k1, 1], [k2, 1]]`), the best conditioned.
//!
//! **Robust estimate.** `N ≥ 3` matches give `NC3` poses, some from wrong matches; their robust
//! mean is found by mean shift ([`super::mean_shift`]) over `(tx, ty, α)`, each axis divided by
//! its bandwidth so one unit window serves all three.
//!
//! **Refinement (our addition).** A triple of neighbouring features spans a small angle, so its
//! pose is sensitive to centimetre errors in the mapped features (the distance to a wall is set
//! by how far apart its corners look). From the mean-shift mode we therefore take the matches
//! that it explains (reprojection residual below `inlier_px`) and refine the pose by
//! Gauss–Newton on the pixel residuals of all of them at once (eq 2.6 as the model), which uses
//! the whole angular span of the image. The estimate is accepted only with at least
//! `min_inliers` inliers and an RMS residual below `max_rms_px`.
//!
//! **Prior (our addition).** Features on one wall lie at similar depths, and then turning the
//! camera by δ and sliding it sideways by `d·δ` leaves every bearing almost unchanged: in our
//! runs a triple with sub-pixel residuals was off by 10–15 cm and 2–3°. Given the odometry
//! prediction and its covariance, the refinement becomes the maximum a posteriori pose: pixel
//! residuals plus the prediction as a Gaussian prior (one iterated Kalman-style update). The
//! images fix what they see well, odometry the rest. With the prior, fewer than three matches
//! are used too (see [`PoseEstimationConfig::min_matches_with_prior`]): each must pass a χ
//! gate on its innovation and carry more information than the prediction already has.
//!
//! **What the images cannot correct: the scale.** Bearings are unchanged when the whole scene
//! and the camera path are scaled about any point, so the images fix the camera pose only
//! relative to the map, and the map's scale is the scale of the odometry baselines it was
//! triangulated from. A *systematic* distance error of odometry (a wheel radius 2 % off)
//! therefore scales map and path alike, and the position error it causes along the
//! displacement from where the map began, about 2 % of that displacement, stays however good
//! the matching is: on the 40-move gallery run of `tests/vision.rs` with a 2 % distance bias
//! and nothing else, odometry ends 7.9 cm off and the corrected pose 7.4 cm (heading and the
//! across-track position, which the images do see, are corrected). Only an absolute length
//! (a known object size, a range sensor, the camera height over a visible floor) could fix
//! it; the 1D scan-line camera of §2.3 has none.

mod three_matches;

pub use three_matches::{WorldImageMatch, heading_from_three, pose_from_three, position_from_two};

use super::camera::{CameraIntrinsics, project};
use super::edges::ImageEdge;
use super::features::MappedFeature;
use super::mean_shift::robust_mode;
use crate::geometry::{Pose, Vec2, wrap_angle};
use crate::linalg::{inverse3, solve3};
use serde::{Deserialize, Serialize};

/// Settings of the pose estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PoseEstimationConfig {
    /// Only features at least this confident are matched. Default 0.5.
    pub min_cf: f64,
    /// A feature matches an edge within this many pixels of its predicted pixel. Default 12.
    pub gate_px: f64,
    /// … and with gradients closer than this, grey levels. Default 40.
    pub gradient_gate: f64,
    /// At most this many matches are used (the closest); `NC3` grows fast. Default 12.
    pub max_matches: usize,
    /// Mean-shift bandwidth for the position, metres. Default 0.05.
    pub bandwidth_m: f64,
    /// Mean-shift bandwidth for the heading, radians. Default 0.02.
    pub bandwidth_rad: f64,
    /// Solutions in the winning window needed to accept the estimate. Default 3.
    pub min_support: usize,
    /// A match is an inlier of the mode when it reprojects within this many pixels. Default 3.
    pub inlier_px: f64,
    /// Inliers needed to accept the refined pose. Default 4.
    pub min_inliers: usize,
    /// Largest RMS reprojection residual of the inliers to accept the pose, pixels. Default 1.5.
    pub max_rms_px: f64,
    /// Pixel σ of a match in the refinement (the mapped features' own errors show up as pixels
    /// too). Default 1.
    pub pixel_sigma_px: f64,
    /// With a prior (the odometry prediction) this many matches suffice. Default 1. Our
    /// deviation from the thesis' three: one bearing to a mapped feature, weighed against the
    /// prediction's covariance, still corrects the heading. It matters after a turn, when
    /// only one or two mapped features remain in view: without it the turn's heading error
    /// stays uncorrected until new features are mapped from the erring pose, and then those
    /// features confirm the error for good (measured on the gallery run: frames 21–23 after
    /// the −30° turn had 1–2 matches). Fewer than three matches skip the triples and the mean
    /// shift, so each match must pass the innovation gate instead. Measured on that run
    /// (seeds 1–8, mean final error, against requiring three): 8.4 → 7.8 cm and 0.27° → 0.18°
    /// with its 2 % distance bias, 3.1 → 1.9 cm and 0.38° → 0.17° without it.
    pub min_matches_with_prior: usize,
    /// Matches used without a consensus must have innovations within this many predicted σ
    /// ([`innovation`]). Default 3.
    pub innovation_gate_sigmas: f64,
    /// Estimates farther than this from the odometry prediction are rejected, metres.
    pub max_correction_m: f64,
    /// … or turned more than this from it, radians.
    pub max_correction_rad: f64,
}

impl Default for PoseEstimationConfig {
    fn default() -> Self {
        Self {
            min_cf: 0.5,
            gate_px: 12.0,
            gradient_gate: 40.0,
            max_matches: 12,
            bandwidth_m: 0.05,
            bandwidth_rad: 0.02,
            min_support: 3,
            inlier_px: 3.0,
            min_inliers: 4,
            max_rms_px: 1.5,
            pixel_sigma_px: 1.0,
            min_matches_with_prior: 1,
            innovation_gate_sigmas: 3.0,
            max_correction_m: 0.5,
            max_correction_rad: 0.2,
        }
    }
}

/// A measured camera pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseEstimate {
    /// The robust pose.
    pub camera_in_world: Pose,
    /// Matches used.
    pub matches: usize,
    /// Triples solved.
    pub solutions: usize,
    /// Solutions inside the winning mean-shift window.
    pub support: usize,
    /// Matches used in the refinement.
    pub inliers: usize,
    /// RMS reprojection residual of the inliers, pixels.
    pub rms_residual_px: f64,
    /// Covariance of `(x, y, α)`: `(JᵀJ/σ² + P⁻¹)⁻¹`, σ = `pixel_sigma_px`, `P` the prior's
    /// covariance when one was given (otherwise that term is absent).
    pub covariance: [[f64; 3]; 3],
}

/// Reprojection residuals (pixels) of matches seen from `pose`; `None` for a point behind.
fn residuals(
    intrinsics: &CameraIntrinsics,
    pose: &Pose,
    matches: &[&WorldImageMatch],
) -> Option<Vec<f64>> {
    matches
        .iter()
        .map(|m| project(intrinsics, pose, m.point_in_world, 0.05).map(|px| px - m.pixel_x))
        .collect()
}

/// Gauss–Newton on the pixel residuals over `(x, y, α)`, from `start`; a few iterations with
/// a numerical Jacobian are plenty for three parameters.
pub fn refine_pose(
    intrinsics: &CameraIntrinsics,
    start: &Pose,
    matches: &[&WorldImageMatch],
) -> Option<(Pose, [[f64; 3]; 3])> {
    refine_pose_with_prior(intrinsics, start, matches, None, 1.0)
}

/// Gauss–Newton on the pixel residuals (σ `sigma_px`) plus, when given, a Gaussian prior on
/// `(x, y, α)` (the odometry prediction and its covariance): the maximum a posteriori pose.
/// Returns the pose and the information matrix `JᵀJ/σ² + P⁻¹` (its inverse is the covariance).
pub fn refine_pose_with_prior(
    intrinsics: &CameraIntrinsics,
    start: &Pose,
    matches: &[&WorldImageMatch],
    prior: Option<(&Pose, &[[f64; 3]; 3])>,
    sigma_px: f64,
) -> Option<(Pose, [[f64; 3]; 3])> {
    let prior = match prior {
        Some((p, c)) => Some((*p, inverse3(c)?)),
        None => None,
    };
    let w = 1.0 / (sigma_px * sigma_px).max(1e-12);
    let mut pose = *start;
    let mut normal = [[0.0; 3]; 3];
    let steps = [1e-5, 1e-5, 1e-6];
    for _ in 0..10 {
        let r0 = residuals(intrinsics, &pose, matches)?;
        let mut jac = vec![[0.0; 3]; r0.len()];
        for (k, h) in steps.iter().enumerate() {
            let mut p = pose;
            match k {
                0 => p.position.x += h,
                1 => p.position.y += h,
                _ => p.heading_rad += h,
            }
            let r = residuals(intrinsics, &p, matches)?;
            for (row, (a, b)) in jac.iter_mut().zip(r.iter().zip(&r0)) {
                row[k] = (a - b) / h;
            }
        }
        // Normal equations (JᵀJ/σ² + P⁻¹) δ = −(Jᵀr/σ² + P⁻¹ (x − x_prior)).
        let mut a = [[0.0; 3]; 3];
        let mut g = [0.0; 3];
        for (row, r) in jac.iter().zip(&r0) {
            for i in 0..3 {
                g[i] -= w * row[i] * r;
                for j in 0..3 {
                    a[i][j] += w * row[i] * row[j];
                }
            }
        }
        if let Some((p0, info)) = &prior {
            let e = [
                pose.position.x - p0.position.x,
                pose.position.y - p0.position.y,
                wrap_angle(pose.heading_rad - p0.heading_rad),
            ];
            for i in 0..3 {
                for j in 0..3 {
                    a[i][j] += info[i][j];
                    g[i] -= info[i][j] * e[j];
                }
            }
        }
        normal = a;
        let delta = solve3(&a, g)?;
        pose.position.x += delta[0];
        pose.position.y += delta[1];
        pose.heading_rad = wrap_angle(pose.heading_rad + delta[2]);
        if delta[0].hypot(delta[1]) < 1e-7 && delta[2].abs() < 1e-8 {
            break;
        }
    }
    pose.is_finite().then_some((pose, normal))
}

/// Fuses two estimates of `(x, y, α)` by their information (the product of the Gaussians):
/// `Σ = (Σa⁻¹ + Σb⁻¹)⁻¹`, `μ = Σ (Σa⁻¹ μa + Σb⁻¹ μb)`, headings compared relative to `a`.
pub fn fuse_poses(
    a: &Pose,
    cov_a: &[[f64; 3]; 3],
    b: &Pose,
    cov_b: &[[f64; 3]; 3],
) -> Option<(Pose, [[f64; 3]; 3])> {
    let ia = inverse3(cov_a)?;
    let ib = inverse3(cov_b)?;
    let mut info = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            info[i][j] = ia[i][j] + ib[i][j];
        }
    }
    let cov = inverse3(&info)?;
    let va = [a.position.x, a.position.y, 0.0];
    let vb = [
        b.position.x,
        b.position.y,
        wrap_angle(b.heading_rad - a.heading_rad),
    ];
    let mut rhs = [0.0; 3];
    for i in 0..3 {
        for j in 0..3 {
            rhs[i] += ia[i][j] * va[j] + ib[i][j] * vb[j];
        }
    }
    let mut x = [0.0; 3];
    for i in 0..3 {
        for j in 0..3 {
            x[i] += cov[i][j] * rhs[j];
        }
    }
    let pose = Pose {
        position: Vec2::new(x[0], x[1]),
        heading_rad: wrap_angle(a.heading_rad + x[2]),
    };
    pose.is_finite().then_some((pose, cov))
}

/// Matches map features to detected edges, seen from `predicted` (unique both ways, greedy by
/// pixel distance; ties by feature id then edge order). Only features with `Cf ≥ min_cf`, in
/// front of the camera and inside the image are considered.
pub fn match_features(
    intrinsics: &CameraIntrinsics,
    predicted: &Pose,
    features: &[MappedFeature],
    edges: &[ImageEdge],
    config: &PoseEstimationConfig,
    range_m: f64,
) -> Vec<WorldImageMatch> {
    let mut candidates: Vec<(f64, u32, usize, Vec2, f64)> = Vec::new();
    for f in features.iter().filter(|f| f.cf >= config.min_cf) {
        if (f.position - predicted.position).length() > range_m {
            continue;
        }
        let Some(px) = project(intrinsics, predicted, f.position, 0.05) else {
            continue;
        };
        for (ei, e) in edges.iter().enumerate() {
            let dpx = (e.pixel_x - px).abs();
            let dg: f64 = f
                .gradient
                .iter()
                .zip(&e.gradient)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            if dpx <= config.gate_px && dg <= config.gradient_gate {
                candidates.push((dpx, f.id, ei, f.position, e.pixel_x));
            }
        }
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut used_f = std::collections::BTreeSet::new();
    let mut used_e = std::collections::BTreeSet::new();
    let mut out = Vec::new();
    for (_, id, ei, pos, px) in candidates {
        if used_f.contains(&id) || used_e.contains(&ei) {
            continue;
        }
        used_f.insert(id);
        used_e.insert(ei);
        out.push(WorldImageMatch {
            point_in_world: pos,
            pixel_x: px,
            feature_id: id,
            edge_index: ei,
        });
    }
    out.sort_by_key(|m| m.feature_id);
    out
}

/// The innovation of one match seen from `predicted`: the pixel residual `r` and the
/// variance the prediction gives it, `J P Jᵀ` (pixels²), `J` the gradient of the feature's
/// pixel over `(x, y, α)` and `P` the prediction's covariance; `None` for a point behind the
/// camera. `|r| / √(J P Jᵀ + σ²)` is the χ test of a Kalman update.
pub fn innovation(
    intrinsics: &CameraIntrinsics,
    predicted: &Pose,
    covariance: &[[f64; 3]; 3],
    m: &WorldImageMatch,
) -> Option<(f64, f64)> {
    let at = |p: &Pose| project(intrinsics, p, m.point_in_world, 0.05);
    let px0 = at(predicted)?;
    let steps = [1e-5, 1e-5, 1e-6];
    let mut j = [0.0; 3];
    for (k, h) in steps.iter().enumerate() {
        let mut p = *predicted;
        match k {
            0 => p.position.x += h,
            1 => p.position.y += h,
            _ => p.heading_rad += h,
        }
        j[k] = (at(&p)? - px0) / h;
    }
    let mut var = 0.0;
    for (a, ja) in j.iter().enumerate() {
        for (b, jb) in j.iter().enumerate() {
            var += ja * covariance[a][b] * jb;
        }
    }
    let r = px0 - m.pixel_x;
    (r.is_finite() && var.is_finite()).then_some((r, var.max(0.0)))
}

/// The robust camera pose from `matches` (all `NC3` triples, mean shift), or `None` when there
/// are fewer than three matches, too little support, or the result strays too far from
/// `predicted`.
///
/// With `prior_covariance` the refinement is the maximum a posteriori pose given the
/// prediction as a Gaussian prior (see the module doc); then `min_matches_with_prior` matches
/// suffice, and with fewer than three or a mean-shift mode with too little support the
/// matches that pass the innovation gate are refined from the prediction.
pub fn estimate_pose(
    intrinsics: &CameraIntrinsics,
    predicted: &Pose,
    matches: &[WorldImageMatch],
    config: &PoseEstimationConfig,
    prior_covariance: Option<&[[f64; 3]; 3]>,
) -> Option<PoseEstimate> {
    let m: Vec<&WorldImageMatch> = matches.iter().take(config.max_matches).collect();
    let fewest = if prior_covariance.is_some() {
        config.min_matches_with_prior.max(1)
    } else {
        3
    };
    if m.len() < fewest {
        return None;
    }
    let mut solutions: Vec<[f64; 3]> = Vec::new();
    for a in 0..m.len() {
        for b in (a + 1)..m.len() {
            for c in (b + 1)..m.len() {
                if let Some(p) = pose_from_three(intrinsics, [m[a], m[b], m[c]]) {
                    // Heading relative to the prediction, so wrapping never splits a cluster.
                    let dh = wrap_angle(p.heading_rad - predicted.heading_rad);
                    solutions.push([
                        p.position.x / config.bandwidth_m,
                        p.position.y / config.bandwidth_m,
                        dh / config.bandwidth_rad,
                    ]);
                }
            }
        }
    }
    let mode = robust_mode(&solutions, 1.0, 200).filter(|m| m.support >= config.min_support);
    let (start, inliers): (Pose, Vec<&WorldImageMatch>) = match (mode, prior_covariance) {
        (Some(mode), _) => {
            let mode_pose = Pose {
                position: Vec2::new(mode.mean[0], mode.mean[1]) * config.bandwidth_m,
                heading_rad: wrap_angle(
                    predicted.heading_rad + mode.mean[2] * config.bandwidth_rad,
                ),
            };
            let inliers = m
                .iter()
                .copied()
                .filter(|x| {
                    project(intrinsics, &mode_pose, x.point_in_world, 0.05)
                        .is_some_and(|px| (px - x.pixel_x).abs() <= config.inlier_px)
                })
                .collect();
            (mode_pose, inliers)
        }
        (None, Some(cov)) => {
            // No consensus vouches for these matches (fewer than three, or no mode with enough
            // support): keep those whose innovation agrees with the prediction's covariance.
            // With fewer than three, a match must also tell more than the prediction does
            // (`J P Jᵀ ≥ σ²`): otherwise it would only bring its feature's own error in.
            let var_px = config.pixel_sigma_px.powi(2);
            let few = m.len() < 3;
            let gated = m
                .iter()
                .copied()
                .filter(|x| {
                    innovation(intrinsics, predicted, cov, x).is_some_and(|(r, var)| {
                        r.abs() <= config.innovation_gate_sigmas * (var + var_px).sqrt()
                            && (!few || var >= var_px)
                    })
                })
                .collect();
            (*predicted, gated)
        }
        (None, None) => return None,
    };
    let needed = if prior_covariance.is_some() {
        fewest
    } else {
        config.min_inliers.max(3)
    };
    if inliers.len() < needed {
        return None;
    }
    let sigma_px = config.pixel_sigma_px.max(1e-3);
    let prior = prior_covariance.map(|c| (predicted, c));
    let (pose, info) = refine_pose_with_prior(intrinsics, &start, &inliers, prior, sigma_px)?;
    let r = residuals(intrinsics, &pose, &inliers)?;
    let rms = (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt();
    if rms.is_nan() || rms > config.max_rms_px {
        return None;
    }
    let covariance = inverse3(&info)?;
    let moved = (pose.position - predicted.position).length();
    let turned = wrap_angle(pose.heading_rad - predicted.heading_rad).abs();
    if !pose.is_finite() || moved > config.max_correction_m || turned > config.max_correction_rad {
        return None;
    }
    Some(PoseEstimate {
        camera_in_world: pose,
        matches: m.len(),
        solutions: solutions.len(),
        support: mode.map_or(0, |m| m.support),
        inliers: inliers.len(),
        rms_residual_px: rms,
        covariance,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn matches_for(cam: &Pose, pts: &[Vec2]) -> Vec<WorldImageMatch> {
        let k = CameraIntrinsics::default();
        pts.iter()
            .enumerate()
            .map(|(i, p)| WorldImageMatch {
                point_in_world: *p,
                pixel_x: project(&k, cam, *p, 0.01).unwrap(),
                feature_id: i as u32,
                edge_index: i,
            })
            .collect()
    }

    proptest! {
        #[test]
        fn three_matches_recover_the_pose(x in -3.0f64..3.0, y in -3.0f64..3.0, h in -3.1f64..3.1,
                                          b in prop::array::uniform3(-0.45f64..0.45),
                                          r in prop::array::uniform3(1.0f64..5.0)) {
            prop_assume!((b[0] - b[1]).abs() > 0.05 && (b[0] - b[2]).abs() > 0.05 && (b[1] - b[2]).abs() > 0.05);
            let cam = Pose::new(x, y, h);
            let pts: Vec<Vec2> = (0..3).map(|i| cam.transform_point(Vec2::from_angle(b[i]) * r[i])).collect();
            let m = matches_for(&cam, &pts);
            let k = CameraIntrinsics::default();
            if let Some(p) = pose_from_three(&k, [&m[0], &m[1], &m[2]]) {
                prop_assert!((p.position - cam.position).length() < 1e-6, "{p:?} vs {cam:?}");
                prop_assert!(wrap_angle(p.heading_rad - cam.heading_rad).abs() < 1e-6);
            } else {
                // Only a degenerate configuration (the three points on a circle through the
                // camera) may fail; it must not be the common case.
                prop_assume!(false);
            }
        }
    }

    #[test]
    fn robust_estimate_ignores_a_wrong_match() {
        let cam = Pose::new(1.0, 2.0, 0.4);
        let pts: Vec<Vec2> = [
            (-0.4, 2.0),
            (-0.2, 3.5),
            (0.0, 2.5),
            (0.15, 4.0),
            (0.3, 3.0),
            (0.42, 2.2),
        ]
        .iter()
        .map(|(b, r)| cam.transform_point(Vec2::from_angle(*b) * *r))
        .collect();
        let mut m = matches_for(&cam, &pts);
        m[2].pixel_x += 25.0; // a wrong match
        let predicted = Pose::new(1.1, 1.95, 0.45);
        let est = estimate_pose(
            &CameraIntrinsics::default(),
            &predicted,
            &m,
            &PoseEstimationConfig::default(),
            None,
        )
        .unwrap();
        assert!(
            (est.camera_in_world.position - cam.position).length() < 0.01,
            "{est:?}"
        );
        assert!(wrap_angle(est.camera_in_world.heading_rad - cam.heading_rad).abs() < 0.005);
        assert_eq!(est.solutions, 20);
    }

    /// The covariance of a prediction with σ 1 cm in position and `sigma_heading_rad`.
    fn prior(sigma_heading_rad: f64) -> [[f64; 3]; 3] {
        [
            [1e-4, 0.0, 0.0],
            [0.0, 1e-4, 0.0],
            [0.0, 0.0, sigma_heading_rad * sigma_heading_rad],
        ]
    }

    #[test]
    fn one_match_with_a_prior_corrects_the_heading() {
        let cam = Pose::new(1.0, 2.0, 0.4);
        let m = matches_for(&cam, &[cam.transform_point(Vec2::new(3.0, 0.2))]);
        // Predicted 1° off with a heading σ of 1°: one bearing is worth more than the prior.
        let predicted = Pose::new(1.0, 2.0, 0.4 + 1f64.to_radians());
        let c = prior(1f64.to_radians());
        let est = estimate_pose(
            &CameraIntrinsics::default(),
            &predicted,
            &m,
            &PoseEstimationConfig::default(),
            Some(&c),
        )
        .expect("one informative match");
        let before = wrap_angle(predicted.heading_rad - cam.heading_rad).abs();
        let after = wrap_angle(est.camera_in_world.heading_rad - cam.heading_rad).abs();
        assert!(after < 0.2 * before, "{after} rad vs {before} rad");
        assert_eq!(est.inliers, 1);
    }

    #[test]
    fn one_match_is_refused_when_uninformative_or_inconsistent() {
        let k = CameraIntrinsics::default();
        let cam = Pose::new(1.0, 2.0, 0.4);
        let m = matches_for(&cam, &[cam.transform_point(Vec2::new(3.0, 0.2))]);
        let cfg = PoseEstimationConfig::default();
        // The prediction already knows the heading to 0.01° (a fraction of a pixel).
        let tight = prior(0.01f64.to_radians());
        assert!(estimate_pose(&k, &cam, &m, &cfg, Some(&tight)).is_none());
        // 30 px away from where a 1° heading σ (≈ 5 px) puts it: outside the χ gate.
        let mut wild = m.clone();
        wild[0].pixel_x += 30.0;
        let loose = prior(1f64.to_radians());
        assert!(estimate_pose(&k, &cam, &wild, &cfg, Some(&loose)).is_none());
        // Without a prior one match is never enough.
        assert!(estimate_pose(&k, &cam, &m, &cfg, None).is_none());
    }
}
