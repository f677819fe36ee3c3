//! `vantage explore`: one exploration, with its outputs in a run directory.

use anyhow::{Context, Result, bail};
use clap::Args;
use std::path::{Path, PathBuf};
use vantage::output::write_json;
use vantage::run::checkpoint::{Checkpoint, Setup, scene_argument};
use vantage::run::{Run, RunSettings, RunSpec};

use vantage_explorer::exploration::{ExplorerConfig, PathRule, Strategy, strategies};
use vantage_explorer::planning::settings::PlannerSettings;
use vantage_scene::load;

#[derive(Debug, Args)]
pub struct ExploreArgs {
    /// Built-in scene name (see `vantage scenes`) or a scene file.
    #[arg(long, default_value = "basic")]
    scene: String,
    /// How to choose moves after the initial scan.
    #[arg(long, default_value = "joint", long_help = strategy_help())]
    strategy: String,
    /// Sensor mode: `corners` (the thesis look-up table), `corners+floor` (the same camera
    /// also reporting where the floor meets the walls: wall faces and free floor), `vision`
    /// (rendered images through the Chapter 2 pipeline) or `vision+floor` (those images with
    /// the floor-boundary detector).
    #[arg(long, default_value = "corners")]
    sensor: String,
    /// Seed of the simulator's noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Stop after this many moves (after the initial scan).
    #[arg(long, allow_hyphen_values = true)]
    max_moves: Option<usize>,
    /// Stop once this distance has been driven, metres.
    #[arg(long, value_name = "METRES")]
    max_distance: Option<f64>,
    #[command(flatten)]
    time: super::budget::TimeArgs,
    /// Move distances r of the view-improvement strategies, metres, comma separated
    /// (default: the thesis. 0,0.4,1.2).
    #[arg(long, value_delimiter = ',')]
    moves: Option<Vec<f64>>,
    /// Stop after this many moves that found no feature and no new area (default 100).
    #[arg(long)]
    stale_moves: Option<usize>,
    /// Joint strategy: stop after this many moves whose best IJ stayed below ε (default 25).
    /// With --stale-moves, a large value keeps a run going to --max-moves (long-run tests).
    #[arg(long)]
    patience: Option<usize>,
    /// View-improvement strategies: a side discovered by a move starts from the importance of
    /// the side it viewed, times the surprise (§5.3.2 compounding; docs/importance.md). Default:
    /// from the initial 100, the rule as printed
    #[arg(long)]
    compound_importance: bool,
    /// Whole-map planner settings, `NAME=VALUE` comma separated, e.g.
    /// `half_life_s=15,max_importance_ratio=1` (names and defaults: docs/planning.md).
    #[arg(long, value_name = "NAME=VALUE,...")]
    planner: Option<String>,
    /// Move length of the `corners` strategy, metres (§3.5.4 uses 2).
    #[arg(long)]
    r: Option<f64>,
    /// Corner-sensor noise: bearing standard deviation (degrees) and range standard deviation
    /// (metres), e.g. `0.5,0.03`. Default none.
    #[arg(long, value_delimiter = ',', value_name = "BEARING_DEG,RANGE_M")]
    corner_noise: Option<Vec<f64>>,
    /// Odometry noise: distance as a fraction of the distance driven, rotation in radians per
    /// radian turned, e.g. `0.02,0.017`. Default none.
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "DISTANCE_FRACTION,RAD_PER_RAD"
    )]
    odometry_noise: Option<Vec<f64>>,
    /// Standard deviations of the explorer's pose uncertainty kept as extra clearance on every
    /// path (default 2; matters only with --odometry-noise).
    #[arg(long, value_name = "K")]
    clearance_sigmas: Option<f64>,
    /// Which floor a path may cross: `certified` (only floor the corners seen prove empty:
    /// no collision with a wall they rule out; the default with --corner-noise or
    /// --odometry-noise) or `certified-or-seen` (also floor merely seen; the default without
    /// noise, explores further).
    #[arg(long, value_name = "RULE")]
    path_rule: Option<PathRule>,
    /// Output directory (default: runs/SCENE-STRATEGY-sSEED).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Do not record the per-move replay (no replay.json, no report.html).
    #[arg(long)]
    no_replay: bool,
    /// Also write the run as a Rerun recording (needs the cargo feature `rerun`).
    #[arg(long, value_name = "FILE.rrd")]
    rerun: Option<PathBuf>,
    /// Save the whole run state to OUT/checkpoint.json after every N strategy moves, so that
    /// `--resume OUT` can continue it after a crash (corner sensor only).
    #[arg(long, value_name = "N")]
    checkpoint_every: Option<usize>,
    /// Continue the run in DIR from its last checkpoint (takes no other option: the run's
    /// settings are in the checkpoint).
    #[arg(long, value_name = "DIR", conflicts_with_all = [
        "scene", "strategy", "sensor", "seed", "max_moves", "max_distance", "max_time", "motion", "moves",
        "stale_moves", "patience", "compound_importance", "planner", "r", "corner_noise", "odometry_noise", "clearance_sigmas", "path_rule", "out", "no_replay",
        "checkpoint_every", "rerun",
    ])]
    resume: Option<PathBuf>,
}

