//! A square-pixel drawing surface in world coordinates (metres), for maps.

use super::{FONT, ensure_font, style};
use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use vantage_geometry::Vec2;

/// A map picture being drawn: world bounds mapped to pixels with equal scale on both axes.
pub struct MapCanvas<'a> {
    area: DrawingArea<BitMapBackend<'a>, Shift>,
    origin: Vec2,
    px_per_m: f64,
    height_px: u32,
}

/// Pixel size of one map panel's longer side.
pub const DEFAULT_SIZE_PX: u32 = 900;

impl<'a> MapCanvas<'a> {
    /// Maps the world rectangle `lo..hi` (plus a margin) onto `buffer`, an RGB buffer of
    /// `width × height` pixels.
    pub fn new(
        buffer: &'a mut [u8],
        width: u32,
        height: u32,
        lo: Vec2,
        hi: Vec2,
        title: &str,
    ) -> Result<Self> {
        ensure_font();
        let area = BitMapBackend::with_buffer(buffer, (width, height)).into_drawing_area();
        area.fill(&style::BACKGROUND)
            .map_err(|e| anyhow!("drawing failed: {e}"))?;
        let title_px = 30.0;
        let margin = 20.0;
        let span = (hi - lo).max(Vec2::splat(1e-3));
        let px_per_m = ((f64::from(width) - 2.0 * margin) / span.x)
            .min((f64::from(height) - 2.0 * margin - title_px) / span.y);
        let used = span * px_per_m;
        let origin_px = Vec2::new(
            (f64::from(width) - used.x) / 2.0,
            title_px + (f64::from(height) - title_px - used.y) / 2.0,
        );
        let canvas = Self {
            area,
            origin: lo
                - Vec2::new(origin_px.x, f64::from(height) - origin_px.y - used.y) / px_per_m,
            px_per_m,
            height_px: height,
        };
        canvas
            .area
            .draw(&Text::new(
                title.to_string(),
                (10, 6),
                (FONT, 20).into_font().color(&BLACK),
            ))
            .map_err(|e| anyhow!("drawing failed: {e}"))?;
        Ok(canvas)
    }

    /// The pixel of a world point.
    pub fn px(&self, p: Vec2) -> (i32, i32) {
        let q = (p - self.origin) * self.px_per_m;
        (
            q.x.round() as i32,
            (f64::from(self.height_px) - q.y).round() as i32,
        )
    }

    /// Pixels per metre.
    pub fn scale(&self) -> f64 {
        self.px_per_m
    }

    /// A straight line between two world points.
    pub fn line(&self, a: Vec2, b: Vec2, color: RGBColor, width_px: u32) -> Result<()> {
        self.area
            .draw(&PathElement::new(
                vec![self.px(a), self.px(b)],
                color.stroke_width(width_px),
            ))
            .map_err(|e| anyhow!("drawing failed: {e}"))
    }

    /// A filled or outlined circle of a world radius (at least one pixel).
    pub fn circle(&self, c: Vec2, radius_m: f64, color: RGBColor, filled: bool) -> Result<()> {
        let r = ((radius_m * self.px_per_m).round() as i32).max(1);
        let style = if filled {
            color.filled()
        } else {
            color.stroke_width(1)
        };
        self.area
            .draw(&Circle::new(self.px(c), r, style))
            .map_err(|e| anyhow!("drawing failed: {e}"))
    }

    /// A filled polygon in world coordinates.
    pub fn polygon(&self, pts: &[Vec2], color: RGBAColor) -> Result<()> {
        let px: Vec<(i32, i32)> = pts.iter().map(|p| self.px(*p)).collect();
        self.area
            .draw(&Polygon::new(px, color.filled()))
            .map_err(|e| anyhow!("drawing failed: {e}"))
    }

    /// A filled axis-aligned rectangle in world coordinates.
    pub fn rect(&self, lo: Vec2, hi: Vec2, color: RGBColor) -> Result<()> {
        let (a, b) = (
            self.px(Vec2::new(lo.x, hi.y)),
            self.px(Vec2::new(hi.x, lo.y)),
        );
        self.area
            .draw(&Rectangle::new([a, b], color.filled()))
            .map_err(|e| anyhow!("drawing failed: {e}"))
    }

    /// Text at a world point.
    pub fn text(&self, at: Vec2, text: &str, size: u32, color: RGBColor) -> Result<()> {
        self.area
            .draw(&Text::new(
                text.to_string(),
                self.px(at),
                (FONT, size).into_font().color(&color),
            ))
            .map_err(|e| anyhow!("drawing failed: {e}"))
    }

    /// Text at a pixel position.
    pub fn text_px(&self, at: (i32, i32), text: &str, size: u32, color: RGBColor) -> Result<()> {
        self.area
            .draw(&Text::new(
                text.to_string(),
                at,
                (FONT, size).into_font().color(&color),
            ))
            .map_err(|e| anyhow!("drawing failed: {e}"))
    }

    /// Finishes drawing into the buffer.
    pub fn finish(self) -> Result<()> {
        self.area
            .present()
            .map_err(|e| anyhow!("drawing failed: {e}"))
    }
}

/// Picture dimensions for world bounds, keeping the aspect ratio, longer side `size_px`.
pub fn dimensions(lo: Vec2, hi: Vec2, size_px: u32) -> (u32, u32) {
    let span = (hi - lo).max(Vec2::splat(1e-3));
    let s = f64::from(size_px);
    if span.x >= span.y {
        (size_px, ((s * span.y / span.x) as u32 + 60).max(200))
    } else {
        (((s * span.x / span.y) as u32 + 40).max(200), size_px + 30)
    }
}

/// Encodes an RGB buffer as PNG and writes it atomically.
pub fn save_png(path: &Path, buffer: Vec<u8>, width: u32, height: u32) -> Result<()> {
    let img = image::RgbImage::from_raw(width, height, buffer)
        .ok_or_else(|| anyhow!("internal: picture buffer has the wrong size"))?;
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )?;
    crate::output::write_atomic(path, &bytes)
}
