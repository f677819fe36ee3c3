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

mod config;

pub use config::MapperConfig;

use super::accumulator::{Accumulator, ViewCone, feature_confidence};
use super::backprojection::{BackProjectedLine, LineErrorModel, match_confidence};
use super::camera::project;
use super::edges::{ImageEdge, ScanLines, detect_vertical_edges};
use super::features::{MappedFeature, bhattacharyya_distance};
use super::pose_estimation::{PoseEstimate, PoseEstimationConfig, estimate_pose, match_features};
use crate::geometry::{Pose, Vec2, wrap_angle};
use crate::linalg::fuse_gaussians;
use crate::linalg::{add3, floor_covariance, is_positive_definite3, sub3, trace3};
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
    previous: Option<(Pose, Vec<BackProjectedLine>, LineErrorModel)>,
    last_odometry: Option<Pose>,
    /// The covariance of the camera pose in the world (odometry's growth since the map was
    /// anchored plus the world uncertainty of the map the pose was corrected against).
    pose_covariance: [[f64; 3]; 3],
    /// The covariance of the camera pose relative to the map features it was last corrected
    /// against (the refinement's own covariance, grown by odometry since): how well two
    /// corrected poses agree with each other, for the pair geometry of step 4.
    relative_covariance: [[f64; 3]; 3],
    /// Each feature's anchor: the world covariance of the camera pose it was first mapped
    /// from, by feature id (see [`Mapper::process_frame`], step 3).
    anchors: std::collections::BTreeMap<u32, (Vec2, [[f64; 3]; 3])>,
    frames: usize,
    /// The previous image's edges (to back-project them again from another pose).
    previous_edges: Vec<ImageEdge>,
    /// The views before the previous one still inside the pair window, newest first.
    earlier: std::collections::VecDeque<(Pose, Vec<BackProjectedLine>, LineErrorModel)>,
}

/// `a⁻¹ ∘ b`: the pose `b` seen from `a`.
fn relative(a: &Pose, b: &Pose) -> Pose {
    Pose {
        position: a.inverse_transform_point(b.position),
        heading_rad: wrap_angle(b.heading_rad - a.heading_rad),
    }
}

/// The prior against an older map replaces the relative one only when its trace is at least
/// this many times larger. When the pose was last corrected against the same features the two
/// agree up to rounding and to where the anchor is carried from (the corrected or the
/// predicted position), and then the relative prior is kept: with a ratio of 1 the weaker of
/// two near-equal priors let the noise-free straight traverse of `basic` map its corners
/// with an RMS of 5.1 cm instead of 4.6 cm. Ratios 1.5–4 give the same results on the
/// `tests/vision.rs` runs; a loop closing makes the difference many times larger.
const LOOP_CLOSURE_TRACE_RATIO: f64 = 2.0;

/// `c` with a small floor so it stays invertible (1 mm, 0.01°).
fn floored(mut c: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    c[0][0] += 1e-6;
    c[1][1] += 1e-6;
    c[2][2] += (0.01f64.to_radians()).powi(2);
    c
}

/// A pose covariance carried over a rigid displacement `delta_in_world`: `F P Fᵀ` with
/// `F = [[1, 0, −Δy], [0, 1, Δx], [0, 0, 1]]` (a heading error δ at the start moves the end
/// by `δ · Δ⊥`).
fn shear(p: &[[f64; 3]; 3], delta_in_world: Vec2) -> [[f64; 3]; 3] {
    let f = [
        [1.0, 0.0, -delta_in_world.y],
        [0.0, 1.0, delta_in_world.x],
        [0.0, 0.0, 1.0],
    ];
    let fp: [[f64; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| f[i][k] * p[k][j]).sum()));
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| fp[i][k] * f[j][k]).sum()))
}

