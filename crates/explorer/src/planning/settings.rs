//! The whole-map planner's settings, with their defaults and the reason for each.

use super::motion::MotionModel;
use serde::{Deserialize, Serialize};

/// At most this many targets are ordered by the tour of a decision.
pub const TOUR_SIZE: usize = 8;

/// Settings of the whole-map planner. Defaults are documented per field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSettings {
    /// Seconds per move (default [`MotionModel::default`]).
    pub motion: MotionModel,
    /// Half-life of the utility's time discount, seconds (default 30: 9 m at 0.3 m/s).
    pub half_life_s: f64,
    /// Unseen area a view must reveal to be informative, m² (default 0.5, eight cells).
    pub min_new_m2: f64,
    /// Normalised obstacle-view improvement Ĩo that makes a view informative (default 0.05).
    pub min_io_n: f64,
    /// The smallest gain worth a trip (default 0.01: a side divided by 10 twice).
    pub min_gain: f64,
    /// Cap on relative obstacle importance Oi / 100 (default 10).
    pub max_importance_ratio: f64,
    /// Nearest stand-off of an obstacle viewpoint, metres (default 0.6).
    pub standoff_min_m: f64,
    /// Farthest stand-off of an obstacle viewpoint, metres (default 3.0).
    pub standoff_max_m: f64,
    /// An obstacle viewpoint moves to the nearest reachable cell within this, metres
    /// (default 0.75).
    pub snap_m: f64,
    /// Longest drive of one move, metres (default 2.0): the map grows, and the plan is
    /// checked, after every move on the way.
    pub max_leg_m: f64,
    /// Targets whose utility is at least this share of the best one's are ordered by the tour
    /// (default 0.5).
    pub competitive_ratio: f64,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            motion: MotionModel::default(),
            half_life_s: 30.0,
            min_new_m2: 0.5,
            min_io_n: 0.05,
            min_gain: 0.01,
            max_importance_ratio: 10.0,
            standoff_min_m: 0.6,
            standoff_max_m: 3.0,
            snap_m: 0.75,
            max_leg_m: 2.0,
            competitive_ratio: 0.5,
        }
    }
}
