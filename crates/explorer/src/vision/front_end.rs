//! The vision front end: camera frames in, the corner observations the explorer integrates out
//! (the camera of Chapter 2 in the loop of Chapters 4–5).
//!
//! A robot whose camera gives images, not corners, hands each frame to a [`VisionFrontEnd`]
//! with the camera pose the explorer believes in. The front end runs the Chapter 2 pipeline
//! ([`Mapper`]): vertical edges (§2.3), back-projection (eq 2.8–2.11), evidence accumulation
//! (eq 2.12–2.15), Cf (eq 2.13), merging (eq 2.16). The features this frame saw, with Cf > 0
//! and within the camera's range, go back as corner observations relative to the believed
//! camera pose, so the world map of Chapter 4 is built from images alone — whether they come
//! from a simulator's renderer or from a recorded sequence.
//!
//! Pose correction (§2.7) is off here: the explorer keeps its own estimate and corrects it
//! against its world map, and the mapper is given that estimate.
//!
//! The same camera's lower rows give the floor boundary ([`Self::floor_profile`], the detector
//! of [`super::floor_boundary`]) through the [`GroundPlane`] the front end holds: by default
//! its focal length is the intrinsics' `Ku·f`, the camera height [`GroundPlane::default`]'s,
//! and the image 4:3 with the principal row in the middle (`(3W/4 − 1)/2` rows below the
//! horizon at the bottom); [`VisionFrontEnd::with_ground_plane`] sets it exactly.

use super::accumulator::AccumulatorConfig;
use super::camera::CameraIntrinsics;
use super::edges::ScanLines;
use super::floor_boundary::{
    FloorBoundaryConfig, FloorImage, FloorRejection, detect_floor_boundary,
};
use super::mapper::{Mapper, MapperConfig};
use crate::observation::{CornerObservation, FloorProfile, GroundPlane};
use vantage_geometry::Pose;

/// Views each new view is paired with ([`MapperConfig::pair_window`]): the last 16 views,
/// half the initial scan of
/// [`VISION_SCAN_VIEWS`](crate::exploration::config::VISION_SCAN_VIEWS) views and, while exploring, the views of the last
/// few moves (a corner seen from three stations of a drive then collects three votes, where
/// consecutive pairs alone rarely give the two a feature needs for `Cf > 0`).
///
/// Measured on the initial scan of `basic` (features with `Cf > 0`; `tests/vision_explore.rs`):
/// 16 views, window 1 (the thesis): 1; 32 views, window 4: 14 (the worst 0.23 m from a true corner).
/// Measured on `vantage explore --sensor vision --scene basic` (certified path rule, range 8 m,
/// the corner-side margin `ExplorerConfig::apply_data_sheet` sets for vision; area at the end,
/// the move that reached 95 %, collisions): window 1: 75.6 %, –, 0; 4: 78.3 %, –, 1; 8:
/// 99.6 %, 30, 1; 12: 99.1 %, 199, 0; 16: 100 %, 66, 0; 24: 82.5 %, –, 1. The window is a
/// tuning of this one scene, not a law (the runs are chaotic: a feature more or less changes
/// every later decision).
pub const PAIR_WINDOW: usize = 16;

/// The Chapter 2 map builder as the explorer's eyes.
#[derive(Debug, Clone)]
pub struct VisionFrontEnd {
    mapper: Mapper,
    range_m: f64,
    ground_plane: GroundPlane,
    floor: FloorBoundaryConfig,
}

impl VisionFrontEnd {
    /// A front end for a camera with `intrinsics` that reports corners out to `range_m`. The
    /// accumulator keeps intersections out to the same range (the mapper's default is 5 m; the
    /// corner sensor sees 8 m; on `basic` with 5 m the joint strategy stops at 81.7 % after 57
    /// moves, with 8 m it reaches 100 %).
    pub fn new(intrinsics: CameraIntrinsics, range_m: f64) -> Self {
        let mapper = Mapper::new(MapperConfig {
            correct_pose: false,
            intrinsics,
            pair_window: PAIR_WINDOW,
            accumulator: AccumulatorConfig {
                range_m,
                ..AccumulatorConfig::default()
            },
            ..MapperConfig::default()
        });
        Self {
            mapper,
            range_m,
            ground_plane: default_ground_plane(&intrinsics),
            floor: FloorBoundaryConfig::default(),
        }
    }

    /// The same front end with the camera's geometry over the floor set to `ground_plane`.
    pub fn with_ground_plane(mut self, ground_plane: GroundPlane) -> Self {
        self.ground_plane = ground_plane;
        self
    }

    /// The same front end with the floor-boundary detector's settings `floor`.
    pub fn with_floor_boundary(mut self, floor: FloorBoundaryConfig) -> Self {
        self.floor = floor;
        self
    }

    /// The camera's geometry over the floor.
    pub fn ground_plane(&self) -> &GroundPlane {
        &self.ground_plane
    }

    /// The floor boundary of one frame's lower rows (relative to the camera, so no pose is
    /// needed), or why the frame gives none.
    pub fn floor_profile(&self, image: &FloorImage) -> Result<FloorProfile, FloorRejection> {
        detect_floor_boundary(
            image,
            &self.mapper.config().intrinsics,
            &self.ground_plane,
            &self.floor,
        )
    }

    /// The map builder (its accumulator and features, for pictures).
    pub fn mapper(&self) -> &Mapper {
        &self.mapper
    }

    /// Maps one frame taken from `believed_camera_in_world` and reports, relative to that
    /// pose, the confirmed features this frame saw, nearest first.
    pub fn corners(
        &mut self,
        frame: &ScanLines,
        believed_camera_in_world: &Pose,
    ) -> Vec<CornerObservation> {
        let out = self.mapper.process_frame(frame, *believed_camera_in_world);
        let mut seen: Vec<CornerObservation> = out
            .features
            .iter()
            .filter(|f| {
                f.cf > 0.0 && out.seen_feature_ids.contains(&f.id) && f.position.is_finite()
            })
            .filter_map(|f| {
                let in_camera = believed_camera_in_world.inverse_transform_point(f.position);
                let range_m = in_camera.length();
                (range_m > 1e-6 && range_m <= self.range_m).then(|| CornerObservation {
                    bearing_in_camera_rad: in_camera.y.atan2(in_camera.x),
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

/// The ground plane of a camera with `intrinsics`: its `Ku·f`, the default camera height, a
/// 4:3 image with the principal row in the middle (module doc).
fn default_ground_plane(intrinsics: &CameraIntrinsics) -> GroundPlane {
    let height_px = (3 * intrinsics.width_px / 4) as f64;
    GroundPlane {
        focal_px: intrinsics.ku_f_px,
        rows_below_horizon: (height_px - 1.0) / 2.0,
        ..GroundPlane::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_ground_plane_is_the_default_camera_s() {
        let k = CameraIntrinsics::default();
        let front = VisionFrontEnd::new(k, 8.0);
        let g = front.ground_plane();
        let d = GroundPlane::default();
        assert!((g.focal_px - d.focal_px).abs() < 1e-9);
        assert!((g.rows_below_horizon - d.rows_below_horizon).abs() < 1e-12);
        let blank = FloorImage::new(320, 120, vec![[100; 3]; 320 * 120]).unwrap();
        let profile = front.floor_profile(&blank).unwrap();
        assert_eq!(profile.rays().len(), 64);
        let short = FloorImage::new(320, 100, vec![[100; 3]; 320 * 100]).unwrap();
        assert!(matches!(
            front.floor_profile(&short),
            Err(FloorRejection::RowsMismatch { .. })
        ));
    }
}
