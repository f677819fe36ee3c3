//! The bench report: `summary.md` (per-strategy quartiles) and `coverage.png` (median curves).
//!
//! Quartiles are of the runs that reached a threshold; the table says how many did. A run that
//! never reached 95 % is not given a made-up distance (the count shows it instead).

use super::BenchRecord;
use crate::plot::coverage::{CoverageSeries, draw_coverage_panel};
use crate::plot::ensure_font;
use crate::stats::{quantile, quantile_of_sorted, sorted_finite};
use anyhow::{Result, anyhow};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Quartiles (q1, median, q3) of the finite values ([`crate::stats::quantile_of_sorted`]);
/// None for no values.
pub fn quartiles(values: &[f64]) -> Option<(f64, f64, f64)> {
    let v = sorted_finite(values);
    let q = |p: f64| quantile_of_sorted(&v, p);
    Some((q(0.25)?, q(0.5)?, q(0.75)?))
}

fn cell(values: &[f64], total: usize, digits: usize) -> String {
    match quartiles(values) {
        None => format!("— (0/{total})"),
        Some((a, m, b)) if values.len() == total => {
            format!("{m:.digits$} [{a:.digits$}–{b:.digits$}]")
        }
        Some((a, m, b)) => {
            format!(
                "{m:.digits$} [{a:.digits$}–{b:.digits$}] ({}/{total})",
                values.len()
            )
        }
    }
}

/// Per-strategy statistics of the records, one Markdown table.
pub fn summary_markdown(records: &[BenchRecord], strategies: &[String]) -> String {
    let mut out = String::new();
    let scenes: std::collections::BTreeSet<&str> =
        records.iter().map(|r| r.scene.as_str()).collect();
    let _ = writeln!(out, "# Bench summary\n");
    let _ = writeln!(
        out,
        "{} runs; scenes: {}.\n\nMedian [q1–q3] over runs; `(k/n)`: only k of n runs reached the \
         threshold. Distances in metres; times (t→) in seconds of the run's motion model \
         (turns and drives at the robot's rates, one view per move; `vantage explore --help`, \
         `--motion`); decision time in ms (median of each run's median). Failures: runs that \
         errored or collided.\n",
        records.len(),
        scenes.iter().copied().collect::<Vec<_>>().join(", ")
    );
    let rules: std::collections::BTreeSet<&str> = records.iter().map(BenchRecord::rule).collect();
    let rules: Vec<&str> = rules.into_iter().collect();
    let sensors: std::collections::BTreeSet<&str> =
        records.iter().map(BenchRecord::sensor).collect();
    let sensors: Vec<&str> = sensors.into_iter().collect();
    let motions: std::collections::BTreeSet<String> =
        records.iter().map(BenchRecord::motion_text).collect();
    let motions: Vec<String> = motions.into_iter().collect();
    let _ = writeln!(
        out,
        "Path rule: {}. Sensor: {}. Motion model: {}.\n",
        rules.join(", "),
        sensors.join(", "),
        motions.join("; ")
    );
    let _ = writeln!(
        out,
        "| strategy | runs | d→90 % | d→95 % | d→99 % | t→90 % | t→95 % | t→99 % | final area % | moves | decision ms | collisions | failures |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for s in strategies {
        let rs: Vec<&BenchRecord> = records.iter().filter(|r| &r.strategy == s).collect();
        if rs.is_empty() {
            continue;
        }
        let n = rs.len();
        let pick = |f: fn(&BenchRecord) -> Option<f64>| -> Vec<f64> {
            rs.iter().filter_map(|r| f(r)).collect()
        };
        let _ = writeln!(
            out,
            "| {s} | {n} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            cell(&pick(|r| r.distance_to_90), n, 1),
            cell(&pick(|r| r.distance_to_95), n, 1),
            cell(&pick(|r| r.distance_to_99), n, 1),
            cell(&pick(|r| r.time_to_90), n, 0),
            cell(&pick(|r| r.time_to_95), n, 0),
            cell(&pick(|r| r.time_to_99), n, 0),
            cell(&pick(|r| Some(r.area_seen_pct)), n, 1),
            cell(&pick(|r| Some(r.moves as f64)), n, 0),
            cell(&pick(|r| Some(r.planning_ms_median)), n, 2),
            rs.iter().map(|r| r.collisions).sum::<usize>(),
            rs.iter().filter(|r| r.failed()).count(),
        );
    }
    out.push_str(&per_scene_markdown(
        records,
        strategies,
        &scenes,
        "Median distance to 95 % per scene (m)",
        |r| r.distance_to_95,
        1,
    ));
    out.push_str(&per_scene_markdown(
        records,
        strategies,
        &scenes,
        "Median time to 95 % per scene (s)",
        |r| r.time_to_95,
        0,
    ));
    out.push_str(&ratios_markdown(records, strategies));
    let errors: Vec<&BenchRecord> = records.iter().filter(|r| r.error.is_some()).collect();
    if !errors.is_empty() {
        let _ = writeln!(out, "\n## Errors\n");
        for r in errors {
            let _ = writeln!(
                out,
                "- {} / {} / seed {}: {}",
                r.scene,
                r.strategy,
                r.seed,
                r.error.as_deref().unwrap_or("")
            );
        }
    }
    out
}

