//! The exploration strategies and their registry: one table ([`REGISTRY`]) of every strategy's
//! name, what it chooses and whether it is a peer, and one constructor ([`build`]) that makes
//! any of them from its name and the user's [`StrategyOptions`] (the run's seed included).
//!
//! | name | thesis | chooses the candidate with |
//! |---|---|---|
//! | `obstacle-view` | §4.4.1 | the largest obstacle-view improvement Io |
//! | `area-view` | §4.4.2 | the largest area-view improvement Ia |
//! | `similarity` | §4.4.3 | the smallest position similarity Ip |
//! | `joint` | Ch 5 | the largest joint improvement IJ, with obstacle importance |
//! | `whole-map` | §6.2 | IJ of viewpoints anywhere reachable, discounted by the time to get there |
//! | `corners` | §3.5.4 | openings and corners of Chapter 3, utilities summed, fixed `r` |
//! | `scan-only` | §4.4 | nothing: stops after the initial scan |
//! | `frontier` | peer | explore_lite's frontier cost 3·distance − size (Yamauchi 1997) |
//! | `nearest-frontier` | peer | the frontier closest along the path (Yamauchi 1997) |
//! | `random-walk` | peer | a seeded random safe move (a floor) |

pub mod corners;
pub mod frontier;
pub mod nearest_frontier;
pub mod random_walk;
pub mod view_improvement;
pub mod whole_map;

pub use view_improvement::{Measure, StoppingRule, ViewImprovement};

use super::strategy::{ScanOnly, Strategy};

/// Move length of the `corners` strategy when none is given (Fig 3.16 uses 2 m).
pub const DEFAULT_CORNER_R_M: f64 = 2.0;

/// One strategy of the registry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StrategyInfo {
    /// The command-line name.
    pub name: &'static str,
    /// What it chooses, in one line (the table of the module doc).
    pub summary: &'static str,
    /// A peer (not from the thesis): run beside the thesis' strategies for comparison.
    pub peer: bool,
}

const fn entry(name: &'static str, summary: &'static str, peer: bool) -> StrategyInfo {
    StrategyInfo {
        name,
        summary,
        peer,
    }
}

/// Every strategy [`build`] makes, in the order the command-line help lists them.
pub const REGISTRY: [StrategyInfo; 10] = [
    entry("joint", "the largest joint improvement IJ (Ch 5)", false),
    entry(
        "whole-map",
        "IJ anywhere reachable, discounted by the time to get there (§6.2)",
        false,
    ),
    entry(
        "obstacle-view",
        "the largest obstacle-view improvement Io (§4.4.1)",
        false,
    ),
    entry(
        "area-view",
        "the largest area-view improvement Ia (§4.4.2)",
        false,
    ),
    entry(
        "similarity",
        "the smallest position similarity Ip (§4.4.3)",
        false,
    ),
    entry(
        "corners",
        "openings and corners of Chapter 3, fixed r (§3.5.4)",
        false,
    ),
    entry(
        "scan-only",
        "nothing: stops after the initial scan (§4.4)",
        false,
    ),
    entry(
        "frontier",
        "explore_lite's frontier cost 3·distance − size",
        true,
    ),
    entry(
        "nearest-frontier",
        "the frontier closest along the path",
        true,
    ),
    entry("random-walk", "a seeded random safe move (a floor)", true),
];

/// The registered names, in [`REGISTRY`] order.
pub fn names() -> Vec<&'static str> {
    REGISTRY.iter().map(|s| s.name).collect()
}

/// The registry entry of `name`, if there is one.
pub fn info(name: &str) -> Option<&'static StrategyInfo> {
    REGISTRY.iter().find(|s| s.name == name)
}

