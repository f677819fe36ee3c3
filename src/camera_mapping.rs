//! The Chapter 2 experiment put together: a simulated camera run
//! ([`vantage_sim::camera_run`], frames and poses from the world side) mapped frame by frame by
//! the explorer's map builder ([`Mapper`], §2.3–§2.7). The simulator only renders; the mapper is
//! given each image with its odometry pose, as it is given recorded frames
//! ([`crate::recorded`]), and the true pose stays beside the output for scoring.

use vantage_explorer::robot::Move;
use vantage_explorer::vision::{FrameOutput, Mapper, MapperConfig};
use vantage_geometry::Pose;
use vantage_scene::Scene;
use vantage_sim::camera_run::{CameraRunConfig, frames};

/// One mapped frame of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct MappedFrame {
    /// The true camera pose.
    pub true_camera_in_world: Pose,
    /// The camera pose by odometry alone.
    pub odometry_camera_in_world: Pose,
    /// What the mapper produced.
    pub output: FrameOutput,
}

/// Runs the robot from `start` through `moves`, an image after each (and one at the start),
/// and maps every image with `mapper` from its odometry pose. `on_frame` sees each mapped frame
/// and the mapper as they are made (for pictures and recordings); the mapped frames are
/// returned.
pub fn run(
    scene: &Scene,
    start: Pose,
    moves: &[Move],
    config: &CameraRunConfig,
    mapper: &mut Mapper,
    mut on_frame: impl FnMut(&MappedFrame, &Mapper),
) -> Vec<MappedFrame> {
    let mut log = Vec::with_capacity(moves.len() + 1);
    for frame in frames(scene, start, moves, config) {
        let mapped = MappedFrame {
            true_camera_in_world: frame.true_camera_in_world,
            odometry_camera_in_world: frame.odometry_camera_in_world,
            output: mapper.process_frame(&frame.lines, frame.odometry_camera_in_world),
        };
        on_frame(&mapped, mapper);
        log.push(mapped);
    }
    log
}

/// A mapper configured for a run's camera: its intrinsics, and intersections kept out to the
/// robot's range.
pub fn mapper_for(config: &CameraRunConfig) -> Mapper {
    let mut mc = MapperConfig {
        intrinsics: config.render.intrinsics,
        ..MapperConfig::default()
    };
    mc.accumulator.range_m = config.robot.range_m;
    Mapper::new(mc)
}
