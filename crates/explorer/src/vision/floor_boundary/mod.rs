//! The floor-boundary detector: in each sampled image column, the row where the floor ends,
//! turned into a [`FloorProfile`] by the ground-plane constraint (eq F.1–F.3 of
//! [`crate::observation::floor`]).
//!
//! # Method
//!
//! 1. **Learn the floor of this frame** from the bottom rows ([`model`]): the floor is what
//!    the camera sees just in front of the robot. The model is a chromaticity (lighting
//!    invariant) with a threshold set by the frame's own spread, and an intensity range. The
//!    frame is rejected ([`FloorRejection`]) when the model cannot be learned or trusted:
//!    over-exposed, too dark, too few floor-like bottom pixels, a noise burst, or a floor model
//!    too wide to tell a wall from the floor.
//! 2. **Scan each sampled column up from the bottom row** and stop at the first row that
//!    starts a run of at least [`FloorBoundaryConfig::min_run_px`] non-floor rows (or a shorter
//!    run that reaches the horizon). The checkerboard's tile edges are grey-to-grey steps: the
//!    chromaticity does not see them and the intensity range, widened by half its bounds,
//!    spans both shades even when the bottom rows show only one, so the scan does not stop
//!    there; an isolated noisy pixel is shorter than the run.
//! 3. **Place the boundary.** When the run starts at row centre `v` (rows below the horizon,
//!    the convention of [`image`]), the floor's last pixel is the one below it and the boundary
//!    is their common edge, `v + 0.5`. With [`FloorBoundaryConfig::subpixel`] the edge moves by
//!    the share of floor colour in the two pixels beside it (a pixel straddling the boundary
//!    mixes the two colours), at most half a pixel. A run that starts at the bottom row puts the
//!    boundary at or below the bottom row's lower edge: a wall nearer than the nearest floor the
//!    image shows, [`FloorReach::Near`](crate::observation::FloorReach::Near). No run at all
//!    is open floor to the horizon.
//! 4. **Turn the row into a reach** with [`GroundPlane::reach_of_row`]: a wall at the range
//!    of eq F.2 with the σ of eq F.3, open floor beyond the plane's maximum range, or near.
//!
//! Columns: [`FloorBoundaryConfig::rays`] columns evenly over the width, at the centres of
//! equal slices (`⌊(j + ½)·W/n⌋` for ray `j`), each with the bearing of its pixel centre
//! ([`CameraIntrinsics::bearing_of_pixel`], anticlockwise from the optical axis, so the
//! rightmost column has the smallest bearing). The profile lists the rays by ascending
//! bearing, right to left in the image.
//!
//! # Assumptions
//!
//! - The camera looks horizontally from a known height over a flat floor (the ground plane).
//! - Walls are taller than the camera: above a wall's base a column shows that wall up to the
//!   horizon, and never floor again. So the first run of non-floor rows is the nearest wall.
//! - The floor is distinguishable from the walls: it is less colourful than
//!   [`FloorBoundaryConfig::floor_prior_max_chroma`] and the walls are more colourful than the
//!   learned threshold, or differ from it in brightness by more than the intensity margin.
//! - The floor looks the same near and far (no strong shading gradient across it).
//!
//! Nothing here knows the scene or the pose: a frame's profile comes from its pixels alone.

pub mod image;
mod model;

pub use image::{FloorImage, FloorImageError};

use crate::observation::floor::GroundPlaneError;
use crate::observation::{FloorProfile, FloorProfileError, FloorRay, GroundPlane};
use crate::vision::CameraIntrinsics;
use model::FloorModel;
use serde::{Deserialize, Serialize};

