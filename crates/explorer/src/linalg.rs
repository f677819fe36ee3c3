//! Small dense matrices of the estimators: 2×2 covariances of positions (m²) and 3×3
//! covariances and information matrices of poses `(x, y, θ)`.
//!
//! Matrices are stored row major as `[[f64; N]; N]`, the form the world map and the vision
//! map serialise; glam's [`DMat2`] and [`DMat3`] do the arithmetic where their order of
//! operations is the estimators' own (determinants, products, sums, the 3×3 inverse). The
//! 2×2 inverse divides each cofactor by the determinant, as the estimators always have.
//!
//! **One tolerance.** A matrix counts as singular when its determinant is not finite or is
//! within [`SINGULAR_TOLERANCE`] of zero relative to the sum of the absolute products it is
//! the signed sum of (the permanent of `|A|`, which bounds the determinant's rounding error:
//! about `n·ε·perm|A|`, ε = 2.2·10⁻¹⁶). Below it fewer than four of the determinant's digits
//! are its own and the inverse is noise. The test is relative, so it does not depend on units
//! (m², rad², or their inverses, the information matrices), and every inverse, solve and
//! Gaussian product here uses it.

use glam::{DMat2, DMat3, DVec3};
use vantage_geometry::Vec2;

/// A 2×2 covariance, row major, m².
pub type Covariance = [[f64; 2]; 2];

/// A 3×3 matrix, row major.
pub type Mat3 = [[f64; 3]; 3];

/// Relative tolerance of singularity (see the module docs): `|det A| ≤ 10⁻¹² · perm |A|`.
pub const SINGULAR_TOLERANCE: f64 = 1e-12;

fn glam2(m: &Covariance) -> DMat2 {
    DMat2::from_cols_array_2d(m).transpose()
}

fn rows2(m: DMat2) -> Covariance {
    m.transpose().to_cols_array_2d()
}

/// True when a determinant `det` of terms summing in absolute value to `permanent` is
/// singular by [`SINGULAR_TOLERANCE`].
fn singular(det: f64, permanent: f64) -> bool {
    !(det.is_finite() && det.abs() > SINGULAR_TOLERANCE * permanent)
}

/// The determinant of a 2×2 matrix.
pub fn det2(m: &Covariance) -> f64 {
    glam2(m).determinant()
}

/// The inverse of a 2×2 matrix; `None` when singular (module docs).
pub fn inverse2(m: &Covariance) -> Option<Covariance> {
    let det = det2(m);
    let permanent = (m[0][0] * m[1][1]).abs() + (m[0][1] * m[1][0]).abs();
    if singular(det, permanent) {
        return None;
    }
    Some([
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ])
}

/// `m · v`.
pub fn mul_vec2(m: &Covariance, v: Vec2) -> Vec2 {
    glam2(m) * v
}

/// `a + b`.
pub fn add2(a: &Covariance, b: &Covariance) -> Covariance {
    rows2(glam2(a) + glam2(b))
}

/// `vᵀ m v`: with `m` an information matrix, the squared Mahalanobis length of `v`.
pub fn quadratic_form2(m: &Covariance, v: Vec2) -> f64 {
    v.dot(mul_vec2(m, v))
}

/// Eigenvalues of a symmetric 2×2 matrix, larger first.
pub fn eigenvalues2(m: &Covariance) -> (f64, f64) {
    let tr = m[0][0] + m[1][1];
    let d = ((m[0][0] - m[1][1]).powi(2) / 4.0 + m[0][1] * m[1][0])
        .max(0.0)
        .sqrt();
    (tr / 2.0 + d, tr / 2.0 - d)
}

/// The product of two Gaussian densities `N(mean_a, cov_a)·N(mean_b, cov_b)`, renormalised:
/// `Σ = (Σa⁻¹ + Σb⁻¹)⁻¹`, `μ = Σ (Σa⁻¹ μa + Σb⁻¹ μb)`. `None` when a covariance or the
/// fused information is singular, or the mean is not finite.
pub fn fuse_gaussians(
    mean_a: Vec2,
    cov_a: &Covariance,
    mean_b: Vec2,
    cov_b: &Covariance,
) -> Option<(Vec2, Covariance)> {
    let ia = inverse2(cov_a)?;
    let ib = inverse2(cov_b)?;
    let cov = inverse2(&add2(&ia, &ib))?;
    let mean = mul_vec2(&cov, mul_vec2(&ia, mean_a) + mul_vec2(&ib, mean_b));
    mean.is_finite().then_some((mean, cov))
}

/// The sum of the absolute products of a 3×3 determinant (the permanent of `|m|`).
fn permanent3(m: &Mat3) -> f64 {
    let a = m.map(|r| r.map(f64::abs));
    a[0][0] * (a[1][1] * a[2][2] + a[1][2] * a[2][1])
        + a[0][1] * (a[1][0] * a[2][2] + a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] + a[1][1] * a[2][0])
}

