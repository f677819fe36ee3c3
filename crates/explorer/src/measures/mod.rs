//! The view-improvement measures of a candidate pose (thesis §4.3, §5.2) and their joint use.
//!
//! | measure | thesis | file |
//! |---|---|---|
//! | obstacle-view improvement Io | eq 4.2 | [`obstacle_view`] |
//! | area-view improvement Ia | eq 4.3 | [`area_view`] |
//! | position similarity Ip | eq 4.4 | [`similarity`] |
//! | joint improvement IJ | eq 5.1 | [`joint`] |
//! | obstacle importance Oi | §5.2.1 | [`importance`] |
//!
//! The products of eq 4.2 and 4.3 over the views a bin or cell has kept are
//! [`crate::view_memory::view_product`]: the memory uses the same bound to stop storing views
//! that cannot change a product.

pub mod area_view;
pub mod importance;
pub mod joint;
pub mod obstacle_view;
pub mod similarity;
