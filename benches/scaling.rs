//! How the cost grows with the map: one joint decision against the number of world features
//! (50, 200, 1000, 5000), adding one view to that knowledge, and the simulated sensor's
//! visibility queries against the number of wall segments. Scenes are generated office plans
//! (`vantage_scene::import::generate`).
//!
//! World maps are built by feeding the corner observations of views from seeded random
//! positions of the plan (clear of walls by the robot's radius) into the explorer's parts — the
//! free space, the world map and the robot's body at each view position — exactly as
//! `Explorer::observe` and `Explorer::apply_odometry` do, but without driving between the views
//! (a drive would sweep the body through walls). Views are fed until the map holds the wanted
//! number of features. The decision is `ViewImprovement::decide` (joint measure) from the last
//! view's pose, on a clone of the state and of a strategy that has already decided once there
//! (so its view memory is current, as during a run).
//!
//! Adding a view is timed in two parts, as `Explorer::observe` and `Explorer::apply_odometry`
//! do them, for one seeded random position after another added to a live copy of the state (as
//! in a run, where the map's lists keep spare room): the robot's body, the free space and the
//! world map; and bringing a current view memory up to date with the new view (the sensor's own
//! work is not timed).

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};
use vantage_explorer::exploration::strategies::{Measure, ViewImprovement};
use vantage_explorer::exploration::{
    BODY_FRACTION, ExplorerConfig, FREE_CELL_M, Strategy, StrategyContext,
};
use vantage_explorer::free_space::FreeSpace;
use vantage_explorer::region::Region;
use vantage_explorer::view_memory::ViewMemory;
use vantage_explorer::world_map::{FeatureObservation, WorldMap};
use vantage_geometry::{Pose, Vec2};
use vantage_scene::Scene;
use vantage_scene::import::generate::generate;
use vantage_sim::sensor::visibility::line_of_sight;
use vantage_sim::sensor::{CornerNoise, CornerSensor};

/// The explorer's knowledge after some views.
#[derive(Clone)]
struct State {
    config: ExplorerConfig,
    region: Region,
    map: WorldMap,
    free: FreeSpace,
    memory: ViewMemory,
    views: Vec<Pose>,
    path: Vec<Pose>,
}

/// Rooms of the generated plan for about `features` features (≈ 9 features per room, measured).
fn rooms_for(features: usize) -> usize {
    (features / 6).max(4)
}

fn random_pose(scene: &Scene, rng: &mut ChaCha8Rng, clearance_m: f64) -> Pose {
    let (lo, hi) = scene.bounds();
    loop {
        let p = Vec2::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
        if scene.in_region(p) && scene.clearance(p) >= clearance_m {
            return Pose {
                position: p,
                heading_rad: rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            };
        }
    }
}

/// A world map of at least `features` features (or the plan's all, after 20 000 views).
fn state_with(features: usize) -> (Scene, State) {
    let scene = generate(7, rooms_for(features)).expect("generated plan");
    let config = ExplorerConfig::default();
    let region = Region::new(scene.region.clone());
    let mut state = State {
        config,
        free: FreeSpace::new(&region, FREE_CELL_M, 0.0),
        memory: ViewMemory::new(config.memory, &region),
        region,
        map: WorldMap::new(config.map),
        views: Vec::new(),
        path: Vec::new(),
    };
    let mut sensor = CornerSensor::new(
        config.robot.fov_rad,
        config.robot.range_m,
        CornerNoise::default(),
        1,
    );
    let mut rng = ChaCha8Rng::seed_from_u64(features as u64);
    for _ in 0..20_000 {
        if state.map.features().len() >= features {
            break;
        }
        let (robot, corners) = next_view(&scene, &state, &mut sensor, &mut rng);
        add_view(&mut state, robot, &corners);
    }
    state
        .memory
        .update(&state.region, &state.map, &state.views, &state.config.robot);
    (scene, state)
}

/// A seeded random robot pose clear of walls, and the corners (in the world) its camera sees.
fn next_view(
    scene: &Scene,
    state: &State,
    sensor: &mut CornerSensor,
    rng: &mut ChaCha8Rng,
) -> (Pose, Vec<Vec2>) {
    let robot = random_pose(scene, rng, state.config.robot.radius_m + 0.05);
    let camera = state.config.robot.camera_pose(&robot);
    let corners = sensor
        .observe(scene, &camera)
        .iter()
        .map(|c| camera.transform_point(c.point_in_camera()))
        .collect();
    (robot, corners)
}

/// The explorer's work for one view from `robot` that saw `in_world`: the body at the robot's
/// position, the free space and the world map.
fn add_view(state: &mut State, robot: Pose, in_world: &[Vec2]) {
    let config = state.config;
    let sigma2 = config.sensing.observation_sigma_m.powi(2);
    let radius = config.robot.radius_m;
    state
        .map
        .add_body_path(robot.position, robot.position, radius * BODY_FRACTION);
    state
        .free
        .add_disc_path(robot.position, robot.position, radius);
    state.path.push(robot);
    let camera = config.robot.camera_pose(&robot);
    state.free.add_view(camera.position, in_world);
    let obs: Vec<FeatureObservation> = in_world
        .iter()
        .copied()
        .filter(|p| state.region.accepts_feature(*p))
        .map(|position| FeatureObservation {
            position,
            covariance: [[sigma2, 0.0], [0.0, sigma2]],
            confidence: None,
        })
        .collect();
    state.views.push(camera);
    state
        .map
        .integrate(camera, config.robot.fov_rad, config.robot.range_m, &obs)
        .expect("finite observations");
}

