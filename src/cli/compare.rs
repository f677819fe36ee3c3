//! `vantage compare RUN_DIR... --out F.png`: the coverage curves of several runs in one figure
//! (the thesis' Fig 4.18 compares its strategies this way).

use anyhow::{Context, Result, bail};
use clap::Args;
use std::path::PathBuf;
use vantage::plot::coverage::{CoverageSeries, draw_comparison};

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Run directories (each with a summary.json written by `vantage explore`).
    #[arg(required = true)]
    runs: Vec<PathBuf>,
    /// Output picture.
    #[arg(long, default_value = "compare.png")]
    out: PathBuf,
    /// Title of the figure.
    #[arg(
        long,
        default_value = "area (solid) and obstacles (dashed) seen against distance"
    )]
    title: String,
}

pub fn compare(args: CompareArgs) -> Result<()> {
    let mut labels = Vec::new();
    let mut points = Vec::new();
    for dir in &args.runs {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let v: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
        let Some(curve) = v.get("curve").and_then(|c| c.as_array()) else {
            bail!(
                "{}: field `curve` missing (written by an older vantage?)",
                path.display()
            );
        };
        let mut pts = Vec::with_capacity(curve.len());
        for (i, row) in curve.iter().enumerate() {
            let num = |k: usize| row.get(k).and_then(|x| x.as_f64());
            match (num(0), num(1), num(2)) {
                (Some(d), Some(a), Some(o)) if d.is_finite() && a.is_finite() && o.is_finite() => {
                    pts.push((d, a, o))
                }
                _ => bail!(
                    "{}: curve[{i}] is not [distance, area, obstacles, ...]",
                    path.display()
                ),
            }
        }
        let label = format!(
            "{} {}",
            v.get("scene").and_then(|s| s.as_str()).unwrap_or("?"),
            v.get("strategy").and_then(|s| s.as_str()).unwrap_or("?")
        );
        labels.push(label);
        points.push(pts);
    }
    let series: Vec<CoverageSeries<'_>> = labels
        .iter()
        .zip(points)
        .map(|(l, p)| CoverageSeries {
            label: l,
            points: p,
        })
        .collect();
    draw_comparison(&args.title, &series, &args.out)?;
    outln!("{}", args.out.display());
    Ok(())
}
