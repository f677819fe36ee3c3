//! The whole-map planner (`whole-map`, §6.2) on the built-in scenes: it explores to its own
//! end, says why it ended, plans paths that end at its targets, and repeats itself exactly.
//! Heavy: run with `--release`.

use vantage::run::{RunResult, RunSpec, run};
use vantage_explorer::exploration::Termination;
use vantage_explorer::exploration::strategies::{self, StrategyOptions};
use vantage_explorer::robot::RobotConfig;
use vantage_scene::load;

fn explore(scene: &str, sensor: &str, max_moves: usize) -> RunResult {
    explore_told(scene, sensor, max_moves, false)
}

/// [`explore`] as `vantage explore` runs it: the explorer told the robot's data sheet (with
/// the floor boundary, its paths are certified).
fn explore_as_the_cli(scene: &str, sensor: &str, max_moves: usize) -> RunResult {
    let result = explore_told(scene, sensor, max_moves, true);
    let sum = &result.summary;
    println!(
        "{scene} / whole-map {sensor}: {} moves, {:.1} m, {:.1} %, {:?}",
        sum.moves, sum.distance_m, sum.area_seen_pct, sum.terminated
    );
    result
}

/// True when the planner ended the run itself (`complete` or `unreachable`), not a budget.
fn by_its_own_rule(t: &Termination) -> bool {
    matches!(t, Termination::Complete | Termination::Unreachable)
}

fn explore_told(scene: &str, sensor: &str, max_moves: usize, told: bool) -> RunResult {
    let scene = load(scene, RobotConfig::default().radius_m).expect("built-in scene");
    let mut spec = RunSpec::new(scene);
    spec.settings.max_moves = Some(max_moves);
    spec.settings.set_sensor(sensor).expect("sensor");
    if told {
        spec.settings.tell_explorer_the_robot();
    }
    let mut s = strategies::build("whole-map", &StrategyOptions::seeded(1)).expect("registered");
    run(&spec, s.as_mut(), |_| {}).expect("run")
}

#[test]
fn whole_map_explores_basic_to_its_own_end_with_each_sensor() {
    for sensor in ["corners", "corners+floor"] {
        let result = explore("basic", sensor, 400);
        let sum = &result.summary;
        println!(
            "basic / {sensor}: {} moves, {:.1} m, {:.1} %, {:?}",
            sum.moves, sum.distance_m, sum.area_seen_pct, sum.terminated
        );
        assert_eq!(sum.collisions, 0, "{sensor}");
        assert!(sum.area_seen_pct >= 99.0, "{sensor}: {}", sum.area_seen_pct);
        // It stops by its own rule, long before the cap.
        assert!(
            by_its_own_rule(&sum.terminated),
            "{sensor}: {:?}",
            sum.terminated
        );
        assert!(sum.moves < 200, "{sensor}: {} moves", sum.moves);
    }
}

#[test]
fn plans_lead_to_the_target_and_tours_list_other_targets() {
    let result = explore("hidden-room", "corners", 60);
    let region = &result.explorer.region().clone();
    let mut planned = 0;
    for m in result.moves.iter().filter(|m| !m.scan) {
        let d = &m.decision;
        if d.plan.is_empty() {
            continue;
        }
        planned += 1;
        let target = d.target.expect("a planned move has a target");
        let end = *d.plan.last().expect("non-empty");
        assert!((end - target).length() < 1e-9, "{end:?} vs {target:?}");
        assert!(d.plan.iter().all(|p| region.contains(*p)), "{:?}", d.plan);
        // The move drives the plan's first leg, and no further than a leg.
        assert!(d.mv.drive_m <= 2.0 + 1e-9, "{:?}", d.mv);
        assert!(
            d.tour.iter().all(|t| (*t - target).length() > 1e-9),
            "the tour repeats the target"
        );
        let parts: Vec<&str> = d.parts.iter().map(|(n, _)| n.as_str()).collect();
        for name in ["IJ", "time_s", "path_m"] {
            assert!(parts.contains(&name), "{parts:?}");
        }
        assert!(d.score.is_finite() && d.score >= 0.0, "{}", d.score);
    }
    assert!(planned >= 5, "only {planned} planned moves");
}

#[test]
fn the_same_run_twice_gives_the_same_moves() {
    let a = explore("complex", "corners", 40);
    let b = explore("complex", "corners", 40);
    let key = |r: &RunResult| {
        r.moves
            .iter()
            .map(|m| serde_json::to_string(&m.decision).expect("json"))
            .collect::<Vec<_>>()
    };
    assert_eq!(key(&a), key(&b));
    assert_eq!(
        a.summary.distance_m.to_bits(),
        b.summary.distance_m.to_bits()
    );
}

/// A generated office plan with a corridor whose 2 m mouth a construction line closes that
/// one floor ray crosses (Co 0.75): predicted as opaque, it would leave every view through
/// the mouth unchosen. And a step the layer finds traversable but no leg can drive would draw
/// the robot back to it from both ends of the left corridor.
#[test]
fn whole_map_with_the_floor_enters_a_corridor_behind_a_line_a_floor_ray_crossed() {
    let result = explore_as_the_cli("generated:30", "corners+floor", 2000);
    let sum = &result.summary;
    assert_eq!(sum.collisions, 0);
    assert!(sum.area_seen_pct >= 95.0, "{:.1} %", sum.area_seen_pct);
}

