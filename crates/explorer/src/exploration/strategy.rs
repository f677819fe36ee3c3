//! The seam between the explorer and the ways of choosing a move.

use super::{ExplorerConfig, Termination};
use crate::region::Region;
use crate::robot::Move;
use crate::world_map::{FeatureId, WorldMap};
use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2};

/// What a strategy may look at: the explorer's own knowledge, never ground truth.
#[derive(Debug, Clone, Copy)]
pub struct StrategyContext<'a> {
    /// Settings.
    pub config: &'a ExplorerConfig,
    /// The explorable region.
    pub region: &'a Region,
    /// The world map.
    pub map: &'a WorldMap,
    /// Floor proven free (see [`crate::free_space`]).
    pub free: &'a crate::free_space::FreeSpace,
    /// The robot's pose estimate.
    pub robot: Pose,
    /// Camera poses of every view so far.
    pub views: &'a [Pose],
    /// Robot poses after every move.
    pub path: &'a [Pose],
}

/// A decided move and why.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Decision {
    /// The move.
    pub mv: Move,
    /// A short label: the strategy or phase that chose it.
    pub label: String,
    /// The obstacle (construction line) the move views, if any.
    pub obstacle: Option<(FeatureId, FeatureId)>,
    /// The target position of the robot, metres.
    pub target: Option<Vec2>,
    /// The score the strategy maximised.
    pub score: f64,
    /// Named parts of the score (e.g. Io, Ia, Ip, Oi), for logs and plots.
    pub parts: Vec<(String, f64)>,
    /// Candidates considered.
    pub candidates: usize,
}

impl Decision {
    /// The named part of the score, if the strategy reported it.
    pub fn part(&self, name: &str) -> Option<f64> {
        self.parts.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }
}

/// A way of choosing the next move after the initial scan.
pub trait Strategy {
    /// The name used on the command line and in outputs.
    fn name(&self) -> &str;

    /// The next move, or why the exploration should end.
    fn decide(&mut self, ctx: &StrategyContext<'_>) -> Result<Decision, Termination>;
}

/// The strategy of the first runnable job: stop after the initial scan.
#[derive(Debug, Clone, Copy, Default)]
pub struct ScanOnly;

impl Strategy for ScanOnly {
    fn name(&self) -> &str {
        "scan-only"
    }

    fn decide(&mut self, _ctx: &StrategyContext<'_>) -> Result<Decision, Termination> {
        Err(Termination::InitialScan)
    }
}
