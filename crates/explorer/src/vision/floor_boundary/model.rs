//! The floor's appearance in one frame, learned from the bottom rows of the image, and the
//! checks that decide whether the frame can be trusted at all.
//!
//! # Pixel features
//!
//! For a pixel `p = (R, G, B)` of intensity `I = (R + G + B)/3` the *chromaticity offset* is
//! `c = p/I − 1` (three numbers summing to zero; zero for every grey). A change of the light
//! level scales `p` and leaves `c` unchanged, so `c` separates a grey floor from coloured walls
//! whatever the exposure; the pixel noise `σ` moves it by about `σ/I`. For a saturated colour
//! of HSV saturation `s` the norm `|c|` is at least about `0.7·s/(1 − s/2)` (0.4 at `s = 0.45`).
//!
//! # Learning the floor
//!
//! The bottom rows show the floor just in front of the robot unless a wall stands nearer than
//! the nearest floor the image shows. The model is learned from the bottom-band pixels that
//! the prior calls floor-like (`|c|` at most [`FloorBoundaryConfig::floor_prior_max_chroma`]):
//! their median chromaticity `m`, the 90th percentile `s90` of `|c − m|`, and the 2nd and 98th
//! percentiles of their intensity. A pixel is floor when `|c − m| ≤ τ = max(τ_min, k·s90)` and
//! its intensity lies within the learned range widened by a relative margin (so a grey wall
//! much brighter or darker than the floor is not floor either).
//!
//! # When not to trust a frame
//!
//! A frame is rejected, with the reason, when the floor is over-exposed (too many of the
//! floor-like bottom pixels clipped; clipped walls do not count, and a clipped pixel is never
//! floor), the floor too dark for its chromaticity to mean anything, too few bottom
//! pixels are floor-like to learn from, the pixel noise (estimated robustly from the
//! differences of vertically adjacent floor pixels: `σ = 1.4826·median|Δ|/√2`, the median
//! absolute deviation of a difference of two independent samples) is a burst, or the learned
//! threshold `τ` grows so wide that a coloured wall could pass for floor.

use super::{FloorBoundaryConfig, FloorImage, FloorRejection};

/// A pixel's chromaticity offset `c` and intensity `I` (module doc).
pub(super) fn features(p: [u8; 3]) -> ([f64; 3], f64) {
    let rgb = p.map(f64::from);
    let i = (rgb[0] + rgb[1] + rgb[2]) / 3.0;
    if i < 1.0 {
        return ([0.0; 3], i);
    }
    (rgb.map(|x| x / i - 1.0), i)
}