/// Two targets whose paths cross one step no leg can drive would keep the robot shuttling
/// between them until the move cap; with the step closed it ends by its own rule.
#[test]
fn whole_map_with_the_floor_ends_by_its_own_rule_where_two_paths_cross_an_undrivable_step() {
    let result = explore_as_the_cli("generated:33", "corners+floor", 2000);
    let sum = &result.summary;
    assert_eq!(sum.collisions, 0);
    assert!(by_its_own_rule(&sum.terminated), "{:?}", sum.terminated);
    assert!(sum.moves < 1000, "{} moves", sum.moves);
    assert!(sum.area_seen_pct >= 95.0, "{:.1} %", sum.area_seen_pct);
}

/// A room whose door lies in a corner beside a box: the wall's end and the box leave both
/// cells beside the diagonal step into the door too near one of them, while the straight
/// drive between the step's cells clears both. Without that diagonal the robot, once inside,
/// finds no way back out and ends the run at half the plan.
#[test]
fn whole_map_with_the_floor_leaves_a_room_by_a_diagonal_step_between_a_jamb_and_a_box() {
    let result = explore_as_the_cli("generated:26", "corners+floor", 2000);
    let sum = &result.summary;
    assert_eq!(sum.collisions, 0);
    assert!(sum.area_seen_pct >= 95.0, "{:.1} %", sum.area_seen_pct);
}

/// Whole-map with the floor on `../shared/data/maps/MAP` for `max_moves`, or `None` (and a
/// message) when `../shared/data` is absent: it is not part of the project.
fn whole_map_on_a_shared_map(map: &str, max_moves: usize) -> Option<RunResult> {
    let path = format!("../shared/data/maps/{map}");
    if !std::path::Path::new(&path).exists() {
        eprintln!("skipping: {path} is absent (../shared/data is not part of the project)");
        return None;
    }
    let scene = load(&path, RobotConfig::default().radius_m).expect("scene");
    let mut spec = RunSpec::new(scene);
    spec.settings.max_moves = Some(max_moves);
    spec.settings.set_sensor("corners+floor").expect("sensor");
    spec.settings.tell_explorer_the_robot();
    let mut s = strategies::build("whole-map", &StrategyOptions::seeded(1)).expect("registered");
    Some(run(&spec, s.as_mut(), |_| {}).expect("run"))
}

/// Whole-map with the floor on a shared map runs to `max_moves` without a collision and sees
/// at least `min_pct` of it, or `why` names where it stayed; skipped when `../shared/data` is
/// absent.
fn goes_on_past(map: &str, max_moves: usize, min_pct: f64, why: &str) {
    let Some(result) = whole_map_on_a_shared_map(map, max_moves) else {
        return;
    };
    let sum = &result.summary;
    assert_eq!(sum.collisions, 0);
    assert_eq!(sum.terminated, Termination::MaxMoves, "ended early");
    assert!(
        sum.area_seen_pct >= min_pct,
        "{why}: {:.1} %",
        sum.area_seen_pct
    );
}

/// A real office plan (`ipa_bormann2016/office_i`, from `../shared/data`) whose first room is
/// left through a 0.9 m gap under the end of a wall, and whose rooms open on the corridors by
/// doors of 0.85 m: 0.25 m more than the robot. The floor the way out of the first room needs
/// lies within a metre of the robot at the gap, nearer than the image shows the floor: only a
/// view from a step back, facing it, proves it (a standoff view). The first room is 5.8 % of
/// the building; a path layer that tests a cell's disc against the pairs and wall faces on
/// one side only, or keeps the wide band of a jamb first seen from afar, stays behind a door
/// at under 40 % (docs/planning.md, "Doors the layer shut").
#[test]
fn whole_map_with_the_floor_steps_back_to_prove_the_floor_under_a_wall_end() {
    let Some(result) = whole_map_on_a_shared_map("ipa_bormann2016/office_i.yaml", 400) else {
        return;
    };
    let sum = &result.summary;
    assert_eq!(sum.collisions, 0);
    assert!(
        sum.area_seen_pct >= 40.0,
        "stayed behind a door: {:.1} %",
        sum.area_seen_pct
    );
}

/// A university floor (`amrl_vector/amrl_NYU19`, from `../shared/data`) whose first rooms open
/// on the corridor by doors of 0.8 m, 0.2 m wider than the robot's disc with its margin. A
/// drive through such a door is proven only along its middle: the cells' anchors, at their
/// centres where those are traversable, lie up to half a cell off that line. A planner whose
/// first leg ends only at anchors enters a room through the door and then finds no proven
/// leg out of it: it ends `unreachable` at 8 % after 87 moves (docs/planning.md, "Doors the
/// layer shut").
#[test]
fn whole_map_with_the_floor_leaves_a_room_by_the_middle_of_a_narrow_door() {
    goes_on_past(
        "amrl_vector/amrl_NYU19.yaml",
        200,
        20.0,
        "stayed behind a door",
    );
}

