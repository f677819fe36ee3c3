//! A whole bench: the run list in parallel into `results.jsonl` (resuming what is already
//! there), shards merged, and the report written (`summary.md`, `coverage.png`, `report.html`).

use super::one_run::{Budgets, run_one_cached};
use super::record::{BenchRecord, describe_motion, drop_torn_line, read_results};
use super::run_list::{RunKey, Shard, run_list};
use super::scene_cache::SceneCache;
use super::{html, replays, report};
use anyhow::{Context, Result, anyhow, bail};
use rayon::prelude::*;
use std::collections::BTreeSet;
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;
use vantage_explorer::exploration::ExplorerConfig;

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
    /// Every run's budgets (moves, distance, time) and motion model.
    pub budgets: Budgets,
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
        crate::named_strategy::check(s)?;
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
    let sensor = super::one_run::sensor_name(&spec.explorer);
    if let Some(other) = existing.iter().find(|r| r.sensor() != sensor) {
        bail!(
            "{} holds runs with --sensor {} ({} / {} / seed {}); this call asks for {sensor}: \
             use another --out, or the same sensor",
            results.display(),
            other.sensor(),
            other.scene,
            other.strategy,
            other.seed
        );
    }
    let motion = spec.budgets.motion;
    if let Some(other) = existing
        .iter()
        .find(|r| r.motion.is_some_and(|m| m != motion))
    {
        bail!(
            "{} holds runs timed with the motion model {} ({} / {} / seed {}); this call asks \
             for {}: use another --out, or the same --motion",
            results.display(),
            other.motion_text(),
            other.scene,
            other.strategy,
            other.seed,
            describe_motion(&motion)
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
                    &spec.budgets,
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
    write_report(dir, &all, &order)?;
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
    replays::copy_replays(dirs, out, &records)?;
    write_report(out, &records, &order)?;
    Ok(records)
}

/// Writes `summary.md`, `coverage.png` and `report.html` into `dir`.
pub fn write_report(dir: &Path, records: &[BenchRecord], strategies: &[String]) -> Result<()> {
    crate::output::write_atomic(
        &dir.join("summary.md"),
        report::summary_markdown(records, strategies).as_bytes(),
    )?;
    report::draw_median_coverage(records, strategies, &dir.join("coverage.png"))?;
    html::write(dir, records, strategies)?;
    Ok(())
}
