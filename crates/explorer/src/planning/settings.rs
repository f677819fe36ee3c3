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
    /// Weight of Ĩo in the gain (default 1, eq 5.1's sum; 0 scores a view by the area it
    /// would show only, an ablation for comparing with the area-only frontier peers).
    pub io_weight: f64,
    /// Relative Oi of a frontier viewpoint with the floor boundary (default 10, the cap of a
    /// side's: the unseen floor is what the pioneering instinct seeks; 1 counts a frontier as
    /// a side never seen, as it always counts with the corner camera alone).
    pub frontier_importance_ratio: f64,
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
            io_weight: 1.0,
            frontier_importance_ratio: 10.0,
            standoff_min_m: 0.6,
            standoff_max_m: 3.0,
            snap_m: 0.75,
            max_leg_m: 2.0,
            competitive_ratio: 0.5,
        }
    }
}

/// A setting [`PlannerSettings::with_overrides`] takes: its name and its field.
type Field = (&'static str, fn(&mut PlannerSettings) -> &mut f64);

/// The settings [`PlannerSettings::with_overrides`] takes, in field order (the motion model
/// has its own option).
const FIELDS: [Field; 12] = [
    ("half_life_s", |s| &mut s.half_life_s),
    ("min_new_m2", |s| &mut s.min_new_m2),
    ("min_io_n", |s| &mut s.min_io_n),
    ("min_gain", |s| &mut s.min_gain),
    ("max_importance_ratio", |s| &mut s.max_importance_ratio),
    ("io_weight", |s| &mut s.io_weight),
    ("frontier_importance_ratio", |s| {
        &mut s.frontier_importance_ratio
    }),
    ("standoff_min_m", |s| &mut s.standoff_min_m),
    ("standoff_max_m", |s| &mut s.standoff_max_m),
    ("snap_m", |s| &mut s.snap_m),
    ("max_leg_m", |s| &mut s.max_leg_m),
    ("competitive_ratio", |s| &mut s.competitive_ratio),
];

impl PlannerSettings {
    /// These settings with `NAME=VALUE` pairs, comma separated, put in place (the motion
    /// model has its own option). The error names the pair at fault.
    pub fn with_overrides(mut self, text: &str) -> Result<Self, String> {
        let mut given: Vec<&str> = Vec::new();
        for pair in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (name, value) = pair
                .split_once('=')
                .ok_or_else(|| format!("`{pair}` is not NAME=VALUE"))?;
            let (name, value) = (name.trim(), value.trim());
            let v: f64 = value
                .parse()
                .map_err(|_| format!("{name}: `{value}` is not a number"))?;
            let Some((_, field)) = FIELDS.iter().find(|(n, _)| *n == name) else {
                let known: Vec<&str> = FIELDS.iter().map(|(n, _)| *n).collect();
                return Err(format!(
                    "unknown setting `{name}`; known: {}",
                    known.join(", ")
                ));
            };
            if given.contains(&name) {
                return Err(format!("{name} is given twice"));
            }
            given.push(name);
            *field(&mut self) = v;
        }
        self.check()?;
        Ok(self)
    }

    /// Every setting finite and in its range; the error names the first that is not.
    pub fn check(&self) -> Result<(), String> {
        let positive = [
            ("half_life_s", self.half_life_s),
            ("max_leg_m", self.max_leg_m),
            ("standoff_max_m", self.standoff_max_m),
            ("max_importance_ratio", self.max_importance_ratio),
            ("frontier_importance_ratio", self.frontier_importance_ratio),
        ];
        let non_negative = [
            ("min_new_m2", self.min_new_m2),
            ("min_io_n", self.min_io_n),
            ("min_gain", self.min_gain),
            ("io_weight", self.io_weight),
            ("standoff_min_m", self.standoff_min_m),
            ("snap_m", self.snap_m),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be a positive number, got {v}"));
            }
        }
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} must be a non-negative number, got {v}"));
            }
        }
        if self.standoff_min_m > self.standoff_max_m {
            return Err(format!(
                "standoff_min_m ({}) must not exceed standoff_max_m ({})",
                self.standoff_min_m, self.standoff_max_m
            ));
        }
        if !(self.competitive_ratio > 0.0 && self.competitive_ratio <= 1.0) {
            return Err(format!(
                "competitive_ratio must lie in (0, 1], got {}",
                self.competitive_ratio
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_set_named_fields_and_name_the_pair_at_fault() {
        let s = PlannerSettings::default()
            .with_overrides("max_importance_ratio=1, half_life_s=15")
            .expect("valid");
        let expected = PlannerSettings {
            max_importance_ratio: 1.0,
            half_life_s: 15.0,
            ..PlannerSettings::default()
        };
        assert_eq!(s, expected);
        let err = |t: &str| PlannerSettings::default().with_overrides(t).unwrap_err();
        assert!(err("speed=2").contains("unknown setting `speed`"));
        assert!(err("half_life_s").contains("NAME=VALUE"));
        assert!(err("snap_m=far").contains("snap_m"));
        assert!(err("half_life_s=0").contains("half_life_s must be a positive"));
        assert!(err("min_gain=NaN").contains("min_gain"));
        assert!(err("standoff_min_m=4").contains("standoff_min_m"));
        assert!(err("competitive_ratio=1.5").contains("competitive_ratio"));
        assert!(err("snap_m=1,snap_m=2").contains("snap_m is given twice"));
    }
}