/// A lab (`ipa_bormann2016/lab_a_raw`, from `../shared/data`) whose first room opens on the
/// next through a 0.75 m gap under a box. The robot drives through; a view from 3.7 m away
/// then fits the box's lower edge 11 cm (2.2σ of that far fit) in front of the face a view
/// from 1 m had fitted. Taken for a second wall, its band shut the gap, and the run ended
/// `unreachable` at 12.8 % after 37 moves; two fits within 3σ of their difference are one
/// wall (docs/floor.md, "Two fits of one wall").
#[test]
fn whole_map_with_the_floor_takes_a_far_fit_of_a_wall_seen_near_for_the_same_wall() {
    goes_on_past(
        "ipa_bormann2016/lab_a_raw.yaml",
        100,
        25.0,
        "stayed in the first rooms",
    );
}

/// An office (`ros_slam_real/yujin_rnd_office`, from `../shared/data`) whose main corridor
/// narrows between a post on one side and a cabinet on the other to a diagonal band a few
/// centimetres wider than the robot's: a straight leg drives it, but no chain of the path
/// layer's quarter-metre steps fits it once both sides are in the map. A planner without the
/// legs it drove as steps of the layer can pass it eastwards and end `unreachable` at the
/// corridor's end (64.5 % after 53 moves in one such run; docs/planning.md, "Legs driven are
/// steps").
#[test]
fn whole_map_with_the_floor_drives_back_along_a_leg_it_drove() {
    goes_on_past(
        "ros_slam_real/yujin_rnd_office.yaml",
        100,
        75.0,
        "shut behind the corridor's narrows",
    );
}

/// `complete` means nothing is left to see: a run that ends by its own rule below 99 % says
/// `unreachable`. With 3 cm corner range noise and 5 % odometry noise (seed 3) the robot's
/// estimate drifts 0.2 m, and the path layer can close a gap beside a long wall, leaving a
/// frontier whose only goal is a cell the robot has already looked from.
#[test]
fn whole_map_does_not_call_a_run_complete_while_a_frontier_it_looked_from_remains() {
    use vantage::explorer::localisation::OdometryModel;
    use vantage_sim::sensor::CornerNoise;
    let scene = load("basic", RobotConfig::default().radius_m).expect("built-in scene");
    let mut spec = RunSpec::new(scene);
    spec.settings.seed = 3;
    spec.settings.max_moves = Some(600);
    spec.settings.set_sensor("corners+floor").expect("sensor");
    spec.settings.corner_noise = CornerNoise {
        bearing_sigma_rad: 0.5_f64.to_radians(),
        range_sigma_m: 0.03,
    };
    spec.settings.odometry_noise = OdometryModel {
        distance_sigma_fraction: 0.05,
        rotation_sigma_rad_per_rad: 0.05,
        ..OdometryModel::default()
    };
    spec.settings.tell_explorer_the_robot();
    let mut s = strategies::build("whole-map", &StrategyOptions::seeded(3)).expect("registered");
    let sum = run(&spec, s.as_mut(), |_| {}).expect("run").summary;
    println!(
        "basic, 3 cm / 5 %, seed 3: {} moves, {:.1} %, {:?}",
        sum.moves, sum.area_seen_pct, sum.terminated
    );
    assert_eq!(sum.collisions, 0);
    assert!(by_its_own_rule(&sum.terminated), "{:?}", sum.terminated);
    assert!(
        sum.terminated == Termination::Unreachable || sum.area_seen_pct >= 99.0,
        "{:?} at {:.1} %",
        sum.terminated,
        sum.area_seen_pct
    );
}

/// The planner keeps the path layer's anchors from one decision to the next and tests again
/// only the cells whose inputs changed; a planner restored from a saved state keeps none and
/// tests every cell. Both must decide alike at any point of a run, whatever the views changed.
#[test]
fn anchors_kept_from_the_last_decision_decide_as_anchors_found_afresh() {
    for (scene, sensor) in [("complex", "corners+floor"), ("hidden-room", "corners")] {
        for moves in [12, 25, 40] {
            let scene_spec = load(scene, RobotConfig::default().radius_m).expect("built-in scene");
            let mut spec = RunSpec::new(scene_spec);
            spec.settings.max_moves = Some(moves);
            spec.settings.set_sensor(sensor).expect("sensor");
            spec.settings.tell_explorer_the_robot();
            spec.settings.record_replay = false;
            let mut kept =
                strategies::build("whole-map", &StrategyOptions::seeded(1)).expect("registered");
            let result = run(&spec, kept.as_mut(), |_| {}).expect("run");
            let saved = serde_json::to_string(&kept.save_state().expect("whole-map saves"))
                .expect("serialises");
            let mut afresh =
                serde_json::from_str::<vantage_explorer::exploration::StrategyState>(&saved)
                    .expect("reads back")
                    .into_strategy();
            let a = result.explorer.clone().next_move(kept.as_mut());
            let b = result.explorer.clone().next_move(afresh.as_mut());
            assert_eq!(a, b, "{scene} with {sensor} after {moves} moves");
        }
    }
}
