//! Exploration with the vision sensor (issue #5): the initial scan and the joint strategy.

use vantage::explorer::robot::Move;
use vantage::geometry::Pose;
use vantage::sim::camera_run::{CameraRunConfig, mapper_for, nearest_corner_distance, run};
use vantage::sim::scene::builtin;

#[test]
#[ignore = "diagnostic"]
fn scan_diagnostic() {
    let scene = builtin::by_name("basic").expect("built-in scene");
    let config = CameraRunConfig::default();
    let mut mc = *mapper_for(&config).config();
    mc.pair_window = std::env::var("WINDOW").ok().and_then(|v| v.parse().ok()).unwrap_or(1);
    mc.correct_pose = false;
    if let Some(t) = std::env::var("THRESH").ok().and_then(|v| v.parse().ok()) {
        mc.accumulator.peak_threshold = t;
    }
    let mut mapper = vantage::explorer::vision::Mapper::new(mc);
    let views: usize = std::env::var("VIEWS").ok().and_then(|v| v.parse().ok()).unwrap_or(16);
    let step = std::f64::consts::TAU / views as f64;
    let moves: Vec<Move> = (1..views).map(|_| Move::rotate(step)).collect();
    let log = run(&scene, Pose::new(4.5, 4.0, 0.0), &moves, &config, &mut mapper, |f, _| {
        println!(
            "frame {} edges {} peaks {} new {:?} seen {:?}",
            f.output.frame,
            f.output.edges.len(),
            f.output.peaks,
            f.output.new_feature_ids,
            f.output.seen_feature_ids
        );
    });
    for f in &log.last().expect("frames").output.features {
        println!(
            "feature {} at ({:.3}, {:.3}) cf {:.2} V {} S {} err {:.3}",
            f.id, f.position.x, f.position.y, f.cf, f.votes, f.seen,
            nearest_corner_distance(&scene, f.position)
        );
    }
}
