//! Pictures for the next-best-viewpoint planner (thesis Ch 3): utility curves over θ (Fig 3.7,
//! `vantage nbv --plot`) and maps of θ and σθ over a test area (Figs 3.22, 3.23).

use super::canvas::save_png;
use super::{FONT, ensure_font};
use anyhow::{Result, anyhow};
use plotters::prelude::*;
use std::path::Path;

/// One curve of a line chart: a label and its points `(x, y)`.
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// Points in drawing order; non-finite points break the line.
    pub points: Vec<(f64, f64)>,
    /// Marked points (e.g. the optimum), drawn as dots.
    pub marks: Vec<(f64, f64)>,
}

use super::style::PALETTE;

fn err(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("drawing failed: {e}")
}

/// Draws curves on one chart and writes a PNG. Points outside `y_range` are clipped to it, so
/// poles (the spikes of Fig 3.7) show as vertical lines to the frame.
pub fn draw_curves(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
    x_range: (f64, f64),
    y_range: (f64, f64),
) -> Result<()> {
    ensure_font();
    let (w, h) = (1000u32, 640u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .draw()
            .map_err(err)?;
        let clip = |y: f64| y.clamp(y_range.0, y_range.1);
        for (i, c) in curves.iter().enumerate() {
            let colour = PALETTE[i % PALETTE.len()];
            // Split at non-finite points and at jumps across the whole range (poles).
            let mut pieces: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            let mut last: Option<f64> = None;
            for &(x, y) in &c.points {
                if !(x.is_finite() && y.is_finite()) {
                    pieces.push(Vec::new());
                    last = None;
                    continue;
                }
                if let Some(prev) = last
                    && (prev - y).abs() > (y_range.1 - y_range.0)
                    && prev.signum() != y.signum()
                {
                    if let Some(p) = pieces.last_mut() {
                        p.push((x, clip(prev.signum() * f64::INFINITY)));
                    }
                    pieces.push(vec![(x, clip(y.signum() * f64::INFINITY))]);
                }
                if let Some(p) = pieces.last_mut() {
                    p.push((x, clip(y)));
                }
                last = Some(y);
            }
            let mut first = true;
            for piece in pieces.into_iter().filter(|p| p.len() > 1) {
                let series = chart
                    .draw_series(LineSeries::new(piece, colour.stroke_width(2)))
                    .map_err(err)?;
                if first {
                    series.label(c.label.clone()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                    first = false;
                }
            }
            chart
                .draw_series(
                    c.marks
                        .iter()
                        .map(|&(x, y)| Circle::new((x, clip(y)), 5, colour.filled())),
                )
                .map_err(err)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 15))
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    save_png(path, buf, w, h)
}

/// A scalar field on a regular grid: `values[iy][ix]` at `(x0 + ix·step, y0 + iy·step)`; `None`
/// cells are undefined and drawn grey.
pub struct Field {
    /// x of the first column's centre, metres.
    pub x0: f64,
    /// y of the first row's centre, metres.
    pub y0: f64,
    /// Cell size, metres.
    pub step: f64,
    /// Rows of values (row 0 at `y0`).
    pub values: Vec<Vec<Option<f64>>>,
}

/// A blue–white–red or sequential colour for `t ∈ [0, 1]`.
fn colour_map(t: f64, diverging: bool) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let stops: &[(f64, (f64, f64, f64))] = if diverging {
        &[
            (0.0, (33.0, 102.0, 172.0)),
            (0.5, (247.0, 247.0, 247.0)),
            (1.0, (178.0, 24.0, 43.0)),
        ]
    } else {
        // Viridis, five stops.
        &[
            (0.0, (68.0, 1.0, 84.0)),
            (0.25, (59.0, 82.0, 139.0)),
            (0.5, (33.0, 145.0, 140.0)),
            (0.75, (94.0, 201.0, 98.0)),
            (1.0, (253.0, 231.0, 37.0)),
        ]
    };
    for w in stops.windows(2) {
        let (a, ca) = w[0];
        let (b, cb) = w[1];
        if t <= b {
            let u = (t - a) / (b - a);
            let mix = |x: f64, y: f64| (x + (y - x) * u).round() as u8;
            return RGBColor(mix(ca.0, cb.0), mix(ca.1, cb.1), mix(ca.2, cb.2));
        }
    }
    let (_, c) = stops[stops.len() - 1];
    RGBColor(c.0 as u8, c.1 as u8, c.2 as u8)
}

/// Draws a field as a coloured map with a colour bar, plus marked points (e.g. the corners),
/// and writes a PNG. `range` fixes the colour scale (values outside are clamped);
/// `diverging` picks a blue–white–red scale centred on the middle of the range.
#[allow(clippy::too_many_arguments)]
pub fn draw_field(
    path: &Path,
    title: &str,
    bar_label: &str,
    field: &Field,
    range: (f64, f64),
    diverging: bool,
    points: &[(f64, f64, &str)],
) -> Result<()> {
    ensure_font();
    let rows = field.values.len();
    let cols = field.values.first().map_or(0, Vec::len);
    if rows == 0 || cols == 0 {
        return Err(anyhow!("empty field"));
    }
    let half = field.step / 2.0;
    let x_lo = field.x0 - half;
    let x_hi = field.x0 + field.step * cols as f64 - half;
    let y_lo = field.y0 - half;
    let mut y_hi = field.y0 + field.step * rows as f64 - half;
    for &(_, py, _) in points {
        y_hi = y_hi.max(py + 0.5);
    }
    let (w, h) = (1000u32, 640u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (main, bar) = root.split_horizontally(860);
        let mut chart = ChartBuilder::on(&main)
            .caption(title, (FONT, 20))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()
            .map_err(err)?;
        let span = (range.1 - range.0).max(1e-300);
        let cells = field.values.iter().enumerate().flat_map(|(iy, row)| {
            row.iter().enumerate().map(move |(ix, v)| {
                let cx = field.x0 + field.step * ix as f64;
                let cy = field.y0 + field.step * iy as f64;
                let colour = match v {
                    Some(v) if v.is_finite() => colour_map((v - range.0) / span, diverging),
                    _ => RGBColor(190, 190, 190),
                };
                Rectangle::new(
                    [(cx - half, cy - half), (cx + half, cy + half)],
                    colour.filled(),
                )
            })
        });
        chart.draw_series(cells).map_err(err)?;
        for &(px, py, label) in points {
            chart
                .draw_series(std::iter::once(Circle::new((px, py), 6, BLACK.filled())))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    label.to_string(),
                    (px + 0.2, py + 0.1),
                    (FONT, 16).into_font(),
                )))
                .map_err(err)?;
        }
        // Colour bar.
        let mut bar_chart = ChartBuilder::on(&bar)
            .margin_top(50)
            .margin_bottom(55)
            .margin_right(10)
            .y_label_area_size(75)
            .caption(bar_label, (FONT, 14))
            .build_cartesian_2d(0.0..1.0, range.0..range.1)
            .map_err(err)?;
        bar_chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .label_style((FONT, 13))
            .draw()
            .map_err(err)?;
        let n = 100;
        bar_chart
            .draw_series((0..n).map(|k| {
                let a = range.0 + span * k as f64 / n as f64;
                let b = range.0 + span * (k + 1) as f64 / n as f64;
                Rectangle::new(
                    [(0.0, a), (1.0, b)],
                    colour_map((k as f64 + 0.5) / n as f64, diverging).filled(),
                )
            }))
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    save_png(path, buf, w, h)
}
