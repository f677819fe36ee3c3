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
    /// What has been seen and from where (§4.3), current with the map and the views.
    pub memory: &'a crate::view_memory::ViewMemory,
    /// The robot's pose estimate.
    pub robot: Pose,
    /// Camera poses of every view so far.
    pub views: &'a [Pose],
    /// Robot poses after every move.
    pub path: &'a [Pose],
    /// The pose uncertainty since the last correction.
    pub uncertainty: crate::localisation::PoseUncertainty,
    /// Contact points of drives the bumper stopped: obstacles the map may lack.
    pub bumps: &'a [Vec2],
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
    /// The best candidates considered (at most [`MAX_CONSIDERED`], best first), for pictures of
    /// the decision (report.html, thesis Figs 4.9 and 5.3). Empty for strategies without
    /// scored candidates.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub considered: Vec<Considered>,
    /// Which part of the decided move this is: a robot that doubts its odometry turns and
    /// looks before it drives (see [`super::Explorer::next_move`]).
    #[serde(default, skip_serializing_if = "Leg::is_whole")]
    pub leg: Leg,
    /// The planned path from the robot to the target, as straight legs (points after the
    /// robot's position); empty for strategies that plan one move at a time.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub plan: Vec<Vec2>,
    /// The targets after this one, in the order the planner means to visit them.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tour: Vec<Vec2>,
}

/// A part of a decided move (see [`super::Explorer::next_move`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Leg {
    /// The whole move: rotate, drive, turn, then the view.
    #[default]
    Whole,
    /// The first leg of a move executed in legs (a rotation to look before driving, or the
    /// first step of a large turn), then a view that corrects the pose.
    First,
    /// A later leg of the same decision, planned from the corrected pose: another step of
    /// rotation, or the drive (and what is left of the turn).
    Continued,
}

impl Leg {
    /// True for [`Leg::Whole`].
    pub fn is_whole(&self) -> bool {
        *self == Leg::Whole
    }

    /// The name in `moves.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Leg::Whole => "whole",
            Leg::First => "first",
            Leg::Continued => "continued",
        }
    }
}

/// How many candidates a decision keeps in [`Decision::considered`].
pub const MAX_CONSIDERED: usize = 32;

/// One candidate a strategy considered: where it would have gone and how it scored.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Considered {
    /// Robot position after the candidate's move, metres (world frame).
    pub target: Vec2,
    /// World view heading after the move, radians.
    pub heading_rad: f64,
    /// The score the strategy maximises (finite).
    pub score: f64,
    /// The obstacle (construction line) the candidate views, if any.
    pub obstacle: Option<(FeatureId, FeatureId)>,
}

/// The best `MAX_CONSIDERED` of `scored`, best first. Non-finite scores are dropped; equal
/// scores keep their order in `scored` (generation order), so the list is deterministic.
pub fn top_considered(mut scored: Vec<Considered>) -> Vec<Considered> {
    scored.retain(|c| c.score.is_finite());
    // Stable: ties stay in generation order.
    scored.sort_by(|p, q| q.score.total_cmp(&p.score));
    scored.truncate(MAX_CONSIDERED);
    // Decisions are kept for the whole run (moves.csv, the replay): without this each would
    // hold the capacity of every candidate scored (≈ 5 kB a move on `complex`).
    scored.shrink_to_fit();
    scored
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

    /// The strategy's whole state (settings and memory) for a checkpoint, or `None` when this
    /// strategy cannot be saved (see [`super::strategy_state`]). The default is `None`, so a
    /// strategy defined outside this crate works unchanged but cannot be checkpointed.
    fn save_state(&self) -> Option<super::StrategyState> {
        None
    }
}

#[cfg(test)]
mod considered_tests {
    use super::*;

    fn c(score: f64, x: f64) -> Considered {
        Considered {
            target: Vec2::new(x, 0.0),
            score,
            ..Considered::default()
        }
    }

    #[test]
    fn top_considered_is_best_first_stable_and_bounded() {
        let mut list: Vec<Considered> = (0..100)
            .map(|i| c(f64::from(i % 10), f64::from(i)))
            .collect();
        list.push(c(f64::NAN, -1.0));
        list.push(c(f64::INFINITY, -2.0));
        let top = top_considered(list);
        assert_eq!(top.len(), MAX_CONSIDERED);
        assert!(top.iter().all(|c| c.score.is_finite()));
        assert!(top.windows(2).all(|w| w[0].score >= w[1].score));
        // The ten candidates scoring 9 come first, in generation order.
        let xs: Vec<f64> = top[..10].iter().map(|c| c.target.x).collect();
        assert_eq!(
            xs,
            (0..10).map(|k| f64::from(9 + 10 * k)).collect::<Vec<_>>()
        );
    }
}

/// A strategy that stops after the initial scan (§4.4): the map and memory of the scan alone.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct ScanOnly;

impl Strategy for ScanOnly {
    fn name(&self) -> &str {
        "scan-only"
    }

    fn decide(&mut self, _ctx: &StrategyContext<'_>) -> Result<Decision, Termination> {
        Err(Termination::InitialScan)
    }

    fn save_state(&self) -> Option<super::StrategyState> {
        Some(super::StrategyState::ScanOnly(*self))
    }
}
