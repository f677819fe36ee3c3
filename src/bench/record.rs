//! `results.jsonl`: one [`BenchRecord`] per finished run, appended as runs finish. Reading it
//! back is how a bench resumes (the runs already there are skipped) and how shards merge; a
//! line torn by a kill is cut off, so its run is simply run again.

use super::run_list::RunKey;
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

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
