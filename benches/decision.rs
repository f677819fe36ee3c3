//! One decision of the joint strategy (candidate generation and scoring) on the thesis' basic
//! scene, after the initial scan and 30 moves: the "decision time" figure.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use vantage::run::{RunSpec, run};
use vantage_explorer::exploration::strategies::{Measure, ViewImprovement};
use vantage_explorer::exploration::{Explorer, ExplorerConfig};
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

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = decision
}
criterion_main!(benches);
