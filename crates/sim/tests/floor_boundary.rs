//! The floor-boundary detector on rendered frames of the thesis scenes: the ranges it finds
//! against the true distance to the wall along each ray (cast in the scene).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vantage_explorer::observation::{FloorReach, GroundPlane};
use vantage_explorer::vision::camera::ray_direction_in_world;
use vantage_explorer::vision::floor_boundary::detect_column_boundaries;
use vantage_explorer::vision::{FloorBoundaryConfig, FloorRejection};
use vantage_geometry::{Pose, Vec2};
use vantage_scene::{Scene, builtin};
use vantage_sim::render::{RenderConfig, render_floor_rows, wall_distance_m};

/// `n` poses in the scene's region at least 0.3 m from every wall, seeded.
fn poses(scene: &Scene, n: usize, seed: u64) -> Vec<Pose> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = scene.bounds();
    let mut out = Vec::new();
    while out.len() < n {
        let p = Vec2::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
        if scene.in_region(p) && scene.clearance(p) >= 0.3 {
            out.push(Pose::new(p.x, p.y, rng.random_range(-3.1..3.1)));
        }
    }
    out
}

/// Relative range errors of the walls within 4 m, and the rays whose class is wrong.
fn measure(name: &str, frames: usize) -> (Vec<f64>, usize, usize) {
    let scene = builtin::by_name(name).unwrap();
    let render = RenderConfig::default();
    let plane = GroundPlane::default();
    let config = FloorBoundaryConfig::default();
    let k = render.intrinsics;
    let (mut errors, mut wrong, mut rays) = (Vec::new(), 0, 0);
    for (i, pose) in poses(&scene, frames, 3).iter().enumerate() {
        let image = render_floor_rows(&scene, pose, &render, i as u64);
        let found = match detect_column_boundaries(&image, &k, &plane, &config) {
            Ok(f) => f,
            Err(FloorRejection::TooLittleFloor { .. }) => continue,
            Err(e) => panic!("{name} pose {pose:?}: {e}"),
        };
        for b in found {
            let dir = ray_direction_in_world(&k, pose, b.column as f64);
            let truth = wall_distance_m(&scene, pose.position, dir).unwrap_or(f64::INFINITY);
            let bearing = b.ray.bearing_in_camera_rad;
            let v = plane.row_of_range(truth, bearing);
            rays += 1;
            // Rays within a pixel of a class border may fall either way.
            let near = v >= plane.rows_below_horizon + 1.0;
            let open = v <= plane.row_of_range(plane.max_range_m, bearing) - 1.0;
            let wall = !near
                && !open
                && v > plane.row_of_range(plane.max_range_m, bearing) + 1.0
                && v < plane.rows_below_horizon - 1.0;
            match b.ray.reach {
                FloorReach::Wall { range_m, .. } => {
                    if truth <= 4.0 {
                        errors.push((range_m - truth).abs() / truth);
                    }
                    wrong += usize::from(near || open);
                }
                FloorReach::Near { .. } => wrong += usize::from(wall || open),
                FloorReach::Open { .. } => wrong += usize::from(near || wall),
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    (errors, wrong, rays)
}

#[test]
fn ranges_match_the_true_wall_distance_in_the_thesis_scenes() {
    for name in ["basic", "hidden-room", "complex"] {
        let (errors, wrong, rays) = measure(name, 12);
        let q = |p: f64| errors[((errors.len() - 1) as f64 * p) as usize];
        eprintln!(
            "{name}: {} walls within 4 m, median {:.4}, p90 {:.4}, max {:.4}; {wrong} of {rays} rays misclassified",
            errors.len(),
            q(0.5),
            q(0.9),
            q(1.0)
        );
        assert!(errors.len() > 100, "{name}: {} walls", errors.len());
        assert!(q(0.5) <= 0.02, "{name}: median relative error {}", q(0.5));
        assert!(q(0.9) <= 0.05, "{name}: 90th percentile {}", q(0.9));
        assert!(
            (wrong as f64) <= 0.02 * rays as f64,
            "{name}: {wrong} of {rays} misclassified"
        );
    }
}