/// `--strategy`'s long help: every name the registry knows, with what it chooses.
fn strategy_help() -> String {
    format!(
        "How to choose moves after the initial scan:\n{}",
        vantage::named_strategy::help()
    )
}

pub fn explore(args: ExploreArgs) -> Result<()> {
    if let Some(dir) = &args.resume {
        return resume(dir);
    }
    let explorer = ExplorerConfig::default();
    let scene = load(&args.scene, explorer.robot.radius_m)?;
    super::budget::non_negative("--max-distance", "metres", args.max_distance)?;
    let (max_time_s, motion) = args.time.resolve()?;
    // Checked before any output is written; applied to the settings below.
    RunSettings::default()
        .set_sensor(&args.sensor)
        .map_err(|e| anyhow::anyhow!("--sensor: {e}"))?;
    let mut explorer = explorer;
    let options = strategies::StrategyOptions {
        seed: args.seed,
        moves_m: match args.moves {
            Some(m) if m.iter().any(|r| !(r.is_finite() && *r >= 0.0)) || m.is_empty() => {
                bail!("--moves takes non-negative distances in metres, e.g. 0,0.4,1.2")
            }
            m => m,
        },
        stopping: (args.stale_moves.is_some() || args.patience.is_some()).then(|| {
            let default = strategies::StoppingRule::default();
            strategies::StoppingRule {
                stale_moves: args.stale_moves.unwrap_or(default.stale_moves),
                patience: args.patience.unwrap_or(default.patience),
                ..default
            }
        }),
        corner_r_m: args.r,
        compound_importance: args.compound_importance,
        walk_moves: args.max_moves,
        planner: match &args.planner {
            Some(text) => Some(
                PlannerSettings::default()
                    .with_overrides(text)
                    .map_err(|e| anyhow::anyhow!("--planner: {e}"))?,
            ),
            None => None,
        },
    };
    if args.planner.is_some() && args.strategy != "whole-map" {
        bail!("--planner applies to --strategy whole-map only");
    }
    if let Some(r) = args.r
        && !(r.is_finite() && r > 0.0)
    {
        bail!("--r must be a positive number of metres, got {r}");
    }
    if args.r.is_some() && args.strategy != "corners" {
        bail!("--r applies to --strategy corners only");
    }
    let mut strategy =
        vantage::named_strategy::build(&args.strategy, &options, &scene, explorer.robot, None)?;
    if args.strategy == "corners" {
        // §3.5.4: "the robot's field-of-view constraint is ignored in this example".
        explorer.robot.fov_rad = std::f64::consts::TAU - 1e-6;
    }
    let out = args.out.unwrap_or_else(|| {
        PathBuf::from(format!(
            "runs/{}-{}-s{}",
            scene.name.replace(':', "_"),
            args.strategy,
            args.seed
        ))
    });
    std::fs::create_dir_all(&out)
        .with_context(|| format!("cannot create output directory {}", out.display()))?;
    let mut setup = Setup {
        scene: scene_argument(&args.scene),
        strategy: args.strategy.clone(),
        sensor: args.sensor.clone(),
        run: RunSettings {
            explorer,
            seed: args.seed,
            max_moves: args.max_moves,
            max_distance_m: args.max_distance,
            max_time_s,
            motion,
            record_replay: !args.no_replay,
            ..RunSettings::default()
        },
        checkpoint_every: 0,
        rerun: args.rerun.clone(),
    };
    setup
        .run
        .set_sensor(&args.sensor)
        .map_err(|e| anyhow::anyhow!("--sensor: {e}"))?;
    if let Some(n) = &args.corner_noise {
        if n.len() != 2 || n.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
            bail!("--corner-noise takes two non-negative numbers: BEARING_DEG,RANGE_M");
        }
        setup.run.corner_noise = vantage_sim::sensor::CornerNoise {
            bearing_sigma_rad: n[0].to_radians(),
            range_sigma_m: n[1],
        };
    }
    if let Some(n) = &args.odometry_noise {
        if n.len() != 2 || n.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
            bail!("--odometry-noise takes two non-negative numbers: DISTANCE_FRACTION,RAD_PER_RAD");
        }
        setup.run.odometry_noise = vantage::explorer::localisation::OdometryModel {
            distance_sigma_fraction: n[0],
            rotation_sigma_rad_per_rad: n[1],
            ..Default::default()
        };
    }
    if args.rerun.is_some() && args.no_replay {
        bail!("--rerun needs the replay: drop --no-replay");
    }
    if let Some(path) = &args.rerun {
        // Fail before the run, not after it.
        vantage::export::check_rerun(path)?;
    }
    setup.run.tell_explorer_the_robot();
    if let Some(k) = args.clearance_sigmas {
        if !(k.is_finite() && k >= 0.0) {
            bail!("--clearance-sigmas must be a non-negative number, got {k}");
        }
        setup.run.explorer.safety.clearance_sigmas = k;
    }
    if let Some(rule) = args.path_rule {
        setup.run.explorer.safety.path_rule = rule;
    }
    if let Some(n) = args.checkpoint_every {
        if n == 0 {
            bail!("--checkpoint-every takes a positive number of moves");
        }
        if setup.run.vision {
            bail!(
                "--checkpoint-every supports --sensor corners only (the vision mapper's state is not saved)"
            );
        }
        if strategy.save_state().is_none() {
            bail!("strategy {} cannot be checkpointed", strategy.name());
        }
        setup.checkpoint_every = n;
    }
    let spec = setup.spec(scene.clone());
    let session = Run::start(&spec)?;
    drive(&out, &setup, &spec, strategy.as_mut(), session)
}

