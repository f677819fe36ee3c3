//! Pictures of the vision map builder (thesis Figs 2.9 and 2.10): the accumulator, the features
//! with their 2.5σ error ellipses shaded by `Cf`, and the shrinking covariance areas.

use super::canvas::{DEFAULT_SIZE_PX, MapCanvas, dimensions, save_png};
use super::{FONT, ensure_font, style};
use anyhow::{Result, anyhow};
use plotters::prelude::*;
use std::path::Path;
use vantage_explorer::vision::MappedFeature;
use vantage_explorer::vision::accumulator::Accumulator;
use vantage_geometry::{Pose, Vec2};
use vantage_scene::Scene;

/// The points of a feature's `sigmas`-σ error ellipse.
pub fn ellipse_points(f: &MappedFeature, sigmas: f64, n: usize) -> Vec<Vec2> {
    let c = f.covariance;
    let angle = 0.5 * (2.0 * c[0][1]).atan2(c[0][0] - c[1][1]);
    let (l1, l2) = vantage_explorer::linalg::eigenvalues2(&c);
    let (a, b) = (l1.max(0.0).sqrt() * sigmas, l2.max(0.0).sqrt() * sigmas);
    let (u, v) = (Vec2::from_angle(angle), Vec2::from_angle(angle).perp());
    (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            f.position + u * (a * t.cos()) + v * (b * t.sin())
        })
        .collect()
}

/// Grey level for a confidence: darker = more confident (Fig 2.9).
fn grey_of_cf(cf: f64) -> RGBColor {
    let g = (220.0 - 200.0 * cf.clamp(0.0, 1.0)).round() as u8;
    RGBColor(g, g, g)
}

/// One snapshot of Fig 2.9: accumulator evidence (heat), features (2.5σ ellipses shaded by Cf),
/// ground truth when known, the camera path so far.
pub fn draw_snapshot(
    out: &Path,
    title: &str,
    bounds: (Vec2, Vec2),
    scene: Option<&Scene>,
    accumulator: &Accumulator,
    features: &[MappedFeature],
    path: &[Pose],
) -> Result<()> {
    let (lo, hi) = bounds;
    let (w, h) = dimensions(lo, hi, DEFAULT_SIZE_PX);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let canvas = MapCanvas::new(&mut buf, w, h, lo, hi, title)?;
        if let Some(s) = scene {
            super::scene::draw_ground_truth(&canvas, s, RGBColor(170, 170, 170))?;
        }
        let cells = accumulator.cells_sorted();
        let max = cells.iter().map(|(_, c)| c.evidence).fold(0.0, f64::max);
        let half = accumulator.config().cell_m / 2.0;
        if max > 0.0 {
            for (k, c) in &cells {
                let t = (c.evidence / max).sqrt().clamp(0.0, 1.0);
                if t < 0.05 {
                    continue;
                }
                let colour = RGBColor(255, (230.0 * (1.0 - t)) as u8, (120.0 * (1.0 - t)) as u8);
                let centre = accumulator.cell_centre(*k);
                canvas.rect(
                    centre - Vec2::splat(half),
                    centre + Vec2::splat(half),
                    colour,
                )?;
            }
        }
        for f in features.iter().filter(|f| f.cf > 0.0) {
            let g = grey_of_cf(f.cf);
            let pts = ellipse_points(f, 2.5, 32);
            canvas.polygon(&pts, g.mix(0.6))?;
            for (i, a) in pts.iter().enumerate() {
                canvas.line(*a, pts[(i + 1) % pts.len()], g, 1)?;
            }
            canvas.circle(f.position, 0.02, style::FEATURE, true)?;
        }
        for pair in path.windows(2) {
            canvas.line(pair[0].position, pair[1].position, style::PATH, 2)?;
        }
        if let Some(p) = path.last() {
            canvas.line(p.position, p.position + p.direction() * 0.4, style::PATH, 2)?;
        }
        canvas.finish()?;
    }
    save_png(out, buf, w, h)
}

/// Fig 2.10: the 2.5σ covariance area of some features against the frame number.
pub fn draw_covariance_areas(
    out: &Path,
    title: &str,
    series: &[(u32, Vec<(usize, f64)>)],
) -> Result<()> {
    ensure_font();
    let (w, h) = (800u32, 500u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| anyhow!("drawing failed: {e}"))?;
        let max_frame = series
            .iter()
            .flat_map(|(_, s)| s.iter().map(|p| p.0))
            .max()
            .unwrap_or(1)
            .max(1);
        let max_area = series
            .iter()
            .flat_map(|(_, s)| s.iter().map(|p| p.1 * 1e4))
            .fold(0.0, f64::max)
            .max(1e-6);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, 20))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0usize..max_frame, 0.0..max_area * 1.05)
            .map_err(|e| anyhow!("drawing failed: {e}"))?;
        chart
            .configure_mesh()
            .x_desc("frame")
            .y_desc("2.5σ ellipse area (cm²)")
            .label_style((FONT, 14))
            .draw()
            .map_err(|e| anyhow!("drawing failed: {e}"))?;
        let colours = [
            RGBColor(200, 30, 30),
            RGBColor(20, 60, 220),
            RGBColor(0, 150, 60),
        ];
        for (i, (id, s)) in series.iter().enumerate() {
            let colour = colours[i % colours.len()];
            chart
                .draw_series(LineSeries::new(
                    s.iter().map(|(f, a)| (*f, a * 1e4)),
                    colour.stroke_width(2),
                ))
                .map_err(|e| anyhow!("drawing failed: {e}"))?
                .label(format!("feature {id}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        }
        chart
            .configure_series_labels()
            .label_font((FONT, 14))
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()
            .map_err(|e| anyhow!("drawing failed: {e}"))?;
        root.present().map_err(|e| anyhow!("drawing failed: {e}"))?;
    }
    save_png(out, buf, w, h)
}
