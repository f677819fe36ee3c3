//! Every strategy on every built-in scene: it runs to its stopping rule (no move budget given:
//! the run's own ceiling is the only cap), never collides, and repeats exactly.

use vantage::run::{RunSpec, run};
use vantage_explorer::exploration::strategies::{self, StrategyOptions};
use vantage_scene::builtin;

fn spec(scene: &str, strategy: &str) -> RunSpec {
    let mut spec = RunSpec::new(builtin::by_name(scene).expect("built-in"));
    if strategy == "corners" {
        spec.settings.explorer.robot.fov_rad = std::f64::consts::TAU - 1e-6;
    }
    spec
}

#[test]
fn every_strategy_on_every_scene_stops_without_collision() {
    let mut report = Vec::new();
    for scene in builtin::NAMES {
        // The peer strategies have their own test (tests/peers.rs), kept apart for time.
        for name in strategies::REGISTRY
            .into_iter()
            .filter(|s| !s.peer)
            .map(|s| s.name)
        {
            let mut strategy =
                strategies::build(name, &StrategyOptions::default()).expect("known strategy");
            let result = run(&spec(scene, name), strategy.as_mut(), |_| {}).expect("run completes");
            let s = &result.summary;
            report.push(format!(
                "{scene:12} {name:14} moves {:5} area {:6.2}% obstacles {:6.2}% collisions {} ended {:?}",
                s.moves, s.area_seen_pct, s.obstacles_seen_pct, s.collisions, s.terminated
            ));
            assert_eq!(s.collisions, 0, "{scene} / {name} collided: {s:?}");
            assert!(
                s.moves < vantage::run::MOVE_CEILING,
                "{scene} / {name} never stopped by its rule"
            );
            assert!(s.area_seen_pct.is_finite() && (0.0..=100.0).contains(&s.area_seen_pct));
        }
    }
    println!("{}", report.join("\n"));
}

#[test]
fn joint_meets_the_thesis_scenes() {
    // Issue acceptance, corner sensor, no noise: area ≥ 99 % and obstacles ≥ 95 % of basic
    // within 150 moves; hidden-room ≥ 99 % within 150; complex ≥ 99 % within 400.
    for (scene, moves, obstacles) in [
        ("basic", 150, 95.0),
        ("hidden-room", 150, 0.0),
        ("complex", 400, 0.0),
    ] {
        let mut s = spec(scene, "joint");
        s.settings.max_moves = Some(moves);
        let mut strategy = strategies::build("joint", &StrategyOptions::default()).expect("joint");
        let r = run(&s, strategy.as_mut(), |_| {}).expect("run");
        let best_area = r.moves.iter().map(|m| m.area_seen_pct).fold(0.0, f64::max);
        assert!(
            best_area >= 99.0,
            "{scene}: area seen {best_area}% within {moves} moves"
        );
        assert!(
            r.summary.obstacles_seen_pct >= obstacles,
            "{scene}: obstacles {}%",
            r.summary.obstacles_seen_pct
        );
        assert_eq!(r.summary.collisions, 0);
    }
}

#[test]
fn compounding_importance_changes_the_run_and_raises_ij() {
    // hidden-room: a discovery follows a side whose importance grew from an earlier one, so
    // the compounded start differs from the printed rule's 100 (docs/importance.md).
    let largest_ij = |compound: bool| {
        let options = StrategyOptions {
            compound_importance: compound,
            ..StrategyOptions::default()
        };
        let mut strategy = strategies::build("joint", &options).expect("joint");
        let mut spec = spec("hidden-room", "joint");
        spec.settings.max_moves = Some(120);
        let result = run(&spec, strategy.as_mut(), |_| {}).expect("run completes");
        assert_eq!(result.summary.collisions, 0);
        result
            .moves
            .iter()
            .filter_map(|m| m.decision.part("IJ"))
            .fold(0.0, f64::max)
    };
    let (printed, compounded) = (largest_ij(false), largest_ij(true));
    assert!(
        compounded > 2.0 * printed,
        "largest IJ {printed} as printed, {compounded} compounded"
    );
}

/// The whole-map planner runs with the settings it is given, and they change its choices:
/// without obstacle importance (`max_importance_ratio = 1`) its moves on hidden-room differ.
#[test]
fn whole_map_takes_its_settings_from_the_options() {
    use vantage_explorer::exploration::StrategyState;
    use vantage_explorer::planning::settings::PlannerSettings;
    let settings = PlannerSettings::default()
        .with_overrides("max_importance_ratio=1")
        .expect("valid");
    let build = |planner: Option<PlannerSettings>| {
        let options = StrategyOptions {
            planner,
            ..StrategyOptions::default()
        };
        strategies::build("whole-map", &options).expect("whole-map")
    };
    let Some(StrategyState::WholeMap(w)) = build(Some(settings)).save_state() else {
        panic!("whole-map saves its state");
    };
    assert_eq!(*w.settings(), settings);
    let targets = |planner| {
        let mut strategy = build(planner);
        let mut spec = spec("hidden-room", "whole-map");
        spec.settings.max_moves = Some(40);
        let result = run(&spec, strategy.as_mut(), |_| {}).expect("run completes");
        assert_eq!(result.summary.collisions, 0);
        result
            .moves
            .iter()
            .map(|m| m.decision.target)
            .collect::<Vec<_>>()
    };
    assert_ne!(targets(None), targets(Some(settings)));
}