/// One table of a per-run value (`value`, None when not reached) per scene and strategy:
/// the median [q1–q3] over the scene's runs that reached it.
fn per_scene_markdown(
    records: &[BenchRecord],
    strategies: &[String],
    scenes: &std::collections::BTreeSet<&str>,
    title: &str,
    value: fn(&BenchRecord) -> Option<f64>,
    digits: usize,
) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "\n## {title}\n");
    let mut header = "| scene |".to_string();
    let mut rule = "|---|".to_string();
    for s in strategies {
        header.push_str(&format!(" {s} |"));
        rule.push_str("---|");
    }
    let _ = writeln!(out, "{header}\n{rule}");
    for scene in scenes {
        let mut row = format!("| {scene} |");
        for s in strategies {
            let rs: Vec<&BenchRecord> = records
                .iter()
                .filter(|r| &r.strategy == s && r.scene == *scene)
                .collect();
            let v: Vec<f64> = rs.iter().filter_map(|r| value(r)).collect();
            row.push_str(&format!(" {} |", cell(&v, rs.len(), digits)));
        }
        let _ = writeln!(out, "{row}");
    }
    out
}

/// The reference strategies of the ratio table: the known-map bound and the classic peer.
pub const RATIO_REFERENCES: [&str; 2] = ["oracle", "frontier"];

/// Median distance to 95 % of a strategy's runs that reached it, and how many did of how many.
pub fn median_d95(records: &[BenchRecord], strategy: &str) -> (Option<f64>, usize, usize) {
    let rs: Vec<&BenchRecord> = records.iter().filter(|r| r.strategy == strategy).collect();
    let d: Vec<f64> = rs.iter().filter_map(|r| r.distance_to_95).collect();
    (quantile(&d, 0.5), d.len(), rs.len())
}

/// Per-scene ratios of `strategy`'s median distance to 95 % over `reference`'s, on the scenes
/// where both reached 95 %.
pub fn scene_ratios(records: &[BenchRecord], strategy: &str, reference: &str) -> Vec<f64> {
    let scenes: std::collections::BTreeSet<&str> =
        records.iter().map(|r| r.scene.as_str()).collect();
    let med = |s: &str, scene: &str| {
        let d: Vec<f64> = records
            .iter()
            .filter(|r| r.strategy == s && r.scene == scene)
            .filter_map(|r| r.distance_to_95)
            .collect();
        quantile(&d, 0.5)
    };
    scenes
        .into_iter()
        .filter_map(
            |scene| match (med(strategy, scene), med(reference, scene)) {
                (Some(a), Some(b)) if b > 1e-9 => Some(a / b),
                _ => None,
            },
        )
        .collect()
}

