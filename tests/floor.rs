//! The floor boundary in the loop: explorations with the camera that also reports where the
//! floor meets the walls (`--sensor corners+floor`, `vision+floor`); its certified paths are
//! tested with the corner sensor's in `tests/path_rule.rs`. Heavy: run with `--release`.

mod common;

use common::vantage;
use vantage::run::{RunSpec, run};
use vantage_explorer::exploration::strategies::{self, StrategyOptions};
use vantage_scene::load;

fn spec(scene_name: &str, sensor: &str, moves: usize) -> RunSpec {
    let mut spec = RunSpec::new(load(scene_name, 0.25).expect("scene"));
    spec.settings.set_sensor(sensor).expect("sensor");
    spec.settings.tell_explorer_the_robot();
    spec.settings.max_moves = Some(moves);
    spec
}

#[test]
fn joint_with_the_floor_explores_the_thesis_rooms() {
    for (scene_name, at_least) in [("basic", 95.0), ("hidden-room", 95.0)] {
        let spec = spec(scene_name, "corners+floor", 400);
        let mut s = strategies::build("joint", &StrategyOptions::seeded(1)).expect("joint");
        let sum = run(&spec, s.as_mut(), |_| {}).expect("run").summary;
        assert_eq!(sum.sensor, "corners+floor");
        assert_eq!(sum.collisions, 0, "{scene_name}");
        assert!(
            sum.area_seen_pct >= at_least,
            "{scene_name}: {:.1} % seen",
            sum.area_seen_pct
        );
    }
}

#[test]
fn the_replay_carries_wall_faces_and_floor_profiles() {
    for sensor in ["corners+floor", "vision+floor"] {
        let dir = tempfile::tempdir().unwrap();
        let out = vantage(
            &[
                "explore",
                "--sensor",
                sensor,
                "--max-moves",
                "3",
                "--out",
                "f",
            ],
            dir.path(),
        );
        assert!(
            out.status.success(),
            "{sensor}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.path().join("f/summary.json")).unwrap())
                .unwrap();
        assert_eq!(summary["sensor"], sensor);
        let replay: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.path().join("f/replay.json")).unwrap())
                .unwrap();
        let steps = replay["steps"].as_array().expect("steps");
        assert!(
            steps.iter().any(|s| s.get("fp").is_some()),
            "{sensor}: no profile"
        );
        assert!(
            steps.iter().any(|s| s.get("wf").is_some()),
            "{sensor}: no face"
        );
    }
}
