//! The map builder's settings (§2.6): the camera, edge detection, the accumulator, the error
//! model of eq 2.14, the match confidence of eq 2.12, merging (eq 2.16) and pose correction
//! (§2.7), each with its default and why.

use crate::localisation::OdometryModel;
use crate::vision::accumulator::AccumulatorConfig;
use crate::vision::camera::CameraIntrinsics;
use crate::vision::edges::EdgeConfig;
use crate::vision::pose_estimation::PoseEstimationConfig;
use serde::{Deserialize, Serialize};

/// Everything the map builder can be told.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MapperConfig {
    /// The camera's intrinsics (from [`crate::vision::calibration`]).
    pub intrinsics: CameraIntrinsics,
    /// Edge detection.
    pub edges: EdgeConfig,
    /// The accumulator.
    pub accumulator: AccumulatorConfig,
    /// σP of eq 2.14: camera position uncertainty, metres. Default 0.01.
    pub sigma_position_m: f64,
    /// Camera heading uncertainty added to σβ (one pixel's angle), radians. Default 0.
    pub sigma_heading_rad: f64,
    /// The unit of `g` in eq 2.12, grey levels: `Cm = 1 / (1 + |g_i − g_{i−1}| / unit)`.
    /// Default 4. The thesis does not give the scale of `g`; in raw grey levels the same edge
    /// seen twice differs by a few levels (noise, a 3 % light change), which would already
    /// weigh a correct match down to ~0.2, while different edges differ by ~100 levels.
    pub gradient_unit: f64,
    /// Peaks merge into a feature whose Bhattacharyya distance is below this. Default 3.
    pub merge_threshold: f64,
    /// Correct the camera pose from map features (§2.7). Default true.
    pub correct_pose: bool,
    /// Pose estimation.
    pub pose: PoseEstimationConfig,
    /// The odometry error model, for the prediction's covariance. Default: 2 % of distance,
    /// 1° per radian of rotation.
    pub odometry_noise: OdometryModel,
    /// Fuse the measured pose with the prediction (true) or replace the prediction (false, the
    /// thesis). Default true.
    pub fuse_pose: bool,
    /// Features are reported as seen when matched within this many pixels. Default 4.
    pub seen_gate_px: f64,
    /// Each new view is paired with this many views before it. Default 1: the thesis pairs
    /// each view with the previous one (§2.5). A pair whose fields of view do not overlap
    /// adds nothing: its lines cannot meet inside both views, and `S` counts only cells both
    /// views contain.
    ///
    /// Deviation (for windows above 1): in an in-place scan the camera, 0.15 m ahead of the
    /// turning centre, moves only ~6 cm between views 24° apart; a corner 3 m away is then
    /// seen under a parallax of ~1°, the lines of consecutive views cross far from each
    /// other's intersections, and no cell collects the second vote a feature needs for
    /// `Cf > 0` (eq 2.13). Pairing a view also with the views two or more steps back that
    /// still overlap it widens the baseline (≈ 12 cm two steps back) and gives a corner seen
    /// in three views three pairs instead of two. Every pair is one update, exactly as the
    /// thesis' consecutive pair: its evidence is `Cm · P1 · P2` (eq 2.12–2.15), it adds one
    /// to `V` of the cells it reaches and one to `S` of the cells both its views contain, so
    /// `Cf = 1 − S/V²` keeps its meaning (evidence found where both views could find it).
    #[serde(default = "default_pair_window")]
    pub pair_window: usize,
}

fn default_pair_window() -> usize {
    1
}

impl Default for MapperConfig {
    fn default() -> Self {
        Self {
            intrinsics: CameraIntrinsics::default(),
            edges: EdgeConfig::default(),
            accumulator: AccumulatorConfig::default(),
            sigma_position_m: 0.01,
            sigma_heading_rad: 0.0,
            gradient_unit: 4.0,
            merge_threshold: 3.0,
            correct_pose: true,
            pose: PoseEstimationConfig::default(),
            odometry_noise: OdometryModel {
                distance_sigma_fraction: 0.02,
                rotation_sigma_rad_per_rad: 1f64.to_radians(),
                ..OdometryModel::default()
            },
            fuse_pose: true,
            seen_gate_px: 4.0,
            pair_window: 1,
        }
    }
}