/// The ratio table: each strategy's median distance to 95 % over the oracle's and over
/// frontier's — as a ratio of the pooled medians, and as the median of per-scene ratios (scenes
/// where both reached 95 %, counted). Empty when neither reference is in the records.
pub fn ratios_markdown(records: &[BenchRecord], strategies: &[String]) -> String {
    let refs: Vec<&str> = RATIO_REFERENCES
        .iter()
        .copied()
        .filter(|r| records.iter().any(|x| x.strategy == *r))
        .collect();
    if refs.is_empty() {
        return String::new();
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\n## Distance to 95 % relative to the references\n\n`pooled`: the strategy's median \
         d→95 % (its runs that reached 95 %) over the reference's; `per scene`: the median over \
         scenes of the per-scene ratio, on the n scenes where both reached 95 %. Below 1: \
         shorter than the reference.\n"
    );
    let mut header = "| strategy | reached 95 % | median d→95 % |".to_string();
    let mut rule = "|---|---|---|".to_string();
    for r in &refs {
        header.push_str(&format!(" ÷ {r} pooled | ÷ {r} per scene (n) |"));
        rule.push_str("---|---|");
    }
    let _ = writeln!(out, "{header}\n{rule}");
    for s in strategies {
        let (m, k, n) = median_d95(records, s);
        if n == 0 {
            continue;
        }
        let mut row = format!(
            "| {s} | {k}/{n} | {} |",
            m.map_or("—".to_string(), |m| format!("{m:.1}"))
        );
        for r in &refs {
            let (rm, _, _) = median_d95(records, r);
            let pooled = match (m, rm) {
                (Some(a), Some(b)) if b > 1e-9 => format!("{:.2}", a / b),
                _ => "—".into(),
            };
            let per = scene_ratios(records, s, r);
            let per_scene = match quantile(&per, 0.5) {
                Some(med) => format!("{med:.2} ({})", per.len()),
                None => "— (0)".into(),
            };
            row.push_str(&format!(" {pooled} | {per_scene} |"));
        }
        let _ = writeln!(out, "{row}");
    }
    out
}

/// Area seen (%) of a run after driving `d` metres: the last point at or before `d` (a run
/// that ended earlier keeps its final value).
pub fn area_at(curve: &[[f64; 2]], d: f64) -> f64 {
    curve
        .iter()
        .take_while(|p| p[0] <= d)
        .last()
        .map_or(0.0, |p| p[1])
}

/// A strategy's median curve on `samples` distances from 0 to `max_d`.
pub fn median_curve(records: &[&BenchRecord], max_d: f64, samples: usize) -> Vec<(f64, f64)> {
    (0..=samples)
        .map(|k| {
            let d = max_d * k as f64 / samples.max(1) as f64;
            let values: Vec<f64> = records.iter().map(|r| area_at(&r.curve, d)).collect();
            (d, quantile(&values, 0.5).unwrap_or(0.0))
        })
        .collect()
}

