//! The lower half of a camera frame: the rows in which the floor can appear.
//!
//! A camera looking horizontally images the floor only below the horizon, the principal row
//! `v0 = (H − 1)/2` of an `H`-row frame (principal row in the middle). A [`FloorImage`] holds
//! the rows from the first one below the horizon to the bottom row, all columns, RGB.
//!
//! Row convention (the one of [`GroundPlane`](crate::observation::GroundPlane)): the centre of
//! frame row `r` lies `r − v0` rows below the horizon, and a pixel spans half a row either side
//! of its centre. The bottom row (`r = H − 1`) is the one at `rows_below_horizon = v0`, so row
//! `i` of a floor image with `n` rows (0 at the top) is `v0 − (n − 1 − i)` rows below the
//! horizon. A frame of `H` rows gives the rows `H/2 ..= H − 1` (integer division): its top row
//! is half a row below the horizon for even `H` and on it for odd `H`.

/// The rows of a frame from the horizon down, RGB, row-major (top row first).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FloorImage {
    width_px: usize,
    rows: usize,
    pixels: Vec<[u8; 3]>,
}

/// Why a floor image could not be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FloorImageError {
    /// The pixel buffer does not hold `width × rows` pixels.
    #[error("floor image: expected {expected} pixels ({width} × {rows}), got {got}")]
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
    /// An image needs at least one row and one column.
    #[error("floor image: {width} × {rows} is empty")]
    Empty {
        /// Width asked for.
        width: usize,
        /// Rows asked for.
        rows: usize,
    },
}

impl FloorImage {
    /// Rows of `width_px` RGB pixels, row-major, top row (nearest the horizon) first.
    pub fn new(
        width_px: usize,
        rows: usize,
        pixels: Vec<[u8; 3]>,
    ) -> Result<Self, FloorImageError> {
        if width_px == 0 || rows == 0 {
            return Err(FloorImageError::Empty {
                width: width_px,
                rows,
            });
        }
        if pixels.len() != width_px * rows {
            return Err(FloorImageError::WrongSize {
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

    /// The first frame row of the floor image of an `height_px`-row frame (module doc).
    pub fn first_frame_row(height_px: usize) -> usize {
        height_px / 2
    }

    /// The floor rows of a full RGB frame (`rgb` row-major, 3 bytes a pixel, principal row in
    /// the middle).
    pub fn from_frame(
        width_px: usize,
        height_px: usize,
        rgb: &[u8],
    ) -> Result<Self, FloorImageError> {
        if rgb.len() != width_px * height_px * 3 {
            return Err(FloorImageError::WrongSize {
                width: width_px,
                rows: height_px,
                expected: width_px * height_px,
                got: rgb.len() / 3,
            });
        }
        let first = Self::first_frame_row(height_px);
        let pixels = rgb[first * width_px * 3..]
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        Self::new(width_px, height_px - first, pixels)
    }

    /// Width, pixels.
    pub fn width_px(&self) -> usize {
        self.width_px
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The pixel at `(row, column)`, row 0 at the top.
    pub fn pixel(&self, row: usize, column: usize) -> [u8; 3] {
        self.pixels[row * self.width_px + column]
    }

    /// All pixels, row-major.
    pub fn pixels(&self) -> &[[u8; 3]] {
        &self.pixels
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrong_sizes_are_errors() {
        assert!(matches!(
            FloorImage::new(4, 3, vec![[0; 3]; 11]),
            Err(FloorImageError::WrongSize { expected: 12, .. })
        ));
        assert!(matches!(
            FloorImage::new(0, 3, vec![]),
            Err(FloorImageError::Empty { .. })
        ));
        assert!(FloorImage::from_frame(4, 6, &[0u8; 4 * 6 * 3 - 1]).is_err());
    }

    #[test]
    fn a_frame_gives_its_rows_from_the_horizon_down() {
        // Row r of a 4 × 5 frame is filled with r.
        let rgb: Vec<u8> = (0..5u8).flat_map(|r| [r; 12]).collect();
        let f = FloorImage::from_frame(4, 5, &rgb).unwrap();
        // Five rows: v0 = 2, the horizon row and the two below it.
        assert_eq!(f.rows(), 3);
        assert_eq!(f.pixel(0, 0), [2; 3]);
        assert_eq!(f.pixel(2, 3), [4; 3]);
        assert_eq!(FloorImage::first_frame_row(240), 120);
    }
}