/// Settings of the floor-boundary detector.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FloorBoundaryConfig {
    /// Columns sampled, evenly over the width (at most the width). Default 64.
    pub rays: usize,
    /// Bottom rows the floor model is learned from. Default 8.
    pub bottom_band_rows: usize,
    /// Consecutive non-floor rows that end the floor. Default 3.
    pub min_run_px: usize,
    /// Largest chromaticity offset `|c|` of a bottom pixel taken as a floor sample. Default
    /// 0.25 (walls of HSV saturation 0.45 lie at 0.4 or more).
    pub floor_prior_max_chroma: f64,
    /// Smallest share of floor-like bottom-band pixels to learn from. Default 0.02 (51 pixels
    /// of a 320-pixel, 8-row band).
    pub min_floor_share: f64,
    /// `k`: the colour threshold is `k` times the 90th percentile of the floor samples'
    /// colour distance. Default 2: for Gaussian noise the distance is about Rayleigh, its 90th
    /// percentile 2.15 σ, so a floor pixel passes the threshold at 4.3 σ with probability
    /// 1e-4, and three in a row (a false boundary) about 1e-12.
    pub chroma_spread_factor: f64,
    /// Smallest colour threshold. Default 0.08.
    pub min_chroma_threshold: f64,
    /// Largest colour threshold before the frame is rejected. Default 0.3 (0.1 short of the
    /// least colourful wall of saturation 0.45).
    pub max_chroma_threshold: f64,
    /// Relative margin on the floor's intensity range. Default 0.5: the bottom rows may show
    /// only one shade of a patterned floor (a checkerboard's two tiles differ by a quarter),
    /// so only a grey much brighter or darker than the floor seen there is not floor.
    pub intensity_margin: f64,
    /// Largest share of clipped pixels among the floor-like bottom-band pixels. Default 0.05.
    pub max_clipped_share: f64,
    /// Smallest median floor intensity, grey levels. Default 40.
    pub min_floor_level: f64,
    /// Largest pixel noise σ, grey levels. Default 8.
    pub max_noise_sigma: f64,
    /// Refine the boundary by the colour mix of the pixels beside it. Default true.
    pub subpixel: bool,
}

impl Default for FloorBoundaryConfig {
    fn default() -> Self {
        Self {
            rays: 64,
            bottom_band_rows: 8,
            min_run_px: 3,
            floor_prior_max_chroma: 0.25,
            min_floor_share: 0.02,
            chroma_spread_factor: 2.0,
            min_chroma_threshold: 0.08,
            max_chroma_threshold: 0.3,
            intensity_margin: 0.5,
            max_clipped_share: 0.05,
            min_floor_level: 40.0,
            max_noise_sigma: 8.0,
            subpixel: true,
        }
    }
}

