//! `coverage.png`: area and obstacles seen against distance, and IJ against distance (the
//! thesis' Figures 4.18, 5.9, 5.13, 5.25).

use super::{FONT, ensure_font};
use crate::run::Summary;
use anyhow::{Result, anyhow};
use plotters::prelude::*;
use std::path::Path;

/// One labelled coverage curve: (distance m, area %, obstacles %).
pub struct CoverageSeries<'a> {
    /// Legend label.
    pub label: &'a str,
    /// Points.
    pub points: Vec<(f64, f64, f64)>,
}

use super::style::PALETTE;

/// Draws a run's coverage and joint-improvement curves.
pub fn draw_run_coverage(summary: &Summary, out: &Path) -> Result<()> {
    ensure_font();
    let (w, h) = (1000u32, 760u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let (top, bottom) = root.split_vertically(440);
        let pts: Vec<(f64, f64, f64)> = summary.curve.iter().map(|c| (c[0], c[1], c[2])).collect();
        let series = [CoverageSeries {
            label: "run",
            points: pts,
        }];
        draw_coverage_panel(
            &top,
            &format!(
                "{} · {}: seen against distance",
                summary.scene, summary.strategy
            ),
            &series,
            true,
        )?;
        let max_d = summary.curve.last().map_or(1.0, |c| c[0]).max(1.0);
        let ij: Vec<(f64, f64)> = summary
            .curve
            .iter()
            .map(|c| (c[0], c[3].max(1e-6)))
            .collect();
        let max_ij = ij.iter().map(|p| p.1).fold(1.0, f64::max);
        let mut chart = ChartBuilder::on(&bottom)
            .caption("joint improvement IJ of the chosen move", (FONT, 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..max_d, (1e-6..max_ij * 2.0).log_scale())
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .configure_mesh()
            .x_desc("distance travelled [m]")
            .y_desc("IJ")
            .label_style((FONT, 13))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .draw_series(LineSeries::new(ij, PALETTE[1].stroke_width(2)))
            .map_err(|e| anyhow!("{e}"))?;
        root.present().map_err(|e| anyhow!("{e}"))?;
    }
    super::canvas::save_png(out, buf, w, h)
}

/// Draws coverage curves (area solid, obstacles dashed when `obstacles`) onto an area.
pub fn draw_coverage_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    series: &[CoverageSeries<'_>],
    obstacles: bool,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let max_d = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold(1.0, f64::max);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..max_d * 1.02, 0.0..101.0)
        .map_err(|e| anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc("distance travelled [m]")
        .y_desc("seen [%]")
        .label_style((FONT, 13))
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    for (i, s) in series.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                s.points.iter().map(|p| (p.0, p.1)),
                c.stroke_width(2),
            ))
            .map_err(|e| anyhow!("{e}"))?
            .label(format!("{} area", s.label))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        if obstacles {
            let dashed: Vec<(f64, f64)> = s.points.iter().map(|p| (p.0, p.2)).collect();
            chart
                .draw_series(DashedLineSeries::new(dashed, 6, 4, c.stroke_width(1)))
                .map_err(|e| anyhow!("{e}"))?
                .label(format!("{} obstacles", s.label))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(1))
                });
        }
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    Ok(())
}

/// Draws several runs' coverage curves in one figure.
pub fn draw_comparison(title: &str, series: &[CoverageSeries<'_>], out: &Path) -> Result<()> {
    ensure_font();
    let (w, h) = (1000u32, 560u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        draw_coverage_panel(&root, title, series, true)?;
        root.present().map_err(|e| anyhow!("{e}"))?;
    }
    super::canvas::save_png(out, buf, w, h)
}
