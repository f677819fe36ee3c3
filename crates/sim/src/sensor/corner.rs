//! The corner sensor: the thesis' look-up table (§1.4, §4.4).
//!
//! "The synthetic scene map ... is used in a similar way to a look-up table, where the extremal
//! boundaries of obstacles which are visible from a given viewpoint (taking occlusions by other
//! obstacles into account) are added to the world map" (§1.4). From the *true* camera pose it
//! returns every wall vertex inside the field of view and range that no wall hides, as a
//! bearing and a range in the camera frame, optionally with Gaussian noise.

use super::visibility::line_of_sight;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use vantage_explorer::observation::CornerObservation;
use vantage_geometry::Pose;
use vantage_scene::Scene;

/// Noise of the corner sensor. Default: none (the thesis' Chapters 4–5).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CornerNoise {
    /// Standard deviation of the bearing, radians.
    pub bearing_sigma_rad: f64,
    /// Standard deviation of the range, metres.
    pub range_sigma_m: f64,
}

/// The look-up-table sensor.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CornerSensor {
    fov_rad: f64,
    range_m: f64,
    noise: CornerNoise,
    rng: ChaCha8Rng,
}

impl CornerSensor {
    /// A sensor with the camera's field of view and range, noise, and a seed for the noise.
    pub fn new(fov_rad: f64, range_m: f64, noise: CornerNoise, seed: u64) -> Self {
        Self {
            fov_rad,
            range_m,
            noise,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// What the camera at `camera_in_world` (true pose) reports, nearest first.
    pub fn observe(&mut self, scene: &Scene, camera_in_world: &Pose) -> Vec<CornerObservation> {
        let mut out: Vec<CornerObservation> =
            visible_corners(scene, camera_in_world, self.fov_rad, self.range_m)
                .into_iter()
                .map(|(bearing, range)| CornerObservation {
                    bearing_in_camera_rad: bearing,
                    range_m: range,
                })
                .collect();
        if self.noise.bearing_sigma_rad > 0.0 || self.noise.range_sigma_m > 0.0 {
            let b = Normal::new(0.0, self.noise.bearing_sigma_rad.max(0.0)).ok();
            let r = Normal::new(0.0, self.noise.range_sigma_m.max(0.0)).ok();
            for o in &mut out {
                if let Some(b) = &b {
                    o.bearing_in_camera_rad += b.sample(&mut self.rng);
                }
                if let Some(r) = &r {
                    o.range_m = (o.range_m + r.sample(&mut self.rng)).max(0.01);
                }
            }
        }
        out
    }
}

/// Every scene vertex visible from `camera`: (bearing in the camera frame, range), nearest
/// first. Pure: the ground truth a noise-free sensor reports.
pub fn visible_corners(
    scene: &Scene,
    camera: &Pose,
    fov_rad: f64,
    range_m: f64,
) -> Vec<(f64, f64)> {
    let half = fov_rad / 2.0;
    let mut out: Vec<(f64, f64)> = scene
        .vertices()
        .iter()
        .filter_map(|&v| {
            let range = (v - camera.position).length();
            if range > range_m || range < 1e-6 {
                return None;
            }
            let bearing = camera.bearing_to(v);
            if bearing.abs() > half || !line_of_sight(scene, camera.position, v) {
                return None;
            }
            Some((bearing, range))
        })
        .collect();
    out.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.total_cmp(&b.0)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_geometry::Vec2;
    use vantage_scene::{Scene, Wall};

    fn box_scene() -> Scene {
        let walls = vec![
            Wall::polygon(vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(10.0, 0.0),
                Vec2::new(10.0, 10.0),
                Vec2::new(0.0, 10.0),
            ]),
            Wall::polyline(vec![Vec2::new(5.0, 4.0), Vec2::new(5.0, 6.0)]),
        ];
        let region = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(10.0, 0.0),
            Vec2::new(10.0, 10.0),
            Vec2::new(0.0, 10.0),
        ];
        Scene::new("box", "", walls, region, Pose::new(2.0, 5.0, 0.0))
    }

    #[test]
    fn sees_wall_ends_in_view_only() {
        let scene = box_scene();
        let cam = Pose::new(2.0, 5.0, 0.0);
        let seen = visible_corners(&scene, &cam, 60f64.to_radians(), 20.0);
        // Both ends of the internal wall; the far corners (10,0),(10,10) are outside the 60° view.
        assert_eq!(seen.len(), 2);
        assert!(
            seen.iter()
                .all(|(b, r)| b.abs() < 0.6 && (*r - 3.162).abs() < 0.01)
        );
    }

    #[test]
    fn walls_occlude_and_range_limits() {
        let scene = box_scene();
        let cam = Pose::new(7.0, 5.0, std::f64::consts::PI);
        // Looking left: the internal wall's ends are visible, the corners (0,0) and (0,10) are
        // outside the field of view; with a 170° view, (0,0) and (0,10) appear.
        let wide = visible_corners(&scene, &cam, 170f64.to_radians(), 20.0);
        assert_eq!(wide.len(), 4);
        let short = visible_corners(&scene, &cam, 170f64.to_radians(), 3.0);
        assert_eq!(short.len(), 2);
        // Behind the wall, exactly on its line, nothing further along is hidden by grazing.
        let cam2 = Pose::new(5.0, 1.0, std::f64::consts::FRAC_PI_2);
        let along = visible_corners(&scene, &cam2, 60f64.to_radians(), 20.0);
        assert!(along.iter().any(|(_, r)| (*r - 3.0).abs() < 1e-9));
    }

    #[test]
    fn noise_is_seeded() {
        let scene = box_scene();
        let cam = Pose::new(2.0, 5.0, 0.0);
        let noise = CornerNoise {
            bearing_sigma_rad: 0.01,
            range_sigma_m: 0.05,
        };
        let a = CornerSensor::new(1.0, 20.0, noise, 3).observe(&scene, &cam);
        let b = CornerSensor::new(1.0, 20.0, noise, 3).observe(&scene, &cam);
        let c = CornerSensor::new(1.0, 20.0, noise, 4).observe(&scene, &cam);
        assert_eq!(a, b);
        assert_ne!(a, c);
    }
}
