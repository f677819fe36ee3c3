//! Command-line interface: one file per subcommand, parsed by clap.

/// `println!` that ignores a closed standard output (`vantage ... | head`) instead of panicking.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

mod bench;
mod budget;
mod calibrate;
mod compare;
mod explore;
mod mapbuild;
mod nbv;
mod nbv_figures;
mod render;
mod report;
mod scenes;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Vantage: a robot with one camera explores an unknown scene on its own (Gartshore 2005).
#[derive(Debug, Parser)]
#[command(name = "vantage", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Explore a scene: the initial scan, then moves chosen by a strategy.
    Explore(explore::ExploreArgs),
    /// Draw the coverage curves of several runs in one figure.
    Compare(compare::CompareArgs),
    /// List the built-in scenes.
    Scenes,
    /// Inspect a scene: draw it, or export it as TOML.
    Scene(scenes::SceneArgs),
    /// Next-best viewpoint round a corner, through an opening, or for N corners (thesis Ch 3).
    Nbv(nbv::NbvArgs),
    /// Draw the Ch 3 figures (Fig 3.7, 3.22, 3.23) and the σθ Monte Carlo check.
    NbvFigures(nbv_figures::NbvFiguresArgs),
    /// Render what the camera sees from a pose in a scene (thesis §2.3).
    Render(render::RenderArgs),
    /// Calibrate Ku·f and U0 from chart observations, or write a synthetic chart file (§2.4.1).
    Calibrate(calibrate::CalibrateArgs),
    /// Build a feature map from camera images: simulated traverse or recorded frames (Ch 2).
    Mapbuild(mapbuild::MapbuildArgs),
    /// Rebuild a run directory's report.html (replay of every move) from its files.
    Report(report::ReportArgs),
    /// Benchmark strategies: suite × strategies × seeds in parallel, results and a report.
    Bench(bench::BenchArgs),
}

/// Parses the arguments, runs the command, and turns errors into a message and exit code 1.
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Explore(args) => explore::explore(args),
        Command::Compare(args) => compare::compare(args),
        Command::Scenes => scenes::list(),
        Command::Scene(args) => scenes::scene(args),
        Command::Nbv(args) => nbv::nbv(args),
        Command::NbvFigures(args) => nbv_figures::nbv_figures(args),
        Command::Render(args) => render::render(args),
        Command::Calibrate(args) => calibrate::calibrate(args),
        Command::Mapbuild(args) => mapbuild::mapbuild(args),
        Command::Report(args) => report::report(args),
        Command::Bench(args) => bench::bench(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
