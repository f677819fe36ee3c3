//! One exploration run in the simulator: the loop of Figure 1.1 with ground truth on one side
//! and the explorer on the other, and the metrics that watch both.
//!
//! ```text
//! SimRobotIo (true pose) ──Sensor: corners or frames──► FrontEnd ──corners──► Explorer ──move──┐
//!     ▲                                                                                        │
//!     └──────────── Motion: execute (bumper, odometry noise) ◄─────────────────────────────────┘
//! CoverageGrid / score_obstacles read the true views and the explorer's map, never the reverse.
//! ```
//!
//! The run talks to the simulated robot through the same traits a real robot implements
//! ([`vantage_explorer::robot_io`]); only the metrics read the truth beside them.

pub mod checkpoint;
pub mod moves_csv;
pub mod replay;
pub mod settings;
pub mod summary;
pub mod timing;

pub use settings::{RunSettings, RunSpec, SENSOR_NAMES, data_sheet};
pub use summary::{MoveRecord, Summary};
pub use timing::{TIMING_BUCKETS, Timing, TimingBucket};

use anyhow::{Result, anyhow};
use serde::{Deserialize, Serialize};
use vantage_explorer::exploration::{Decision, Explorer, Strategy, Termination};
use vantage_explorer::region::Region;
use vantage_explorer::robot_io::{FrontEnd, Motion, look};
use vantage_explorer::vision::VisionFrontEnd;
use vantage_geometry::Pose;
use vantage_sim::metrics::obstacles::observable_walls;
use vantage_sim::metrics::{CoverageGrid, score_obstacles};
use vantage_sim::robot::SimRobot;
use vantage_sim::robot_io::{SimCamera, SimRobotIo};
use vantage_sim::sensor::{CornerSensor, DEFAULT_FLOOR_RAYS, FloorSensor, FrameCamera};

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
    /// The floor-boundary sensor, when the explorer's camera reports the floor.
    #[serde(default)]
    floor_sensor: Option<FloorSensor>,
    coverage: CoverageGrid,
    explorer: Explorer,
    true_views: Vec<Pose>,
    true_path: Vec<Pose>,
    moves: Vec<MoveRecord>,
    distance_m: f64,
    /// Time the moves so far took by the motion model, seconds.
    #[serde(default)]
    time_s: f64,
    rotation_rad: f64,
    collisions: usize,
    /// Area seen after the first view (before any move), percent: the time curve's start.
    #[serde(default)]
    initial_area_pct: f64,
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
    /// The rendering camera, when the run sees through images (the corner sensor is in the
    /// state: its noise generator is checkpointed).
    frame_camera: Option<FrameCamera>,
    /// The explorer's side of the camera (the Chapter 2 pipeline for frames).
    front_end: FrontEnd,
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
        let floor_sensor = spec
            .settings
            .explorer
            .sensing
            .floor
            .filter(|_| !spec.settings.vision)
            .map(|ground| {
                FloorSensor::new(
                    ground,
                    robot_cfg.fov_rad,
                    DEFAULT_FLOOR_RAYS,
                    spec.settings.seed ^ 0xF1_0025,
                )
            });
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
            floor_sensor,
            coverage,
            explorer,
            true_views: Vec::new(),
            moves: Vec::new(),
            distance_m: 0.0,
            time_s: 0.0,
            rotation_rad: 0.0,
            collisions: 0,
            initial_area_pct: 0.0,
            strategy_moves: 0,
            planning_ms: Vec::new(),
            recorder: spec
                .settings
                .record_replay
                .then(replay::ReplayRecorder::new),
        };
        let mut run = Self::assemble(spec, state, truth.observable.clone())?;
        run.look()?;
        run.state.initial_area_pct = run.state.coverage.area_seen_pct();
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
        let frame_camera = spec
            .settings
            .vision
            .then(|| FrameCamera::new(spec.settings.seed ^ 0x1A_6E5));
        let front_end = match &frame_camera {
            Some(c) => {
                let vision = VisionFrontEnd::new(c.intrinsics(), robot_cfg.range_m);
                FrontEnd::vision(match spec.settings.explorer.sensing.floor {
                    Some(ground) => vision.with_ground_plane(ground),
                    None => vision,
                })
            }
            None => FrontEnd::corners_only(),
        };
        Ok(Self {
            spec,
            observable,
            frame_camera,
            front_end,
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
        let camera = robot_cfg.camera_pose(&self.state.robot.true_pose());
        let (mut io, explorer) =
            sim_robot_io(self.spec, &mut self.state, self.frame_camera.as_mut());
        let update = look(explorer, &mut io, &mut self.front_end).map_err(|e| anyhow!("{e}"))?;
        let s = &mut self.state;
        s.coverage
            .mark_view(&camera, robot_cfg.fov_rad, robot_cfg.range_m);
        s.true_views.push(camera);
        Ok(update.new_features.len())
    }

    fn record_step(&mut self) {
        let s = &mut self.state;
        if let (Some(r), Some(camera)) = (s.recorder.as_mut(), s.true_views.last()) {
            r.record(s.explorer.map(), camera);
            r.record_layers(&s.explorer);
            r.record_floor(&s.explorer);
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
            if spec.settings.max_time_s.is_some_and(|t| s.time_s >= t) {
                return Ok(Some(Termination::MaxTime));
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
        let (mut io, explorer) = sim_robot_io(spec, &mut self.state, self.frame_camera.as_mut());
        let Ok(report) = io.execute(&decision.mv);
        explorer.apply_odometry(&report.odometry);
        let outcome = io
            .last_outcome()
            .ok_or_else(|| anyhow!("the simulated robot did not report its move"))?;
        let s = &mut self.state;
        s.true_path.push(s.robot.true_pose());
        s.distance_m += outcome.executed.drive_m;
        // The move as commanded: what the robot was told to do takes the time, its view
        // included (the same move whether or not the drive was stopped short).
        s.time_s += spec.settings.motion.move_s(&decision.mv);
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
            time_s: s.time_s,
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
            s.time_s,
            s.rotation_rad,
            s.collisions,
            s.initial_area_pct,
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

/// The simulated robot of `state` as the explorer's [`Sensor`](vantage_explorer::robot_io::Sensor)
/// and [`Motion`] (with `frame_camera` when it sees through images), and the explorer beside it.
fn sim_robot_io<'r>(
    spec: &'r RunSpec,
    state: &'r mut RunState,
    frame_camera: Option<&'r mut FrameCamera>,
) -> (SimRobotIo<'r>, &'r mut Explorer) {
    let floor = spec.settings.explorer.sensing.floor.is_some();
    let camera = match (frame_camera, state.floor_sensor.as_mut()) {
        (Some(c), _) if floor => SimCamera::FramesAndFloor(c),
        (Some(c), _) => SimCamera::Frames(c),
        (None, Some(f)) => SimCamera::CornersAndFloor(&mut state.sensor, f),
        (None, None) => SimCamera::Corners(&mut state.sensor),
    };
    let io = SimRobotIo::new(
        &spec.scene,
        &mut state.robot,
        camera,
        spec.settings.explorer.robot,
    );
    (io, &mut state.explorer)
}