/// Why no floor profile came out of a frame: the inputs do not fit together, or the frame
/// cannot be trusted ([`Self::is_untrusted_frame`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FloorRejection {
    /// The image is not as wide as the camera.
    #[error("floor boundary: the image is {got} px wide, the camera {expected} px")]
    WidthMismatch {
        /// The camera's width.
        expected: usize,
        /// The image's width.
        got: usize,
    },
    /// The image's rows do not run from the horizon to the ground plane's bottom row.
    #[error(
        "floor boundary: {rows} rows do not reach from the horizon to a bottom row {rows_below_horizon} rows below it"
    )]
    RowsMismatch {
        /// Rows of the image.
        rows: usize,
        /// The ground plane's rows below the horizon.
        rows_below_horizon: f64,
    },
    /// The camera intrinsics are not usable.
    #[error("floor boundary: invalid camera intrinsics")]
    InvalidCamera,
    /// The ground plane is not usable.
    #[error(transparent)]
    InvalidGroundPlane(#[from] GroundPlaneError),
    /// A setting is out of range (named).
    #[error("floor boundary: setting {0} is out of range")]
    InvalidConfig(&'static str),
    /// The rays do not make a profile (a camera whose bearings do not ascend).
    #[error(transparent)]
    Profile(#[from] FloorProfileError),
    /// Too many bottom pixels are clipped: over-exposed.
    #[error("floor boundary: over-exposed ({clipped_share:.2} of the bottom pixels clipped)")]
    Overexposed {
        /// Share of clipped bottom-band pixels.
        clipped_share: f64,
    },
    /// Too few bottom pixels look like floor to learn it from.
    #[error("floor boundary: only {floor_share:.2} of the bottom pixels look like floor")]
    TooLittleFloor {
        /// Share of floor-like bottom-band pixels.
        floor_share: f64,
    },
    /// The floor is too dark for its colour to be told apart.
    #[error("floor boundary: the floor is too dark (median level {floor_level:.1})")]
    TooDark {
        /// Median intensity of the floor samples, grey levels.
        floor_level: f64,
    },
    /// The pixel noise is a burst.
    #[error("floor boundary: pixel noise σ {noise_sigma:.1} grey levels")]
    Noisy {
        /// Estimated σ, grey levels.
        noise_sigma: f64,
    },
    /// The floor's colours spread so wide that a wall could pass for floor.
    #[error("floor boundary: the floor model is too wide (threshold {chroma_threshold:.2})")]
    FloorModelTooWide {
        /// The threshold the frame would need.
        chroma_threshold: f64,
    },
}

impl FloorRejection {
    /// True for a frame whose pixels cannot be trusted (exposure, noise, no floor), false for
    /// inputs that do not fit together (sizes, camera, settings).
    pub fn is_untrusted_frame(&self) -> bool {
        matches!(
            self,
            Self::Overexposed { .. }
                | Self::TooLittleFloor { .. }
                | Self::TooDark { .. }
                | Self::Noisy { .. }
                | Self::FloorModelTooWide { .. }
        )
    }
}

/// One sampled column's boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnBoundary {
    /// The image column.
    pub column: usize,
    /// Where the floor ends, rows below the horizon (`None`: floor up to the horizon).
    pub rows_below_horizon: Option<f64>,
    /// The bearing and what the boundary says.
    pub ray: FloorRay,
}

impl FloorBoundaryConfig {
    fn validate(&self) -> Result<(), FloorRejection> {
        let bad = |ok: bool, name| {
            if ok {
                Ok(())
            } else {
                Err(FloorRejection::InvalidConfig(name))
            }
        };
        let unit = |x: f64| (0.0..=1.0).contains(&x);
        let non_negative = |x: f64| x.is_finite() && x >= 0.0;
        bad(self.rays >= 1, "rays")?;
        bad(self.bottom_band_rows >= 2, "bottom_band_rows")?;
        bad(self.min_run_px >= 1, "min_run_px")?;
        bad(
            non_negative(self.floor_prior_max_chroma),
            "floor_prior_max_chroma",
        )?;
        bad(unit(self.min_floor_share), "min_floor_share")?;
        bad(
            non_negative(self.chroma_spread_factor),
            "chroma_spread_factor",
        )?;
        bad(
            non_negative(self.min_chroma_threshold),
            "min_chroma_threshold",
        )?;
        bad(
            non_negative(self.max_chroma_threshold),
            "max_chroma_threshold",
        )?;
        bad(non_negative(self.intensity_margin), "intensity_margin")?;
        bad(unit(self.max_clipped_share), "max_clipped_share")?;
        bad(non_negative(self.min_floor_level), "min_floor_level")?;
        bad(non_negative(self.max_noise_sigma), "max_noise_sigma")
    }
}

/// The sampled columns, left to right (module doc).
pub fn ray_columns(width_px: usize, rays: usize) -> impl Iterator<Item = usize> {
    let n = rays.clamp(1, width_px.max(1));
    (0..n).map(move |j| ((j as f64 + 0.5) * width_px as f64 / n as f64).floor() as usize)
}

/// The boundary of every sampled column, by ascending bearing (right to left), or why the
/// frame gives none.
pub fn detect_column_boundaries(
    image: &FloorImage,
    intrinsics: &CameraIntrinsics,
    plane: &GroundPlane,
    config: &FloorBoundaryConfig,
) -> Result<Vec<ColumnBoundary>, FloorRejection> {
    config.validate()?;
    plane.validate()?;
    if !intrinsics.is_valid() {
        return Err(FloorRejection::InvalidCamera);
    }
    if intrinsics.width_px != image.width_px() {
        return Err(FloorRejection::WidthMismatch {
            expected: intrinsics.width_px,
            got: image.width_px(),
        });
    }
    let top_rows_below = plane.rows_below_horizon - (image.rows() as f64 - 1.0);
    if !(-1e-9..1.0 - 1e-9).contains(&top_rows_below) || image.rows() < config.bottom_band_rows {
        return Err(FloorRejection::RowsMismatch {
            rows: image.rows(),
            rows_below_horizon: plane.rows_below_horizon,
        });
    }
    let model = FloorModel::learn(image, config)?;
    let columns: Vec<usize> = ray_columns(image.width_px(), config.rays).collect();
    Ok(columns
        .into_iter()
        .rev()
        .map(|column| {
            let row = boundary_row(image, &model, column, config).map(|r| top_rows_below + r);
            let bearing = intrinsics.bearing_of_pixel(column as f64);
            ColumnBoundary {
                column,
                rows_below_horizon: row,
                ray: FloorRay {
                    bearing_in_camera_rad: bearing,
                    reach: plane.reach_of_row(row, bearing),
                },
            }
        })
        .collect())
}

/// The floor boundary of one frame as a [`FloorProfile`] (module doc), or why the frame
/// gives none.
pub fn detect_floor_boundary(
    image: &FloorImage,
    intrinsics: &CameraIntrinsics,
    plane: &GroundPlane,
    config: &FloorBoundaryConfig,
) -> Result<FloorProfile, FloorRejection> {
    let rays = detect_column_boundaries(image, intrinsics, plane, config)?
        .into_iter()
        .map(|b| b.ray)
        .collect();
    // Bearings of distinct columns of a valid camera ascend strictly, and every reach is
    // finite: the error is there for a camera that breaks that.
    Ok(FloorProfile::new(rays)?)
}

/// Where the floor ends in `column`, in image rows from the top row's centre (so the caller
/// adds the top row's rows below the horizon); `None` when the floor reaches the top row.
fn boundary_row(
    image: &FloorImage,
    model: &FloorModel,
    column: usize,
    config: &FloorBoundaryConfig,
) -> Option<f64> {
    let n = image.rows();
    let mut run = 0;
    let mut start = n;
    for row in (0..n).rev() {
        if model.is_floor(image.pixel(row, column)) {
            run = 0;
            continue;
        }
        if run == 0 {
            start = row;
        }
        run += 1;
        if run >= config.min_run_px || row == 0 {
            let edge = start as f64 + 0.5;
            if !config.subpixel || start + 1 >= n {
                return Some(edge);
            }
            return Some(edge + subpixel_shift(image, model, column, start));
        }
    }
    None
}

/// How far the boundary below the run starting at `start` moves by the colour mix of the
/// run's first pixel and the floor pixel below it, rows (positive: down, nearer), at most half
/// a row either way.
fn subpixel_shift(image: &FloorImage, model: &FloorModel, column: usize, start: usize) -> f64 {
    // The wall's own colour distance: the median of the run's first three pixels.
    let mut wall: Vec<f64> = (start.saturating_sub(2)..=start)
        .map(|r| model.distance(image.pixel(r, column)))
        .collect();
    wall.sort_by(f64::total_cmp);
    let wall_distance = wall[wall.len() / 2];
    if wall_distance < 2.0 * model.threshold() {
        return 0.0;
    }
    let share =
        |row: usize| model.floor_share(model.distance(image.pixel(row, column)), wall_distance);
    // The run's first pixel holds `share(start)` of floor at its bottom; the pixel below holds
    // `1 − share(start + 1)` of wall at its top.
    ((1.0 - share(start + 1)) - share(start)).clamp(-0.5, 0.5)
}

#[cfg(test)]
mod tests;
