//! The exploration strategies, selectable by name.
//!
//! | name | thesis | chooses the candidate with |
//! |---|---|---|
//! | `obstacle-view` | §4.4.1 | the largest obstacle-view improvement Io |
//! | `area-view` | §4.4.2 | the largest area-view improvement Ia |
//! | `similarity` | §4.4.3 | the smallest position similarity Ip |
//! | `joint` | Ch 5 | the largest joint improvement IJ, with obstacle importance |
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

pub use view_improvement::{Measure, StoppingRule, ViewImprovement};

use super::strategy::{ScanOnly, Strategy};

/// Move length of the `corners` strategy when none is given (Fig 3.16 uses 2 m).
pub const DEFAULT_CORNER_R_M: f64 = 2.0;

/// Names accepted by [`by_name`].
pub const NAMES: [&str; 9] = [
    "joint",
    "obstacle-view",
    "area-view",
    "similarity",
    "corners",
    "scan-only",
    "frontier",
    "nearest-frontier",
    "random-walk",
];

/// The peer strategies (not from the thesis), for benchmarks.
pub const PEERS: [&str; 3] = ["frontier", "nearest-frontier", "random-walk"];

/// A strategy by name, with `seed` for those that draw random numbers (`random-walk`).
pub fn by_name_seeded(name: &str, seed: u64) -> Option<Box<dyn Strategy>> {
    if name == "random-walk" {
        return Some(Box::new(random_walk::RandomWalk::new(
            seed,
            random_walk::DEFAULT_BUDGET,
        )));
    }
    by_name(name)
}

/// A strategy by its command-line name.
pub fn by_name(name: &str) -> Option<Box<dyn Strategy>> {
    by_name_with(name, &StrategyOptions::default())
}

/// Settings a user may change from the command line; `None` keeps a strategy's default.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StrategyOptions {
    /// Move distances r of the view-improvement strategies, metres.
    pub moves_m: Option<Vec<f64>>,
    /// The stopping rule of the view-improvement strategies.
    pub stopping: Option<StoppingRule>,
    /// Move length of the corner strategy, metres.
    pub corner_r_m: Option<f64>,
}

/// A strategy by its command-line name, with options.
pub fn by_name_with(name: &str, options: &StrategyOptions) -> Option<Box<dyn Strategy>> {
    let measure = match name {
        "joint" => Measure::Joint,
        "obstacle-view" => Measure::ObstacleView,
        "area-view" => Measure::AreaView,
        "similarity" => Measure::Similarity,
        "scan-only" => return Some(Box::new(ScanOnly)),
        "corners" => {
            return Some(Box::new(corners::CornersStrategy::new(
                options.corner_r_m.unwrap_or(DEFAULT_CORNER_R_M),
            )));
        }
        "frontier" => {
            return Some(Box::new(frontier::FrontierStrategy::new(
                frontier::FrontierCost::EXPLORE_LITE,
            )));
        }
        "nearest-frontier" => return Some(Box::new(nearest_frontier::nearest_frontier())),
        "random-walk" => {
            return Some(Box::new(random_walk::RandomWalk::new(
                0,
                random_walk::DEFAULT_BUDGET,
            )));
        }
        _ => return None,
    };
    let mut s = ViewImprovement::new(measure);
    if let Some(rule) = options.stopping {
        s = s.with_stopping(rule);
    }
    if let Some(moves) = &options.moves_m {
        s = s.with_candidates(super::candidates::CandidateConfig {
            moves_m: moves.clone(),
            ..Default::default()
        });
    }
    Some(Box::new(s))
}
