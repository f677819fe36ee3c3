//! The simulated camera: the images of Chapter 2, rendered at the true camera pose.
//!
//! Each capture renders the five central scan lines the edge detector reads (§2.3,
//! [`crate::render`]) and numbers the frame, so pixel noise and lighting are seeded per frame.
//! Only pixels leave the simulator: the explorer's own front end
//! ([`vantage_explorer::vision::VisionFrontEnd`]) turns them into corners at the pose it
//! believes in.

use crate::render::{RenderConfig, render_scan_lines};
use vantage_explorer::vision::{CameraIntrinsics, ScanLines};
use vantage_geometry::Pose;
use vantage_scene::Scene;

/// A camera that renders frames of the scene.
#[derive(Debug, Clone)]
pub struct FrameCamera {
    render: RenderConfig,
    frame: u64,
}

impl FrameCamera {
    /// A camera with the default 320-pixel, 60° intrinsics and the given noise seed.
    pub fn new(seed: u64) -> Self {
        Self::with_render(RenderConfig {
            seed,
            ..RenderConfig::default()
        })
    }

    /// A camera that renders with `render` (intrinsics, image height, noise, seed).
    pub fn with_render(render: RenderConfig) -> Self {
        Self { render, frame: 0 }
    }

    /// The camera's intrinsics (what the front end needs to back-project its edges).
    pub fn intrinsics(&self) -> CameraIntrinsics {
        self.render.intrinsics
    }

    /// The next frame, seen from `camera_in_world` (the true pose).
    pub fn capture(&mut self, scene: &Scene, camera_in_world: &Pose) -> ScanLines {
        let lines = render_scan_lines(scene, camera_in_world, &self.render, self.frame);
        self.frame += 1;
        lines
    }
}
