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

/// A hall longer than the floor boundary's range, with two rooms off it: the camera sees the
/// hall's floor to 8 m but proves it free to 6 m at most, so the first frontier lies beyond
/// every cell the robot may plan over. Frontier must still leave its start, and must not
/// spend its run visiting the hall's walls, which the floor boundary sees as walls.
const HALL: &str = r#"
region = [[0, 0], [24, 0], [24, 8], [0, 8]]
[start]
position = [1.5, 4.0]
heading_deg = 0
[[wall]]
points = [[0, 0], [24, 0], [24, 8], [0, 8]]
closed = true
[[wall]]
points = [[12, 0], [12, 3]]
[[wall]]
points = [[12, 8], [12, 5]]
"#;

#[test]
fn the_frontier_peers_with_the_floor_explore_a_hall_longer_than_its_range() {
    let scene = vantage_scene::format::parse_str(HALL, "hall", "hall", 0.25).expect("scene");
    for strategy in ["frontier", "nearest-frontier"] {
        let mut spec = RunSpec::new(scene.clone());
        spec.settings.set_sensor("corners+floor").expect("sensor");
        spec.settings.tell_explorer_the_robot();
        spec.settings.max_moves = Some(400);
        let mut s = strategies::build(strategy, &StrategyOptions::seeded(1)).expect(strategy);
        let result = run(&spec, s.as_mut(), |_| {}).expect("run");
        let sum = &result.summary;
        println!(
            "hall / {strategy}: {} moves, {:.1} m, area {:.1} %, {:?}",
            sum.moves, sum.distance_m, sum.area_seen_pct, sum.terminated
        );
        assert_eq!(sum.collisions, 0, "{strategy}");
        assert!(
            sum.area_seen_pct >= 95.0,
            "{strategy}: {:.1} %",
            sum.area_seen_pct
        );
        assert!(
            sum.moves < 400,
            "{strategy} ran out of moves: {:?}",
            sum.terminated
        );
    }
}

/// Two rooms of 5 m × 5 m side by side, joined by a door in the wall x = 5 m from y = `lo`
/// to y = `hi`, the robot starting in the left one.
fn two_rooms_with_a_door(lo: f64, hi: f64) -> String {
    format!(
        r#"
region = [[0, 0], [10, 0], [10, 5], [0, 5]]
[start]
position = [1.5, 2.5]
heading_deg = 0
[[wall]]
points = [[0, 0], [10, 0], [10, 5], [0, 5]]
closed = true
[[wall]]
points = [[5, 0], [5, {lo}]]
[[wall]]
points = [[5, {hi}], [5, 5]]
"#
    )
}

/// Whole-map with the floor, as the CLI runs it, in [`two_rooms_with_a_door`]: the area seen
/// (%) and the farthest x the robot reached (m). Asserts no collision.
fn whole_map_through_a_door(lo: f64, hi: f64) -> (f64, f64) {
    let text = two_rooms_with_a_door(lo, hi);
    let scene = vantage_scene::format::parse_str(&text, "door", "door", 0.25).expect("scene");
    let mut spec = RunSpec::new(scene);
    spec.settings.set_sensor("corners+floor").expect("sensor");
    spec.settings.tell_explorer_the_robot();
    spec.settings.max_moves = Some(400);
    let mut s = strategies::build("whole-map", &StrategyOptions::seeded(1)).expect("whole-map");
    let result = run(&spec, s.as_mut(), |_| {}).expect("run");
    let sum = &result.summary;
    let farthest = result
        .true_path
        .iter()
        .map(|p| p.position.x)
        .fold(f64::NEG_INFINITY, f64::max);
    println!(
        "door {lo}–{hi} m / whole-map: {} moves, area {:.1} %, farthest x {farthest:.2} m, {:?}",
        sum.moves, sum.area_seen_pct, sum.terminated
    );
    assert_eq!(sum.collisions, 0);
    (sum.area_seen_pct, farthest)
}

/// A door 0.85 m wide: a certified path through it keeps a cell's diagonal of the free-space
/// certificate from each jamb twice over (the certificate's margin from the faces, and the
/// path's from uncertified floor), which 5 cm cells leave no room for beside a robot of
/// 0.25 m radius.
#[test]
fn whole_map_with_the_floor_drives_through_a_door_a_little_wider_than_its_clearance() {
    let (area, farthest) = whole_map_through_a_door(2.075, 2.925);
    assert!(
        farthest > 5.3,
        "never went through the door: x ≤ {farthest:.2} m"
    );
    assert!(area >= 99.0, "{area:.1} %");
}

/// A door 0.8 m wide whose middle (y = 2.45 m) lies 7.5 cm off the nearest row of cell
/// centres: the band where a robot of 0.25 m radius plus its margins clears both jambs is a
/// few centimetres wide and holds no centre, so the path layer's cells in the door stand at
/// points shifted off their centres.
#[test]
fn whole_map_with_the_floor_drives_through_a_door_whose_band_misses_the_cell_centres() {
    let (_, farthest) = whole_map_through_a_door(2.05, 2.85);
    assert!(
        farthest > 5.3,
        "never went through the door: x ≤ {farthest:.2} m"
    );
}

/// `certified-or-seen` with the floor trusts only floor a floor ray reached. On
/// `generated:30` whole-map came within 0.25 m of a box, facing its east face: too near for
/// the image to show the face's foot, and both of the box's corners outside the view. The
/// seen-area histogram held the floor behind that face as seen, and the next leg drove into it
/// (move 208).
#[test]
fn certified_or_seen_with_the_floor_keeps_off_a_face_too_near_to_image() {
    let mut spec = spec("generated:30", "corners+floor", 230);
    spec.settings.explorer.safety.path_rule =
        vantage_explorer::exploration::PathRule::CertifiedOrSeen;
    let mut s = strategies::build("whole-map", &StrategyOptions::seeded(1)).expect("whole-map");
    let sum = run(&spec, s.as_mut(), |_| {}).expect("run").summary;
    println!(
        "generated:30 / whole-map, certified-or-seen: {} moves, area {:.1} %, {:?}",
        sum.moves, sum.area_seen_pct, sum.terminated
    );
    assert_eq!(sum.collisions, 0);
    assert!(sum.area_seen_pct >= 90.0, "{:.1} %", sum.area_seen_pct);
}

/// Whole-map with rendered images and the floor detector: the thesis' `complex` and the
/// `basic` layout with the most floor behind boxes, as `vantage explore --sensor
/// vision+floor --strategy whole-map` runs them.
#[test]
fn whole_map_with_vision_and_the_floor_explores_complex_and_basic() {
    for (scene_name, at_least) in [("complex", 95.0), ("basic:6", 99.0)] {
        let spec = spec(scene_name, "vision+floor", 2000);
        let mut s = strategies::build("whole-map", &StrategyOptions::seeded(1)).expect("whole-map");
        let sum = run(&spec, s.as_mut(), |_| {}).expect("run").summary;
        println!(
            "{scene_name} / whole-map, vision+floor: {} moves, area {:.2} %, {:?}",
            sum.moves, sum.area_seen_pct, sum.terminated
        );
        assert_eq!(sum.collisions, 0, "{scene_name}");
        assert!(
            sum.area_seen_pct >= at_least,
            "{scene_name}: {:.2} % seen",
            sum.area_seen_pct
        );
    }
}
