//! Area-view improvement Ia (thesis §4.3.2, eq 4.3).
//!
//! ```text
//! Ia = Σ_{i,j} Π_{p=1..P_T} (n·w'(i,j)_X − n·w(i,j)_p)        (eq 4.3)
//! ```
//!
//! over the area cells visible from the candidate X. As for Io (docs/design.md, E3): magnitudes,
//! the empty product is 1 (a cell never seen is worth most), and since an area cell has no
//! normal we compare the directions of the viewlines themselves: |angle(w_X, w_p)| / π.
//! A product stops once it is negligible ([`NEGLIGIBLE_PRODUCT`](crate::view_memory::view_product::NEGLIGIBLE_PRODUCT)).

use crate::view_memory::AreaHistogram;
use crate::view_memory::view_product::{angle_difference_factor, product_of_factors};
use vantage_geometry::Vec2;

/// Eq 4.3 with the E3 reading, for the cells `visible` from a camera at `camera`.
pub fn area_view_improvement(area: &AreaHistogram, camera: Vec2, visible: &[usize]) -> f64 {
    visible
        .iter()
        .map(|&i| {
            let w = area.centre(i) - camera;
            let dir = w.y.atan2(w.x);
            product_of_factors(
                area.directions(i)
                    .iter()
                    .map(|&p| angle_difference_factor(dir, f64::from(p))),
            )
        })
        .sum()
}
