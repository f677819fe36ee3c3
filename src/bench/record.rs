//! `results.jsonl`: one [`BenchRecord`] per finished run, appended as runs finish. Reading it
//! back is how a bench resumes (the runs already there are skipped) and how shards merge; a
//! line torn by a kill is cut off, so its run is simply run again.

use super::run_list::RunKey;
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;
use vantage_explorer::planning::MotionModel;

/// One line of `results.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchRecord {
    /// Scene name.
    pub scene: String,
    /// Strategy name.
    pub strategy: String,
    /// Seed.
    pub seed: u64,
    /// The run's error, if it failed (the numbers below are then zero).
    #[serde(default)]
    pub error: Option<String>,
    /// Why the run ended (Debug form of the termination).
    pub terminated: String,
    /// Strategy moves.
    pub moves: usize,
    /// Distance driven, metres.
    pub distance_m: f64,
    /// Time by the motion model, seconds (0 in records written before time was measured).
    #[serde(default)]
    pub time_s: f64,
    /// Area seen at the end, %.
    pub area_seen_pct: f64,
    /// Obstacles seen at the end, %.
    pub obstacles_seen_pct: f64,
    /// Collisions (must be zero).
    pub collisions: usize,
    /// Distance to 90 % area, metres.
    pub distance_to_90: Option<f64>,
    /// Distance to 95 % area, metres.
    pub distance_to_95: Option<f64>,
    /// Distance to 99 % area, metres.
    pub distance_to_99: Option<f64>,
    /// Time to 90 % area, seconds (absent in records written before time was measured).
    #[serde(default)]
    pub time_to_90: Option<f64>,
    /// Time to 95 % area, seconds.
    #[serde(default)]
    pub time_to_95: Option<f64>,
    /// Time to 99 % area, seconds.
    #[serde(default)]
    pub time_to_99: Option<f64>,
    /// Decisions timed.
    pub decisions: usize,
    /// Median decision time, ms (wall clock: varies between identical runs).
    pub planning_ms_median: f64,
    /// 99th percentile decision time, ms.
    pub planning_ms_p99: f64,
    /// Wall-clock time of the whole run, s.
    pub wall_s: f64,
    /// (distance m, area seen %) after every strategy move, starting after the initial scan.
    pub curve: Vec<[f64; 2]>,
    /// The explorers' path rule (`certified`, `certified-or-seen`); absent in records written
    /// before the rule existed, which used `certified-or-seen`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path_rule: Option<String>,
    /// The sensor (`corners`, `corners+floor`); absent in records written before the floor
    /// boundary existed, which used `corners`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor: Option<String>,
    /// The motion model the times are in; absent in records written before time was
    /// measured (their times are absent too).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionModel>,
}

impl BenchRecord {
    /// The path rule the run used (records from before the rule: the default).
    pub fn rule(&self) -> &str {
        self.path_rule
            .as_deref()
            .unwrap_or(vantage_explorer::exploration::PathRule::CertifiedOrSeen.name())
    }

    /// The sensor the run used (records from before the floor boundary: `corners`).
    pub fn sensor(&self) -> &str {
        self.sensor.as_deref().unwrap_or("corners")
    }

    /// The motion model of the record's times, in words (`not recorded` for records from
    /// before time was measured).
    pub fn motion_text(&self) -> String {
        self.motion
            .as_ref()
            .map_or_else(|| "not recorded".into(), describe_motion)
    }

    /// The run this record is of.
    pub fn key(&self) -> RunKey {
        RunKey {
            scene: self.scene.clone(),
            strategy: self.strategy.clone(),
            seed: self.seed,
        }
    }

    /// True when the run failed (an error) or collided.
    pub fn failed(&self) -> bool {
        self.error.is_some() || self.collisions > 0
    }
}

/// A motion model in words: drive speed, turn rate in °/s (to three decimals, so that a rate
/// given in °/s reads back as given) and time per view.
pub fn describe_motion(m: &MotionModel) -> String {
    let turn_dps = (m.turn_radps.to_degrees() * 1e3).round() / 1e3;
    format!(
        "{} m/s, {turn_dps} °/s, {} s per view",
        m.drive_mps, m.view_s
    )
}

/// Reads `results.jsonl` (missing file: no records). Lines that do not parse are an error.
pub fn read_results(path: &Path) -> Result<Vec<BenchRecord>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(n, l)| {
            serde_json::from_str(l)
                .with_context(|| format!("{}:{}: not a bench record", path.display(), n + 1))
        })
        .collect()
}

/// Cuts a last line without its newline off `results.jsonl`: the record a kill interrupted
/// while it was being appended (its run is simply run again). Complete lines are kept.
pub fn drop_torn_line(path: &Path) -> Result<()> {
    let text = match std::fs::read(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    if text.is_empty() || text.ends_with(b"\n") {
        return Ok(());
    }
    let keep = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    crate::output::write_atomic(path, &text[..keep])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_from_before_time_load_without_times() {
        let old = r#"{"scene":"basic","strategy":"joint","seed":1,"error":null,"terminated":"MaxMoves","moves":4,"distance_m":2.5,"area_seen_pct":40.0,"obstacles_seen_pct":30.0,"collisions":0,"distance_to_90":null,"distance_to_95":null,"distance_to_99":null,"decisions":4,"planning_ms_median":1.0,"planning_ms_p99":2.0,"wall_s":0.1,"curve":[[0.0,20.0]]}"#;
        let r: BenchRecord = serde_json::from_str(old).unwrap();
        assert!(r.time_s.abs() < f64::EPSILON);
        assert_eq!(
            (r.time_to_90, r.time_to_95, r.time_to_99),
            (None, None, None)
        );
        assert_eq!(r.motion, None);
        assert_eq!(r.motion_text(), "not recorded");
        let timed = BenchRecord {
            time_s: 12.5,
            time_to_90: Some(7.0),
            motion: Some(MotionModel::default()),
            ..r
        };
        let line = serde_json::to_string(&timed).unwrap();
        assert_eq!(serde_json::from_str::<BenchRecord>(&line).unwrap(), timed);
        assert_eq!(timed.motion_text(), "0.3 m/s, 45 °/s, 1 s per view");
    }
}
