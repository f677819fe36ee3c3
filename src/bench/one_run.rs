//! One bench run: the strategy by name ([`crate::named_strategy`], the `oracle` bound included),
//! the exploration, and the [`BenchRecord`] it becomes. A run that fails is a record with its error, not a failed bench.

use super::record::BenchRecord;
use super::replays;
use super::run_list::RunKey;
use super::scene_cache::SceneCache;
use crate::named_strategy;
use crate::run::{RunSpec, run_with_truth};
use anyhow::Result;
use std::path::Path;
use vantage_explorer::exploration::ExplorerConfig;
use vantage_explorer::exploration::strategies::StrategyOptions;
use vantage_explorer::planning::MotionModel;

/// The budgets of every run of a bench (the first reached ends a run) and the motion model
/// its time is counted in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budgets {
    /// Move cap (after the initial scan), so every run ends.
    pub max_moves: usize,
    /// Distance budget, metres.
    pub max_distance_m: Option<f64>,
    /// Time budget, seconds.
    pub max_time_s: Option<f64>,
    /// How long each move takes.
    pub motion: MotionModel,
}

impl Budgets {
    /// A move cap only, with the default motion model.
    pub fn moves(max_moves: usize) -> Self {
        Self {
            max_moves,
            max_distance_m: None,
            max_time_s: None,
            motion: MotionModel::default(),
        }
    }
}

/// Runs one bench run; errors become a record with `error` set.
pub fn run_one(key: &RunKey, max_moves: usize) -> BenchRecord {
    run_one_replayed(key, max_moves, None)
}

/// [`run_one`], also writing the run's replay into `bench_dir/runs/NAME/` when `bench_dir` is
/// given (see [`replays`]); a replay that cannot be written makes the run an error.
pub fn run_one_replayed(key: &RunKey, max_moves: usize, bench_dir: Option<&Path>) -> BenchRecord {
    run_one_cached(
        key,
        &Budgets::moves(max_moves),
        &ExplorerConfig::default(),
        &SceneCache::default(),
        bench_dir,
    )
}

/// [`run_one_replayed`] with the explorer's settings given and scenes shared through `cache`.
pub fn run_one_cached(
    key: &RunKey,
    budgets: &Budgets,
    explorer: &ExplorerConfig,
    cache: &SceneCache,
    bench_dir: Option<&Path>,
) -> BenchRecord {
    let started = std::time::Instant::now();
    let mut record = BenchRecord {
        scene: key.scene.clone(),
        strategy: key.strategy.clone(),
        seed: key.seed,
        error: None,
        terminated: String::new(),
        moves: 0,
        distance_m: 0.0,
        time_s: 0.0,
        area_seen_pct: 0.0,
        obstacles_seen_pct: 0.0,
        collisions: 0,
        distance_to_90: None,
        distance_to_95: None,
        distance_to_99: None,
        time_to_90: None,
        time_to_95: None,
        time_to_99: None,
        decisions: 0,
        planning_ms_median: 0.0,
        planning_ms_p99: 0.0,
        wall_s: 0.0,
        curve: Vec::new(),
        path_rule: Some(explorer.safety.path_rule.name().to_string()),
        sensor: Some(sensor_name(explorer).to_string()),
        motion: Some(budgets.motion),
    };
    let outcome = (|| -> Result<_> {
        let explorer = *explorer;
        let prepared = cache.get(&key.scene, &explorer)?;
        let mut strategy = named_strategy::build(
            &key.strategy,
            &StrategyOptions::seeded(key.seed),
            &prepared.scene,
            explorer.robot,
            Some(prepared.truth.coverage.clone()),
        )?;
        let mut spec = RunSpec::new(prepared.scene.clone());
        spec.settings.explorer = explorer;
        spec.settings.seed = key.seed;
        spec.settings.max_moves = Some(budgets.max_moves);
        spec.settings.max_distance_m = budgets.max_distance_m;
        spec.settings.max_time_s = budgets.max_time_s;
        spec.settings.motion = budgets.motion;
        spec.settings.record_replay = bench_dir.is_some();
        let result = run_with_truth(&spec, &prepared.truth, strategy.as_mut(), |_| {})?;
        if let Some(dir) = bench_dir {
            replays::write_run_replay(dir, &spec, &result)?;
        }
        Ok(result)
    })();
    cache.done(&key.scene);
    match outcome {
        Ok(result) => {
            let s = &result.summary;
            record.terminated = format!("{:?}", s.terminated);
            record.moves = s.moves;
            record.distance_m = s.distance_m;
            record.time_s = s.time_s;
            record.area_seen_pct = s.area_seen_pct;
            record.obstacles_seen_pct = s.obstacles_seen_pct;
            record.collisions = s.collisions;
            record.distance_to_90 = s.distance_to_pct.p90;
            record.distance_to_95 = s.distance_to_pct.p95;
            record.distance_to_99 = s.distance_to_pct.p99;
            record.time_to_90 = s.time_to_pct.p90;
            record.time_to_95 = s.time_to_pct.p95;
            record.time_to_99 = s.time_to_pct.p99;
            record.decisions = result.timing.decisions;
            record.planning_ms_median = result.timing.planning_ms_median;
            record.planning_ms_p99 = result.timing.planning_ms_p99;
            // The initial scan's coverage (distance 0) first, then every strategy move.
            let scan_end = result
                .moves
                .iter()
                .take_while(|m| m.scan)
                .last()
                .map_or(0.0, |m| m.area_seen_pct);
            record.curve.push([0.0, scan_end]);
            record.curve.extend(s.curve.iter().map(|c| [c[0], c[1]]));
        }
        Err(e) => {
            record.error = Some(format!("{e:#}"));
            record.terminated = "Error".into();
        }
    }
    record.wall_s = started.elapsed().as_secs_f64();
    record
}

/// The name of the sensor a bench run with `explorer`'s settings simulates.
pub fn sensor_name(explorer: &ExplorerConfig) -> &'static str {
    if explorer.sensing.floor.is_some() {
        "corners+floor"
    } else {
        "corners"
    }
}
