//! Step 3 of the map builder (thesis §2.7, fused with the prediction; see the parent module's
//! doc for the deviation and the loop closure): match the map's confident features to this
//! image's edges within a gate that grows with the prediction's doubt, solve for the camera
//! pose with the prediction as prior, and update the two pose covariances.

use super::Mapper;
use super::covariance::{floored, shear};
use crate::geometry::{Pose, Vec2};
use crate::linalg::{add3, is_positive_definite3, sub3, trace3};
use crate::vision::camera::project;
use crate::vision::edges::ImageEdge;
use crate::vision::pose_estimation::{
    PoseEstimate, PoseEstimationConfig, WorldImageMatch, estimate_pose, match_features,
};
use std::collections::BTreeMap;

use super::MapperConfig;

/// The prior against an older map replaces the relative one only when its trace is at least
/// this many times larger. When the pose was last corrected against the same features the two
/// agree up to rounding and to where the anchor is carried from (the corrected or the
/// predicted position), and then the relative prior is kept: with a ratio of 1 the weaker of
/// two near-equal priors let the noise-free straight traverse of `basic` map its corners
/// with an RMS of 5.1 cm instead of 4.6 cm. Ratios 1.5–4 give the same results on the
/// `tests/vision.rs` runs; a loop closing makes the difference many times larger.
const LOOP_CLOSURE_TRACE_RATIO: f64 = 2.0;

/// The matching gate for a prediction of covariance `c`, pixels: the configured gate widened
/// by 3σ of the heading and 3σ of the position seen at 2 m, in pixels (capped at 60 px).
fn gate_px(cfg: &MapperConfig, c: &[[f64; 3]; 3]) -> f64 {
    let widen_px = 3.0
        * cfg.intrinsics.ku_f_px
        * (c[2][2].max(0.0).sqrt() + c[0][0].max(c[1][1]).max(0.0).sqrt() / 2.0);
    (cfg.pose.gate_px + widen_px).min(60.0)
}

/// The prediction's uncertainty relative to a map anchored with `anchor` (carried to the
/// prediction), given its world covariance `pose_covariance` and its covariance relative to
/// the map it was last corrected against, `relative_covariance`. Usually the matched map was
/// built since the last correction, and that is the relative covariance. When the map is
/// older and better known in the world than the last one (a loop closed), the prediction is
/// less sure of its place in *it*: its world covariance less the anchor, if that difference
/// is a covariance at all and clearly the larger ([`LOOP_CLOSURE_TRACE_RATIO`]).
fn prior_against(
    pose_covariance: &[[f64; 3]; 3],
    relative_covariance: &[[f64; 3]; 3],
    anchor: &[[f64; 3]; 3],
) -> [[f64; 3]; 3] {
    let relative = floored(*relative_covariance);
    let against_anchor = floored(sub3(pose_covariance, anchor));
    if is_positive_definite3(&against_anchor)
        && trace3(&against_anchor) > LOOP_CLOSURE_TRACE_RATIO * trace3(&relative)
    {
        sub3(pose_covariance, anchor)
    } else {
        *relative_covariance
    }
}

/// The world uncertainty of the matched map as seen at a camera at `camera_position`: each
/// matched feature's anchor (in `anchors`, by feature id) carried rigidly from where it was
/// taken to here (an error of the anchor pose moves the whole map built from it, and a camera
/// placed exactly in that map moves with it: [`shear`]); of those, the best known (smallest
/// trace). Zero when no matched feature has an anchor.
fn map_anchor(
    anchors: &BTreeMap<u32, (Vec2, [[f64; 3]; 3])>,
    matches: &[WorldImageMatch],
    camera_position: Vec2,
) -> [[f64; 3]; 3] {
    matches
        .iter()
        .filter_map(|m| anchors.get(&m.feature_id))
        .map(|(at, c)| shear(c, camera_position - *at))
        .min_by(|a, b| trace3(a).total_cmp(&trace3(b)))
        .unwrap_or([[0.0; 3]; 3])
}

impl Mapper {
    /// The prediction's uncertainty relative to a map anchored with `anchor` ([`prior_against`]).
    fn prior(&self, anchor: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        prior_against(&self.pose_covariance, &self.relative_covariance, anchor)
    }

    /// Corrects the `predicted` camera pose from the map features this image's `edges` show
    /// (§2.7); the measured pose when there was one. A correction becomes the relative
    /// covariance, and the world covariance the map's anchor plus it when that is the smaller.
    ///
    /// Candidates are found within the widest gate, that of the world covariance (a closing
    /// loop's features may be that far off), and each kept within its own feature's gate
    /// ([`prior_against`]).
    pub(super) fn correct_pose(
        &mut self,
        edges: &[ImageEdge],
        predicted: &Pose,
    ) -> Option<PoseEstimate> {
        let cfg = self.config;
        let pose_cfg = PoseEstimationConfig {
            gate_px: gate_px(&cfg, &self.pose_covariance)
                .max(gate_px(&cfg, &self.relative_covariance)),
            ..cfg.pose
        };
        let matches: Vec<_> = match_features(
            &cfg.intrinsics,
            predicted,
            &self.features,
            edges,
            &pose_cfg,
            cfg.accumulator.range_m,
        )
        .into_iter()
        .filter(|m| {
            let anchor = map_anchor(&self.anchors, std::slice::from_ref(m), predicted.position);
            let gate_px = gate_px(&cfg, &self.prior(&anchor));
            project(&cfg.intrinsics, predicted, m.point_in_world, 0.05)
                .is_some_and(|px| (px - m.pixel_x).abs() <= gate_px)
        })
        .collect();
        let anchor = map_anchor(&self.anchors, &matches, predicted.position);
        let prior = floored(self.prior(&anchor));
        let estimate = estimate_pose(
            &cfg.intrinsics,
            predicted,
            &matches,
            &pose_cfg,
            cfg.fuse_pose.then_some(&prior),
        )?;
        self.relative_covariance = estimate.covariance;
        // In the world the pose is now as well known as the map plus the pose relative to it,
        // and never worse than the prediction was.
        let world = add3(&anchor, &estimate.covariance);
        if trace3(&world) < trace3(&self.pose_covariance) {
            self.pose_covariance = world;
        }
        Some(estimate)
    }
}
