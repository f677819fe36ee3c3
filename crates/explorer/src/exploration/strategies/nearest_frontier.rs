//! `nearest-frontier`: Yamauchi's (1997) original rule — drive to the frontier closest along
//! the planned path, look round, repeat. The machinery (occupancy from the view memory,
//! frontiers, planning, blacklisting) is [`super::frontier`]'s; only the ranking differs.

use super::frontier::{FrontierCost, FrontierStrategy};

/// The `nearest-frontier` strategy.
pub fn nearest_frontier() -> FrontierStrategy {
    FrontierStrategy::new(FrontierCost::Nearest)
}
