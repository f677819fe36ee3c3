//! `vantage bench`: many explorations — suite × strategies × seeds — run in parallel, one JSON
//! line per run, and the per-strategy statistics that compare them.
//!
//! A bench directory holds:
//! - `results.jsonl`: one [`BenchRecord`] per finished run, appended as runs finish (a rerun
//!   with the same directory skips the runs already there, so an interrupted bench resumes);
//! - `summary.md`: per strategy, the median and quartiles of the distance driven until 90, 95
//!   and 99 % of the area was seen, of the moves, decision times, collisions and failures;
//! - `coverage.png`: each strategy's median area-seen curve against distance.
//!
//! `--shard I/N` keeps every N-th run of the (deterministic) run list, starting at the I-th,
//! so N machines can share a bench; [`merge`] joins their directories.

pub mod html;
pub mod report;

use crate::run::{RunSpec, SceneTruth, run_with_truth};
use anyhow::{Context, Result, anyhow, bail};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::io::Write;
use std::path::Path;
use std::sync::{Arc, Mutex, OnceLock};
use vantage_explorer::exploration::{ExplorerConfig, Strategy, strategies};
use vantage_scene::load;
use vantage_sim::oracle;

/// Built-in scenes of the `thesis` suite.
pub const THESIS_SCENES: [&str; 3] = ["basic", "hidden-room", "complex"];

/// Where `--suite shared` looks for maps, relative to the working directory (the repository
/// root, next to the `shared` checkout).
pub const SHARED_DATA_DIR: &str = "../shared/data";

/// A resolved suite: the scenes to run, and the files of a directory suite that were left out
/// because they do not import (with the importer's reason).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Suite {
    /// Scene names or paths, in run order.
    pub scenes: Vec<String>,
    /// Files skipped: (path, reason).
    pub skipped: Vec<(String, String)>,
}

/// The scene names of a suite: `thesis`, or `generated:N` (N generated office plans,
/// `generated:1` … `generated:N`). Directory suites (`shared`, a path) are resolved by
/// [`resolve_suite`].
pub fn suite_scenes(suite: &str) -> Result<Vec<String>> {
    if suite == "thesis" {
        return Ok(THESIS_SCENES.iter().map(|s| s.to_string()).collect());
    }
    if let Some(n) = suite.strip_prefix("generated:") {
        let n: u64 = n
            .parse()
            .with_context(|| format!("suite {suite:?}: N must be a whole number"))?;
        if n == 0 {
            bail!("suite {suite:?}: N must be at least 1");
        }
        return Ok((1..=n).map(|k| format!("generated:{k}")).collect());
    }
    bail!("unknown suite {suite:?} (available: thesis, shared, generated:N, or a directory)")
}

/// Resolves any suite: `thesis`, `generated:N`, `shared` (every map under
/// [`SHARED_DATA_DIR`] that imports) or a directory (every `.toml` scene file and every map
/// [`vantage_scene::import::survey::find_maps`] finds under it, recursively, that loads). Files
/// that do not load are listed in [`Suite::skipped`]; a directory with no loadable scene is an
/// error.
pub fn resolve_suite(suite: &str, robot_radius_m: f64) -> Result<Suite> {
    if suite == "thesis" || suite.starts_with("generated:") {
        return Ok(Suite {
            scenes: suite_scenes(suite)?,
            skipped: Vec::new(),
        });
    }
    let dir = if suite == "shared" {
        let dir = Path::new(SHARED_DATA_DIR);
        if !dir.is_dir() {
            bail!(
                "suite shared: {SHARED_DATA_DIR} not found (run from the repository root, next \
                 to the shared checkout), so the shared maps are skipped"
            );
        }
        dir
    } else {
        let dir = Path::new(suite);
        if !dir.is_dir() {
            return suite_scenes(suite).map(|scenes| Suite {
                scenes,
                skipped: Vec::new(),
            });
        }
        dir
    };
    let files = scene_files(dir);
    let mut out = Suite::default();
    for f in files {
        let name = f.display().to_string();
        match load(&name, robot_radius_m) {
            Ok(_) => out.scenes.push(name),
            Err(e) => out.skipped.push((name, e.to_string())),
        }
    }
    if out.scenes.is_empty() {
        bail!(
            "suite {suite:?}: no scene file or importable map in {} ({} skipped)",
            dir.display(),
            out.skipped.len()
        );
    }
    Ok(out)
}