fn norm(c: [f64; 3]) -> f64 {
    (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
}

/// The `q`-quantile of `values` by nearest rank (reorders `values`); 0 for none.
fn quantile_in_place(values: &mut [f64], q: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let k = ((values.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize;
    *values.select_nth_unstable_by(k, f64::total_cmp).1
}

/// A channel value at or above this counts as clipped.
const CLIPPED: u8 = 254;

/// True when a channel is clipped: the pixel's colour is unknown.
fn is_clipped(p: [u8; 3]) -> bool {
    p.iter().any(|&v| v >= CLIPPED)
}

/// The floor's appearance in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct FloorModel {
    /// Median chromaticity offset `m` of the floor.
    chroma: [f64; 3],
    /// Median of `|c − m|` over the floor samples: how far a typical floor pixel lies.
    typical_distance: f64,
    /// `τ`: the largest `|c − m|` of a floor pixel.
    threshold: f64,
    /// Intensity range of floor pixels, margins included.
    intensity: (f64, f64),
}

impl FloorModel {
    /// Learns the model from the bottom `config.bottom_band_rows` rows of `image`, or says
    /// why the frame cannot be trusted.
    pub(super) fn learn(
        image: &FloorImage,
        config: &FloorBoundaryConfig,
    ) -> Result<Self, FloorRejection> {
        let (w, n) = (image.width_px(), image.rows());
        let band = config.bottom_band_rows.min(n);
        let first = n - band;
        let total = (band * w) as f64;
        // Floor-like samples of the band (clipped ones counted apart), with a mask for the
        // noise pairs.
        let mut like = vec![false; band * w];
        let mut chroma: [Vec<f64>; 3] = Default::default();
        let mut intensity = Vec::with_capacity(band * w);
        let mut clipped = 0usize;
        for r in first..n {
            for c in 0..w {
                let p = image.pixel(r, c);
                let (ch, i) = features(p);
                if i < 1.0 || norm(ch) > config.floor_prior_max_chroma {
                    continue;
                }
                if is_clipped(p) {
                    clipped += 1;
                    continue;
                }
                like[(r - first) * w + c] = true;
                for k in 0..3 {
                    chroma[k].push(ch[k]);
                }
                intensity.push(i);
            }
        }
        let clipped_share = clipped as f64 / (clipped + intensity.len()).max(1) as f64;
        if clipped_share > config.max_clipped_share {
            return Err(FloorRejection::Overexposed { clipped_share });
        }
        let share = intensity.len() as f64 / total;
        if share < config.min_floor_share {
            return Err(FloorRejection::TooLittleFloor { floor_share: share });
        }
        let level = quantile_in_place(&mut intensity, 0.5);
        if level < config.min_floor_level {
            return Err(FloorRejection::TooDark { floor_level: level });
        }
        let noise = noise_sigma(image, first, &like);
        if noise > config.max_noise_sigma {
            return Err(FloorRejection::Noisy { noise_sigma: noise });
        }
        let lo = quantile_in_place(&mut intensity, 0.02);
        let hi = quantile_in_place(&mut intensity, 0.98);
        let m = [0, 1, 2].map(|k| quantile_in_place(&mut chroma[k], 0.5));
        let mut distance: Vec<f64> = (0..chroma[0].len())
            .map(|j| norm([0, 1, 2].map(|k| chroma[k][j] - m[k])))
            .collect();
        let typical_distance = quantile_in_place(&mut distance, 0.5);
        let threshold = (config.chroma_spread_factor * quantile_in_place(&mut distance, 0.9))
            .max(config.min_chroma_threshold);
        if threshold > config.max_chroma_threshold {
            return Err(FloorRejection::FloorModelTooWide {
                chroma_threshold: threshold,
            });
        }
        Ok(Self {
            chroma: m,
            typical_distance,
            threshold,
            intensity: (
                lo * (1.0 - config.intensity_margin),
                hi * (1.0 + config.intensity_margin),
            ),
        })
    }

    /// `|c − m|` of a pixel: how far its colour lies from the floor's.
    pub(super) fn distance(&self, p: [u8; 3]) -> f64 {
        norm(self.distance_and_intensity(p).0)
    }

    fn distance_and_intensity(&self, p: [u8; 3]) -> ([f64; 3], f64) {
        let (c, i) = features(p);
        ([0, 1, 2].map(|k| c[k] - self.chroma[k]), i)
    }

    /// True when the pixel looks like the floor. A clipped pixel never does: its colour is
    /// lost (a bright wall clips towards white, which is as grey as the floor).
    pub(super) fn is_floor(&self, p: [u8; 3]) -> bool {
        if is_clipped(p) {
            return false;
        }
        let (d, i) = self.distance_and_intensity(p);
        norm(d) <= self.threshold && i >= self.intensity.0 && i <= self.intensity.1
    }

    /// `τ`, the largest colour distance of a floor pixel.
    pub(super) fn threshold(&self) -> f64 {
        self.threshold
    }

    /// How much of a pixel at colour distance `d` is floor, when the wall beside it lies at
    /// `wall_distance`: 1 at a typical floor pixel's distance, 0 at the wall's, linear between
    /// (the colour of a pixel straddling the boundary mixes the two).
    pub(super) fn floor_share(&self, d: f64, wall_distance: f64) -> f64 {
        let span = wall_distance - self.typical_distance;
        if span <= 0.0 {
            return 0.0;
        }
        ((wall_distance - d) / span).clamp(0.0, 1.0)
    }
}

/// The pixel noise σ, grey levels, from the differences of vertically adjacent floor-like
/// pixels of the band starting at row `first` (module doc); 0 when there are none.
fn noise_sigma(image: &FloorImage, first: usize, like: &[bool]) -> f64 {
    let w = image.width_px();
    let band = like.len() / w.max(1);
    let mut diffs = Vec::with_capacity(like.len() * 3);
    for r in 0..band.saturating_sub(1) {
        for c in 0..w {
            if like[r * w + c] && like[(r + 1) * w + c] {
                let (a, b) = (image.pixel(first + r, c), image.pixel(first + r + 1, c));
                for k in 0..3 {
                    diffs.push((f64::from(a[k]) - f64::from(b[k])).abs());
                }
            }
        }
    }
    1.4826 * quantile_in_place(&mut diffs, 0.5) / std::f64::consts::SQRT_2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chromaticity_ignores_the_light_level() {
        let (a, _) = features([200, 100, 50]);
        let (b, _) = features([100, 50, 25]);
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-12);
        }
        assert!(features([90, 90, 90]).0.iter().all(|x| x.abs() < 1e-12));
        assert!(features([0, 0, 0]).1.abs() < 1e-12);
    }

    #[test]
    fn quantiles_by_nearest_rank() {
        let mut v = vec![5.0, 1.0, 4.0, 2.0, 3.0];
        assert_eq!(quantile_in_place(&mut v, 0.5).to_bits(), 3f64.to_bits());
        assert_eq!(quantile_in_place(&mut v, 1.0).to_bits(), 5f64.to_bits());
        assert_eq!(quantile_in_place(&mut [], 0.5).to_bits(), 0f64.to_bits());
    }
}
