//! The robust mean by mean shift (thesis §2.4.1, after Comaniciu & Meer 1997, 1999).
//!
//! Given a cloud of estimates, some of them outliers, the mean shift finds the densest place:
//! start at one estimate, take the plain mean of every estimate within a fixed distance (the
//! *bandwidth*, a flat kernel as the thesis describes), move there, repeat until the mean stops
//! moving. The thesis starts from one randomly chosen estimate; one random start can land on a
//! small cluster of outliers, so [`robust_mode`] starts from every estimate (or a deterministic,
//! evenly spaced subset of them) and keeps the mode with the most estimates inside its window
//! (ties: the earlier start). That removes the randomness and keeps the result reproducible.
//!
//! Coordinates must be normalised to comparable ranges before calling (the thesis normalises
//! `Ku·f` and `U0` "to the same range" so one bandwidth serves both): callers divide each axis by
//! its own scale.

/// The result of one mean-shift run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode<const D: usize> {
    /// The converged mean.
    pub mean: [f64; D],
    /// How many points lie within the bandwidth of `mean`.
    pub support: usize,
}

fn distance_sq<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Mean of the points within `bandwidth` of `centre` and how many there are.
fn window_mean<const D: usize>(
    points: &[[f64; D]],
    centre: &[f64; D],
    bandwidth: f64,
) -> Option<([f64; D], usize)> {
    let r2 = bandwidth * bandwidth;
    let mut sum = [0.0; D];
    let mut n = 0usize;
    for p in points.iter().filter(|p| distance_sq(p, centre) <= r2) {
        for (s, v) in sum.iter_mut().zip(p) {
            *s += v;
        }
        n += 1;
    }
    if n == 0 {
        return None;
    }
    Some((sum.map(|s| s / n as f64), n))
}

/// Runs the flat-kernel mean shift from `start` until the mean moves less than
/// `tolerance` (same units as the points) or `max_iterations` is reached.
///
/// Returns `None` when no point lies within the bandwidth of the start, or when the bandwidth
/// is not a positive finite number.
pub fn mean_shift<const D: usize>(
    points: &[[f64; D]],
    start: [f64; D],
    bandwidth: f64,
    tolerance: f64,
    max_iterations: usize,
) -> Option<Mode<D>> {
    if !(bandwidth.is_finite() && bandwidth > 0.0) {
        return None;
    }
    let mut centre = start;
    let mut support = 0;
    for _ in 0..max_iterations.max(1) {
        let (mean, n) = window_mean(points, &centre, bandwidth)?;
        let moved = distance_sq(&mean, &centre).sqrt();
        centre = mean;
        support = n;
        if moved <= tolerance {
            break;
        }
    }
    // The support at the final mean.
    if let Some((_, n)) = window_mean(points, &centre, bandwidth) {
        support = n;
    }
    Some(Mode {
        mean: centre,
        support,
    })
}

/// The densest mode of `points`: mean shift from up to `max_starts` evenly spaced points (all of
/// them when there are fewer), keeping the mode with the largest support (ties: earliest start).
///
/// Non-finite points are ignored. `None` when no finite point is given.
pub fn robust_mode<const D: usize>(
    points: &[[f64; D]],
    bandwidth: f64,
    max_starts: usize,
) -> Option<Mode<D>> {
    let finite: Vec<[f64; D]> = points
        .iter()
        .filter(|p| p.iter().all(|v| v.is_finite()))
        .copied()
        .collect();
    if finite.is_empty() {
        return None;
    }
    let starts = max_starts.clamp(1, finite.len());
    let step = finite.len() as f64 / starts as f64;
    let tolerance = bandwidth * 1e-4;
    let mut best: Option<Mode<D>> = None;
    for i in 0..starts {
        let start = finite[((i as f64 * step) as usize).min(finite.len() - 1)];
        if let Some(mode) = mean_shift(&finite, start, bandwidth, tolerance, 100)
            && best.is_none_or(|b| mode.support > b.support)
        {
            best = Some(mode);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Normal};

    #[test]
    fn finds_the_inlier_cluster_among_outliers() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let noise = Normal::new(0.0, 0.01).unwrap();
        let mut pts: Vec<[f64; 2]> = (0..70)
            .map(|_| [0.3 + noise.sample(&mut rng), -0.2 + noise.sample(&mut rng)])
            .collect();
        pts.extend((0..30).map(|_| [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)]));
        let mode = robust_mode(&pts, 0.05, 200).unwrap();
        assert!((mode.mean[0] - 0.3).abs() < 0.01, "{mode:?}");
        assert!((mode.mean[1] + 0.2).abs() < 0.01, "{mode:?}");
        assert!(mode.support >= 65);
    }

    #[test]
    fn empty_or_bad_input_gives_none() {
        assert!(robust_mode::<2>(&[], 0.1, 10).is_none());
        assert!(robust_mode(&[[f64::NAN, 0.0]], 0.1, 10).is_none());
        assert!(mean_shift(&[[0.0]], [0.0], f64::NAN, 1e-6, 10).is_none());
        assert!(mean_shift(&[[0.0]], [5.0], 0.1, 1e-6, 10).is_none());
    }
}
