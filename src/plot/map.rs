//! `map.png`: the end state of a run in two panels.
//!
//! - **World map** (thesis Figs 4.8–4.10): ground truth in light grey; the construction lines
//!   shaded by Co (black for Co = 1 fading to white for Co = 0); each obstacle's two view
//!   histograms drawn as two lines slightly offset to either side, grey for the clockwise side and
//!   blue for the counter-clockwise one, darker where more views are stored (Fig 4.8's
//!   convention); the wall faces seen on the floor boundary (orange); the features; the path
//!   with every view's direction; for a strategy that plans over the whole map, the last
//!   decision's planned path (from the robot's position before that move), a ring at its target
//!   and its tour on from there (teal).
//! - **Area**: the available area coloured by what ground truth says was seen (green) or not
//!   (sand); over it the explorer's own seen-area histogram (grey, darker for more views) and the
//!   floor it has proven free (blue outline cells are not drawn: blue fill).

use super::canvas::{DEFAULT_SIZE_PX, MapCanvas, dimensions, save_png};
use super::scene::draw_ground_truth;
use super::style;
use crate::run::RunResult;
use anyhow::Result;
use plotters::style::RGBColor;
use std::path::Path;
use vantage_explorer::view_memory::Side;
use vantage_explorer::view_memory::obstacle_histogram::bin_centres;
use vantage_geometry::{Pose, Vec2};

/// Draws the end state of a run.
pub fn draw_run_map(result: &RunResult, scene: &vantage_scene::Scene, out: &Path) -> Result<()> {
    let (lo, hi) = scene.bounds();
    let (w, h) = dimensions(lo, hi, DEFAULT_SIZE_PX);
    let s = &result.summary;
    let explorer = &result.explorer;
    let memory = explorer.memory();

    let mut left = vec![255u8; (w * h * 3) as usize];
    {
        let title = format!(
            "{} · {} · {} moves, {:.1} m · obstacles {:.1}% · world map",
            s.scene, s.strategy, s.moves, s.distance_m, s.obstacles_seen_pct
        );
        let canvas = MapCanvas::new(&mut left, w, h, lo, hi, &title)?;
        draw_ground_truth(&canvas, scene, RGBColor(215, 215, 215))?;
        let map = explorer.map();
        for line in map.lines() {
            let width = if line.co >= map.config().obstacle_co {
                2
            } else {
                1
            };
            canvas.line(
                line.segment.a,
                line.segment.b,
                style::by_confidence(style::LINE_CW, line.co),
                width,
            )?;
        }
        // Obstacle histograms: one offset line per bin and side, darker for more views.
        let offset = 4.0 / canvas.scale();
        for ((a, b, side), hist) in memory.obstacles() {
            let Some(line) = map.obstacles().find(|l| (l.a, l.b) == (*a, *b)) else {
                continue;
            };
            let n = side.normal(&line) * offset;
            let base = if *side == Side::Left {
                style::LINE_CCW
            } else {
                RGBColor(90, 90, 90)
            };
            let centres = bin_centres(&line, memory.config().obstacle_bin_m);
            let half = line.segment.delta() / (2.0 * centres.len() as f64);
            for (c, views) in centres.iter().zip(&hist.bins) {
                if views.is_empty() {
                    continue;
                }
                let level = (views.len() as f64 / 8.0).min(1.0) * 0.8 + 0.2;
                canvas.line(
                    *c - half + n,
                    *c + half + n,
                    style::by_confidence(base, level),
                    2,
                )?;
            }
        }
        for face in map.wall_faces() {
            canvas.line(face.segment.a, face.segment.b, style::WALL_FACE, 2)?;
        }
        for f in map.features() {
            canvas.circle(map.anchor(f.id), 0.06, style::FEATURE, true)?;
        }
        draw_path(&canvas, result)?;
        draw_last_plan(&canvas, result)?;
        canvas.finish()?;
    }

    let mut right = vec![255u8; (w * h * 3) as usize];
    {
        let title = format!(
            "area seen {:.1}% of {:.1} m² · explorer's seen-area histogram",
            s.area_seen_pct, s.available_area_m2
        );
        let canvas = MapCanvas::new(&mut right, w, h, lo, hi, &title)?;
        let cell = result.coverage.cell_m();
        for (corner, available, seen) in result.coverage.cells() {
            if available {
                let c = if seen {
                    style::SEEN
                } else {
                    RGBColor(250, 230, 200)
                };
                canvas.rect(corner, corner + Vec2::splat(cell), c)?;
            }
        }
        let free = explorer.free_space();
        let fc = free.cell_m();
        for corner in free.cells() {
            canvas.rect(corner, corner + Vec2::splat(fc), RGBColor(205, 222, 245))?;
        }
        let area = memory.area();
        let ac = area.cell_m();
        for (centre, count) in area.cells() {
            if count > 0 {
                let level = (count as f64 / 20.0).min(1.0);
                let r = ac * (0.15 + 0.25 * level);
                canvas.rect(
                    centre - Vec2::splat(r),
                    centre + Vec2::splat(r),
                    style::by_confidence(RGBColor(60, 60, 60), 0.3 + 0.7 * level),
                )?;
            }
        }
        for sgm in scene.segments() {
            canvas.line(sgm.segment.a, sgm.segment.b, style::WALL, 2)?;
        }
        draw_path(&canvas, result)?;
        canvas.finish()?;
    }

    // Side by side.
    let (w2, row) = (2 * w, (w * 3) as usize);
    let mut both = Vec::with_capacity((w2 * h * 3) as usize);
    for y in 0..h as usize {
        both.extend_from_slice(&left[y * row..(y + 1) * row]);
        both.extend_from_slice(&right[y * row..(y + 1) * row]);
    }
    save_png(out, both, w2, h)
}

