//! The product over stored views that eq 4.2 (obstacle bins) and eq 4.3 (area cells) take:
//! one factor per view a bin or cell has kept, the difference between that view's direction
//! and the candidate's, as a magnitude (docs/design.md, E3).
//!
//! It lives with the view memory because the memory uses it too: a cell stops storing
//! directions once no candidate's product could change ([`super::area_histogram::saturated`]).

/// The difference of two view directions as a factor in [0, 1]: 0 for the same direction, 1
/// for opposite ones. The terms of the products in eq 4.2 and eq 4.3 (with magnitudes, E3).
pub fn angle_difference_factor(a_rad: f64, b_rad: f64) -> f64 {
    vantage_geometry::angle_between(a_rad, b_rad).abs() / std::f64::consts::PI
}

/// Below this a product of eq 4.2 or eq 4.3 stops being evaluated.
///
/// Deviation for speed: every factor is in [0, 1], so the product only falls as more stored
/// views are multiplied in, and a bin or cell whose product is already under 10⁻¹² adds nothing
/// a decision can tell apart from 0 (a never-seen bin or cell adds 1). Without the cut the cost
/// of a product grows with every view that saw the bin or cell, and on a run of thousands of
/// moves through a finished map that made decisions several times slower; with it a product
/// stops after a few dozen factors.
pub const NEGLIGIBLE_PRODUCT: f64 = 1e-12;

/// `Π factors`, stopped once it is below [`NEGLIGIBLE_PRODUCT`] (the factors are in [0, 1]).
pub fn product_of_factors(factors: impl IntoIterator<Item = f64>) -> f64 {
    let mut product = 1.0;
    for f in factors {
        product *= f;
        if product < NEGLIGIBLE_PRODUCT {
            break;
        }
    }
    product
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_of_factors_is_the_product_until_it_is_negligible() {
        assert!((product_of_factors([0.5, 0.25, 0.8]) - 0.1).abs() < 1e-15);
        assert!((product_of_factors([]) - 1.0).abs() < 1e-15);
        // Stops at the first partial product below the cut: never below cut × smallest factor.
        let cut = product_of_factors(std::iter::repeat_n(0.5, 10_000));
        assert!(
            (NEGLIGIBLE_PRODUCT * 0.5..NEGLIGIBLE_PRODUCT).contains(&cut),
            "{cut}"
        );
        assert!(product_of_factors([0.3, 0.0, 0.9]).abs() < 1e-300);
    }
}
