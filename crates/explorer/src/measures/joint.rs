//! Normalisation of the measures and the joint improvement IJ (thesis §5.2, eq 5.1).
//!
//! "The original values are divided by their respective maximum values (chosen after a number
//! of test runs)" (§5.2). Our maxima, from the geometry rather than test runs:
//! - Io: the bins of an obstacle one view can hold at full range, `range / bin`;
//! - Ia: the area cells of one full field of view, `(fov/2)·range² / cell²`;
//! - Ip: ten coincident views.
//!
//! Each normalised value is clamped to [0, 1].
//!
//! Eq 5.1 prints `IJ = max(Ĩo + Ĩa + (1 − Ĩp))`, while §5.3.2 reports IJ values of 10¹²: the
//! obstacle importance multiplies the sum (docs/design.md, E5). We use
//!
//! ```text
//! IJ = Oi · (Ĩo + Ĩa + 1 − Ĩp)        (eq 5.1, E5)
//! ```
//!
//! maximised over the candidates.

use serde::{Deserialize, Serialize};

/// The maxima that normalise Io, Ia and Ip to [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Normalisation {
    /// Divides Io.
    pub io_max: f64,
    /// Divides Ia.
    pub ia_max: f64,
    /// Divides Ip.
    pub ip_max: f64,
}

impl Normalisation {
    /// The maxima for a camera of `fov_rad`, `range_m` and histograms of `bin_m` / `cell_m`.
    pub fn for_camera(fov_rad: f64, range_m: f64, bin_m: f64, cell_m: f64) -> Self {
        Self {
            io_max: (range_m / bin_m).max(1.0),
            ia_max: (fov_rad / 2.0 * range_m * range_m / (cell_m * cell_m)).max(1.0),
            ip_max: 10.0,
        }
    }

    /// The three normalised measures (Ĩo, Ĩa, Ĩp), each in [0, 1].
    pub fn apply(&self, io: f64, ia: f64, ip: f64) -> (f64, f64, f64) {
        let n = |v: f64, m: f64| {
            if v.is_finite() {
                (v / m).clamp(0.0, 1.0)
            } else {
                0.0
            }
        };
        (n(io, self.io_max), n(ia, self.ia_max), n(ip, self.ip_max))
    }
}

/// Eq 5.1 with E5: `IJ = Oi · (Ĩo + Ĩa + 1 − Ĩp)`.
pub fn joint_improvement(importance: f64, io_n: f64, ia_n: f64, ip_n: f64) -> f64 {
    let v = importance * (io_n + ia_n + 1.0 - ip_n);
    if v.is_finite() { v.max(0.0) } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn normalised_in_range(io in -1e9f64..1e9, ia in -1e9f64..1e9, ip in -1e9f64..1e9, oi in 0.0f64..1e30) {
            let n = Normalisation::for_camera(1.0, 5.0, 0.25, 0.25);
            let (a, b, c) = n.apply(io, ia, ip);
            for v in [a, b, c] { prop_assert!((0.0..=1.0).contains(&v)); }
            let j = joint_improvement(oi, a, b, c);
            prop_assert!(j.is_finite() && j >= 0.0 && j <= 3.0 * oi + 1e-9);
        }
    }
}