fn draw_path(canvas: &MapCanvas<'_>, result: &RunResult) -> Result<()> {
    let path: Vec<Vec2> = result.true_path.iter().map(|p| p.position).collect();
    for pair in path.windows(2) {
        canvas.line(pair[0], pair[1], style::PATH, 2)?;
    }
    draw_views(canvas, &result.true_views)
}

/// The last decision's plan and tour, if its strategy made them (nothing otherwise).
fn draw_last_plan(canvas: &MapCanvas<'_>, result: &RunResult) -> Result<()> {
    let Some(last) = result.moves.last() else {
        return Ok(());
    };
    let d = &last.decision;
    if d.plan.is_empty() && d.tour.is_empty() {
        return Ok(());
    }
    // `true_path[k]` is the robot's pose before move `k`.
    let before = result.true_path.get(result.moves.len() - 1);
    let path: Vec<Vec2> = before
        .map(|p| p.position)
        .into_iter()
        .chain(d.plan.iter().copied())
        .collect();
    for pair in path.windows(2) {
        canvas.line(pair[0], pair[1], style::PLAN, 3)?;
    }
    let target = d.target.or(d.plan.last().copied());
    if let Some(t) = target {
        canvas.circle(t, 0.15, style::PLAN, false)?;
    }
    let tour: Vec<Vec2> = target.into_iter().chain(d.tour.iter().copied()).collect();
    for pair in tour.windows(2) {
        canvas.line(pair[0], pair[1], style::PLAN, 1)?;
    }
    for t in &d.tour {
        canvas.circle(*t, 0.08, style::PLAN, true)?;
    }
    Ok(())
}

fn draw_views(canvas: &MapCanvas<'_>, views: &[Pose]) -> Result<()> {
    for v in views {
        canvas.circle(v.position, 0.04, style::PATH, true)?;
        canvas.line(
            v.position,
            v.position + v.direction() * 0.35,
            style::PATH,
            1,
        )?;
    }
    Ok(())
}