/// `a⁻¹`: the pose that undoes `a`.
fn inverse(a: &Pose) -> Pose {
    relative(a, &Pose::new(0.0, 0.0, 0.0))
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

    /// The variance of the heading change odometry reports for one step (the heading part of
    /// [`Self::grow_covariance`]), rad².
    fn step_heading_variance(&self, step: &Pose) -> f64 {
        let n = self.config.odometry_noise;
        ((n.rotation_sigma_rad_per_rad + n.rotation_bias_rad_per_rad.abs())
            * step.heading_rad.abs()
            + n.heading_sigma_rad_per_m * step.position.length())
        .powi(2)
    }

    /// Grows the pose covariances by one odometry step (`step` in the camera frame at heading
    /// `heading_rad`; see [`Self::grown`]).
    fn grow_covariance(&mut self, heading_rad: f64, step: &Pose) {
        self.pose_covariance = self.grown(self.pose_covariance, heading_rad, step);
        self.relative_covariance = self.grown(self.relative_covariance, heading_rad, step);
    }

    /// `covariance` carried through one odometry step to first order, `F P Fᵀ + Q`: `F` moves
    /// the step's displacement `Δ` (world frame) with the heading, `F = [[1, 0, −Δy], [0, 1,
    /// Δx], [0, 0, 1]]`, so a heading error sweeps the position sideways *and stays correlated
    /// with it* (a heading corrected later corrects the position it swept); `Q` has σ along
    /// the motion `distance_sigma_fraction · d` and σ of the heading `rotation_sigma_rad_per_rad ·
    /// |Δα| + heading_sigma_rad_per_m · d` (biases added to the σ).
    fn grown(&self, covariance: [[f64; 3]; 3], heading_rad: f64, step: &Pose) -> [[f64; 3]; 3] {
        let n = self.config.odometry_noise;
        let d = step.position.length();
        let delta = Vec2::from_angle(heading_rad).rotate(step.position);
        let dir = delta.normalize_or_zero();
        let var_along = ((n.distance_sigma_fraction + n.distance_bias_fraction.abs()) * d).powi(2);
        let var_heading = self.step_heading_variance(step);
        let mut c = shear(&covariance, delta);
        c[0][0] += var_along * dir.x * dir.x;
        c[0][1] += var_along * dir.x * dir.y;
        c[1][0] += var_along * dir.x * dir.y;
        c[1][1] += var_along * dir.y * dir.y;
        c[2][2] += var_heading;
        c
    }

    /// The prediction's uncertainty relative to a map anchored with `anchor` (carried to the
    /// prediction). Usually the matched map was built since the last correction, and that is
    /// the relative covariance. When the map is older and better known in the world than the
    /// last one (a loop closed), the prediction is less sure of its place in *it*: its world
    /// covariance less the anchor, if that difference is a covariance at all and clearly the
    /// larger ([`LOOP_CLOSURE_TRACE_RATIO`]).
    fn prior_against(&self, anchor: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let relative = floored(self.relative_covariance);
        let against_anchor = floored(sub3(&self.pose_covariance, anchor));
        if is_positive_definite3(&against_anchor)
            && trace3(&against_anchor) > LOOP_CLOSURE_TRACE_RATIO * trace3(&relative)
        {
            sub3(&self.pose_covariance, anchor)
        } else {
            self.relative_covariance
        }
    }

    /// The world uncertainty of the matched map as seen at a camera at `camera_position`: each
    /// matched feature's anchor carried rigidly from where it was taken to here (an error of
    /// the anchor pose moves the whole map built from it, and a camera placed exactly in that
    /// map moves with it: [`shear`]); of those, the best known (smallest trace). Zero when no
    /// matched feature has an anchor.
    fn map_anchor(
        &self,
        matches: &[super::pose_estimation::WorldImageMatch],
        camera_position: Vec2,
    ) -> [[f64; 3]; 3] {
        matches
            .iter()
            .filter_map(|m| self.anchors.get(&m.feature_id))
            .map(|(at, c)| shear(c, camera_position - *at))
            .min_by(|a, b| trace3(a).total_cmp(&trace3(b)))
            .unwrap_or([[0.0; 3]; 3])
    }

    /// Processes one image: `odometry_camera_in_world` is the camera pose the odometry reports
    /// (only its change since the previous frame is used after the first frame).
    pub fn process_frame(
        &mut self,
        lines: &ScanLines,
        odometry_camera_in_world: Pose,
    ) -> FrameOutput {
        let cfg = self.config;
        let edges = detect_vertical_edges(lines, &cfg.edges);
        // The heading variance of the previous pose, before this frame's step grows it.
        let previous_heading_var = self.relative_covariance[2][2];
        let mut odometry_step = None;
        let predicted = match (&self.previous, &self.last_odometry) {
            (Some((last_camera, _, _)), Some(last_odo)) => {
                let (last_camera, step) =
                    (*last_camera, relative(last_odo, &odometry_camera_in_world));
                self.grow_covariance(last_camera.heading_rad, &step);
                odometry_step = Some(step);
                last_camera.compose(&step)
            }
            _ => odometry_camera_in_world,
        };
        self.last_odometry = Some(odometry_camera_in_world);

        let mut pose_estimate = None;
        let mut camera = predicted;
        if cfg.correct_pose {
            // The matching gate grows with the prediction's uncertainty relative to each
            // feature ([`Self::prior_against`]): 3σ of the heading, and 3σ of the position
            // seen at 2 m, in pixels (capped at 60 px). Candidates are found within the widest
            // gate, that of the world covariance (a closing loop's features may be that far
            // off), and each kept within its own feature's gate.
            let gate_for = |c: &[[f64; 3]; 3]| {
                let widen_px = 3.0
                    * cfg.intrinsics.ku_f_px
                    * (c[2][2].max(0.0).sqrt() + c[0][0].max(c[1][1]).max(0.0).sqrt() / 2.0);
                (cfg.pose.gate_px + widen_px).min(60.0)
            };
            let pose_cfg = PoseEstimationConfig {
                gate_px: gate_for(&self.pose_covariance).max(gate_for(&self.relative_covariance)),
                ..cfg.pose
            };
            let matches: Vec<_> = match_features(
                &cfg.intrinsics,
                &predicted,
                &self.features,
                &edges,
                &pose_cfg,
                cfg.accumulator.range_m,
            )
            .into_iter()
            .filter(|m| {
                let anchor = self.map_anchor(std::slice::from_ref(m), predicted.position);
                let gate_px = gate_for(&self.prior_against(&anchor));
                project(&cfg.intrinsics, &predicted, m.point_in_world, 0.05)
                    .is_some_and(|px| (px - m.pixel_x).abs() <= gate_px)
            })
            .collect();
            let anchor = self.map_anchor(&matches, predicted.position);
            let prior = floored(self.prior_against(&anchor));
            pose_estimate = estimate_pose(
                &cfg.intrinsics,
                &predicted,
                &matches,
                &pose_cfg,
                cfg.fuse_pose.then_some(&prior),
            );
            if let Some(est) = pose_estimate {
                camera = est.camera_in_world;
                self.relative_covariance = est.covariance;
                // In the world the pose is now as well known as the map plus the pose relative
                // to it, and never worse than the prediction was.
                let world = add3(&anchor, &est.covariance);
                if trace3(&world) < trace3(&self.pose_covariance) {
                    self.pose_covariance = world;
                }
            }
        }

        let model = LineErrorModel {
            sigma_beta_rad: cfg.intrinsics.pixel_angle_rad() + cfg.sigma_heading_rad,
            sigma_position_m: cfg.sigma_position_m,
        };
        let lines_now: Vec<BackProjectedLine> = edges
            .iter()
            .map(|e| BackProjectedLine::new(&cfg.intrinsics, &camera, e))
            .collect();

        let mut peaks = 0;
        let mut seen: std::collections::BTreeSet<u32> = std::collections::BTreeSet::new();
        let mut new_ids = Vec::new();
        if let Some(stored_previous) = self.previous.take() {
            let (mut prev_camera, mut prev_lines, prev_model) = stored_previous.clone();
            // The pair's relative geometry (see the module doc, step 4): from odometry when
            // its heading change is better known than that of the two corrected poses.
            if let (Some(step), Some(est)) = (odometry_step, &pose_estimate) {
                let corrected_var = est.covariance[2][2] + previous_heading_var;
                if self.step_heading_variance(&step) < corrected_var {
                    prev_camera = camera.compose(&inverse(&step));
                    prev_lines = self
                        .previous_edges
                        .iter()
                        .map(|e| BackProjectedLine::new(&cfg.intrinsics, &prev_camera, e))
                        .collect();
                }
            }
            let (cone_a, cone_b) = (self.cone(prev_camera), self.cone(camera));
            self.accumulator.begin_update(cone_a, cone_b);
            for a in &prev_lines {
                for b in &lines_now {
                    let unit = cfg.gradient_unit.max(1e-9);
                    let cm = match_confidence(
                        &a.gradient.map(|v| v / unit),
                        &b.gradient.map(|v| v / unit),
                    );
                    self.accumulator.add_pair(a, &prev_model, b, &model, cm);
                }
            }
            // The wider pairs of the window (see `MapperConfig::pair_window`), from the poses
            // the earlier views were mapped from.
            let cone_now = self.cone(camera);
            for (earlier_camera, earlier_lines, earlier_model) in &self.earlier {
                let cone_earlier = self.cone(*earlier_camera);
                self.accumulator.continue_update(cone_earlier, cone_now);
                for a in earlier_lines {
                    for b in &lines_now {
                        let unit = cfg.gradient_unit.max(1e-9);
                        let cm = match_confidence(
                            &a.gradient.map(|v| v / unit),
                            &b.gradient.map(|v| v / unit),
                        );
                        self.accumulator.add_pair(a, earlier_model, b, &model, cm);
                    }
                }
            }
            if cfg.pair_window > 1 {
                self.earlier.push_front(stored_previous);
                self.earlier.truncate(cfg.pair_window - 1);
            }
            let found = self.accumulator.extract_peaks();
            peaks = found.len();
            for peak in found.iter().filter(|p| p.cf() > 0.0) {
                let best = self
                    .features
                    .iter()
                    .enumerate()
                    .map(|(i, f)| {
                        (
                            i,
                            bhattacharyya_distance(
                                f.position,
                                &f.covariance,
                                peak.mean,
                                &peak.covariance,
                            ),
                        )
                    })
                    .filter(|(_, d)| d.is_finite())
                    .min_by(|a, b| a.1.total_cmp(&b.1));
                let floor = cfg.accumulator.cell_m.powi(2) / 12.0;
                match best {
                    Some((i, d)) if d < cfg.merge_threshold => {
                        let f = &mut self.features[i];
                        if let Some((m, c)) =
                            fuse_gaussians(f.position, &f.covariance, peak.mean, &peak.covariance)
                        {
                            f.position = m;
                            f.covariance = floor_covariance(&c, floor);
                        }
                        f.cell = peak.cell;
                        seen.insert(f.id);
                    }
                    _ => {
                        // The gradient of the current edge whose line passes closest to the peak.
                        let gradient = lines_now
                            .iter()
                            .map(|l| (l.offsets(peak.mean), l.gradient))
                            .filter(|((_, d2), _)| *d2 > 0.0)
                            .min_by(|a, b| a.0.0.total_cmp(&b.0.0))
                            .map_or([0.0; 3], |(_, g)| g);
                        let id = self.next_id;
                        self.next_id += 1;
                        self.features.push(MappedFeature {
                            id,
                            position: peak.mean,
                            covariance: floor_covariance(&peak.covariance, floor),
                            cf: peak.cf(),
                            votes: peak.votes,
                            seen: peak.seen,
                            gradient,
                            cell: peak.cell,
                        });
                        new_ids.push(id);
                        seen.insert(id);
                        self.anchors
                            .insert(id, (camera.position, self.pose_covariance));
                    }
                }
            }
        }
        // Refresh S, V, Cf of every feature from its accumulator cell.
        for f in &mut self.features {
            f.votes = self.accumulator.votes(f.cell);
            f.seen = self.accumulator.seen(f.cell);
            f.cf = feature_confidence(f.seen, f.votes);
        }
        // Features this image shows: matched tightly from the pose used; their gradients follow.
        let seen_cfg = PoseEstimationConfig {
            min_cf: 0.0,
            gate_px: cfg.seen_gate_px,
            ..cfg.pose
        };
        let matched = match_features(
            &cfg.intrinsics,
            &camera,
            &self.features,
            &edges,
            &seen_cfg,
            cfg.accumulator.range_m,
        );
        for m in &matched {
            seen.insert(m.feature_id);
            if let (Some(f), Some(e)) = (
                self.features.iter_mut().find(|f| f.id == m.feature_id),
                edges.get(m.edge_index),
            ) {
                for ch in 0..3 {
                    f.gradient[ch] = 0.8 * f.gradient[ch] + 0.2 * e.gradient[ch];
                }
            }
        }

        self.previous = Some((camera, lines_now, model));
        self.previous_edges = edges.clone();
        let frame = self.frames;
        self.frames += 1;
        FrameOutput {
            frame,
            odometry_camera_in_world,
            predicted_camera_in_world: predicted,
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A heading σ of 1° and no position error, carried 2 m east.
    fn carried_heading() -> [[f64; 3]; 3] {
        let var = 1f64.to_radians().powi(2);
        let p = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, var]];
        shear(&p, Vec2::new(2.0, 0.0))
    }

    #[test]
    fn a_heading_error_sweeps_the_position_sideways_and_stays_correlated() {
        let c = carried_heading();
        let var = 1f64.to_radians().powi(2);
        // Sideways (y) by 2 m · δ, fully correlated with the heading; nothing along x.
        assert!((c[1][1] - 4.0 * var).abs() < 1e-15, "{c:?}");
        assert!((c[1][2] - 2.0 * var).abs() < 1e-15 && (c[2][1] - c[1][2]).abs() < 1e-18);
        assert!(c[0][0].abs() < 1e-18 && c[0][2].abs() < 1e-18);
        assert!((c[2][2] - var).abs() < 1e-18);
    }

    #[test]
    fn carrying_twice_is_carrying_once_over_the_sum() {
        let p = [[4e-4, 1e-5, -2e-5], [1e-5, 9e-4, 3e-5], [-2e-5, 3e-5, 3e-4]];
        let (a, b) = (Vec2::new(0.7, -0.2), Vec2::new(-1.1, 0.4));
        let twice = shear(&shear(&p, a), b);
        let once = shear(&p, a + b);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (twice[i][j] - once[i][j]).abs() < 1e-15,
                    "{twice:?} vs {once:?}"
                );
            }
        }
    }

    #[test]
    fn positive_definite_tells_a_covariance_from_a_difference_that_is_none() {
        assert!(is_positive_definite3(&floored([[0.0; 3]; 3])));
        // Fully correlated (singular) is not positive definite; floored it is.
        let c = carried_heading();
        assert!(!is_positive_definite3(&c));
        assert!(is_positive_definite3(&floored(c)));
        // A difference with a negative variance is no covariance.
        let d = sub3(&floored([[0.0; 3]; 3]), &floored(floored([[0.0; 3]; 3])));
        assert!(!is_positive_definite3(&d));
        assert!(!is_positive_definite3(&[[f64::NAN; 3]; 3]));
    }
}
