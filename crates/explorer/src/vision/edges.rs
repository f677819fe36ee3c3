//! Vertical edges on the central scan lines (thesis §2.3, Fig 2.3).
//!
//! Indoor scenes are full of vertical boundaries: wall corners, door frames, the ends of
//! furniture. Only edges crossing the central scan lines are looked for (five lines of one
//! interlaced field in the thesis), which keeps the cost tiny. The 5×5 mask of Fig 2.3,
//!
//! ```text
//!  1  1  0 -1 -1
//!  2  2  0 -2 -2
//!  2  2  0 -2 -2
//!  2  2  0 -2 -2
//!  1  1  0 -1 -1
//! ```
//!
//! an extended Sobel, is convolved with each colour channel at every column of the middle line,
//! giving the RGB gradient vector `g` (left minus right). Its magnitude `|g|` peaks at a
//! vertical edge; non-maxima suppression along the line keeps only local maxima above a
//! threshold, giving a sparse list of edges. The outer eight pixels on each side are ignored
//! (lens distortion, §2.4.1).
//!
//! Units: we divide the mask response by 16 (the sum of its positive weights), so `g` is the
//! colour step across the edge in grey levels (0–255): a clean step from 200 to 80 in one
//! channel gives 120. The thesis does not fix a scale; this one makes the edge threshold and the
//! match confidence `Cm` of eq 2.12 read in grey levels.
//!
//! Sub-pixel position (our addition, [`EdgeConfig::subpixel`]): a parabola through `|g|` at the
//! maximum and its two neighbours. For an ideal step the mask response is 8, 16, 16, 8 (× step)
//! over four columns, symmetric about the true boundary, so the vertex of the parabola lands on
//! it exactly, removing the half-pixel bias of a plain arg-max. The thesis works to whole pixels
//! and we keep its σβ of one pixel in the error model either way.

use serde::{Deserialize, Serialize};

/// The mask of Fig 2.3, rows top to bottom, columns left to right.
pub const VERTICAL_EDGE_MASK: [[f64; 5]; 5] = [
    [1.0, 1.0, 0.0, -1.0, -1.0],
    [2.0, 2.0, 0.0, -2.0, -2.0],
    [2.0, 2.0, 0.0, -2.0, -2.0],
    [2.0, 2.0, 0.0, -2.0, -2.0],
    [1.0, 1.0, 0.0, -1.0, -1.0],
];

/// The sum of the mask's positive weights: dividing by it turns the response into a step size.
const MASK_GAIN: f64 = 16.0;

/// A few image rows (the central scan lines), RGB, row-major.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScanLines {
    width_px: usize,
    rows: usize,
    pixels: Vec<[u8; 3]>,
}

/// Why scan lines could not be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ScanLinesError {
    /// The pixel buffer does not hold `width × rows` pixels.
    #[error("scan lines: expected {expected} pixels ({width} × {rows}), got {got}")]
    WrongSize {
        /// Width asked for.
        width: usize,
        /// Rows asked for.
        rows: usize,
        /// Pixels expected.
        expected: usize,
        /// Pixels given.
        got: usize,
    },
    /// The mask needs five rows.
    #[error("scan lines: the 5×5 edge mask needs at least 5 rows, got {0}")]
    TooFewRows(usize),
}

impl ScanLines {
    /// Rows of `width_px` RGB pixels, row-major; at least five rows.
    pub fn new(width_px: usize, rows: usize, pixels: Vec<[u8; 3]>) -> Result<Self, ScanLinesError> {
        if rows < 5 {
            return Err(ScanLinesError::TooFewRows(rows));
        }
        if pixels.len() != width_px * rows {
            return Err(ScanLinesError::WrongSize {
                width: width_px,
                rows,
                expected: width_px * rows,
                got: pixels.len(),
            });
        }
        Ok(Self {
            width_px,
            rows,
            pixels,
        })
    }

    /// The five rows centred on row `centre` of a full RGB frame (`rgb` row-major, 3 bytes a
    /// pixel), clamped to the frame.
    pub fn from_frame(
        width_px: usize,
        height_px: usize,
        rgb: &[u8],
        centre: usize,
    ) -> Result<Self, ScanLinesError> {
        if height_px < 5 {
            return Err(ScanLinesError::TooFewRows(height_px));
        }
        if rgb.len() != width_px * height_px * 3 {
            return Err(ScanLinesError::WrongSize {
                width: width_px,
                rows: height_px,
                expected: width_px * height_px,
                got: rgb.len() / 3,
            });
        }
        let first = centre.saturating_sub(2).min(height_px - 5);
        let pixels = (first..first + 5)
            .flat_map(|r| {
                (0..width_px).map(move |c| {
                    let i = (r * width_px + c) * 3;
                    [rgb[i], rgb[i + 1], rgb[i + 2]]
                })
            })
            .collect();
        Self::new(width_px, 5, pixels)
    }

    /// Width, pixels.
    pub fn width_px(&self) -> usize {
        self.width_px
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The pixel at `(row, column)`.
    pub fn pixel(&self, row: usize, column: usize) -> [u8; 3] {
        self.pixels[row * self.width_px + column]
    }

    /// All pixels, row-major.
    pub fn pixels(&self) -> &[[u8; 3]] {
        &self.pixels
    }
}

/// Settings of the edge detector.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EdgeConfig {
    /// Pixels ignored on each side (thesis §2.4.1: eight).
    pub border_px: usize,
    /// Smallest `|g|` kept, grey levels. Default 20.
    pub min_strength: f64,
    /// Refine each edge to sub-pixel position (see the module doc). Default true.
    pub subpixel: bool,
}