/// Scene files (`.toml`) and importable maps under `dir`, recursively, sorted.
pub fn scene_files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = vantage_scene::import::survey::find_maps(dir);
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p
                .extension()
                .is_some_and(|x| x.eq_ignore_ascii_case("toml"))
            {
                out.push(p);
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

/// A shard: the `index`-th (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("shard {s:?}: expected I/N"))?;
        let index: usize = i.parse().map_err(|_| format!("shard {s:?}: bad I"))?;
        let count: usize = n.parse().map_err(|_| format!("shard {s:?}: bad N"))?;
        if count == 0 || index == 0 || index > count {
            return Err(format!("shard {s:?}: need 1 ≤ I ≤ N"));
        }
        Ok(Self { index, count })
    }
}

/// One run of a bench.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RunKey {
    /// Scene name.
    pub scene: String,
    /// Strategy name.
    pub strategy: String,
    /// Seed.
    pub seed: u64,
}

/// The run list: scenes × strategies × seeds 1..=K, in that nesting order, then the shard's
/// share of it.
pub fn run_list(
    scenes: &[String],
    strategies: &[String],
    seeds: u64,
    shard: Option<Shard>,
) -> Vec<RunKey> {
    let mut keys = Vec::new();
    for scene in scenes {
        for strategy in strategies {
            for seed in 1..=seeds {
                keys.push(RunKey {
                    scene: scene.clone(),
                    strategy: strategy.clone(),
                    seed,
                });
            }
        }
    }
    match shard {
        Some(s) => keys
            .into_iter()
            .enumerate()
            .filter(|(k, _)| k % s.count == s.index - 1)
            .map(|(_, key)| key)
            .collect(),
        None => keys,
    }
}

/// One line of `results.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchRecord {
    /// Scene name.
    pub scene: String,
    /// Strategy name.
    pub strategy: String,
    /// Seed.
    pub seed: u64,
    /// The run's error, if it failed (the numbers below are then zero).
    #[serde(default)]
    pub error: Option<String>,
    /// Why the run ended (Debug form of the termination).
    pub terminated: String,
    /// Strategy moves.
    pub moves: usize,
    /// Distance driven, metres.
    pub distance_m: f64,
    /// Area seen at the end, %.
    pub area_seen_pct: f64,
    /// Obstacles seen at the end, %.
    pub obstacles_seen_pct: f64,
    /// Collisions (must be zero).
    pub collisions: usize,
    /// Distance to 90 % area, metres.
    pub distance_to_90: Option<f64>,
    /// Distance to 95 % area, metres.
    pub distance_to_95: Option<f64>,
    /// Distance to 99 % area, metres.
    pub distance_to_99: Option<f64>,
    /// Decisions timed.
    pub decisions: usize,
    /// Median decision time, ms (wall clock: varies between identical runs).
    pub planning_ms_median: f64,
    /// 99th percentile decision time, ms.
    pub planning_ms_p99: f64,
    /// Wall-clock time of the whole run, s.
    pub wall_s: f64,
    /// (distance m, area seen %) after every strategy move, starting after the initial scan.
    pub curve: Vec<[f64; 2]>,
    /// The explorers' path rule (`certified`, `certified-or-seen`); absent in records written
    /// before the rule existed, which used `certified-or-seen`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path_rule: Option<String>,
}

