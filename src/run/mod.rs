//! One exploration run in the simulator: the loop of Figure 1.1 with ground truth on one side
//! and the explorer on the other, and the metrics that watch both.
//!
//! ```text
//! SimRobot (true pose) ──camera pose──► CornerSensor ──observations──► Explorer ──move──┐
//!     ▲                                                                                   │
//!     └────────────── execute (bumper, odometry noise) ◄──────────────────────────────────┘
//! CoverageGrid / score_obstacles read the true views and the explorer's map, never the reverse.
//! ```

pub mod moves_csv;
pub mod replay;
pub mod summary;

pub use summary::{MoveRecord, Summary};

use anyhow::{Result, anyhow};
use vantage_explorer::exploration::{Decision, Explorer, ExplorerConfig, Strategy, Termination};
use vantage_explorer::region::Region;
use vantage_geometry::Pose;
use vantage_sim::metrics::obstacles::observable_walls;
use vantage_sim::metrics::{CoverageConfig, CoverageGrid, score_obstacles};
use vantage_sim::robot::{OdometryNoise, SimRobot};
use vantage_sim::scene::Scene;
use vantage_sim::sensor::{CornerNoise, CornerSensor};

/// Everything that defines a run. Same spec and seed, same outputs.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// Ground truth.
    pub scene: Scene,
    /// The explorer's settings.
    pub explorer: ExplorerConfig,
    /// Seed of every random choice in the simulator (sensor and odometry noise).
    pub seed: u64,
    /// Corner-sensor noise.
    pub corner_noise: CornerNoise,
    /// Odometry noise.
    pub odometry_noise: OdometryNoise,
    /// Stop after this many moves after the initial scan.
    pub max_moves: Option<usize>,
    /// Stop once this distance has been driven, metres.
    pub max_distance_m: Option<f64>,
    /// Coverage grid settings.
    pub coverage: CoverageConfig,
    /// Tolerance for a mapped feature to stand for a true wall end, metres.
    pub obstacle_tolerance_m: f64,
    /// Images and the Chapter 2 pipeline instead of the corner look-up table.
    pub vision: bool,
    /// Record the world map's changes view by view for `replay.json` / `report.html`.
    pub record_replay: bool,
}

impl RunSpec {
    /// A noise-free run of `scene` with default settings.
    pub fn new(scene: Scene) -> Self {
        Self {
            scene,
            explorer: ExplorerConfig::default(),
            seed: 1,
            corner_noise: CornerNoise::default(),
            odometry_noise: OdometryNoise::default(),
            max_moves: None,
            max_distance_m: None,
            coverage: CoverageConfig::default(),
            obstacle_tolerance_m: 0.15,
            vision: false,
            record_replay: false,
        }
    }
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The numbers.
    pub summary: Summary,
    /// One record per move (the initial scan's rotations included, flagged).
    pub moves: Vec<MoveRecord>,
    /// The explorer at the end (its map, views, path).
    pub explorer: Explorer,
    /// True camera poses of every view.
    pub true_views: Vec<Pose>,
    /// True robot poses after every move, from the start.
    pub true_path: Vec<Pose>,
    /// The coverage grid at the end.
    pub coverage: CoverageGrid,
    /// Wall-clock planning times (not in the summary: they differ between identical runs).
    pub timing: Timing,
    /// The world map's changes view by view (step 0 the initial view), when
    /// [`RunSpec::record_replay`] is set.
    pub replay: Option<Vec<replay::ReplayStep>>,
}

/// `timing.json`: how long decisions took, milliseconds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Timing {
    /// Decisions timed (strategy moves, plus the final one that stopped the run).
    pub decisions: usize,
    /// Median decision time.
    pub planning_ms_median: f64,
    /// 99th percentile decision time.
    pub planning_ms_p99: f64,
    /// Longest decision.
    pub planning_ms_max: f64,
}

impl Timing {
    fn from_samples(samples: &[f64]) -> Self {
        let mut v = samples.to_vec();
        v.sort_by(f64::total_cmp);
        let q = |p: f64| {
            if v.is_empty() {
                0.0
            } else {
                v[((v.len() - 1) as f64 * p).round() as usize]
            }
        };
        Self {
            decisions: v.len(),
            planning_ms_median: q(0.5),
            planning_ms_p99: q(0.99),
            planning_ms_max: q(1.0),
        }
    }
}

/// A hard ceiling on moves when the caller gives none, so that no strategy can loop forever.
pub const MOVE_CEILING: usize = 100_000;

/// The ground truth a run measures against that depends only on the scene, the robot and the
/// coverage settings: the coverage grid (available area) and which walls are observable.
/// Computing it is most of a run's cost on a large map, so a bench computes it once per scene
/// and hands it to [`run_with_truth`].
#[derive(Debug, Clone)]
pub struct SceneTruth {
    /// The coverage grid with nothing seen yet.
    pub coverage: CoverageGrid,
    /// Per wall segment: observable from some reachable position.
    pub observable: Vec<bool>,
}

impl SceneTruth {
    /// Computes the truth of `spec`'s scene.
    pub fn new(spec: &RunSpec) -> Self {
        let robot_cfg = spec.explorer.robot;
        let coverage = CoverageGrid::new(
            &spec.scene,
            robot_cfg.radius_m,
            robot_cfg.range_m,
            spec.coverage,
        );
        let observable = observable_walls(&spec.scene, coverage.samples(), robot_cfg.range_m);
        Self {
            coverage,
            observable,
        }
    }
}

