//! One exploration run in the simulator: the loop of Figure 1.1 with ground truth on one side
//! and the explorer on the other, and the metrics that watch both.
//!
//! ```text
//! SimRobot (true pose) ──camera pose──► CornerSensor ──observations──► Explorer ──move──┐
//!     ▲                                                                                   │
//!     └────────────── execute (bumper, odometry noise) ◄──────────────────────────────────┘
//! CoverageGrid / score_obstacles read the true views and the explorer's map, never the reverse.
//! ```

pub mod checkpoint;
pub mod moves_csv;
pub mod replay;
pub mod summary;

pub use summary::{MoveRecord, Summary};

use anyhow::{Result, anyhow};
use serde::{Deserialize, Serialize};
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
    /// Everything else (what a checkpoint stores to rebuild the spec).
    pub settings: RunSettings,
}

impl RunSpec {
    /// A noise-free run of `scene` with default settings.
    pub fn new(scene: Scene) -> Self {
        Self {
            scene,
            settings: RunSettings::default(),
        }
    }
}

/// A run's settings besides its scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSettings {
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

impl Default for RunSettings {
    /// Noise-free, unbounded, corner sensor, no replay.
    fn default() -> Self {
        Self {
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

/// Sets the explorer up for the vision sensor: an initial scan of [`SCAN_VIEWS`] views evenly
/// round a full turn instead of the corner sensor's 16 (see that constant for why), and paths
/// over certified free space only ([`PathRule::Certified`]).
///
/// Why the certified rule: the vision map holds only the corners the accumulator has confirmed
/// (`Cf > 0`, eq 2.13), far fewer than the corner sensor reports, so the seen-area rule, which
/// trusts floor merely inside a field of view unless a *mapped* wall occludes it, drives
/// through walls the map lacks. Measured on `basic` with pair windows 4, 8, 12, 16 and 24:
/// `certified-or-seen` collided in 3 of the 5 runs, `certified` in 3 too, both 0 with window
/// 16, where `certified` reaches 95 % of the area at move 66 and `certified-or-seen` at move
/// 181. The rule is kept for the reason, not for these numbers. A later `--path-rule`
/// overrides this.
///
/// And the certificate keeps a cell's diagonal from every side joining two corners
/// ([`FreeSpace::with_corner_side_margin`]): such a side may be a wall the vision map lacks;
/// and it pulls every corner a tenth of its range towards the camera ([`VISION_DEPTH_SHRINK`]).
///
/// [`FreeSpace::with_corner_side_margin`]: vantage_explorer::free_space::FreeSpace::with_corner_side_margin
///
/// [`SCAN_VIEWS`]: vantage_sim::sensor::vision::SCAN_VIEWS
/// [`PathRule::Certified`]: vantage_explorer::exploration::PathRule::Certified
pub fn use_vision_sensor(explorer: &mut ExplorerConfig) {
    let views = vantage_sim::sensor::vision::SCAN_VIEWS;
    explorer.scan_views = views;
    explorer.scan_step_rad = std::f64::consts::TAU / views as f64;
    explorer.path_rule = vantage_explorer::exploration::PathRule::Certified;
    explorer.free_corner_side_margin_m =
        vantage_explorer::exploration::FREE_CELL_M * std::f64::consts::SQRT_2;
    explorer.free_depth_shrink_fraction = VISION_DEPTH_SHRINK;
}

/// Share of its range by which the vision sensor's corners are pulled towards the camera
/// before they certify free floor ([`FreeSpace::with_depth_shrink`]): a triangulated corner's
/// depth error grows with its range, and one placed too deep carried the certificate past
/// its wall (`basic:2`, `basic:3`, `basic:4`: one collision each). Measured with 0.1 on the
/// seven `basic` layouts, `hidden-room` and `complex` (`--max-moves 200`): 0 collisions;
/// with 0.05, `basic` itself collided once.
///
/// [`FreeSpace::with_depth_shrink`]: vantage_explorer::free_space::FreeSpace::with_depth_shrink
pub const VISION_DEPTH_SHRINK: f64 = 0.1;

/// Gives the explorer its robot's data sheet: the simulator's noise models as the explorer's
/// beliefs. Odometry noise becomes its
/// [`OdometryModel`](vantage_explorer::exploration::pose_correction::OdometryModel) (it then
/// tracks its pose uncertainty, corrects against the map and keeps clearance for it); corner
/// noise becomes a corner position σ — the range σ and the bearing σ taken at a typical 3 m —
/// kept as clearance and used as the observations' σ (their covariance in the map, and the
/// sensor's variance when correcting the pose against it), and sight lines must cross a
/// construction line 2σ inside its ends, plus 2σ of the bearing times their length, to count
/// against it (`basic`'s long wall was ruled out by lines that grazed its far end, and
/// driven into), and observations are associated
/// by the merge radius alone (see `WorldMapConfig::covariance_gate`).
///
/// A robot that knows it is noisy also drives only over floor its corners prove empty
/// ([`PathRule::Certified`](vantage_explorer::exploration::PathRule)): the floor merely
/// *seen* is placed from poses and sight lines it doubts, and in the noise sweep the seen
/// rule let the robot graze walls whose position it had right to 2–3 cm (7 collisions in 36
/// noisy runs of `basic` and `hidden-room`, against 0 with the certified rule). A later
/// explicit choice (`--path-rule`) overrides this. With no noise nothing changes (the thesis
/// setting).
///
/// And its certificate keeps a cell's diagonal, plus 2σ of a corner's range and 2σ of its
/// bearing times the side's distance, from every side joining two corners
/// ([`FreeSpace::with_corner_side_margin`], `…_per_m`), as the vision sensor's does: such a
/// side may be a thin wall seen from both sides, and a noisy robot's map may lack it (a
/// sight line to a noisy corner just past its end rules it out). Without the margin the
/// certificates of the two sides met on the wall, and `basic` with 5 cm corner noise and
/// exact odometry (seed 1, `--clearance-sigmas 3`) drove into its long wall at move 218.
///
/// [`FreeSpace::with_corner_side_margin`]: vantage_explorer::free_space::FreeSpace::with_corner_side_margin
pub fn tell_explorer_the_noise(
    explorer: &mut ExplorerConfig,
    corner: &CornerNoise,
    odometry: &OdometryNoise,
) {
    explorer.odometry = vantage_explorer::exploration::pose_correction::OdometryModel {
        distance_sigma_fraction: odometry.distance_fraction,
        rotation_sigma_rad_per_rad: odometry.rotation_rad_per_rad,
    };
    // A noisy robot associates by distance alone: a gate of a few σ of the (floor)
    // covariance split noisy re-observations into duplicates (the #8 case: 61 features and
    // 2 collisions instead of 0).
    if odometry.distance_fraction > 0.0
        || odometry.rotation_rad_per_rad > 0.0
        || corner.range_sigma_m > 0.0
        || corner.bearing_sigma_rad > 0.0
    {
        explorer.map.covariance_gate = false;
        explorer.path_rule = vantage_explorer::exploration::PathRule::Certified;
        explorer.free_corner_side_margin_m = explorer
            .free_corner_side_margin_m
            .max(vantage_explorer::exploration::FREE_CELL_M * std::f64::consts::SQRT_2);
    }
    let sigma_m = corner.range_sigma_m.hypot(3.0 * corner.bearing_sigma_rad);
    if sigma_m.is_finite() && sigma_m > 0.0 {
        explorer.corner_sigma_m = sigma_m;
        explorer.corner_bearing_sigma_rad = corner.bearing_sigma_rad.max(0.0);
        explorer.observation_sigma_m = explorer.observation_sigma_m.max(sigma_m);
        explorer.map.crossing_margin_m = explorer.map.crossing_margin_m.max(2.0 * sigma_m);
        explorer.free_corner_side_margin_m = explorer.free_corner_side_margin_m.max(
            vantage_explorer::exploration::FREE_CELL_M * std::f64::consts::SQRT_2
                + 2.0 * corner.range_sigma_m,
        );
        explorer.free_corner_side_margin_per_m = explorer
            .free_corner_side_margin_per_m
            .max(2.0 * corner.bearing_sigma_rad);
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
    /// Decision times by move bucket, in run order (at most [`TIMING_BUCKETS`] buckets of
    /// equal size): whether decisions slow down over a long run.
    pub buckets: Vec<TimingBucket>,
}

/// Most buckets in [`Timing::buckets`].
pub const TIMING_BUCKETS: usize = 20;

/// Decision times of a run of consecutive moves, milliseconds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TimingBucket {
    /// First move of the bucket (0 = the first move after the initial scan).
    pub first_move: usize,
    /// Moves in the bucket.
    pub moves: usize,
    /// Mean decision time.
    pub mean_ms: f64,
    /// Median decision time.
    pub median_ms: f64,
    /// Longest decision.
    pub max_ms: f64,
}

impl Timing {
    fn from_samples(samples: &[f64]) -> Self {
        let sorted = |s: &[f64]| {
            let mut v = s.to_vec();
            v.sort_by(f64::total_cmp);
            v
        };
        let q = |v: &[f64], p: f64| crate::stats::quantile_of_sorted(v, p).unwrap_or(0.0);
        let v = sorted(samples);
        let size = samples.len().div_ceil(TIMING_BUCKETS).max(1);
        let buckets = samples
            .chunks(size)
            .enumerate()
            .map(|(i, chunk)| {
                let c = sorted(chunk);
                TimingBucket {
                    first_move: i * size,
                    moves: c.len(),
                    mean_ms: c.iter().sum::<f64>() / c.len() as f64,
                    median_ms: q(&c, 0.5),
                    max_ms: q(&c, 1.0),
                }
            })
            .collect();
        Self {
            decisions: v.len(),
            planning_ms_median: q(&v, 0.5),
            planning_ms_p99: q(&v, 0.99),
            planning_ms_max: q(&v, 1.0),
            buckets,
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
        let robot_cfg = spec.settings.explorer.robot;
        let coverage = CoverageGrid::new(
            &spec.scene,
            robot_cfg.radius_m,
            robot_cfg.range_m,
            spec.settings.coverage,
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
    let mut session = Run::start_with_truth(spec, truth)?;
    loop {
        if let Some(terminated) = session.step(strategy, &mut on_move)? {
            return Ok(session.finish(strategy.name(), terminated));
        }
    }
}

/// Everything a run has accumulated, as data: the simulator (true pose, random-number
/// generators of the odometry and sensor noise), the coverage grid, the explorer (world map,
/// free space, estimates), the records of every move and the replay recording. With the
/// strategy's own state ([`Strategy::save_state`]) it is all a run needs to continue: see
/// [`checkpoint`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunState {
    robot: SimRobot,
    sensor: CornerSensor,
    coverage: CoverageGrid,
    explorer: Explorer,
    true_views: Vec<Pose>,
    true_path: Vec<Pose>,
    moves: Vec<MoveRecord>,
    distance_m: f64,
    rotation_rad: f64,
    collisions: usize,
    strategy_moves: usize,
    /// Wall-clock decision times so far, milliseconds (for `timing.json` only).
    planning_ms: Vec<f64>,
    recorder: Option<replay::ReplayRecorder>,
}

impl RunState {
    /// Moves chosen by the strategy so far (after the initial scan).
    pub fn strategy_moves(&self) -> usize {
        self.strategy_moves
    }

    /// True while the explorer is still in its initial scan.
    pub fn scanning(&self) -> bool {
        self.explorer.scanning()
    }

    /// The explorer: the robot's own world map, free space and pose estimate.
    pub fn explorer(&self) -> &Explorer {
        &self.explorer
    }
}

/// A run in progress: the [`RunState`] and what is derived from the spec alone.
pub struct Run<'a> {
    spec: &'a RunSpec,
    observable: Vec<bool>,
    vision: Option<vantage_sim::sensor::vision::VisionSensor>,
    state: RunState,
}

impl<'a> Run<'a> {
    /// A new run: the simulator and explorer at the start, and the first view taken.
    pub fn start(spec: &'a RunSpec) -> Result<Self> {
        Self::start_with_truth(spec, &SceneTruth::new(spec))
    }

    /// [`Run::start`] with the scene's truth already computed (it must be of `spec`'s scene,
    /// robot and coverage settings).
    pub fn start_with_truth(spec: &'a RunSpec, truth: &SceneTruth) -> Result<Self> {
        let scene = &spec.scene;
        let robot_cfg = spec.settings.explorer.robot;
        robot_cfg.validate().map_err(|e| anyhow!(e))?;
        let robot = SimRobot::new(
            scene.start,
            robot_cfg.radius_m,
            spec.settings.odometry_noise,
            spec.settings.seed ^ 0x0D0_0E7E,
        );
        let sensor = CornerSensor::new(
            robot_cfg.fov_rad,
            robot_cfg.range_m,
            spec.settings.corner_noise,
            spec.settings.seed ^ 0x5E_4502,
        );
        let coverage = truth.coverage.clone();
        let explorer = Explorer::new(
            spec.settings.explorer,
            Region::new(scene.region.clone()),
            scene.start,
        );
        let state = RunState {
            true_path: vec![robot.true_pose()],
            robot,
            sensor,
            coverage,
            explorer,
            true_views: Vec::new(),
            moves: Vec::new(),
            distance_m: 0.0,
            rotation_rad: 0.0,
            collisions: 0,
            strategy_moves: 0,
            planning_ms: Vec::new(),
            recorder: spec
                .settings
                .record_replay
                .then(replay::ReplayRecorder::new),
        };
        let mut run = Self::assemble(spec, state, truth.observable.clone())?;
        run.look()?;
        run.record_step();
        Ok(run)
    }

    /// A run continued from `state` (saved by a run of the same `spec`).
    pub fn resume(spec: &'a RunSpec, state: RunState) -> Result<Self> {
        let robot_cfg = spec.settings.explorer.robot;
        let observable = observable_walls(&spec.scene, state.coverage.samples(), robot_cfg.range_m);
        Self::assemble(spec, state, observable)
    }

    /// The run around `state`, with the walls observable in its scene.
    fn assemble(spec: &'a RunSpec, state: RunState, observable: Vec<bool>) -> Result<Self> {
        let robot_cfg = spec.settings.explorer.robot;
        robot_cfg.validate().map_err(|e| anyhow!(e))?;
        let vision = spec.settings.vision.then(|| {
            vantage_sim::sensor::vision::VisionSensor::new(
                robot_cfg.range_m,
                spec.settings.seed ^ 0x1A_6E5,
            )
        });
        Ok(Self {
            spec,
            observable,
            vision,
            state,
        })
    }

    /// The accumulated state (for checkpoints).
    pub fn state(&self) -> &RunState {
        &self.state
    }

    /// Takes a view from the current true pose and gives it to the explorer; returns the
    /// number of new world features.
    fn look(&mut self) -> Result<usize> {
        let robot_cfg = self.spec.settings.explorer.robot;
        let s = &mut self.state;
        let camera = robot_cfg.camera_pose(&s.robot.true_pose());
        let corners = match self.vision.as_mut() {
            Some(v) => v.observe(&self.spec.scene, &camera, &s.explorer.camera_estimate()),
            None => s.sensor.observe(&self.spec.scene, &camera),
        };
        s.coverage
            .mark_view(&camera, robot_cfg.fov_rad, robot_cfg.range_m);
        s.true_views.push(camera);
        let update = s
            .explorer
            .observe(&corners)
            .map_err(|e| anyhow!("world map: {e}"))?;
        Ok(update.new_features.len())
    }

    fn record_step(&mut self) {
        let s = &mut self.state;
        if let (Some(r), Some(camera)) = (s.recorder.as_mut(), s.true_views.last()) {
            r.record(s.explorer.map(), camera);
            r.record_layers(&s.explorer);
        }
    }

    /// One move: checks the budgets, asks the explorer (and `strategy`) for a move, executes
    /// it in the simulator and takes the next view. `Some` when the run has ended, with why.
    pub fn step(
        &mut self,
        strategy: &mut dyn Strategy,
        mut on_move: impl FnMut(&MoveRecord),
    ) -> Result<Option<Termination>> {
        let spec = self.spec;
        let scanning = self.state.explorer.scanning();
        if !scanning {
            let s = &self.state;
            if spec
                .settings
                .max_moves
                .is_some_and(|m| s.strategy_moves >= m)
            {
                return Ok(Some(Termination::MaxMoves));
            }
            if spec
                .settings
                .max_distance_m
                .is_some_and(|d| s.distance_m >= d)
            {
                return Ok(Some(Termination::MaxDistance));
            }
            if s.strategy_moves >= MOVE_CEILING {
                return Ok(Some(Termination::MaxMoves));
            }
        }
        let started = std::time::Instant::now();
        let next = self.state.explorer.next_move(strategy);
        let decision: Decision = match next {
            Ok(d) => d,
            Err(t) => return Ok(Some(t)),
        };
        // A later leg of a move executed in legs was decided with its first: it is neither a
        // decision to time nor a move of the budget.
        let decided = !scanning && decision.leg != vantage_explorer::exploration::Leg::Continued;
        if decided {
            self.state
                .planning_ms
                .push(started.elapsed().as_secs_f64() * 1e3);
        }
        if !decision.mv.is_valid() {
            return Err(anyhow!(
                "strategy {} produced an invalid move {:?}",
                strategy.name(),
                decision.mv
            ));
        }
        let s = &mut self.state;
        let outcome = s.robot.execute(&spec.scene, &decision.mv);
        s.explorer.apply_odometry(&outcome.odometry);
        s.true_path.push(s.robot.true_pose());
        s.distance_m += outcome.executed.drive_m;
        s.rotation_rad += outcome.executed.rotation_rad();
        s.collisions += usize::from(outcome.collided);
        if decided {
            s.strategy_moves += 1;
        }
        let new_features = self.look()?;
        self.record_step();
        let s = &mut self.state;
        let obstacles = score_obstacles(
            &spec.scene,
            &self.observable,
            s.explorer.map(),
            spec.settings.obstacle_tolerance_m,
        );
        // The record keeps only the candidates the replay shows: a run holds every record
        // until its end, and a strategy lists up to `MAX_CONSIDERED`.
        let mut decision = decision;
        decision.considered.truncate(replay::REPLAY_CANDIDATES);
        decision.considered.shrink_to_fit();
        let record = MoveRecord {
            index: s.moves.len(),
            scan: scanning,
            decision,
            true_pose: s.robot.true_pose(),
            estimated_pose: s.explorer.robot_estimate(),
            collided: outcome.collided,
            distance_m: s.distance_m,
            rotation_rad: s.rotation_rad,
            area_seen_pct: s.coverage.area_seen_pct(),
            obstacles_seen_pct: obstacles.pct,
            new_features,
            position_sigma_m: s.explorer.uncertainty().position_sigma_m,
            heading_sigma_rad: s.explorer.uncertainty().heading_sigma_rad,
        };
        on_move(&record);
        s.moves.push(record);
        Ok(None)
    }

    /// The results of a run that ended with `terminated`.
    pub fn finish(self, strategy_name: &str, terminated: Termination) -> RunResult {
        let spec = self.spec;
        let s = self.state;
        let obstacles = score_obstacles(
            &spec.scene,
            &self.observable,
            s.explorer.map(),
            spec.settings.obstacle_tolerance_m,
        );
        let summary = Summary::new(
            spec,
            strategy_name,
            &s.explorer,
            &s.coverage,
            &obstacles,
            &s.moves,
            s.strategy_moves,
            s.distance_m,
            s.rotation_rad,
            s.collisions,
            terminated,
        );
        RunResult {
            summary,
            timing: Timing::from_samples(&s.planning_ms),
            moves: s.moves,
            explorer: s.explorer,
            true_views: s.true_views,
            true_path: s.true_path,
            coverage: s.coverage,
            replay: s.recorder.map(replay::ReplayRecorder::finish),
        }
    }
}