impl BenchRecord {
    /// The path rule the run used (records from before the rule: the default).
    pub fn rule(&self) -> &str {
        self.path_rule
            .as_deref()
            .unwrap_or(vantage_explorer::exploration::PathRule::CertifiedOrSeen.name())
    }

    /// The run this record is of.
    pub fn key(&self) -> RunKey {
        RunKey {
            scene: self.scene.clone(),
            strategy: self.strategy.clone(),
            seed: self.seed,
        }
    }

    /// True when the run failed (an error) or collided.
    pub fn failed(&self) -> bool {
        self.error.is_some() || self.collisions > 0
    }
}

/// Every strategy name the bench accepts: the explorer's strategies and the `oracle` bound.
pub fn strategy_names() -> Vec<&'static str> {
    let mut names = strategies::NAMES.to_vec();
    names.push(oracle::NAME);
    names
}

/// A strategy by name for a run of `scene`: the explorer's strategies see only what the robot
/// observes; `oracle` ([`vantage_sim::oracle`]) is handed the ground-truth scene (and the
/// run's coverage grid) — it is the known-map bound, not an explorer.
pub fn strategy_for(
    name: &str,
    seed: u64,
    scene: &vantage_scene::Scene,
    explorer: &ExplorerConfig,
    truth: &SceneTruth,
) -> Option<Box<dyn Strategy>> {
    if name == oracle::NAME {
        return Some(Box::new(
            oracle::Oracle::new(
                scene.clone(),
                explorer.robot,
                vantage_sim::metrics::CoverageConfig::default(),
                oracle::OracleConfig::default(),
            )
            .with_coverage_grid(truth.coverage.clone()),
        ));
    }
    strategies::by_name_seeded(name, seed)
}

/// A loaded scene and its truth ([`SceneTruth`]), shared by the runs of one scene.
#[derive(Debug)]
struct Prepared {
    scene: vantage_scene::Scene,
    truth: SceneTruth,
}

type Slot = Arc<OnceLock<std::result::Result<Arc<Prepared>, String>>>;

/// Scenes loaded and measured once for all their runs (import, coverage grid, observable
/// walls: most of a run's cost on a large map). A scene is dropped when its last run is done.
#[derive(Debug, Default)]
pub struct SceneCache {
    slots: Mutex<BTreeMap<String, (Slot, usize)>>,
}

impl SceneCache {
    /// A cache expecting these runs (each scene is kept until its runs are done).
    pub fn for_runs(keys: &[RunKey]) -> Self {
        let mut slots = BTreeMap::new();
        for k in keys {
            slots
                .entry(k.scene.clone())
                .or_insert_with(|| (Slot::default(), 0))
                .1 += 1;
        }
        Self {
            slots: Mutex::new(slots),
        }
    }

    fn get(&self, scene: &str, explorer: &ExplorerConfig) -> Result<Arc<Prepared>> {
        let slot = {
            let mut slots = self.slots.lock().map_err(|_| anyhow!("scene cache lock"))?;
            slots
                .entry(scene.to_string())
                .or_insert_with(|| (Slot::default(), 1))
                .0
                .clone()
        };
        slot.get_or_init(|| {
            let loaded = load(scene, explorer.robot.radius_m).map_err(|e| e.to_string())?;
            let mut spec = RunSpec::new(loaded.clone());
            spec.settings.explorer = *explorer;
            Ok(Arc::new(Prepared {
                truth: SceneTruth::new(&spec),
                scene: loaded,
            }))
        })
        .clone()
        .map_err(|e| anyhow!(e))
    }

    fn done(&self, scene: &str) {
        if let Ok(mut slots) = self.slots.lock()
            && let Some((_, left)) = slots.get_mut(scene)
        {
            *left = left.saturating_sub(1);
            if *left == 0 {
                slots.remove(scene);
            }
        }
    }
}

