//! A simulated camera run: the robot executes moves (with odometry noise), the camera
//! ([`FrameCamera`]) renders what it sees, and the caller's vision map builder
//! ([`vantage_explorer::vision::Mapper`]) maps it. Ground truth stays on this side: the mapper
//! is given images and odometry only.
//!
//! Also the ground-truth scores of a vision map: the distance of each mapped feature to the
//! nearest true corner ([`Scene::vertices`]).

use crate::render::RenderConfig;
use crate::sensor::FrameCamera;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use vantage_explorer::localisation::OdometryModel;
use vantage_explorer::robot::{Move, RobotConfig};
use vantage_explorer::vision::camera::camera_pose_with_pan;
use vantage_explorer::vision::{FrameOutput, MappedFeature, Mapper, MapperConfig};
use vantage_geometry::{Pose, Vec2, wrap_angle};
use vantage_scene::Scene;

/// How the run is set up.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CameraRunConfig {
    /// The robot (camera offset).
    pub robot: RobotConfig,
    /// Camera pan relative to the robot's heading, radians.
    pub pan_rad: f64,
    /// The renderer.
    pub render: RenderConfig,
    /// Odometry error model.
    pub noise: OdometryModel,
    /// Seed of the odometry errors.
    pub seed: u64,
}

impl Default for CameraRunConfig {
    fn default() -> Self {
        Self {
            robot: RobotConfig::default(),
            pan_rad: 0.0,
            render: RenderConfig::default(),
            noise: OdometryModel::default(),
            seed: 1,
        }
    }
}

/// One frame of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunFrame {
    /// The true camera pose.
    pub true_camera_in_world: Pose,
    /// The camera pose by odometry alone.
    pub odometry_camera_in_world: Pose,
    /// What the mapper produced.
    pub output: FrameOutput,
}

/// `frames − 1` straight drives of `step_m` (the first image is taken before moving).
pub fn straight_traverse(frames: usize, step_m: f64) -> Vec<Move> {
    (1..frames.max(1))
        .map(|_| Move {
            rotate_rad: 0.0,
            drive_m: step_m,
            turn_rad: 0.0,
        })
        .collect()
}

/// Runs the robot from `start` through `moves`, an image after each (and one at the start).
/// `on_frame` sees each frame as it is made (for pictures); the full log is returned.
pub fn run(
    scene: &Scene,
    start: Pose,
    moves: &[Move],
    config: &CameraRunConfig,
    mapper: &mut Mapper,
    mut on_frame: impl FnMut(&RunFrame, &Mapper),
) -> Vec<RunFrame> {
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut truth = start;
    let mut odometry = start;
    let camera_in_robot = config.robot.camera_in_robot();
    let mut camera = FrameCamera::with_render(config.render);
    let mut log = Vec::with_capacity(moves.len() + 1);
    for i in 0..=moves.len() {
        if i > 0 {
            let commanded = moves[i - 1];
            truth = crate::robot::executed_with_errors(&config.noise, &commanded, &mut rng)
                .apply(&truth);
            odometry = commanded.apply(&odometry);
        }
        let true_camera = camera_pose_with_pan(&truth, camera_in_robot, config.pan_rad);
        let odo_camera = camera_pose_with_pan(&odometry, camera_in_robot, config.pan_rad);
        let lines = camera.capture(scene, &true_camera);
        let output = mapper.process_frame(&lines, odo_camera);
        let frame = RunFrame {
            true_camera_in_world: true_camera,
            odometry_camera_in_world: odo_camera,
            output,
        };
        on_frame(&frame, mapper);
        log.push(frame);
    }
    log
}

/// A mapper configured for a run's camera.
pub fn mapper_for(config: &CameraRunConfig) -> Mapper {
    let mut mc = MapperConfig {
        intrinsics: config.render.intrinsics,
        ..MapperConfig::default()
    };
    mc.accumulator.range_m = config.robot.range_m;
    Mapper::new(mc)
}

/// Ground-truth scores of a vision map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FeatureScore {
    /// Features scored.
    pub features: usize,
    /// RMS distance to the nearest true corner, metres (0 with no features).
    pub rms_error_m: f64,
    /// Largest distance to the nearest true corner, metres.
    pub max_error_m: f64,
}

/// Distance from `p` to the nearest true corner.
pub fn nearest_corner_distance(scene: &Scene, p: Vec2) -> f64 {
    scene
        .vertices()
        .iter()
        .map(|v| (*v - p).length())
        .fold(f64::INFINITY, f64::min)
}

/// Scores the features with `cf > min_cf` against the scene's corners.
pub fn score_features(scene: &Scene, features: &[MappedFeature], min_cf: f64) -> FeatureScore {
    let errors: Vec<f64> = features
        .iter()
        .filter(|f| f.cf > min_cf)
        .map(|f| nearest_corner_distance(scene, f.position))
        .collect();
    let n = errors.len();
    FeatureScore {
        features: n,
        rms_error_m: if n == 0 {
            0.0
        } else {
            (errors.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt()
        },
        max_error_m: errors.iter().copied().fold(0.0, f64::max),
    }
}

/// Position and heading error of a camera pose against the truth.
pub fn pose_error(estimate: &Pose, truth: &Pose) -> (f64, f64) {
    (
        (estimate.position - truth.position).length(),
        wrap_angle(estimate.heading_rad - truth.heading_rad).abs(),
    )
}
