//! The simulated camera: the images of Chapter 2, rendered at the true camera pose.
//!
//! Each capture renders the five central scan lines the edge detector reads (§2.3,
//! [`crate::render`]) and numbers the frame, so pixel noise and lighting are seeded per frame.
//! [`FrameCamera::capture_with_floor`] also renders the rows below the horizon, where the
//! floor boundary lies, from the same frame: the scan lines are those [`FrameCamera::capture`]
//! would have given, and the frame counter advances the same way.
//! Only pixels leave the simulator: the explorer's own front end
//! ([`vantage_explorer::vision::VisionFrontEnd`]) turns them into corners at the pose it
//! believes in.

use crate::render::{RenderConfig, render_scan_lines, render_scan_lines_and_floor};
use vantage_explorer::vision::{CameraIntrinsics, FloorImage, ScanLines};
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

    /// The next frame's scan lines and floor rows, seen from `camera_in_world` (the true
    /// pose): one frame number, one light level and noise draw for both.
    pub fn capture_with_floor(
        &mut self,
        scene: &Scene,
        camera_in_world: &Pose,
    ) -> (ScanLines, FloorImage) {
        let both = render_scan_lines_and_floor(scene, camera_in_world, &self.render, self.frame);
        self.frame += 1;
        both
    }

    /// The renderer's settings (image height, noise, seed).
    pub fn render_config(&self) -> &RenderConfig {
        &self.render
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_scene::builtin;

    #[test]
    fn captures_with_the_floor_number_frames_as_plain_captures_do() {
        let scene = builtin::by_name("hidden-room").unwrap();
        let pose = Pose::new(2.0, 2.0, 0.4);
        let (mut plain, mut both) = (FrameCamera::new(5), FrameCamera::new(5));
        for _ in 0..3 {
            let lines = plain.capture(&scene, &pose);
            let (lines_too, floor) = both.capture_with_floor(&scene, &pose);
            assert_eq!(lines, lines_too);
            assert_eq!(floor.rows(), 120);
        }
    }
}