/// Runs one bench run; errors become a record with `error` set.
pub fn run_one(key: &RunKey, max_moves: usize) -> BenchRecord {
    run_one_replayed(key, max_moves, None)
}

/// [`run_one`], also writing the run's replay into `bench_dir/runs/NAME/` when `bench_dir` is
/// given (see [`html`]); a replay that cannot be written makes the run an error.
pub fn run_one_replayed(key: &RunKey, max_moves: usize, bench_dir: Option<&Path>) -> BenchRecord {
    run_one_cached(
        key,
        max_moves,
        &ExplorerConfig::default(),
        &SceneCache::default(),
        bench_dir,
    )
}

/// [`run_one_replayed`] with the explorer's settings given and scenes shared through `cache`.
pub fn run_one_cached(
    key: &RunKey,
    max_moves: usize,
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
        area_seen_pct: 0.0,
        obstacles_seen_pct: 0.0,
        collisions: 0,
        distance_to_90: None,
        distance_to_95: None,
        distance_to_99: None,
        decisions: 0,
        planning_ms_median: 0.0,
        planning_ms_p99: 0.0,
        wall_s: 0.0,
        curve: Vec::new(),
        path_rule: Some(explorer.safety.path_rule.name().to_string()),
    };
    let outcome = (|| -> Result<_> {
        let explorer = *explorer;
        let prepared = cache.get(&key.scene, &explorer)?;
        let mut strategy = strategy_for(
            &key.strategy,
            key.seed,
            &prepared.scene,
            &explorer,
            &prepared.truth,
        )
        .ok_or_else(|| anyhow!("unknown strategy {:?}", key.strategy))?;
        let mut spec = RunSpec::new(prepared.scene.clone());
        spec.settings.explorer = explorer;
        spec.settings.seed = key.seed;
        spec.settings.max_moves = Some(max_moves);
        spec.settings.record_replay = bench_dir.is_some();
        let result = run_with_truth(&spec, &prepared.truth, strategy.as_mut(), |_| {})?;
        if let Some(dir) = bench_dir {
            html::write_run_replay(dir, &spec, &result)?;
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
            record.area_seen_pct = s.area_seen_pct;
            record.obstacles_seen_pct = s.obstacles_seen_pct;
            record.collisions = s.collisions;
            record.distance_to_90 = s.distance_to_pct.p90;
            record.distance_to_95 = s.distance_to_pct.p95;
            record.distance_to_99 = s.distance_to_pct.p99;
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

/// Reads `results.jsonl` (missing file: no records). Lines that do not parse are an error.
pub fn read_results(path: &Path) -> Result<Vec<BenchRecord>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(n, l)| {
            serde_json::from_str(l)
                .with_context(|| format!("{}:{}: not a bench record", path.display(), n + 1))
        })
        .collect()
}

/// Cuts a last line without its newline off `results.jsonl`: the record a kill interrupted
/// while it was being appended (its run is simply run again). Complete lines are kept.
pub fn drop_torn_line(path: &Path) -> Result<()> {
    let text = match std::fs::read(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    if text.is_empty() || text.ends_with(b"\n") {
        return Ok(());
    }
    let keep = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    crate::output::write_atomic(path, &text[..keep])
}

/// What to bench.
#[derive(Debug, Clone)]
pub struct BenchSpec {
    /// Scene names.
    pub scenes: Vec<String>,
    /// Strategy names, in report order.
    pub strategies: Vec<String>,
    /// Seeds 1..=seeds.
    pub seeds: u64,
    /// Parallel runs.
    pub jobs: usize,
    /// Move cap per run.
    pub max_moves: usize,
    /// This machine's share.
    pub shard: Option<Shard>,
    /// Write every run's replay (`runs/NAME/report.html`, linked from `report.html`).
    pub replays: bool,
    /// The explorer's settings for every run (the path rule, say).
    pub explorer: ExplorerConfig,
}

/// Runs the bench into `dir` (resuming), then writes the report. `on_done(done, total)` is
/// called after each run.
pub fn run_bench(
    spec: &BenchSpec,
    dir: &Path,
    on_start: impl Fn(usize),
    on_done: impl Fn(&BenchRecord) + Sync,
) -> Result<Vec<BenchRecord>> {
    for s in &spec.strategies {
        if !strategy_names().contains(&s.as_str()) {
            bail!(
                "unknown strategy {s:?} (available: {})",
                strategy_names().join(", ")
            );
        }
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create output directory {}", dir.display()))?;
    let results = dir.join("results.jsonl");
    drop_torn_line(&results)?;
    let existing = read_results(&results)?;
    let rule = spec.explorer.safety.path_rule.name();
    if let Some(other) = existing.iter().find(|r| r.rule() != rule) {
        bail!(
            "{} holds runs under --path-rule {} ({} / {} / seed {}); this call asks for {rule}: \
             use another --out, or the same rule",
            results.display(),
            other.rule(),
            other.scene,
            other.strategy,
            other.seed
        );
    }
    let done: BTreeSet<RunKey> = existing.iter().map(BenchRecord::key).collect();
    let todo: Vec<RunKey> = run_list(&spec.scenes, &spec.strategies, spec.seeds, spec.shard)
        .into_iter()
        .filter(|k| !done.contains(k))
        .collect();
    on_start(todo.len());
    let cache = SceneCache::for_runs(&todo);
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&results)
        .with_context(|| format!("cannot open {}", results.display()))?;
    let file = Mutex::new(file);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(spec.jobs.max(1))
        .build()?;
    let written: Result<Vec<()>> = pool.install(|| {
        todo.par_iter()
            .map(|key| {
                let record = run_one_cached(
                    key,
                    spec.max_moves,
                    &spec.explorer,
                    &cache,
                    spec.replays.then_some(dir),
                );
                let mut line = serde_json::to_string(&record)?;
                line.push('\n');
                {
                    let mut f = file.lock().map_err(|_| anyhow!("results file lock"))?;
                    f.write_all(line.as_bytes())?;
                    f.flush()?;
                }
                on_done(&record);
                Ok(())
            })
            .collect()
    });
    written?;
    let all = read_results(&results)?;
    // The asked strategies first, then any others already in the file (an earlier call's).
    let mut order = spec.strategies.clone();
    for r in &all {
        if !order.contains(&r.strategy) {
            order.push(r.strategy.clone());
        }
    }
    report::write_report(dir, &all, &order)?;
    Ok(all)
}

/// Merges bench directories into `out`: records deduplicated by run (the first directory
/// wins), then the report.
pub fn merge(dirs: &[&Path], out: &Path) -> Result<Vec<BenchRecord>> {
    let mut seen = BTreeSet::new();
    let mut records = Vec::new();
    let mut order: Vec<String> = Vec::new();
    for d in dirs {
        let rs = read_results(&d.join("results.jsonl"))?;
        if rs.is_empty() {
            bail!("{}: no results.jsonl records", d.display());
        }
        for r in rs {
            if seen.insert(r.key()) {
                if !order.contains(&r.strategy) {
                    order.push(r.strategy.clone());
                }
                records.push(r);
            }
        }
    }
    records.sort_by_key(BenchRecord::key);
    let mut text = String::new();
    for r in &records {
        text.push_str(&serde_json::to_string(r)?);
        text.push('\n');
    }
    crate::output::write_atomic(&out.join("results.jsonl"), text.as_bytes())?;
    copy_replays(dirs, out, &records)?;
    report::write_report(out, &records, &order)?;
    Ok(records)
}

/// Copies each record's replay (`runs/NAME/`) from the first shard directory that has it into
/// `out`, so that the merged report links every replay and the merged directory stands alone.
fn copy_replays(dirs: &[&Path], out: &Path, records: &[BenchRecord]) -> Result<()> {
    for r in records {
        let name = html::run_dir_name(&r.scene, &r.strategy, r.seed);
        let target = out.join(html::RUNS_DIR).join(&name);
        let Some(source) = dirs
            .iter()
            .map(|d| d.join(html::RUNS_DIR).join(&name))
            .find(|d| d.join(crate::report::REPORT_FILE).is_file())
        else {
            continue;
        };
        if source == target {
            continue;
        }
        std::fs::create_dir_all(&target)
            .with_context(|| format!("cannot create {}", target.display()))?;
        for entry in std::fs::read_dir(&source)
            .with_context(|| format!("cannot read {}", source.display()))?
        {
            let path = entry?.path();
            if path.is_file()
                && let Some(file) = path.file_name()
            {
                let bytes = std::fs::read(&path)
                    .with_context(|| format!("cannot read {}", path.display()))?;
                crate::output::write_atomic(&target.join(file), &bytes)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_run_list() {
        let scenes = suite_scenes("generated:3").unwrap();
        let strategies = vec!["a".to_string(), "b".to_string()];
        let all = run_list(&scenes, &strategies, 2, None);
        assert_eq!(all.len(), 12);
        let mut union: Vec<RunKey> = (1..=5)
            .flat_map(|i| run_list(&scenes, &strategies, 2, Some(Shard { index: i, count: 5 })))
            .collect();
        union.sort();
        let mut sorted = all.clone();
        sorted.sort();
        assert_eq!(union, sorted);
    }

    #[test]
    fn shard_and_suite_parsing() {
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        assert!("0/3".parse::<Shard>().is_err());
        assert!("4/3".parse::<Shard>().is_err());
        assert!(suite_scenes("nope").is_err());
        assert!(suite_scenes("generated:0").is_err());
        assert_eq!(suite_scenes("thesis").unwrap().len(), 3);
        assert_eq!(resolve_suite("generated:4", 0.25).unwrap().scenes.len(), 4);
        assert!(resolve_suite("generated:x", 0.25).is_err());
    }

    #[test]
    fn directory_suite_lists_scene_files_and_skips_broken_ones() {
        let dir = tempfile::tempdir().unwrap();
        let good = "region = [[0, 0], [6, 0], [6, 4], [0, 4]]\n[start]\nposition = [1.0, 1.0]\n\
                    [[wall]]\npoints = [[0, 0], [6, 0], [6, 4], [0, 4]]\nclosed = true\n";
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        std::fs::write(dir.path().join("a.toml"), good).unwrap();
        std::fs::write(dir.path().join("sub/b.toml"), good).unwrap();
        std::fs::write(dir.path().join("broken.toml"), "region = 3").unwrap();
        std::fs::write(dir.path().join("notes.txt"), "not a scene").unwrap();
        let suite = resolve_suite(dir.path().to_str().unwrap(), 0.25).unwrap();
        assert_eq!(suite.scenes.len(), 2, "{suite:?}");
        assert!(suite.scenes[0].ends_with("a.toml"));
        assert!(suite.scenes[1].ends_with("b.toml"));
        assert_eq!(suite.skipped.len(), 1);
        assert!(suite.skipped[0].0.ends_with("broken.toml"));
        let empty = tempfile::tempdir().unwrap();
        assert!(resolve_suite(empty.path().to_str().unwrap(), 0.25).is_err());
    }

    #[test]
    fn shared_suite_imports_the_shared_maps() {
        if !Path::new(SHARED_DATA_DIR).is_dir() {
            println!("skipped: {SHARED_DATA_DIR} is absent");
            return;
        }
        let suite = resolve_suite("shared", 0.25).unwrap();
        // docs/maps.md: 53 of 54 files import; the bare intel.pgm needs a resolution.
        assert!(suite.scenes.len() >= 50, "{}", suite.scenes.len());
        assert!(suite.skipped.iter().all(|(_, why)| !why.is_empty()));
    }
}
