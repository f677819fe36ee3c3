//! Drawing a scene: region, walls, vertices and the start pose.

use super::canvas::{DEFAULT_SIZE_PX, MapCanvas, dimensions, save_png};
use super::style;
use anyhow::Result;
use plotters::style::{Color, RGBColor};
use std::path::Path;
use vantage_scene::Scene;

/// Draws the scene's ground truth onto a canvas.
pub fn draw_ground_truth(
    canvas: &MapCanvas<'_>,
    scene: &Scene,
    wall_color: RGBColor,
) -> Result<()> {
    canvas.polygon(&scene.region, RGBColor(245, 245, 250).to_rgba())?;
    for s in scene.segments() {
        canvas.line(s.segment.a, s.segment.b, wall_color, 3)?;
    }
    Ok(())
}

/// Draws a scene to a PNG: region, walls, the vertical edges and the start.
pub fn draw_scene(scene: &Scene, out: &Path) -> Result<()> {
    let (lo, hi) = scene.bounds();
    let (w, h) = dimensions(lo, hi, DEFAULT_SIZE_PX);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let canvas = MapCanvas::new(
            &mut buf,
            w,
            h,
            lo,
            hi,
            &format!("scene {}: {}", scene.name, scene.description),
        )?;
        draw_ground_truth(&canvas, scene, style::WALL)?;
        for v in scene.vertices() {
            canvas.circle(*v, 0.05, style::FEATURE, true)?;
        }
        let start = scene.start;
        canvas.circle(start.position, 0.25, style::PATH, false)?;
        canvas.line(
            start.position,
            start.position + start.direction() * 0.5,
            style::PATH,
            2,
        )?;
        canvas.finish()?;
    }
    save_png(out, buf, w, h)
}
