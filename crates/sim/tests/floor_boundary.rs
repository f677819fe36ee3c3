//! The floor-boundary detector on rendered frames of the thesis scenes: the ranges it finds
//! against the true distance to the wall along each ray (cast in the scene), and its classes
//! (near, wall, open) against the classes the true distance gives.

use vantage_explorer::observation::GroundPlane;
use vantage_explorer::vision::floor_boundary::detect_column_boundaries;
use vantage_explorer::vision::{FloorBoundaryConfig, FloorRejection};
use vantage_scene::builtin;
use vantage_sim::floor_truth::{BoundaryScore, free_poses, score_boundaries};
use vantage_sim::render::{RenderConfig, render_floor_rows};

/// The score of `frames` frames from free poses of scene `name`; frames showing too little
/// floor to learn it from (facing a wall at arm's length) are left out.
fn measure(name: &str, frames: usize) -> BoundaryScore {
    let scene = builtin::by_name(name).unwrap();
    let render = RenderConfig::default();
    let (k, plane) = (render.intrinsics, GroundPlane::default());
    let mut score = BoundaryScore::default();
    for (i, pose) in free_poses(&scene, frames, 0.3, 3).iter().enumerate() {
        let image = render_floor_rows(&scene, pose, &render, i as u64);
        match detect_column_boundaries(&image, &k, &plane, &FloorBoundaryConfig::default()) {
            Ok(found) => score.merge(score_boundaries(&scene, &k, &plane, pose, &found, 4.0)),
            Err(FloorRejection::TooLittleFloor { .. }) => {}
            Err(e) => panic!("{name} pose {pose:?}: {e}"),
        }
    }
    score
}

#[test]
fn ranges_match_the_true_wall_distance_in_the_thesis_scenes() {
    for name in ["basic", "hidden-room", "complex"] {
        let mut s = measure(name, 12);
        let errors = &mut s.relative_errors;
        errors.sort_by(f64::total_cmp);
        let q = |p: f64| errors[((errors.len() - 1) as f64 * p) as usize];
        let wrong: usize = s.misclassified.iter().sum();
        eprintln!(
            "{name}: {} walls within 4 m, median {:.4}, p90 {:.4}, max {:.4}; {wrong} of {} rays misclassified",
            errors.len(),
            q(0.5),
            q(0.9),
            q(1.0),
            s.classified
        );
        assert!(errors.len() > 100, "{name}: {} walls", errors.len());
        assert!(q(0.5) <= 0.02, "{name}: median relative error {}", q(0.5));
        assert!(q(0.9) <= 0.05, "{name}: 90th percentile {}", q(0.9));
        assert!(
            wrong as f64 <= 0.02 * s.classified as f64,
            "{name}: {wrong} of {} misclassified",
            s.classified
        );
    }
}
