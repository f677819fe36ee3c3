//! The frame-by-frame map builder (thesis §2.3–§2.7 put together).
//!
//! For each new image with its odometry reading:
//!
//! 1. detect the vertical edges on the central scan lines ([`super::edges`]);
//! 2. predict the camera pose: the last pose used for mapping moved by the odometry increment
//!    since the last frame;
//! 3. optionally correct it (§2.7): match confident map features to the edges and solve for
//!    the pose from all triples ([`super::pose_estimation`]); the corrected pose is used from
//!    here on, and the next prediction starts from it, so odometry drift does not accumulate.
//!    Deviation: the thesis replaces the odometry pose by the measured one. Measured from the
//!    features of one wall, the distance to that wall is poorly determined (centimetre errors
//!    in the mapped corners move it by many centimetres), and replacing made our runs *worse*
//!    than odometry. We fuse instead: the prediction carries a covariance grown by the odometry
//!    noise model ([`MapperConfig::odometry_noise`]) and enters the pose refinement as a prior
//!    (the maximum a posteriori pose, one iterated Kalman-style update; no filter state beyond
//!    the pose and its covariance).
//!    **Loop closure.** A corrected pose is only as well placed in the world as the map it
//!    was matched against, and that map was built from poses that had drifted. So the mapper
//!    keeps two covariances: the pose relative to the map it was last corrected against (the
//!    refinement's, grown by odometry: the usual prior), and the pose in the world. Every
//!    feature remembers the world covariance of the pose it was first mapped from (its
//!    anchor), carried rigidly to wherever it is seen from. A correction leaves the world
//!    covariance at the anchor plus the relative covariance (never above the prediction's), so
//!    matching the map just built no longer pretends to remove the drift; and when the matched
//!    features are older and better anchored than the relative prior admits (the robot is
//!    back where it started), the prior is the world covariance less the anchor, and the
//!    images may undo the loop's drift. Both covariances are carried through each odometry
//!    step to first order (`F P Fᵀ + Q`), keeping the correlation a heading error builds
//!    with the position it sweeps sideways, so a heading corrected at the loop's end corrects
//!    that position too; and each match is gated by the prediction's uncertainty relative
//!    to its own feature (a closing loop's features may be as far off as the world
//!    covariance allows). Measured on the 40-move loop of `tests/vision.rs` (mean final
//!    error, against odometry's 6.0 cm and 4.65°): seeds 1–8 went from 5.8 cm and 3.78° to
//!    2.1 cm and 0.39° (without the anchors, with the rest: 5.8 cm, 3.76°). On the noisy
//!    gallery zig-zag seeds 1–8 end at 7.9 cm (was 7.8) and 0.17° (was 0.18°); on the
//!    held-out seeds 9–16 at 7.5 cm (was 7.6) and 0.12° (was 0.04°; odometry 7.8 cm,
//!    0.30°), a cost of these changes that stays with the anchors switched off;
//! 4. back-project the edges (eq 2.8–2.11) and add the evidence of every pair of lines from this
//!    view and the previous one to the accumulator (eq 2.12–2.15) — and, with
//!    [`MapperConfig::pair_window`] above 1, of this view and each of the views before that
//!    (a deviation that widens the baseline of in-place scans; see there);
//!    Deviation: the thesis back-projects each view from its own (corrected) pose. Two views
//!    0.1 m apart see a feature 3 m away under a parallax of only ~2°, so a relative heading
//!    error of 0.06° between the two poses already moves the intersection ~3 % (9 cm) in
//!    depth; the corrected poses jitter by that much from frame to frame, while odometry's
//!    heading change over a straight drive is nearly exact. So when the odometry step's
//!    heading variance is below that of the two corrected poses (their sum), the previous
//!    view is placed by the odometry step back from this frame's pose: the pair keeps
//!    odometry's relative geometry and the correction's place in the world. Over a turn
//!    (σ ∝ the angle) the corrected poses are kept. Measured on the noisy gallery run of
//!    `tests/vision.rs` (seeds 1–8, mean final error): 8.1 → 7.8 cm and 0.19° → 0.18° with
//!    its 2 % distance bias, 2.4 → 1.9 cm and 0.25° → 0.17° without it; on the straight
//!    traverse of `basic` (render seeds 1–8) the mean corner RMS stays 3.4 cm;
//! 5. extract the accumulator's peaks, keep those with `Cf > 0` (eq 2.13) and merge them into the
//!    feature list by the Bhattacharyya distance (eq 2.16), fusing the Gaussians;
//! 6. refresh every feature's `S`, `V` and `Cf`, and report which features this image saw.
//!
//! The output of each frame ([`FrameOutput`]) is what the world map needs: the camera pose used,
//! the current features, and the ids seen in this image (the visibility lines of eq 4.1).
//!
//! [`Mapper::process_frame`] runs the steps in order, each a function of its own: step 1 is
//! `edges::detect_vertical_edges`; step 2 `Mapper::predict`, with the pose algebra in
//! `covariance` (pure); step 3 in `correction` (the matching gate, the loop-closure prior,
//! the map's anchor); step 4 in `evidence` (back-projection, the pair geometry, the pair
//! evidence); steps 5–6 in `merging` (the peaks merged into features, `S`, `V`, `Cf`, the
//! features seen).

