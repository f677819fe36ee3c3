//! The exploration strategies, selectable by name.
//!
//! | name | thesis | chooses the candidate with |
//! |---|---|---|
//! | `obstacle-view` | §4.4.1 | the largest obstacle-view improvement Io |
//! | `area-view` | §4.4.2 | the largest area-view improvement Ia |
//! | `similarity` | §4.4.3 | the smallest position similarity Ip |
//! | `joint` | Ch 5 | the largest joint improvement IJ, with obstacle importance |
//! | `scan-only` | §4.4 | nothing: stops after the initial scan |

pub mod view_improvement;

pub use view_improvement::{Measure, StoppingRule, ViewImprovement};

use super::strategy::{ScanOnly, Strategy};

/// Names accepted by [`by_name`].
pub const NAMES: [&str; 5] = [
    "joint",
    "obstacle-view",
    "area-view",
    "similarity",
    "scan-only",
];

/// A strategy by its command-line name.
pub fn by_name(name: &str) -> Option<Box<dyn Strategy>> {
    let measure = match name {
        "joint" => Measure::Joint,
        "obstacle-view" => Measure::ObstacleView,
        "area-view" => Measure::AreaView,
        "similarity" => Measure::Similarity,
        "scan-only" => return Some(Box::new(ScanOnly)),
        _ => return None,
    };
    Some(Box::new(ViewImprovement::new(measure)))
}
