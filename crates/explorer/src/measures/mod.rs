//! The view-improvement measures of a candidate pose (thesis §4.3, §5.2) and their joint use.
//!
//! | measure | thesis | file |
//! |---|---|---|
//! | obstacle-view improvement Io | eq 4.2 | [`obstacle_view`] |
//! | area-view improvement Ia | eq 4.3 | [`area_view`] |
//! | position similarity Ip | eq 4.4 | [`similarity`] |
//! | joint improvement IJ | eq 5.1 | [`joint`] |
//! | obstacle importance Oi | §5.2.1 | [`importance`] |

pub mod area_view;
pub mod importance;
pub mod joint;
pub mod obstacle_view;
pub mod similarity;

/// The difference of two view directions as a factor in [0, 1]: 0 for the same direction, 1
/// for opposite ones. The terms of the products in eq 4.2 and eq 4.3 (with magnitudes, E3).
pub fn angle_difference_factor(a_rad: f64, b_rad: f64) -> f64 {
    vantage_geometry::angle_between(a_rad, b_rad).abs() / std::f64::consts::PI
}
