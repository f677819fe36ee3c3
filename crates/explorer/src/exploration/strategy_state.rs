//! A strategy's whole state as data, for checkpoints.
//!
//! Strategies are trait objects (`Box<dyn Strategy>`), and serde cannot serialise a trait
//! object. Of the two usual ways out — a pair of `save`/`restore` methods that every strategy
//! implements against an opaque value, or one serialisable enum over the known strategies —
//! Vantage takes the enum: each built-in strategy derives `Serialize`/`Deserialize` on its own
//! struct (settings, view memory, plateau counters, goals, random-number generator), and
//! [`Strategy::save_state`] wraps a clone of itself in the matching variant.
//! Restoring is then [`StrategyState::into_strategy`]: the variant *is* the strategy, so a
//! checkpoint needs neither the command line that built the strategy nor a second constructor
//! that could drift from the first.
//!
//! A strategy defined elsewhere (a benchmark's oracle, say) keeps the trait's default
//! `save_state`, which returns `None`: the run still works, but asking it for a checkpoint is
//! an error rather than a silently incomplete file.
//!
//! The enum is externally tagged (`{"ViewImprovement": {...}}`), so a checkpoint records which
//! strategy it holds and a mismatched file fails to load with serde's message.

use super::Strategy;
use super::strategies::corners::CornersStrategy;
use super::strategies::frontier::FrontierStrategy;
use super::strategies::random_walk::RandomWalk;
use super::strategies::view_improvement::ViewImprovement;
use super::strategies::whole_map::WholeMap;
use super::strategy::ScanOnly;
use serde::{Deserialize, Serialize};

/// The saved state of one of the built-in strategies.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum StrategyState {
    /// `joint`, `obstacle-view`, `area-view`, `similarity`.
    ViewImprovement(Box<ViewImprovement>),
    /// `corners` (§3.5.4).
    Corners(Box<CornersStrategy>),
    /// `frontier`, `nearest-frontier`.
    Frontier(Box<FrontierStrategy>),
    /// `random-walk`, its generator included.
    RandomWalk(Box<RandomWalk>),
    /// `scan-only`.
    ScanOnly(ScanOnly),
    /// `whole-map`.
    WholeMap(Box<WholeMap>),
}

impl StrategyState {
    /// The strategy, exactly as it was saved.
    pub fn into_strategy(self) -> Box<dyn Strategy> {
        match self {
            Self::ViewImprovement(s) => s,
            Self::Corners(s) => s,
            Self::Frontier(s) => s,
            Self::RandomWalk(s) => s,
            Self::ScanOnly(s) => Box::new(s),
            Self::WholeMap(s) => s,
        }
    }
}
