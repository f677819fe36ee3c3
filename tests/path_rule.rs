//! The `certified` path rule: every explorer strategy, on the built-in scenes and on
//! generated plans, never touches a wall, and still moves. Heavy: run with `--release`.

use vantage::run::{RunSpec, run};
use vantage_explorer::exploration::strategies::{self, StrategyOptions};
use vantage_explorer::exploration::{ExplorerConfig, PathRule, SafetyConfig};
use vantage_scene::load;

/// Every strategy under the certified rule, with the sensor `sensor`, on the built-in scenes
/// and two generated plans: 0 collisions, and every run drives.
fn certified_paths_never_collide_with(sensor: &str) {
    for scene_name in [
        "basic",
        "hidden-room",
        "complex",
        "generated:3",
        "generated:7",
    ] {
        for strategy in ["joint", "frontier", "random-walk"] {
            let explorer = ExplorerConfig::default();
            let scene = load(scene_name, explorer.robot.radius_m).expect("scene");
            let mut spec = RunSpec::new(scene);
            spec.settings.explorer = explorer;
            spec.settings.set_sensor(sensor).expect("sensor");
            spec.settings.tell_explorer_the_robot();
            spec.settings.explorer.safety = SafetyConfig {
                path_rule: PathRule::Certified,
                ..spec.settings.explorer.safety
            };
            spec.settings.max_moves = Some(150);
            let mut s =
                strategies::build(strategy, &StrategyOptions::seeded(3)).expect("registered");
            let sum = run(&spec, s.as_mut(), |_| {}).expect("run").summary;
            println!(
                "{sensor}: {scene_name} / {strategy}: {} moves, {:.1} m, area {:.1} %",
                sum.moves, sum.distance_m, sum.area_seen_pct
            );
            assert_eq!(sum.collisions, 0, "{sensor}: {scene_name} / {strategy}");
            assert!(
                sum.distance_m > 0.0,
                "{sensor}: {scene_name} / {strategy} never drove"
            );
        }
    }
}

#[test]
fn certified_paths_never_collide() {
    certified_paths_never_collide_with("corners");
}

#[test]
fn certified_paths_with_the_floor_never_collide() {
    certified_paths_never_collide_with("corners+floor");
}

#[test]
fn path_rules_parse_by_their_names() {
    for (name, rule) in PathRule::NAMES {
        assert_eq!(name.parse::<PathRule>(), Ok(rule));
        assert_eq!(rule.to_string(), name);
    }
    assert!("anywhere".parse::<PathRule>().is_err());
}
