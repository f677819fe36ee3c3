//! Obstacle-view improvement Io (thesis §4.3.1, eq 4.2).
//!
//! ```text
//! Io = Σ_{i=1..N} Π_{p=1..P_T} (n·w_iX − n·w_ip)        (eq 4.2)
//! ```
//!
//! summed over the bins `i` of the obstacle side visible from the candidate X, the product over
//! the P_T views stored in bin i. Our reading (docs/design.md, E3): the product of *signed*
//! differences flips sign with the number of views, so each factor is a magnitude; we compare
//! the stored angles ξ rather than n·w = cos ξ (see `view_memory::obstacle_histogram`), as
//! |ξ_X − ξ_p| / π ∈ [0, 1]; and the empty product — a bin never seen — is 1, so an unseen
//! bin is worth most. Io therefore counts, roughly, the bins X would see for the first time,
//! plus a little for bins it would see from a new angle. A product stops once it is negligible
//! ([`NEGLIGIBLE_PRODUCT`](crate::view_memory::view_product::NEGLIGIBLE_PRODUCT)).

use crate::view_memory::ObstacleHistogram;
use crate::view_memory::view_product::{angle_difference_factor, product_of_factors};

/// Eq 4.2 with the E3 reading, for the bins `visible` from the candidate (bin index, ξ_X).
pub fn obstacle_view_improvement(histogram: &ObstacleHistogram, visible: &[(usize, f64)]) -> f64 {
    visible
        .iter()
        .map(|&(i, xi)| {
            histogram.bins.get(i).map_or(1.0, |stored| {
                product_of_factors(stored.iter().map(|&p| angle_difference_factor(xi, p)))
            })
        })
        .sum()
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "these tests pin exact values")]
mod tests {
    use super::*;

    #[test]
    fn unseen_bins_count_one_and_repeats_count_nothing() {
        let h = ObstacleHistogram {
            bins: vec![vec![], vec![0.3], vec![0.3, -0.3]],
        };
        assert_eq!(obstacle_view_improvement(&h, &[(0, 0.1)]), 1.0);
        assert_eq!(obstacle_view_improvement(&h, &[(1, 0.3)]), 0.0);
        let mirrored = obstacle_view_improvement(&h, &[(1, -0.3)]);
        assert!((mirrored - 0.6 / std::f64::consts::PI).abs() < 1e-12);
        assert!(obstacle_view_improvement(&h, &[(2, 0.0)]) < mirrored);
    }
}