mod config;
mod correction;
mod covariance;
mod evidence;
mod merging;

pub use config::MapperConfig;

use super::accumulator::{Accumulator, ViewCone};
use super::edges::{ImageEdge, ScanLines, detect_vertical_edges};
use super::features::MappedFeature;
use super::pose_estimation::PoseEstimate;
use crate::geometry::{Pose, Vec2};
use evidence::{MappedView, back_project, line_error_model, odometry_placed_previous};
use serde::{Deserialize, Serialize};

/// What one frame produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameOutput {
    /// Frame number, from 0.
    pub frame: usize,
    /// The odometry reading given for this frame (camera pose in the odometry frame).
    pub odometry_camera_in_world: Pose,
    /// The prediction from the last mapped pose plus the odometry increment.
    pub predicted_camera_in_world: Pose,
    /// The camera pose used for mapping (corrected when the correction succeeded).
    pub camera_in_world: Pose,
    /// The pose measured from map features, when there was one.
    pub pose_estimate: Option<PoseEstimate>,
    /// The edges detected.
    pub edges: Vec<ImageEdge>,
    /// Peaks extracted from the accumulator this frame.
    pub peaks: usize,
    /// Features matched to an edge of this image, or updated from it (sorted ids).
    pub seen_feature_ids: Vec<u32>,
    /// Features created this frame (sorted ids).
    pub new_feature_ids: Vec<u32>,
    /// Every feature of the map after this frame, by id.
    pub features: Vec<MappedFeature>,
}

/// The incremental map builder.
#[derive(Debug, Clone)]
pub struct Mapper {
    config: MapperConfig,
    accumulator: Accumulator,
    features: Vec<MappedFeature>,
    next_id: u32,
    /// The previous view, to pair with the next.
    previous: Option<MappedView>,
    last_odometry: Option<Pose>,
    /// The covariance of the camera pose in the world (odometry's growth since the map was
    /// anchored plus the world uncertainty of the map the pose was corrected against).
    pose_covariance: [[f64; 3]; 3],
    /// The covariance of the camera pose relative to the map features it was last corrected
    /// against (the refinement's own covariance, grown by odometry since): how well two
    /// corrected poses agree with each other, for the pair geometry of step 4.
    relative_covariance: [[f64; 3]; 3],
    /// Each feature's anchor: the world covariance of the camera pose it was first mapped
    /// from, by feature id (see the module doc, step 3).
    anchors: std::collections::BTreeMap<u32, (Vec2, [[f64; 3]; 3])>,
    frames: usize,
    /// The previous image's edges (to back-project them again from another pose).
    previous_edges: Vec<ImageEdge>,
    /// The views before the previous one still inside the pair window, newest first.
    earlier: std::collections::VecDeque<MappedView>,
}

/// Step 2's prediction: the camera pose, the odometry step it was moved by (none on the
/// first frame) and the heading variance of the pose it was moved from.
struct Prediction {
    camera: Pose,
    odometry_step: Option<Pose>,
    previous_heading_var: f64,
}

impl Mapper {
    /// An empty map.
    pub fn new(config: MapperConfig) -> Self {
        Self {
            config,
            accumulator: Accumulator::new(config.accumulator),
            features: Vec::new(),
            next_id: 0,
            previous: None,
            last_odometry: None,
            pose_covariance: [[0.0; 3]; 3],
            relative_covariance: [[0.0; 3]; 3],
            anchors: std::collections::BTreeMap::new(),
            frames: 0,
            previous_edges: Vec::new(),
            earlier: std::collections::VecDeque::new(),
        }
    }

