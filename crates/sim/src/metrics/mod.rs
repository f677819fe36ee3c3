//! Ground-truth metrics (docs/design.md §5). These read the scene and the explorer's world map
//! side by side; nothing here feeds back into a decision.
//!
//! - **area seen %** ([`coverage`]): the share of the *available* area — free space in the
//!   region that some reachable pose can see — that has fallen inside the camera's field of
//!   view, unoccluded, at least once.
//! - **obstacles seen %** ([`obstacles`]): the share of observable ground-truth walls that the
//!   world map represents correctly: both end features mapped within tolerance and the line
//!   between them kept as an obstacle (Co ≥ 0.7).

pub mod coverage;
pub mod obstacles;

pub use coverage::{CoverageConfig, CoverageGrid};
pub use obstacles::{ObstacleScore, score_obstacles};
