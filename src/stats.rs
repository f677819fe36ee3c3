//! Quantiles of a sample, one definition for every statistic Vantage prints (bench quartiles
//! and median curves, decision-time medians and percentiles, the Monte Carlo tables).
//!
//! The definition is linear interpolation between order statistics, type 7 of Hyndman & Fan,
//! "Sample quantiles in statistical packages" (The American Statistician 50(4), 1996), the
//! default of R and NumPy: for `n` sorted values `v[0] ≤ … ≤ v[n−1]` and `p ∈ [0, 1]`,
//!
//! ```text
//!     h = (n − 1)·p,   Q(p) = v[⌊h⌋] + (h − ⌊h⌋)·(v[⌈h⌉] − v[⌊h⌋])
//! ```
//!
//! so `Q(0)` is the minimum, `Q(1)` the maximum, and the median of an even count is the mean of
//! the middle two.

/// The `p`-quantile of `sorted` (ascending), by linear interpolation (module doc). `None` for
/// no values or `p` outside `[0, 1]`.
pub fn quantile_of_sorted(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() || !(0.0..=1.0).contains(&p) {
        return None;
    }
    let h = (sorted.len() - 1) as f64 * p;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    Some(sorted[lo] + (sorted[hi] - sorted[lo]) * (h - lo as f64))
}

/// The finite values of `values`, sorted ascending (NaN and infinities dropped).
pub fn sorted_finite(values: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// The `p`-quantile of the finite values of `values` ([`quantile_of_sorted`] of
/// [`sorted_finite`]); `None` when none is finite.
pub fn quantile(values: &[f64], p: f64) -> Option<f64> {
    quantile_of_sorted(&sorted_finite(values), p)
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // the expected values are exact in binary
mod tests {
    use super::*;

    #[test]
    fn interpolates_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile_of_sorted(&v, 0.0), Some(1.0));
        assert_eq!(quantile_of_sorted(&v, 1.0), Some(4.0));
        assert_eq!(quantile_of_sorted(&v, 0.5), Some(2.5));
        assert_eq!(quantile_of_sorted(&v, 0.25), Some(1.75));
        assert_eq!(quantile_of_sorted(&[7.0], 0.99), Some(7.0));
    }

    #[test]
    fn empty_or_out_of_range_is_none() {
        assert_eq!(quantile_of_sorted(&[], 0.5), None);
        assert_eq!(quantile_of_sorted(&[1.0], 1.5), None);
        assert_eq!(quantile_of_sorted(&[1.0], f64::NAN), None);
        assert_eq!(quantile(&[f64::NAN, f64::INFINITY], 0.5), None);
    }

    #[test]
    fn unsorted_input_is_sorted_and_non_finite_dropped() {
        assert_eq!(
            quantile(&[4.0, f64::NAN, 1.0, 3.0, 2.0, 5.0], 0.5),
            Some(3.0)
        );
    }
}
