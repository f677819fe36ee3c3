//! `timing.json`: how long a run's decisions took, overall and in buckets of consecutive moves,
//! so that a slowdown over a long run shows. Wall-clock, so not part of the summary.

/// `timing.json`: how long decisions took, milliseconds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Timing {
    /// Decisions timed (strategy moves, plus the final one that stopped the run).
    pub decisions: usize,
    /// Median decision time.
    pub planning_ms_median: f64,
    /// 99th percentile decision time.
    pub planning_ms_p99: f64,
    /// Longest decision.
    pub planning_ms_max: f64,
    /// Decision times by move bucket, in run order (at most [`TIMING_BUCKETS`] buckets of
    /// equal size): whether decisions slow down over a long run.
    pub buckets: Vec<TimingBucket>,
}

/// Most buckets in [`Timing::buckets`].
pub const TIMING_BUCKETS: usize = 20;

/// Decision times of a run of consecutive moves, milliseconds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TimingBucket {
    /// First move of the bucket (0 = the first move after the initial scan).
    pub first_move: usize,
    /// Moves in the bucket.
    pub moves: usize,
    /// Mean decision time.
    pub mean_ms: f64,
    /// Median decision time.
    pub median_ms: f64,
    /// Longest decision.
    pub max_ms: f64,
}

impl Timing {
    pub(crate) fn from_samples(samples: &[f64]) -> Self {
        let sorted = |s: &[f64]| {
            let mut v = s.to_vec();
            v.sort_by(f64::total_cmp);
            v
        };
        let q = |v: &[f64], p: f64| crate::stats::quantile_of_sorted(v, p).unwrap_or(0.0);
        let v = sorted(samples);
        let size = samples.len().div_ceil(TIMING_BUCKETS).max(1);
        let buckets = samples
            .chunks(size)
            .enumerate()
            .map(|(i, chunk)| {
                let c = sorted(chunk);
                TimingBucket {
                    first_move: i * size,
                    moves: c.len(),
                    mean_ms: c.iter().sum::<f64>() / c.len() as f64,
                    median_ms: q(&c, 0.5),
                    max_ms: q(&c, 1.0),
                }
            })
            .collect();
        Self {
            decisions: v.len(),
            planning_ms_median: q(&v, 0.5),
            planning_ms_p99: q(&v, 0.99),
            planning_ms_max: q(&v, 1.0),
            buckets,
        }
    }
}