/// `--resume DIR`: the run in `DIR` from its checkpoint.
fn resume(dir: &Path) -> Result<()> {
    let checkpoint = Checkpoint::load(dir)?;
    let setup = checkpoint.setup.clone();
    let scene = load(&setup.scene, setup.run.explorer.robot.radius_m)?;
    checkpoint.check_scene(&scene)?;
    let spec = setup.spec(scene);
    let mut strategy = checkpoint.strategy.into_strategy();
    let session = Run::resume(&spec, checkpoint.state)?;
    drive(dir, &setup, &spec, strategy.as_mut(), session)
}

/// Runs `session` to its end, checkpointing as `setup` asks, and writes the outputs.
fn drive(
    out: &Path,
    setup: &Setup,
    spec: &RunSpec,
    strategy: &mut dyn Strategy,
    mut session: Run<'_>,
) -> Result<()> {
    let scene = &spec.scene;
    let bar = indicatif::ProgressBar::new(setup.run.max_moves.map_or(0, |m| m as u64 + 15));
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {pos} moves {wide_msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
    );
    let terminated = loop {
        let before = session.state().strategy_moves();
        let step = session.step(strategy, |m| {
            bar.set_position(m.index as u64 + 1);
            bar.set_message(format!(
                "{:.1} m, area {:.1}%, obstacles {:.1}%",
                m.distance_m, m.area_seen_pct, m.obstacles_seen_pct
            ));
        })?;
        if let Some(t) = step {
            break t;
        }
        let moved = session.state().strategy_moves();
        if setup.checkpoint_every > 0
            && moved > before
            && moved.is_multiple_of(setup.checkpoint_every)
        {
            let Some(state) = strategy.save_state() else {
                bail!("strategy {} cannot be checkpointed", strategy.name());
            };
            Checkpoint::save(out, setup, scene, session.state(), state)?;
        }
    };
    let result = session.finish(strategy.name(), terminated);
    bar.finish_and_clear();
    write_json(&out.join("summary.json"), &result.summary)?;
    vantage::output::write_atomic(
        &out.join("moves.csv"),
        vantage::run::moves_csv::moves_csv(&result.moves).as_bytes(),
    )?;
    write_json(&out.join("timing.json"), &result.timing)?;
    vantage::plot::map::draw_run_map(&result, scene, &out.join("map.png"))?;
    vantage::plot::coverage::draw_run_coverage(&result.summary, &out.join("coverage.png"))?;
    let report = match vantage::run::replay::ReplayFile::from_run(spec, &result) {
        Some(replay) => {
            // Compact JSON: a long run's replay is tens of megabytes pretty-printed.
            let mut text = serde_json::to_string(&replay)?;
            text.push('\n');
            vantage::output::write_atomic(&out.join("replay.json"), text.as_bytes())?;
            if let Some(path) = &setup.rerun {
                vantage::export::write_rerun(path, &replay)?;
            }
            Some(vantage::report::write(out)?)
        }
        None => None,
    };
    // The run is complete: its checkpoint would only resume into the same outputs.
    let checkpoint = Checkpoint::path(out);
    if checkpoint.exists() {
        std::fs::remove_file(&checkpoint)
            .with_context(|| format!("cannot remove {}", checkpoint.display()))?;
    }
    let s = &result.summary;
    outln!(
        "{} / {}: {} moves, {} views, {:.2} m driven, {:.1} rad turned, {:.1} s\n  area seen {:.1}% of {:.1} m², obstacles seen {:.1}% ({} of {} walls), {} features, {} collisions, ended: {:?}",
        s.scene,
        s.strategy,
        s.moves,
        s.views,
        s.distance_m,
        s.rotation_rad,
        s.time_s,
        s.area_seen_pct,
        s.available_area_m2,
        s.obstacles_seen_pct,
        s.correct_walls,
        s.observable_walls,
        s.features,
        s.collisions,
        s.terminated
    );
    outln!("{}", out.join("summary.json").display());
    outln!("{}", out.join("map.png").display());
    outln!("{}", out.join("coverage.png").display());
    if let Some(path) = &setup.rerun {
        outln!("{}", path.display());
    }
    if let Some(report) = report {
        outln!("{}", report.display());
    }
    Ok(())
}