/// `coverage.png`: one panel per scene (all scenes pooled when there are more than four),
/// each strategy's median area curve.
pub fn draw_median_coverage(
    records: &[BenchRecord],
    strategies: &[String],
    out: &Path,
) -> Result<()> {
    ensure_font();
    let scenes: Vec<String> = {
        let set: std::collections::BTreeSet<&str> =
            records.iter().map(|r| r.scene.as_str()).collect();
        set.into_iter().map(String::from).collect()
    };
    let panels: Vec<(String, Vec<&BenchRecord>)> = if scenes.len() <= 4 {
        scenes
            .iter()
            .map(|s| {
                (
                    s.clone(),
                    records.iter().filter(|r| &r.scene == s).collect(),
                )
            })
            .collect()
    } else {
        vec![(
            format!("{} scenes pooled", scenes.len()),
            records.iter().collect(),
        )]
    };
    let (w, ph) = (1000u32, 440u32);
    let h = ph * panels.len().max(1) as u32;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for ((title, rs), area) in panels.iter().zip(areas.iter()) {
            let max_d = rs
                .iter()
                .flat_map(|r| r.curve.last().map(|p| p[0]))
                .fold(1.0, f64::max);
            let series: Vec<CoverageSeries<'_>> = strategies
                .iter()
                .filter_map(|s| {
                    let of: Vec<&BenchRecord> = rs
                        .iter()
                        .copied()
                        .filter(|r| &r.strategy == s && r.error.is_none())
                        .collect();
                    (!of.is_empty()).then(|| CoverageSeries {
                        label: s.as_str(),
                        points: median_curve(&of, max_d, 200)
                            .into_iter()
                            .map(|(d, a)| (d, a, 0.0))
                            .collect(),
                    })
                })
                .collect();
            draw_coverage_panel(
                area,
                &format!("{title}: median area seen against distance"),
                &series,
                false,
            )?;
        }
        root.present().map_err(|e| anyhow!("{e}"))?;
    }
    crate::plot::canvas::save_png(out, buf, w, h)
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // the expected values are inputs picked out exactly
mod tests {
    use super::*;

    #[test]
    fn quartiles_interpolate() {
        assert_eq!(quartiles(&[]), None);
        assert_eq!(quartiles(&[2.0]), Some((2.0, 2.0, 2.0)));
        assert_eq!(quartiles(&[4.0, 1.0, 3.0, 2.0, 5.0]), Some((2.0, 3.0, 4.0)));
    }

    #[test]
    fn area_at_holds_the_last_value() {
        let c = [[0.0, 50.0], [1.0, 70.0], [3.0, 90.0]];
        assert_eq!(area_at(&c, 0.5), 50.0);
        assert_eq!(area_at(&c, 2.9), 70.0);
        assert_eq!(area_at(&c, 10.0), 90.0);
    }

    fn rec(scene: &str, strategy: &str, d95: Option<f64>) -> BenchRecord {
        BenchRecord {
            scene: scene.into(),
            strategy: strategy.into(),
            seed: 1,
            error: None,
            terminated: "Converged".into(),
            moves: 1,
            distance_m: d95.unwrap_or(1.0),
            time_s: d95.map_or(10.0, |d| 10.0 * d),
            area_seen_pct: 99.0,
            obstacles_seen_pct: 0.0,
            collisions: 0,
            distance_to_90: d95,
            distance_to_95: d95,
            distance_to_99: None,
            time_to_90: d95.map(|d| 8.0 * d),
            time_to_95: d95.map(|d| 10.0 * d),
            time_to_99: None,
            decisions: 1,
            planning_ms_median: 0.0,
            planning_ms_p99: 0.0,
            wall_s: 0.0,
            curve: Vec::new(),
            path_rule: None,
            sensor: None,
            motion: None,
        }
    }

    #[test]
    fn ratios_to_the_references() {
        let records = vec![
            rec("a", "oracle", Some(10.0)),
            rec("b", "oracle", Some(20.0)),
            rec("a", "joint", Some(15.0)),
            rec("b", "joint", None),
            rec("a", "frontier", Some(30.0)),
            rec("b", "frontier", Some(30.0)),
        ];
        assert_eq!(median_d95(&records, "joint"), (Some(15.0), 1, 2));
        assert_eq!(scene_ratios(&records, "joint", "oracle"), vec![1.5]);
        assert_eq!(scene_ratios(&records, "frontier", "oracle"), vec![3.0, 1.5]);
        let names: Vec<String> = ["joint", "frontier", "oracle"].map(String::from).to_vec();
        let md = ratios_markdown(&records, &names);
        // joint: 15 / median(10, 20) = 1.00 pooled; 1.5 on the one scene both reached.
        assert!(
            md.contains("| joint | 1/2 | 15.0 | 1.00 | 1.50 (1) | 0.50 | 0.50 (1) |"),
            "{md}"
        );
        assert!(ratios_markdown(&records[2..4], &names).is_empty());
    }
}
