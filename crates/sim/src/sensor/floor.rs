//! The simulated floor boundary: what a floor-boundary detector on the robot's camera would
//! report, computed from ground truth with the camera's own error model.
//!
//! For each sampled image column ([`column_bearings`]) a ray is cast in plan view from the
//! *true* camera pose to the nearest wall; the wall's range gives the row where the floor meets
//! it (eq F.1 of [`vantage_explorer::observation::floor`]), the row gets Gaussian noise of the
//! ground plane's `row_sigma_px` (seeded), and the noisy row is classified exactly as a
//! detector's would be ([`GroundPlane::reach_of_row`]: a wall nearer than the bottom row shows,
//! a wall with its range and σ from eq F.2–F.3, or open floor past `max_range_m`). So the
//! explorer meets the same quantisation error whether the profile comes from pixels or from
//! this look-up.

use crate::index::SegmentIndex;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use vantage_explorer::observation::{FloorProfile, FloorRay, GroundPlane, column_bearings};
use vantage_geometry::{Pose, Segment, Vec2, segments_intersection};
use vantage_scene::Scene;

/// Default number of sampled columns (one every 5 pixels of a 320-pixel image).
pub const DEFAULT_FLOOR_RAYS: usize = 64;

/// Tile of the wall index, metres.
const INDEX_TILE_M: f64 = 2.0;

/// The look-up floor-boundary sensor.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FloorSensor {
    ground: GroundPlane,
    bearings: Vec<f64>,
    rng: ChaCha8Rng,
    /// The walls of the scene last observed (by its segment count), indexed (derived data).
    #[serde(skip)]
    walls: Option<(usize, SegmentIndex)>,
}

impl FloorSensor {
    /// A sensor with the camera's geometry over the floor, its field of view, `rays` sampled
    /// columns and a seed for the row noise.
    pub fn new(ground: GroundPlane, fov_rad: f64, rays: usize, seed: u64) -> Self {
        Self {
            ground,
            bearings: column_bearings(fov_rad, rays.max(2)),
            rng: ChaCha8Rng::seed_from_u64(seed),
            walls: None,
        }
    }

    /// The camera's geometry over the floor.
    pub fn ground_plane(&self) -> &GroundPlane {
        &self.ground
    }

    /// What the detector reports from the camera at `camera_in_world` (true pose).
    pub fn observe(&mut self, scene: &Scene, camera_in_world: &Pose) -> FloorProfile {
        let n = scene.segments().len();
        if self.walls.as_ref().map(|(k, _)| *k) != Some(n) {
            self.walls = Some((n, SegmentIndex::new(scene.segments(), INDEX_TILE_M)));
        }
        let far = 1.5 * self.ground.max_range_m + 1.0;
        let o = camera_in_world.position;
        let near: Vec<Segment> = self
            .walls
            .as_ref()
            .map(|(_, index)| {
                index
                    .near_box(o - Vec2::splat(far), o + Vec2::splat(far))
                    .into_iter()
                    .copied()
                    .collect()
            })
            .unwrap_or_default();
        let noise = Normal::new(0.0, self.ground.row_sigma_px.max(0.0)).ok();
        let rays = self
            .bearings
            .iter()
            .map(|&b| {
                let dir = Vec2::from_angle(camera_in_world.heading_rad + b);
                let ray = Segment::new(o, o + dir * far);
                let hit = near
                    .iter()
                    .filter_map(|w| segments_intersection(&ray, w, 0.0))
                    .map(|h| h.t * far)
                    .fold(f64::INFINITY, f64::min);
                let row = hit.is_finite().then(|| {
                    let v = self.ground.row_of_range(hit.max(1e-6), b);
                    v + noise.as_ref().map_or(0.0, |n| n.sample(&mut self.rng))
                });
                FloorRay {
                    bearing_in_camera_rad: b,
                    reach: self.ground.reach_of_row(row.filter(|v| *v > 0.0), b),
                }
            })
            .collect();
        // Ascending finite bearings and finite non-negative ranges by construction.
        FloorProfile::new(rays).unwrap_or_default()
    }
}

/// True range to the nearest wall along `bearing` from `camera`, if within `far_m` (for tests
/// and metrics).
pub fn true_wall_range(scene: &Scene, camera: &Pose, bearing_rad: f64, far_m: f64) -> Option<f64> {
    let dir = Vec2::from_angle(camera.heading_rad + bearing_rad);
    let ray = Segment::new(camera.position, camera.position + dir * far_m);
    scene
        .segments()
        .iter()
        .filter_map(|w| segments_intersection(&ray, &w.segment, 0.0))
        .map(|h| h.t * far_m)
        .reduce(f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_explorer::observation::FloorReach;
    use vantage_scene::builtin;

    #[test]
    fn noise_free_ranges_are_the_true_ranges_and_far_walls_are_open() {
        let scene = builtin::basic(builtin::BASIC_SEED);
        let ground = GroundPlane {
            row_sigma_px: 0.0,
            ..GroundPlane::default()
        };
        let mut sensor = FloorSensor::new(ground, 60f64.to_radians(), 64, 1);
        let camera = scene.start;
        let profile = sensor.observe(&scene, &camera);
        assert_eq!(profile.rays().len(), 64);
        let mut walls = 0;
        for ray in profile.rays() {
            let truth = true_wall_range(&scene, &camera, ray.bearing_in_camera_rad, 100.0);
            match (ray.reach, truth) {
                (FloorReach::Wall { range_m, .. }, Some(t)) => {
                    walls += 1;
                    assert!((range_m - t).abs() < 1e-9, "{range_m} vs {t}");
                }
                (FloorReach::Open { .. }, Some(t)) => assert!(t > ground.max_range_m - 1e-9),
                (FloorReach::Near { range_m }, Some(t)) => assert!(t <= range_m + 1e-9),
                (_, None) => assert!(matches!(ray.reach, FloorReach::Open { .. })),
            }
        }
        assert!(walls > 0);
    }

    #[test]
    fn row_noise_is_seeded_and_grows_with_range() {
        let scene = builtin::basic(builtin::BASIC_SEED);
        let observe = |seed| {
            FloorSensor::new(GroundPlane::default(), 1.0, 64, seed).observe(&scene, &scene.start)
        };
        assert_eq!(observe(3), observe(3));
        assert_ne!(observe(3), observe(4));
        for ray in observe(3).rays() {
            if let FloorReach::Wall { range_m, sigma_m } = ray.reach {
                let g = GroundPlane::default();
                let expected = g.range_sigma_m(range_m, ray.bearing_in_camera_rad);
                assert!((sigma_m - expected).abs() < 1e-12);
            }
        }
    }
}
