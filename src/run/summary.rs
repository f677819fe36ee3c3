//! `summary.json`: the numbers of a run. Nothing that varies between identical runs (wall-clock
//! times) goes here, so two runs with the same arguments write identical files.

use super::RunSpec;
use serde::{Deserialize, Serialize};
use vantage_explorer::exploration::{Decision, Explorer, Termination};
use vantage_geometry::Pose;
use vantage_sim::metrics::{CoverageGrid, ObstacleScore};

/// One executed move.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MoveRecord {
    /// Position in the run, from 0 (initial scan rotations included).
    pub index: usize,
    /// True for the rotations of the initial scan.
    pub scan: bool,
    /// What was decided and why.
    pub decision: Decision,
    /// True robot pose after the move.
    pub true_pose: Pose,
    /// The explorer's estimate after the move.
    pub estimated_pose: Pose,
    /// The drive stopped at a wall.
    pub collided: bool,
    /// Cumulative distance driven, metres.
    pub distance_m: f64,
    /// Cumulative time by the run's motion model, seconds (the views' included).
    #[serde(default)]
    pub time_s: f64,
    /// Cumulative rotation, radians.
    pub rotation_rad: f64,
    /// Area seen after the move, percent of the available area.
    pub area_seen_pct: f64,
    /// Obstacles seen after the move, percent of the observable walls.
    pub obstacles_seen_pct: f64,
    /// World features created by the view after the move.
    pub new_features: usize,
    /// The explorer's own position standard deviation after the move (and its view's pose
    /// correction), metres: what it believed its error to be, beside `true_pose`.
    #[serde(default)]
    pub position_sigma_m: f64,
    /// The explorer's heading standard deviation after the move, radians.
    #[serde(default)]
    pub heading_sigma_rad: f64,
}

/// The summary of a run.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// Strategy name.
    pub strategy: String,
    /// Sensor mode.
    pub sensor: String,
    /// Seed.
    pub seed: u64,
    /// Moves chosen by the strategy (after the initial scan).
    pub moves: usize,
    /// Views taken (the initial scan's included).
    pub views: usize,
    /// Distance driven, metres.
    pub distance_m: f64,
    /// Time the run took by its motion model (turns, drives and views), seconds.
    pub time_s: f64,
    /// Total rotation, radians.
    pub rotation_rad: f64,
    /// Area seen, percent of the available area.
    pub area_seen_pct: f64,
    /// Available area, m².
    pub available_area_m2: f64,
    /// Obstacles seen, percent of the observable walls.
    pub obstacles_seen_pct: f64,
    /// Observable walls.
    pub observable_walls: usize,
    /// Correctly mapped walls.
    pub correct_walls: usize,
    /// World features at the end.
    pub features: usize,
    /// Construction lines at the end.
    pub lines: usize,
    /// Lines with Co ≥ 0.7 at the end.
    pub obstacle_lines: usize,
    /// Drives stopped by a wall (must be zero).
    pub collisions: usize,
    /// Why the run ended.
    pub terminated: Termination,
    /// Error of the final pose estimate, metres.
    pub final_pose_error_m: f64,
    /// Pose corrections the explorer made against its map (0 with perfect odometry).
    pub pose_corrections: usize,
    /// Distance (metres) at which the area seen first reached 90, 95 and 99 % (null if never).
    pub distance_to_pct: DistanceToPct,
    /// Time (seconds) at which the area seen first reached 90, 95 and 99 % (null if never).
    pub time_to_pct: DistanceToPct,
    /// Per move after the initial scan: [distance_m, area_seen_pct, obstacles_seen_pct, IJ,
    /// Ĩo, Ĩa, Ĩp] (the scores of the chosen candidate; 0 where a strategy has none).
    pub curve: Vec<[f64; 7]>,
}

/// Distances (or times) at which coverage thresholds were first reached.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DistanceToPct {
    /// Area seen ≥ 90 %.
    #[serde(rename = "90")]
    pub p90: Option<f64>,
    /// Area seen ≥ 95 %.
    #[serde(rename = "95")]
    pub p95: Option<f64>,
    /// Area seen ≥ 99 %.
    #[serde(rename = "99")]
    pub p99: Option<f64>,
}

impl DistanceToPct {
    /// From (distance or time, area %) pairs in order.
    pub fn from_curve(points: impl Iterator<Item = (f64, f64)> + Clone) -> Self {
        let first = |t: f64| points.clone().find(|(_, a)| *a >= t).map(|(d, _)| d);
        Self {
            p90: first(90.0),
            p95: first(95.0),
            p99: first(99.0),
        }
    }
}

impl Summary {
    #[allow(clippy::too_many_arguments)] // assembling the record from the loop's accumulators
    pub(super) fn new(
        spec: &RunSpec,
        strategy: &str,
        explorer: &Explorer,
        coverage: &CoverageGrid,
        obstacles: &ObstacleScore,
        moves: &[MoveRecord],
        strategy_moves: usize,
        distance_m: f64,
        time_s: f64,
        rotation_rad: f64,
        collisions: usize,
        initial_area_pct: f64,
        terminated: Termination,
    ) -> Self {
        let final_true = moves
            .last()
            .map(|m| m.true_pose)
            .unwrap_or(spec.scene.start);
        let round = |v: f64, digits: i32| {
            let k = 10f64.powi(digits);
            (v * k).round() / k
        };
        // The initial scan drives nothing: its coverage counts as reached at 0 m. It takes
        // time, so the time curve starts at the first view (0 s) and goes move by move.
        let scan_end = moves
            .iter()
            .rev()
            .find(|m| m.scan)
            .map_or(0.0, |m| m.area_seen_pct);
        Self {
            scene: spec.scene.name.clone(),
            strategy: strategy.to_string(),
            sensor: spec.settings.sensor_name().into(),
            seed: spec.settings.seed,
            moves: strategy_moves,
            views: explorer.views().len(),
            distance_m: round(distance_m, 4),
            time_s: round(time_s, 4),
            rotation_rad: round(rotation_rad, 4),
            area_seen_pct: round(coverage.area_seen_pct(), 3),
            available_area_m2: round(coverage.available_m2(), 3),
            obstacles_seen_pct: round(obstacles.pct, 3),
            observable_walls: obstacles.observable,
            correct_walls: obstacles.correct,
            features: explorer.map().features().len(),
            lines: explorer.map().lines().count(),
            obstacle_lines: explorer.map().obstacles().count(),
            collisions,
            terminated,
            final_pose_error_m: round(
                (explorer.robot_estimate().position - final_true.position).length(),
                6,
            ),
            pose_corrections: explorer.corrections(),
            distance_to_pct: DistanceToPct::from_curve(
                std::iter::once((0.0, scan_end)).chain(
                    moves
                        .iter()
                        .map(|m| (round(m.distance_m, 4), m.area_seen_pct)),
                ),
            ),
            time_to_pct: DistanceToPct::from_curve(
                std::iter::once((0.0, initial_area_pct))
                    .chain(moves.iter().map(|m| (round(m.time_s, 4), m.area_seen_pct))),
            ),
            curve: moves
                .iter()
                .filter(|m| !m.scan)
                .map(|m| {
                    let part = |name: &str| m.decision.part(name).unwrap_or(0.0);
                    [
                        round(m.distance_m, 4),
                        round(m.area_seen_pct, 3),
                        round(m.obstacles_seen_pct, 3),
                        part("IJ"),
                        round(part("Io_n"), 6),
                        round(part("Ia_n"), 6),
                        round(part("Ip_n"), 6),
                    ]
                })
                .collect(),
        }
    }
}
