//! A simulated camera run: the robot executes moves (with odometry noise) and the camera
//! ([`FrameCamera`]) renders what it sees from the true pose. Out come frames and poses only:
//! mapping them is the explorer's business (its Chapter 2 map builder is handed the images and
//! the odometry poses, never the truth), so this crate renders the experiment and scores it.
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
use vantage_explorer::vision::{MappedFeature, ScanLines};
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

/// One frame of a run: where the camera was, where odometry says it was, and what it saw.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFrame {
    /// The true camera pose.
    pub true_camera_in_world: Pose,
    /// The camera pose by odometry alone.
    pub odometry_camera_in_world: Pose,
    /// The image's central scan lines, rendered from the true pose.
    pub lines: ScanLines,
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

/// The frames of the robot's run from `start` through `moves`: one at the start and one after
/// each move, rendered as they are asked for.
pub fn frames<'a>(
    scene: &'a Scene,
    start: Pose,
    moves: &'a [Move],
    config: &CameraRunConfig,
) -> impl Iterator<Item = RunFrame> + 'a {
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let (noise, pan_rad) = (config.noise, config.pan_rad);
    let camera_in_robot = config.robot.camera_in_robot();
    let mut camera = FrameCamera::with_render(config.render);
    let (mut truth, mut odometry) = (start, start);
    (0..=moves.len()).map(move |i| {
        if i > 0 {
            let commanded = moves[i - 1];
            truth = crate::robot::executed_with_errors(&noise, &commanded, &mut rng).apply(&truth);
            odometry = commanded.apply(&odometry);
        }
        let true_camera = camera_pose_with_pan(&truth, camera_in_robot, pan_rad);
        let odometry_camera = camera_pose_with_pan(&odometry, camera_in_robot, pan_rad);
        RunFrame {
            lines: camera.capture(scene, &true_camera),
            true_camera_in_world: true_camera,
            odometry_camera_in_world: odometry_camera,
        }
    })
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

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_scene::builtin;

    #[test]
    fn a_run_gives_a_frame_before_and_after_every_move() {
        let scene = builtin::by_name("basic").expect("built-in scene");
        let start = Pose::new(4.5, 3.5, 0.5);
        let moves = straight_traverse(4, 0.1);
        let exact: Vec<RunFrame> =
            frames(&scene, start, &moves, &CameraRunConfig::default()).collect();
        assert_eq!(exact.len(), 4);
        // Without noise odometry is the truth, and each image is seen from its own pose.
        for f in &exact {
            assert_eq!(f.true_camera_in_world, f.odometry_camera_in_world);
        }
        assert_ne!(exact[0].lines, exact[3].lines);
        let noisy = CameraRunConfig {
            noise: OdometryModel {
                distance_sigma_fraction: 0.05,
                ..OdometryModel::default()
            },
            ..CameraRunConfig::default()
        };
        let drifted: Vec<RunFrame> = frames(&scene, start, &moves, &noisy).collect();
        let last = drifted.last().expect("frames");
        assert_eq!(
            last.odometry_camera_in_world,
            exact[3].odometry_camera_in_world
        );
        assert_ne!(last.true_camera_in_world, last.odometry_camera_in_world);
    }
}
