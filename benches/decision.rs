//! One decision of the joint strategy (candidate generation and scoring) on the thesis' basic
//! scene, after the initial scan and 30 moves: the "decision time" figure.
//!
//! One decision of `whole-map` (occupancy grid, path layer, every reachable viewpoint scored,
//! the tour) against the size of the map: the basic scene and three maps of `--suite shared`
//! (`../shared/data`, relative to the working directory), up to the largest by explorable
//! region, `maps/stage_bitmaps/hospital.yaml` (140.0 × 53.4 m, 3760 m² of region,
//! docs/maps.md). Each is timed after the initial scan and [`WHOLE_MAP_MOVES`] moves of
//! `whole-map` itself (a real run: the corner sensor unless `VANTAGE_DECISION_SENSOR` says,
//! perfect odometry, as for joint above), on a clone of that run's explorer and strategy, so
//! that the decision sees a map and a strategy state as a run has them. The shared maps are
//! skipped, with a message, when `../shared` is absent.
//! `VANTAGE_DECISION_MAPS=basic,../shared/data/…` chooses the maps,
//! `VANTAGE_DECISION_MOVES=N` the moves before the timed decision, and
//! `VANTAGE_DECISION_SENSOR=corners+floor` the sensor (one of `--sensor`'s names; the
//! camera's data sheet is applied as `explore` applies it, and the path rule is
//! `certified`, as in the whole-map runs with the floor boundary). The label names a sensor
//! other than the default corner sensor.

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use vantage::run::{RunSpec, run};
use vantage_explorer::exploration::strategies::whole_map::WholeMap;
use vantage_explorer::exploration::strategies::{Measure, ViewImprovement};
use vantage_explorer::exploration::{Explorer, ExplorerConfig, PathRule};
use vantage_explorer::localisation::OdometryModel;
use vantage_explorer::region::Region;
use vantage_scene::builtin;
use vantage_sim::robot::SimRobot;
use vantage_sim::sensor::{CornerNoise, CornerSensor};

/// Replays `moves` strategy moves of the joint strategy and returns the explorer and strategy
/// just before the next decision.
fn state_after(scene_name: &str, moves: usize) -> (Explorer, ViewImprovement) {
    let scene = builtin::by_name(scene_name).expect("built-in scene");
    let config = ExplorerConfig::default();
    let mut robot = SimRobot::new(
        scene.start,
        config.robot.radius_m,
        OdometryModel::default(),
        1,
    );
    let mut sensor = CornerSensor::new(
        config.robot.fov_rad,
        config.robot.range_m,
        CornerNoise::default(),
        1,
    );
    let mut explorer = Explorer::new(config, Region::new(scene.region.clone()), scene.start);
    let mut strategy = ViewImprovement::new(Measure::Joint);
    let look = |robot: &SimRobot, sensor: &mut CornerSensor, explorer: &mut Explorer| {
        let camera = config.robot.camera_pose(&robot.true_pose());
        explorer
            .observe(&sensor.observe(&scene, &camera))
            .expect("finite observations");
    };
    look(&robot, &mut sensor, &mut explorer);
    let total = config.sensing.scan_views - 1 + moves;
    for _ in 0..total {
        let Ok(d) = explorer.next_move(&mut strategy) else {
            break;
        };
        let out = robot.execute(&scene, &d.mv);
        explorer.apply_odometry(&out.odometry);
        look(&robot, &mut sensor, &mut explorer);
    }
    (explorer, strategy)
}

fn decision(c: &mut Criterion) {
    let (explorer, strategy) = state_after("basic", 30);
    c.bench_function("joint decision, basic, after 30 moves", |b| {
        b.iter_batched(
            || (explorer.clone(), strategy.clone()),
            |(mut e, mut s)| e.next_move(&mut s).map(|d| d.score).unwrap_or(0.0),
            BatchSize::LargeInput,
        )
    });
    // A whole short run, for the cost of everything around the decision too.
    let mut spec = RunSpec::new(builtin::basic(builtin::BASIC_SEED));
    spec.settings.max_moves = Some(20);
    c.bench_function("basic run, scan and 20 joint moves", |b| {
        b.iter(|| {
            run(&spec, &mut ViewImprovement::new(Measure::Joint), |_| {})
                .map(|r| r.summary.area_seen_pct)
                .unwrap_or(0.0)
        })
    });
}

