//! Exploration with the vision sensor (issue #5): rendered images through the Chapter 2 mapper
//! feed the explorer of Chapters 4–5.
//!
//! The in-place scan moves the camera (0.15 m ahead of the turning centre) only a few
//! centimetres between views, so consecutive pairs alone confirm almost nothing (`Cf > 0`
//! needs two votes, eq 2.13); the vision sensor pairs each view with the 16 before it
//! (`MapperConfig::pair_window`), scans 32 views and keeps to certified free space.

use vantage::camera_mapping::{mapper_for, run as camera_run};
use vantage::explorer::robot::Move;
use vantage::explorer::vision::Mapper;
use vantage::geometry::Pose;
use vantage::run::{RunSpec, run};
use vantage::scene::builtin;
use vantage::sim::camera_run::{CameraRunConfig, nearest_corner_distance};
use vantage_explorer::exploration::strategies::{self, StrategyOptions};

/// The features with `Cf > 0` an in-place scan of `views` views maps from the start of
/// `basic` with a pair window of `window`, and their largest error (metres).
fn scan_features(views: usize, window: usize) -> (usize, f64) {
    let scene = builtin::by_name("basic").expect("built-in scene");
    let config = CameraRunConfig::default();
    let mut mc = *mapper_for(&config).config();
    mc.pair_window = window;
    mc.correct_pose = false;
    let mut mapper = Mapper::new(mc);
    let step = std::f64::consts::TAU / views as f64;
    let moves: Vec<Move> = (1..views).map(|_| Move::rotate(step)).collect();
    let log = camera_run(
        &scene,
        Pose::new(4.5, 4.0, 0.0),
        &moves,
        &config,
        &mut mapper,
        |_, _| {},
    );
    let features = &log.last().expect("frames").output.features;
    let confirmed: Vec<f64> = features
        .iter()
        .filter(|f| f.cf > 0.0)
        .map(|f| nearest_corner_distance(&scene, f.position))
        .collect();
    let worst = confirmed.iter().copied().fold(0.0, f64::max);
    (confirmed.len(), worst)
}

#[test]
fn a_pair_window_confirms_corners_in_an_in_place_scan() {
    let (thesis, _) = scan_features(16, 1);
    let (wide, wide_worst) = scan_features(32, 4);
    println!("16 views, window 1: {thesis}; 32 views, window 4: {wide} (worst {wide_worst:.3} m)");
    // Consecutive pairs of the thesis scan confirm at most a couple of corners.
    assert!(thesis <= 2, "{thesis}");
    assert!(wide >= 10, "{wide}");
    assert!(wide_worst < 0.3, "{wide_worst}");
}

#[test]
fn vision_explores_basic_to_95_percent_in_200_moves_without_collision() {
    // Issue #5 acceptance: `vantage explore --sensor vision --scene basic` (joint strategy).
    let mut spec = RunSpec::new(builtin::by_name("basic").expect("built-in"));
    spec.settings.vision = true;
    spec.settings.max_moves = Some(200);
    spec.settings.tell_explorer_the_robot();
    let mut strategy =
        strategies::build("joint", &StrategyOptions::default()).expect("known strategy");
    let (mut moves, mut first_95) = (0, None);
    let result = run(&spec, strategy.as_mut(), |m| {
        moves += usize::from(!m.scan);
        if !m.scan && first_95.is_none() && m.area_seen_pct >= 95.0 {
            first_95 = Some(moves);
        }
    })
    .expect("run completes");
    let s = &result.summary;
    println!(
        "moves {} area {:.1}% (95 % at move {first_95:?}) features {} collisions {} ended {:?}",
        s.moves, s.area_seen_pct, s.features, s.collisions, s.terminated
    );
    assert_eq!(s.collisions, 0, "{s:?}");
    assert!(s.moves <= 200, "{s:?}");
    assert!(s.area_seen_pct >= 95.0, "{s:?}");
}

#[test]
fn vision_exploration_repeats_exactly() {
    let record = || {
        let mut spec = RunSpec::new(builtin::by_name("basic").expect("built-in"));
        spec.settings.vision = true;
        spec.settings.max_moves = Some(40);
        spec.settings.tell_explorer_the_robot();
        let mut strategy =
            strategies::build("joint", &StrategyOptions::default()).expect("known strategy");
        let result = run(&spec, strategy.as_mut(), |_| {}).expect("run completes");
        serde_json::to_string(&result.moves).expect("moves serialise")
    };
    assert_eq!(record(), record());
}