fn decide(state: &State, strategy: &mut ViewImprovement) -> f64 {
    let ctx = StrategyContext {
        config: &state.config,
        region: &state.region,
        map: &state.map,
        free: &state.free,
        memory: &state.memory,
        robot: *state.path.last().expect("a view"),
        views: &state.views,
        path: &state.path,
        // A noise-free robot that has bumped into nothing.
        uncertainty: Default::default(),
        bumps: &[],
    };
    strategy.decide(&ctx).map(|d| d.score).unwrap_or(0.0)
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("joint decision vs world features");
    group.sample_size(10);
    let mut scenes = Vec::new();
    // `VANTAGE_SCALING_SIZES=50,200` limits the sizes (building the 5000-feature map takes
    // long: the map grows superlinearly per view).
    let sizes: Vec<usize> = std::env::var("VANTAGE_SCALING_SIZES")
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![50, 200, 1000, 5000]);
    for n in sizes {
        let started = std::time::Instant::now();
        let (scene, state) = state_with(n);
        eprintln!(
            "{n}: {} features, {} views, {} pairs, {} wall segments ({:.1} s to build)",
            state.map.features().len(),
            state.views.len(),
            state.map.pair_walls().len(),
            scene.segments().len(),
            started.elapsed().as_secs_f64()
        );
        // A strategy that has decided once on this state (its obstacle importance knows every
        // side), as in a run; the state's view memory is current, as the explorer keeps it.
        let mut warm = ViewImprovement::new(Measure::Joint);
        let first = std::time::Instant::now();
        decide(&state, &mut warm);
        eprintln!(
            "{n}: first decision {:.0} ms",
            first.elapsed().as_secs_f64() * 1e3
        );
        group.bench_with_input(BenchmarkId::from_parameter(n), &state, |b, s| {
            b.iter_batched(
                || (s.clone(), warm.clone()),
                |(s, mut strategy)| decide(&s, &mut strategy),
                BatchSize::LargeInput,
            )
        });
        scenes.push((n, scene, state));
    }
    group.finish();

    let mut group = c.benchmark_group("adding one view vs world features");
    group.sample_size(10);
    for (n, scene, state) in &scenes {
        let config = state.config;
        // Views are added to a live copy of the state, one more seeded random view each
        // iteration, as during a run (the state grows by the views the benchmark adds, a few
        // per cent of those it was built from).
        let views = |seed: u64| {
            let sensor = CornerSensor::new(
                config.robot.fov_rad,
                config.robot.range_m,
                CornerNoise::default(),
                2,
            );
            (sensor, ChaCha8Rng::seed_from_u64(seed))
        };
        let mut live = state.clone();
        let (mut sensor, mut rng) = views(*n as u64 + 1);
        group.bench_function(BenchmarkId::new("world map and free space", n), |b| {
            b.iter_custom(|iters| {
                let mut spent = Duration::ZERO;
                for _ in 0..iters {
                    let (robot, corners) = next_view(scene, &live, &mut sensor, &mut rng);
                    let started = Instant::now();
                    add_view(&mut live, robot, &corners);
                    spent += started.elapsed();
                }
                spent
            })
        });
        // The memory as the explorer keeps it: current with the state before each view.
        let mut live = state.clone();
        let (mut sensor, mut rng) = views(*n as u64 + 1);
        group.bench_function(BenchmarkId::new("view memory", n), |b| {
            b.iter_custom(|iters| {
                let mut spent = Duration::ZERO;
                for _ in 0..iters {
                    let (robot, corners) = next_view(scene, &live, &mut sensor, &mut rng);
                    add_view(&mut live, robot, &corners);
                    let started = Instant::now();
                    live.memory
                        .update(&live.region, &live.map, &live.views, &config.robot);
                    spent += started.elapsed();
                }
                spent
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("sensor visibility vs wall segments");
    group.sample_size(10);
    for (n, scene, _) in &scenes {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let poses: Vec<Pose> = (0..64).map(|_| random_pose(scene, &mut rng, 0.3)).collect();
        let segments = scene.segments().len();
        group.bench_function(
            BenchmarkId::new("line_of_sight ×64", format!("{segments} segments ({n})")),
            |b| {
                b.iter(|| {
                    poses
                        .windows(2)
                        .filter(|w| line_of_sight(scene, w[0].position, w[1].position))
                        .count()
                })
            },
        );
        let config = ExplorerConfig::default();
        let mut sensor = CornerSensor::new(
            config.robot.fov_rad,
            config.robot.range_m,
            CornerNoise::default(),
            1,
        );
        group.bench_function(
            BenchmarkId::new(
                "corner sensor view ×64",
                format!("{segments} segments ({n})"),
            ),
            |b| {
                b.iter(|| {
                    poses
                        .iter()
                        .map(|p| sensor.observe(scene, &config.robot.camera_pose(p)).len())
                        .sum::<usize>()
                })
            },
        );
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = scaling
}
criterion_main!(benches);
