//! Small dense matrices of the estimators: 2×2 covariances of positions, 3×3 of poses.

/// The inverse of a symmetric 3×3 matrix; `None` when singular.
pub fn inverse3(m: [[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    // Only symmetric matrices are inverted here, so row/column order does not matter.
    let g = glam::DMat3::from_cols_array_2d(&m);
    let det = g.determinant();
    if !(det.is_finite() && det.abs() > 1e-300) {
        return None;
    }
    let inv = g.inverse().to_cols_array_2d();
    inv.iter().flatten().all(|v| v.is_finite()).then_some(inv)
}

/// The inverse of a 2×2 matrix; `None` when singular.
pub fn inverse2(m: [[f64; 2]; 2]) -> Option<[[f64; 2]; 2]> {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if !(det.is_finite() && det.abs() > 1e-300) {
        return None;
    }
    Some([
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ])
}