/// Moves of `whole-map` before its timed decision, unless `VANTAGE_DECISION_MOVES` says.
const WHOLE_MAP_MOVES: usize = 40;

/// The maps of the whole-map decision, smallest region first; the last is the largest map of
/// `--suite shared`.
const WHOLE_MAP_SCENES: [&str; 4] = [
    "basic",
    "../shared/data/maps/ipa_bormann2016/lab_ipa.yaml",
    "../shared/data/maps/ipa_bormann2016/lab_intel.yaml",
    "../shared/data/maps/stage_bitmaps/hospital.yaml",
];

fn whole_map_decision(c: &mut Criterion) {
    let names: Vec<String> = std::env::var("VANTAGE_DECISION_MAPS")
        .ok()
        .map(|v| v.split(',').map(|x| x.trim().to_string()).collect())
        .unwrap_or_else(|| WHOLE_MAP_SCENES.map(String::from).to_vec());
    let moves = std::env::var("VANTAGE_DECISION_MOVES")
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(WHOLE_MAP_MOVES);
    let sensor = std::env::var("VANTAGE_DECISION_SENSOR")
        .ok()
        .map(|v| v.trim().to_string())
        .filter(|v| !v.is_empty() && v != "corners");
    let mut group = c.benchmark_group("whole-map decision");
    group.sample_size(20);
    for name in names {
        if name.ends_with(".yaml") && !std::path::Path::new(&name).is_file() {
            eprintln!(
                "skipping the whole-map decision on {name}: not found (run from the repository \
                 root, next to the shared checkout)"
            );
            continue;
        }
        let mut spec = RunSpec::new(
            vantage_scene::load(&name, spec_radius()).unwrap_or_else(|e| panic!("{name}: {e}")),
        );
        spec.settings.max_moves = Some(moves);
        spec.settings.record_replay = false;
        if let Some(sensor) = &sensor {
            spec.settings
                .set_sensor(sensor)
                .unwrap_or_else(|e| panic!("VANTAGE_DECISION_SENSOR: {e}"));
            spec.settings.tell_explorer_the_robot();
            spec.settings.explorer.safety.path_rule = PathRule::Certified;
        }
        let mut strategy = WholeMap::default();
        let started = std::time::Instant::now();
        let result = run(&spec, &mut strategy, |_| {}).unwrap_or_else(|e| panic!("{name}: {e}"));
        let explorer = result.explorer;
        let label = match &sensor {
            Some(sensor) => format!("{} after {moves} moves, {sensor}", spec.scene.name),
            None => format!("{} after {moves} moves", spec.scene.name),
        };
        eprintln!(
            "{label}: region {:.0} m², {} moves ({:?}), {} features, {} views, area seen {:.1} % \
             ({:.1} s to build)",
            vantage_geometry::signed_area(&spec.scene.region).abs(),
            result.summary.moves,
            result.summary.terminated,
            explorer.map().features().len(),
            explorer.views().len(),
            result.summary.area_seen_pct,
            started.elapsed().as_secs_f64()
        );
        match explorer.clone().next_move(&mut strategy.clone()) {
            Ok(d) => eprintln!(
                "{label}: the timed decision heads for {:?}, {} legs, {} targets after",
                d.target,
                d.plan.len(),
                d.tour.len()
            ),
            Err(t) => eprintln!("{label}: the timed decision ends the run ({t:?})"),
        }
        group.bench_with_input(
            BenchmarkId::from_parameter(&label),
            &(explorer, strategy),
            |b, (e, s)| {
                b.iter_batched(
                    || (e.clone(), s.clone()),
                    |(mut e, mut s)| e.next_move(&mut s).map(|d| d.score).unwrap_or(0.0),
                    BatchSize::LargeInput,
                )
            },
        );
    }
    group.finish();
}

/// The robot radius scenes are validated for (the default robot's).
fn spec_radius() -> f64 {
    ExplorerConfig::default().robot.radius_m
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = decision, whole_map_decision
}
criterion_main!(benches);
