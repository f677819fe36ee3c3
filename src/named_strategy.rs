//! Every strategy a run can be given by name: the explorer's registry
//! ([`vantage_explorer::exploration::strategies::REGISTRY`]) and the simulator's known-map bound
//! `oracle` ([`vantage_sim::oracle`]), which is handed the ground-truth scene and so cannot live
//! on the explorer's side. `vantage explore` and `vantage bench` build their strategies here.

use anyhow::{Result, bail};
use vantage_explorer::exploration::Strategy;
use vantage_explorer::exploration::strategies::{self, StrategyOptions};
use vantage_explorer::robot::RobotConfig;
use vantage_sim::metrics::{CoverageConfig, CoverageGrid};
use vantage_sim::oracle;

/// Every name [`build`] accepts: the explorer's strategies, then `oracle`.
pub fn names() -> Vec<&'static str> {
    let mut names = strategies::names();
    names.push(oracle::NAME);
    names
}

/// One line per name, for the command-line help: `name: what it chooses`.
pub fn help() -> String {
    let mut lines: Vec<String> = strategies::REGISTRY
        .iter()
        .map(|s| {
            let peer = if s.peer { " (peer)" } else { "" };
            format!("{}: {}{peer}", s.name, s.summary)
        })
        .collect();
    lines.push(format!(
        "{}: the known-map bound, handed the ground truth",
        oracle::NAME
    ));
    lines.join("\n")
}

/// The strategy called `name`, with `options` (the run's seed among them). `oracle` is built
/// for `scene` and `robot`, reusing `coverage` (the run's coverage grid, nothing seen) when
/// given. An unknown name is an error listing [`names`].
pub fn build(
    name: &str,
    options: &StrategyOptions,
    scene: &vantage_scene::Scene,
    robot: RobotConfig,
    coverage: Option<CoverageGrid>,
) -> Result<Box<dyn Strategy>> {
    if name == oracle::NAME {
        let bound = oracle::Oracle::new(
            scene.clone(),
            robot,
            CoverageConfig::default(),
            oracle::OracleConfig::default(),
        );
        return Ok(Box::new(match coverage {
            Some(grid) => bound.with_coverage_grid(grid),
            None => bound,
        }));
    }
    check(name)?;
    Ok(strategies::build(name, options)?)
}

/// Refuses a name [`build`] does not know, with a message listing [`names`].
pub fn check(name: &str) -> Result<()> {
    if !names().contains(&name) {
        bail!(
            "unknown strategy {name:?} (available: {})",
            names().join(", ")
        );
    }
    Ok(())
}