/// Runs one exploration. `on_move` is called after every move (progress bars, logs).
pub fn run(
    spec: &RunSpec,
    strategy: &mut dyn Strategy,
    on_move: impl FnMut(&MoveRecord),
) -> Result<RunResult> {
    run_with_truth(spec, &SceneTruth::new(spec), strategy, on_move)
}

/// [`run`] with the scene's truth already computed (it must be of `spec`'s scene, robot and
/// coverage settings).
pub fn run_with_truth(
    spec: &RunSpec,
    truth: &SceneTruth,
    strategy: &mut dyn Strategy,
    mut on_move: impl FnMut(&MoveRecord),
) -> Result<RunResult> {
    let scene = &spec.scene;
    let robot_cfg = spec.explorer.robot;
    robot_cfg.validate().map_err(|e| anyhow!(e))?;
    let mut robot = SimRobot::new(
        scene.start,
        robot_cfg.radius_m,
        spec.odometry_noise,
        spec.seed ^ 0x0D0_0E7E,
    );
    let mut vision = spec.vision.then(|| {
        vantage_sim::sensor::vision::VisionSensor::new(robot_cfg.range_m, spec.seed ^ 0x1A_6E5)
    });
    let mut sensor = CornerSensor::new(
        robot_cfg.fov_rad,
        robot_cfg.range_m,
        spec.corner_noise,
        spec.seed ^ 0x5E_4502,
    );
    let mut coverage = truth.coverage.clone();
    let observable = truth.observable.clone();
    let mut explorer = Explorer::new(
        spec.explorer,
        Region::new(scene.region.clone()),
        scene.start,
    );

    let mut true_views = Vec::new();
    let mut true_path = vec![robot.true_pose()];
    let mut moves: Vec<MoveRecord> = Vec::new();
    let mut distance_m = 0.0;
    let mut rotation_rad = 0.0;
    let mut collisions = 0usize;
    let mut strategy_moves = 0usize;
    let mut planning_ms: Vec<f64> = Vec::new();

    let mut look = |robot: &SimRobot,
                    explorer: &mut Explorer,
                    coverage: &mut CoverageGrid,
                    views: &mut Vec<Pose>|
     -> Result<usize> {
        let camera = robot_cfg.camera_pose(&robot.true_pose());
        let corners = match vision.as_mut() {
            Some(v) => v.observe(scene, &camera, &explorer.camera_estimate()),
            None => sensor.observe(scene, &camera),
        };
        coverage.mark_view(&camera, robot_cfg.fov_rad, robot_cfg.range_m);
        views.push(camera);
        let update = explorer
            .observe(&corners)
            .map_err(|e| anyhow!("world map: {e}"))?;
        Ok(update.new_features.len())
    };
    look(&robot, &mut explorer, &mut coverage, &mut true_views)?;
    let mut recorder = spec.record_replay.then(replay::ReplayRecorder::new);
    let mut record_step = |explorer: &Explorer, views: &[Pose]| {
        if let (Some(r), Some(camera)) = (recorder.as_mut(), views.last()) {
            r.record(explorer.map(), camera);
            r.record_layers(explorer);
        }
    };
    record_step(&explorer, &true_views);

    let terminated = loop {
        let scanning = explorer.scanning();
        if !scanning {
            if spec.max_moves.is_some_and(|m| strategy_moves >= m) {
                break Termination::MaxMoves;
            }
            if spec.max_distance_m.is_some_and(|d| distance_m >= d) {
                break Termination::MaxDistance;
            }
            if strategy_moves >= MOVE_CEILING {
                break Termination::MaxMoves;
            }
        }
        let started = std::time::Instant::now();
        let next = explorer.next_move(strategy);
        if !scanning {
            planning_ms.push(started.elapsed().as_secs_f64() * 1e3);
        }
        let decision: Decision = match next {
            Ok(d) => d,
            Err(t) => break t,
        };
        if !decision.mv.is_valid() {
            return Err(anyhow!(
                "strategy {} produced an invalid move {:?}",
                strategy.name(),
                decision.mv
            ));
        }
        let outcome = robot.execute(scene, &decision.mv);
        explorer.apply_odometry(&outcome.odometry);
        true_path.push(robot.true_pose());
        distance_m += outcome.executed.drive_m;
        rotation_rad += outcome.executed.rotation_rad();
        collisions += usize::from(outcome.collided);
        if !scanning {
            strategy_moves += 1;
        }
        let new_features = look(&robot, &mut explorer, &mut coverage, &mut true_views)?;
        record_step(&explorer, &true_views);
        let obstacles = score_obstacles(
            scene,
            &observable,
            explorer.map(),
            spec.obstacle_tolerance_m,
        );
        let record = MoveRecord {
            index: moves.len(),
            scan: scanning,
            decision,
            true_pose: robot.true_pose(),
            estimated_pose: explorer.robot_estimate(),
            collided: outcome.collided,
            distance_m,
            rotation_rad,
            area_seen_pct: coverage.area_seen_pct(),
            obstacles_seen_pct: obstacles.pct,
            new_features,
        };
        on_move(&record);
        moves.push(record);
    };

    let obstacles = score_obstacles(
        scene,
        &observable,
        explorer.map(),
        spec.obstacle_tolerance_m,
    );
    let summary = Summary::new(
        spec,
        strategy.name(),
        &explorer,
        &coverage,
        &obstacles,
        &moves,
        strategy_moves,
        distance_m,
        rotation_rad,
        collisions,
        terminated,
    );
    Ok(RunResult {
        summary,
        moves,
        explorer,
        true_views,
        true_path,
        coverage,
        timing: Timing::from_samples(&planning_ms),
        replay: recorder.map(replay::ReplayRecorder::finish),
    })
}