impl Default for EdgeConfig {
    fn default() -> Self {
        Self {
            border_px: 8,
            min_strength: 20.0,
            subpixel: true,
        }
    }
}

/// One detected vertical edge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImageEdge {
    /// Pixel coordinate along the scan line (column centre = integer).
    pub pixel_x: f64,
    /// The RGB gradient `g` (left minus right), grey levels.
    pub gradient: [f64; 3],
    /// `|g|`, grey levels.
    pub strength: f64,
}

/// The RGB gradient of Fig 2.3 at every column of the middle of the five central rows; columns
/// where the mask does not fit are zero.
pub fn gradient_line(lines: &ScanLines) -> Vec<[f64; 3]> {
    let w = lines.width_px();
    let top = (lines.rows() - 5) / 2;
    let mut out = vec![[0.0; 3]; w];
    if w < 5 {
        return out;
    }
    // Column sums of the mask: each column's weights are (1, 2, 2, 2, 1) × sign, so first sum
    // each image column over the five rows with those weights, then combine columns.
    let row_weight = [1.0, 2.0, 2.0, 2.0, 1.0];
    let mut column_sum = vec![[0.0f64; 3]; w];
    for (c, sum) in column_sum.iter_mut().enumerate() {
        for (r, wgt) in row_weight.iter().enumerate() {
            let p = lines.pixel(top + r, c);
            for ch in 0..3 {
                sum[ch] += wgt * f64::from(p[ch]);
            }
        }
    }
    for x in 2..w - 2 {
        for ch in 0..3 {
            out[x][ch] = (column_sum[x - 2][ch] + column_sum[x - 1][ch]
                - column_sum[x + 1][ch]
                - column_sum[x + 2][ch])
                / MASK_GAIN;
        }
    }
    out
}

fn magnitude(g: &[f64; 3]) -> f64 {
    (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt()
}

/// Detects the vertical edges on the central scan lines: mask of Fig 2.3, non-maxima
/// suppression of `|g|` along the line, threshold, borders ignored, optional sub-pixel
/// refinement. Edges come out left to right.
pub fn detect_vertical_edges(lines: &ScanLines, config: &EdgeConfig) -> Vec<ImageEdge> {
    let g = gradient_line(lines);
    let s: Vec<f64> = g.iter().map(magnitude).collect();
    let w = lines.width_px();
    // The mask needs two columns either side, non-max suppression one more.
    let lo = config.border_px.max(3);
    let hi = w.saturating_sub(config.border_px.max(3));
    let mut edges = Vec::new();
    for x in lo..hi {
        // Strictly greater than the left neighbour, at least the right one: a two-column plateau
        // reports its left column (then moved half a pixel by the sub-pixel step).
        if s[x] < config.min_strength || s[x] <= s[x - 1] || s[x] < s[x + 1] {
            continue;
        }
        let mut pixel_x = x as f64;
        if config.subpixel {
            let denom = s[x - 1] - 2.0 * s[x] + s[x + 1];
            if denom < -1e-12 {
                pixel_x += (0.5 * (s[x - 1] - s[x + 1]) / denom).clamp(-0.5, 0.5);
            }
        }
        edges.push(ImageEdge {
            pixel_x,
            gradient: g[x],
            strength: s[x],
        });
    }
    edges
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step_image(width: usize, edge_after: usize, left: [u8; 3], right: [u8; 3]) -> ScanLines {
        let pixels = (0..5)
            .flat_map(|_| (0..width).map(move |c| if c <= edge_after { left } else { right }))
            .collect();
        ScanLines::new(width, 5, pixels).unwrap()
    }

    #[test]
    fn finds_a_step_at_the_boundary_with_subpixel_accuracy() {
        let img = step_image(64, 30, [200, 100, 50], [80, 100, 170]);
        let edges = detect_vertical_edges(&img, &EdgeConfig::default());
        assert_eq!(edges.len(), 1, "{edges:?}");
        assert!((edges[0].pixel_x - 30.5).abs() < 1e-9);
        assert!((edges[0].gradient[0] - 120.0).abs() < 1e-9);
        assert!((edges[0].gradient[2] + 120.0).abs() < 1e-9);
    }

    #[test]
    fn borders_are_ignored_and_flat_images_have_no_edges() {
        let img = step_image(64, 4, [255, 255, 255], [0, 0, 0]);
        assert!(detect_vertical_edges(&img, &EdgeConfig::default()).is_empty());
        let flat = step_image(64, 100, [90, 90, 90], [90, 90, 90]);
        assert!(detect_vertical_edges(&flat, &EdgeConfig::default()).is_empty());
    }

    #[test]
    fn wrong_sizes_are_errors() {
        assert!(ScanLines::new(10, 4, vec![[0; 3]; 40]).is_err());
        assert!(ScanLines::new(10, 5, vec![[0; 3]; 49]).is_err());
        assert!(ScanLines::from_frame(4, 6, &[0u8; 4 * 6 * 3], 3).is_ok());
    }
}
