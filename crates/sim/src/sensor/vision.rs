//! The vision sensor: the camera of Chapter 2 in the loop of Chapters 4–5.
//!
//! Each view renders the central scan lines of the image the true camera sees ([`crate::render`]),
//! and the explorer's Chapter 2 pipeline ([`vantage_explorer::vision::mapper::Mapper`]) turns
//! them into world features: vertical edges, back-projection, evidence accumulation, Cf. The
//! features this frame saw, with Cf > 0 and within the camera's range, are handed to the explorer
//! as corner observations relative to the camera pose it believes in — so the world map of
//! Chapter 4 is built from images, with nothing of the scene but pixels crossing over.
//!
//! Pose correction (§2.7) is off here: the explorer keeps its own odometry estimate, and the
//! mapper is given that estimate (with noise-free odometry they agree).

use crate::render::{RenderConfig, render_scan_lines};
use vantage_explorer::observation::CornerObservation;
use vantage_explorer::vision::accumulator::AccumulatorConfig;
use vantage_explorer::vision::mapper::{Mapper, MapperConfig};
use vantage_geometry::Pose;
use vantage_scene::Scene;

/// Views each new view is paired with ([`MapperConfig::pair_window`]): the last 16 views,
/// half the initial scan of [`SCAN_VIEWS`] views and, while exploring, the views of the last
/// few moves (a corner seen from three stations of a drive then collects three votes, where
/// consecutive pairs alone rarely give the two a feature needs for `Cf > 0`).
///
/// Measured on the initial scan of `basic` (features with `Cf > 0`; `tests/vision_explore.rs`):
/// 16 views, window 1 (the thesis): 1; 32 views, window 4: 14 (the worst 0.23 m from a true corner).
/// Measured on `vantage explore --sensor vision --scene basic` (certified path rule, range 8 m,
/// the corner-side margin `vantage::run::use_vision_sensor` sets; area at the end,
/// the move that reached 95 %, collisions): window 1: 75.6 %, –, 0; 4: 78.3 %, –, 1; 8:
/// 99.6 %, 30, 1; 12: 99.1 %, 199, 0; 16: 100 %, 66, 0; 24: 82.5 %, –, 1. The window is a
/// tuning of this one scene, not a law (the runs are chaotic: a feature more or less changes
/// every later decision); see issue #5.
pub const PAIR_WINDOW: usize = 16;

/// Views of the initial scan with the vision sensor (§4.4 takes 16, 24° apart).
///
/// Deviation: with 16 views a corner falls inside two or three fields of view, so at most
/// three view pairs can vote for it; with 32 views (11.25° apart) it is inside five, and with
/// [`PAIR_WINDOW`] they give up to ten pairs, the wider ones 12–15 cm apart. See the numbers at
/// [`PAIR_WINDOW`].
pub const SCAN_VIEWS: usize = 32;

/// A camera and the Chapter 2 mapper.
#[derive(Debug, Clone)]
pub struct VisionSensor {
    render: RenderConfig,
    mapper: Mapper,
    range_m: f64,
    frame: u64,
}

impl VisionSensor {
    /// A camera with the default 320-pixel, 60° intrinsics, the given range and noise seed.
    /// The accumulator keeps intersections out to `range_m` (the mapper's default is 5 m; the
    /// corner sensor sees 8 m; on `basic` with 5 m the joint strategy stops at 81.7 % after 57
    /// moves, with 8 m it reaches 100 %).
    pub fn new(range_m: f64, seed: u64) -> Self {
        let render = RenderConfig {
            seed,
            ..RenderConfig::default()
        };
        let mapper = Mapper::new(MapperConfig {
            correct_pose: false,
            intrinsics: render.intrinsics,
            pair_window: PAIR_WINDOW,
            accumulator: AccumulatorConfig {
                range_m,
                ..AccumulatorConfig::default()
            },
            ..MapperConfig::default()
        });
        Self {
            render,
            mapper,
            range_m,
            frame: 0,
        }
    }

    /// Takes one image at the true camera pose and reports, relative to the believed camera
    /// pose, the mapped features this frame saw.
    pub fn observe(
        &mut self,
        scene: &Scene,
        true_camera: &Pose,
        believed_camera: &Pose,
    ) -> Vec<CornerObservation> {
        let lines = render_scan_lines(scene, true_camera, &self.render, self.frame);
        self.frame += 1;
        let out = self.mapper.process_frame(&lines, *believed_camera);
        let mut seen: Vec<CornerObservation> = out
            .features
            .iter()
            .filter(|f| {
                f.cf > 0.0 && out.seen_feature_ids.contains(&f.id) && f.position.is_finite()
            })
            .filter_map(|f| {
                let local = believed_camera.inverse_transform_point(f.position);
                let range_m = local.length();
                (range_m > 1e-6 && range_m <= self.range_m).then(|| CornerObservation {
                    bearing_in_camera_rad: local.y.atan2(local.x),
                    range_m,
                })
            })
            .collect();
        seen.sort_by(|a, b| {
            a.range_m
                .total_cmp(&b.range_m)
                .then(a.bearing_in_camera_rad.total_cmp(&b.bearing_in_camera_rad))
        });
        seen
    }
}