/// The inverse of a 3×3 matrix; `None` when singular (module docs) or not finite.
pub fn inverse3(m: &Mat3) -> Option<Mat3> {
    // Read as columns the rows make `mᵀ`, whose inverse `(m⁻¹)ᵀ` has `m⁻¹`'s rows as columns.
    let transposed = DMat3::from_cols_array_2d(m);
    if singular(transposed.determinant(), permanent3(m)) {
        return None;
    }
    let inv = transposed.inverse().to_cols_array_2d();
    inv.iter().flatten().all(|v| v.is_finite()).then_some(inv)
}

/// The solution `x` of `m x = b`, `m⁻¹ b`; `None` when `m` is singular (module docs).
pub fn solve3(m: &Mat3, b: [f64; 3]) -> Option<[f64; 3]> {
    let inv = DMat3::from_cols_array_2d(&inverse3(m)?).transpose();
    let x = inv * DVec3::from_array(b);
    x.is_finite().then_some(x.to_array())
}

/// Raises every eigenvalue of a symmetric covariance to at least `floor` (m²).
pub fn floor_covariance(m: &Covariance, floor: f64) -> Covariance {
    let (l1, l2) = eigenvalues2(m);
    if l2 >= floor {
        return *m;
    }
    // Eigenvector of l1 (or the x axis for an isotropic matrix).
    let v = if m[0][1].abs() > 1e-30 {
        Vec2::new(l1 - m[1][1], m[0][1]).normalize()
    } else if m[0][0] >= m[1][1] {
        Vec2::X
    } else {
        Vec2::Y
    };
    let (a, b) = (l1.max(floor), l2.max(floor));
    let w = v.perp();
    [
        [a * v.x * v.x + b * w.x * w.x, a * v.x * v.y + b * w.x * w.y],
        [a * v.x * v.y + b * w.x * w.y, a * v.y * v.y + b * w.y * w.y],
    ]
}

/// The sum of the diagonal (m² and rad² added: only used to rank covariances of one kind).
pub fn trace3(c: &Mat3) -> f64 {
    c[0][0] + c[1][1] + c[2][2]
}

/// `a − b`, elementwise.
pub fn sub3(a: &Mat3, b: &Mat3) -> Mat3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] - b[i][j]))
}

/// `a + b`, elementwise.
pub fn add3(a: &Mat3, b: &Mat3) -> Mat3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + b[i][j]))
}

/// Sylvester's criterion: a symmetric 3×3 matrix is positive definite when its three leading
/// principal minors are.
pub fn is_positive_definite3(m: &Mat3) -> bool {
    let minor2 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    m[0][0] > 0.0 && minor2 > 0.0 && det > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fusion_of_equal_gaussians_halves_the_covariance() {
        let c = [[4e-4, 1e-4], [1e-4, 2e-4]];
        let (m, f) = fuse_gaussians(Vec2::ZERO, &c, Vec2::new(0.02, 0.0), &c).unwrap();
        assert!((m - Vec2::new(0.01, 0.0)).length() < 1e-12);
        for i in 0..2 {
            for j in 0..2 {
                assert!((f[i][j] - c[i][j] / 2.0).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn inverses_undo_their_matrix_and_refuse_singular_ones_at_any_scale() {
        let m = [[4e-4, 1e-4], [1e-4, 2e-4]];
        let i = inverse2(&m).unwrap();
        let v = Vec2::new(0.3, -0.7);
        assert!((mul_vec2(&i, mul_vec2(&m, v)) - v).length() < 1e-12);
        for scale in [1e-9, 1.0, 1e9] {
            let rank_one = [[scale, 2.0 * scale], [2.0 * scale, 4.0 * scale]];
            assert!(inverse2(&rank_one).is_none(), "{scale}");
            let tiny = [[1e-4 * scale, 0.0], [0.0, 1e-4 * scale]];
            assert!(inverse2(&tiny).is_some(), "{scale}");
        }
        let a = [[2.0, 0.5, 0.1], [0.5, 1.0, -0.2], [0.1, -0.2, 0.5]];
        let ai = inverse3(&a).unwrap();
        let product = DMat3::from_cols_array_2d(&ai) * DMat3::from_cols_array_2d(&a);
        assert!(product.abs_diff_eq(DMat3::IDENTITY, 1e-12), "{product}");
        let x = solve3(&a, [1.0, 2.0, 3.0]).unwrap();
        for (row, b) in a.iter().zip([1.0, 2.0, 3.0]) {
            assert!((row.iter().zip(&x).map(|(m, x)| m * x).sum::<f64>() - b).abs() < 1e-12);
        }
        let singular = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]];
        assert!(inverse3(&singular).is_none() && solve3(&singular, [1.0; 3]).is_none());
        assert!(inverse3(&[[f64::NAN; 3]; 3]).is_none());
    }

    #[test]
    fn eigenvalues_of_a_rotated_ellipse() {
        let (s, c) = 0.4f64.sin_cos();
        let (a, b) = (3e-3, 1e-4);
        let m = [
            [a * c * c + b * s * s, (a - b) * c * s],
            [(a - b) * c * s, a * s * s + b * c * c],
        ];
        let (l1, l2) = eigenvalues2(&m);
        assert!((l1 - a).abs() < 1e-15 && (l2 - b).abs() < 1e-15);
        assert!((det2(&m) - a * b).abs() < 1e-18);
    }
}