    /// The settings.
    pub fn config(&self) -> &MapperConfig {
        &self.config
    }

    /// The accumulator (for pictures).
    pub fn accumulator(&self) -> &Accumulator {
        &self.accumulator
    }

    /// The current features, by id.
    pub fn features(&self) -> &[MappedFeature] {
        &self.features
    }

    fn cone(&self, camera: Pose) -> ViewCone {
        ViewCone {
            camera_in_world: camera,
            half_fov_rad: self
                .config
                .intrinsics
                .half_fov_rad(self.config.edges.border_px),
            range_m: self.config.accumulator.range_m,
        }
    }

    /// Step 2: the last pose used for mapping moved by the odometry increment since the last
    /// frame, both pose covariances grown by that step ([`covariance::grown`]); the odometry
    /// reading itself on the first frame.
    fn predict(&mut self, odometry_camera_in_world: Pose) -> Prediction {
        // The heading variance of the previous pose, before this frame's step grows it.
        let previous_heading_var = self.relative_covariance[2][2];
        let mut odometry_step = None;
        let camera = match (&self.previous, &self.last_odometry) {
            (Some(previous), Some(last_odo)) => {
                let last_camera = previous.camera;
                let step = covariance::relative(last_odo, &odometry_camera_in_world);
                let noise = self.config.odometry_noise;
                let heading = last_camera.heading_rad;
                self.pose_covariance =
                    covariance::grown(&noise, self.pose_covariance, heading, &step);
                self.relative_covariance =
                    covariance::grown(&noise, self.relative_covariance, heading, &step);
                odometry_step = Some(step);
                last_camera.compose(&step)
            }
            _ => odometry_camera_in_world,
        };
        self.last_odometry = Some(odometry_camera_in_world);
        Prediction {
            camera,
            odometry_step,
            previous_heading_var,
        }
    }

    /// Processes one image: `odometry_camera_in_world` is the camera pose the odometry reports
    /// (only its change since the previous frame is used after the first frame). The steps of
    /// the module doc, in order.
    pub fn process_frame(
        &mut self,
        lines: &ScanLines,
        odometry_camera_in_world: Pose,
    ) -> FrameOutput {
        let cfg = self.config;
        // 1. Vertical edges on the central scan lines (§2.3).
        let edges = detect_vertical_edges(lines, &cfg.edges);
        // 2. The prediction from odometry.
        let predicted = self.predict(odometry_camera_in_world);
        // 3. Pose correction (§2.7), fused with the prediction.
        let pose_estimate = if cfg.correct_pose {
            self.correct_pose(&edges, &predicted.camera)
        } else {
            None
        };
        let camera = pose_estimate.map_or(predicted.camera, |e| e.camera_in_world);
        // 4. Back-projection (eq 2.8–2.11) and the evidence of the pairs (eq 2.12–2.15);
        // 5. the peaks merged into the features (eq 2.13, eq 2.16).
        let now = MappedView {
            camera,
            lines: back_project(&cfg.intrinsics, &camera, &edges),
            model: line_error_model(&cfg),
        };
        let mut seen = std::collections::BTreeSet::new();
        let mut peaks = 0;
        let mut new_ids = Vec::new();
        if let Some(previous) = self.previous.take() {
            let previous_at = odometry_placed_previous(
                &cfg.odometry_noise,
                predicted.odometry_step,
                pose_estimate.as_ref(),
                predicted.previous_heading_var,
                &camera,
            );
            self.accumulate_pairs(previous, previous_at, &now);
            let found = self.accumulator.extract_peaks();
            peaks = found.len();
            new_ids = self.merge_peaks(&found, &now.lines, &camera, &mut seen);
        }
        // 6. S, V and Cf of every feature (eq 2.13), and the features this image shows.
        merging::refresh_confidence(&mut self.features, &mut self.accumulator);
        self.mark_seen(&edges, &camera, &mut seen);

        self.previous = Some(now);
        self.previous_edges = edges.clone();
        let frame = self.frames;
        self.frames += 1;
        FrameOutput {
            frame,
            odometry_camera_in_world,
            predicted_camera_in_world: predicted.camera,
            camera_in_world: camera,
            pose_estimate,
            edges,
            peaks,
            seen_feature_ids: seen.into_iter().collect(),
            new_feature_ids: new_ids,
            features: self.features.clone(),
        }
    }
}