/// Settings a user may change from the command line; `None` keeps a strategy's default.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StrategyOptions {
    /// Seed of the strategies that draw random numbers (`random-walk`): the run's seed.
    pub seed: u64,
    /// Move distances r of the view-improvement strategies, metres.
    pub moves_m: Option<Vec<f64>>,
    /// The stopping rule of the view-improvement strategies.
    pub stopping: Option<StoppingRule>,
    /// Move length of the corner strategy, metres.
    pub corner_r_m: Option<f64>,
    /// The view-improvement strategies compound obstacle importance (§5.3.2, see
    /// [`crate::measures::importance`]); off is the rule as printed.
    pub compound_importance: bool,
    /// Move budget of the random walk; `None` keeps [`random_walk::DEFAULT_BUDGET`]. A run
    /// given a move budget passes it here, so the walk lasts as long as the run allows.
    pub walk_moves: Option<usize>,
    /// Settings of the whole-map planner; `None` keeps [`PlannerSettings::default`].
    ///
    /// [`PlannerSettings::default`]: crate::planning::settings::PlannerSettings::default
    pub planner: Option<crate::planning::settings::PlannerSettings>,
}

impl StrategyOptions {
    /// Every strategy's defaults, with the run's `seed`.
    pub fn seeded(seed: u64) -> Self {
        Self {
            seed,
            ..Self::default()
        }
    }
}

/// A name [`build`] does not know; the message lists the known ones.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown strategy {name:?} (available: {})", names().join(", "))]
pub struct UnknownStrategy {
    /// The name asked for.
    pub name: String,
}

/// The strategy registered as `name` ([`REGISTRY`]), with `options`.
pub fn build(name: &str, options: &StrategyOptions) -> Result<Box<dyn Strategy>, UnknownStrategy> {
    let measure = match name {
        "joint" => Measure::Joint,
        "obstacle-view" => Measure::ObstacleView,
        "area-view" => Measure::AreaView,
        "similarity" => Measure::Similarity,
        "scan-only" => return Ok(Box::new(ScanOnly)),
        "whole-map" => {
            return Ok(Box::new(whole_map::WholeMap::new(
                options.planner.unwrap_or_default(),
            )));
        }
        "corners" => {
            return Ok(Box::new(corners::CornersStrategy::new(
                options.corner_r_m.unwrap_or(DEFAULT_CORNER_R_M),
            )));
        }
        "frontier" => {
            return Ok(Box::new(frontier::FrontierStrategy::new(
                frontier::FrontierCost::EXPLORE_LITE,
            )));
        }
        "nearest-frontier" => return Ok(Box::new(nearest_frontier::nearest_frontier())),
        "random-walk" => {
            return Ok(Box::new(random_walk::RandomWalk::new(
                options.seed,
                options.walk_moves.unwrap_or(random_walk::DEFAULT_BUDGET),
            )));
        }
        _ => {
            return Err(UnknownStrategy {
                name: name.to_string(),
            });
        }
    };
    let mut s = ViewImprovement::new(measure);
    if let Some(rule) = options.stopping {
        s = s.with_stopping(rule);
    }
    if let Some(moves) = &options.moves_m {
        // Eq 4.4's radius D is 3r, r the longest move (§4.4.3).
        let longest_m = moves.iter().copied().fold(0.0, f64::max);
        s = s.with_candidates(super::candidates::CandidateConfig {
            moves_m: moves.clone(),
            similarity_radius_m: 3.0 * longest_m,
        });
    }
    s = s.with_compound_importance(options.compound_importance);
    Ok(Box::new(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registered_name_builds_and_others_are_refused() {
        for s in REGISTRY {
            let built = build(s.name, &StrategyOptions::seeded(3)).expect("registered");
            assert!(!built.name().is_empty(), "{}", s.name);
        }
        let err = build("nope", &StrategyOptions::default())
            .err()
            .expect("unknown");
        let message = err.to_string();
        assert!(message.contains("\"nope\""), "{message}");
        assert!(names().iter().all(|n| message.contains(n)), "{message}");
    }

    #[test]
    fn peers_are_the_three_non_thesis_strategies() {
        let peers: Vec<&str> = REGISTRY.iter().filter(|s| s.peer).map(|s| s.name).collect();
        assert_eq!(peers, ["frontier", "nearest-frontier", "random-walk"]);
        assert_eq!(info("joint").map(|s| s.peer), Some(false));
        assert!(info("oracle").is_none());
    }
}
