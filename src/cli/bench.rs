//! `vantage bench`: suite × strategies × seeds in parallel, with a resumable results file and
//! a report (see [`vantage::bench`]).

use anyhow::{Result, bail};
use clap::{Args, Subcommand};
use std::path::PathBuf;
use vantage::bench::{self, BenchSpec, Shard};

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct BenchArgs {
    #[command(subcommand)]
    command: Option<BenchCommand>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Debug, Subcommand)]
enum BenchCommand {
    /// Merge bench directories (e.g. shards) into one, and write its report.
    Merge {
        /// Bench directories to merge.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Debug, Args)]
struct RunArgs {
    /// `thesis` (basic, hidden-room, complex), `generated:N` (N generated office plans),
    /// `shared` (every map in ../shared/data that imports) or a directory (every scene file
    /// and importable map in it).
    #[arg(long, default_value = "thesis")]
    suite: String,
    /// Comma-separated strategy names.
    #[arg(
        long,
        default_value = "joint,frontier,nearest-frontier,random-walk",
        long_help = format!(
            "Comma-separated strategy names, of:\n{}",
            vantage::named_strategy::help()
        )
    )]
    strategies: String,
    /// Seeds 1..=K per scene and strategy.
    #[arg(long, default_value_t = 1)]
    seeds: u64,
    /// Parallel runs.
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Move cap per run (after the initial scan), so every run ends.
    #[arg(long, default_value_t = 400)]
    max_moves: usize,
    /// Distance budget per run, metres: a run stops once it has driven this far.
    #[arg(long, value_name = "METRES")]
    max_distance: Option<f64>,
    #[command(flatten)]
    time: super::budget::TimeArgs,
    /// Output directory (results.jsonl, summary.md, coverage.png).
    #[arg(long, default_value = "runs/bench")]
    out: PathBuf,
    /// Run only this share of the run list: I/N (1-based).
    #[arg(long)]
    shard: Option<Shard>,
    /// Do not write each run's replay (runs/NAME/report.html, linked from report.html).
    #[arg(long)]
    no_replays: bool,
    /// Which floor the explorers' paths may cross: `certified` or `certified-or-seen` (see
    /// `vantage explore --help`). Default: `certified-or-seen` for `--sensor corners`,
    /// `certified` for `corners+floor`. An output directory holds one rule: resuming it under
    /// another is refused.
    #[arg(long, value_name = "RULE")]
    path_rule: Option<vantage_explorer::exploration::PathRule>,
    /// The robot's camera: `corners` (the thesis look-up table, the default) or
    /// `corners+floor` (also where the floor meets the walls). An output directory holds one
    /// sensor: resuming it with another is refused.
    #[arg(long, default_value = "corners", value_parser = ["corners", "corners+floor"])]
    sensor: String,
}

pub fn bench(args: BenchArgs) -> Result<()> {
    if let Some(BenchCommand::Merge { dirs, out }) = args.command {
        let dirs: Vec<&std::path::Path> = dirs.iter().map(PathBuf::as_path).collect();
        let records = bench::merge(&dirs, &out)?;
        outln!("{} runs merged", records.len());
        outln!("{}", out.join("summary.md").display());
        return Ok(());
    }
    let a = args.run;
    if a.seeds == 0 {
        bail!("--seeds must be at least 1");
    }
    if a.jobs == 0 {
        bail!("--jobs must be at least 1");
    }
    let max_distance_m = super::budget::non_negative("--max-distance", "metres", a.max_distance)?;
    let (max_time_s, motion) = a.time.resolve()?;
    let strategies: Vec<String> = a
        .strategies
        .split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect();
    if strategies.is_empty() {
        bail!("--strategies is empty");
    }
    let suite = bench::resolve_suite(
        &a.suite,
        vantage_explorer::exploration::ExplorerConfig::default()
            .robot
            .radius_m,
    )?;
    for (file, why) in &suite.skipped {
        eprintln!("skipped (does not import): {file}: {why}");
    }
    let spec = BenchSpec {
        scenes: suite.scenes,
        strategies,
        seeds: a.seeds,
        jobs: a.jobs,
        budgets: bench::Budgets {
            max_moves: a.max_moves,
            max_distance_m,
            max_time_s,
            motion,
        },
        shard: a.shard,
        replays: !a.no_replays,
        explorer: vantage_explorer::exploration::ExplorerConfig {
            safety: vantage_explorer::exploration::SafetyConfig {
                path_rule: a.path_rule.unwrap_or(if a.sensor == "corners+floor" {
                    vantage_explorer::exploration::PathRule::Certified
                } else {
                    vantage_explorer::exploration::PathRule::CertifiedOrSeen
                }),
                ..Default::default()
            },
            sensing: vantage_explorer::exploration::SensingConfig {
                floor: (a.sensor == "corners+floor")
                    .then(vantage_explorer::observation::GroundPlane::default),
                ..Default::default()
            },
            ..Default::default()
        },
    };
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:30} {pos}/{len} runs, {elapsed} elapsed, ~{eta} left {wide_msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let started = std::time::Instant::now();
    let records = bench::run_bench(
        &spec,
        &a.out,
        |n| bar.set_length(n as u64),
        |r| {
            bar.inc(1);
            bar.set_message(format!("{} / {} / s{}", r.scene, r.strategy, r.seed));
        },
    )?;
    bar.finish_and_clear();
    outln!(
        "{} runs in {} ({:.1} s this call)",
        records.len(),
        a.out.display(),
        started.elapsed().as_secs_f64()
    );
    outln!("{}", a.out.join("summary.md").display());
    outln!("{}", a.out.join("coverage.png").display());
    outln!("{}", a.out.join(bench::html::BENCH_REPORT_FILE).display());
    Ok(())
}
