//! `map.png`: ground truth, the area seen, the world map's construction lines shaded by Co
//! (thesis Fig 4.8: black for Co = 1 fading to white for Co = 0), the features, and every view
//! with its direction.

use super::canvas::{DEFAULT_SIZE_PX, MapCanvas, dimensions, save_png};
use super::scene::draw_ground_truth;
use super::style;
use crate::run::RunResult;
use anyhow::Result;
use plotters::style::RGBColor;
use std::path::Path;
use vantage_geometry::{Pose, Vec2};

/// Draws the end state of a run.
pub fn draw_run_map(result: &RunResult, scene: &vantage_sim::Scene, out: &Path) -> Result<()> {
    let (lo, hi) = scene.bounds();
    let (w, h) = dimensions(lo, hi, DEFAULT_SIZE_PX);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let s = &result.summary;
        let title = format!(
            "{} · {} · {} moves, {:.1} m · area {:.1}% · obstacles {:.1}%",
            s.scene, s.strategy, s.moves, s.distance_m, s.area_seen_pct, s.obstacles_seen_pct
        );
        let canvas = MapCanvas::new(&mut buf, w, h, lo, hi, &title)?;
        draw_ground_truth(&canvas, scene, RGBColor(200, 200, 200))?;
        let cell = result.coverage.cell_m();
        for (corner, available, seen) in result.coverage.cells() {
            if available && seen {
                canvas.rect(corner, corner + Vec2::splat(cell), style::SEEN)?;
            } else if available {
                canvas.rect(corner, corner + Vec2::splat(cell), RGBColor(250, 235, 215))?;
            }
        }
        let free = result.explorer.free_space();
        let fc = free.cell_m();
        for corner in free.cells() {
            canvas.rect(corner, corner + Vec2::splat(fc), RGBColor(200, 220, 245))?;
        }
        for sgm in scene.segments() {
            canvas.line(sgm.segment.a, sgm.segment.b, RGBColor(170, 170, 170), 5)?;
        }
        let map = result.explorer.map();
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
        for f in map.features() {
            canvas.circle(map.anchor(f.id), 0.06, style::FEATURE, true)?;
        }
        draw_views(&canvas, &result.true_views, result.summary.views)?;
        let path: Vec<Vec2> = result.true_path.iter().map(|p| p.position).collect();
        for pair in path.windows(2) {
            canvas.line(pair[0], pair[1], style::PATH, 2)?;
        }
        canvas.finish()?;
    }
    save_png(out, buf, w, h)
}

fn draw_views(canvas: &MapCanvas<'_>, views: &[Pose], _count: usize) -> Result<()> {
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
