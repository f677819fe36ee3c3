//! The pose algebra of the map builder's prediction (step 2 of the pipeline in the parent
//! module): relative poses, and a pose covariance carried through an odometry step to first
//! order, `F P Fᵀ + Q`, so a heading error sweeps the position sideways and stays correlated
//! with it. Pure functions of poses, covariances and the odometry error model.

use crate::geometry::{Pose, Vec2, wrap_angle};
use crate::localisation::OdometryModel;

/// `a⁻¹ ∘ b`: the pose `b` seen from `a`.
pub(super) fn relative(a: &Pose, b: &Pose) -> Pose {
    Pose {
        position: a.inverse_transform_point(b.position),
        heading_rad: wrap_angle(b.heading_rad - a.heading_rad),
    }
}

/// `a⁻¹`: the pose that undoes `a`.
pub(super) fn inverse(a: &Pose) -> Pose {
    relative(a, &Pose::new(0.0, 0.0, 0.0))
}

/// `c` with a small floor so it stays invertible (1 mm, 0.01°).
pub(super) fn floored(mut c: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    c[0][0] += 1e-6;
    c[1][1] += 1e-6;
    c[2][2] += (0.01f64.to_radians()).powi(2);
    c
}

/// A pose covariance carried over a rigid displacement `delta_in_world`: `F P Fᵀ` with
/// `F = [[1, 0, −Δy], [0, 1, Δx], [0, 0, 1]]` (a heading error δ at the start moves the end
/// by `δ · Δ⊥`).
pub(super) fn shear(p: &[[f64; 3]; 3], delta_in_world: Vec2) -> [[f64; 3]; 3] {
    let f = [
        [1.0, 0.0, -delta_in_world.y],
        [0.0, 1.0, delta_in_world.x],
        [0.0, 0.0, 1.0],
    ];
    let fp: [[f64; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| f[i][k] * p[k][j]).sum()));
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| fp[i][k] * f[j][k]).sum()))
}

/// The variance of the heading change odometry reports for one step (the heading part of
/// [`grown`]), rad²: σ `rotation_sigma_rad_per_rad · |Δα| + heading_sigma_rad_per_m · d`, the
/// bias added to the σ.
pub(super) fn step_heading_variance(noise: &OdometryModel, step: &Pose) -> f64 {
    ((noise.rotation_sigma_rad_per_rad + noise.rotation_bias_rad_per_rad.abs())
        * step.heading_rad.abs()
        + noise.heading_sigma_rad_per_m * step.position.length())
    .powi(2)
}

/// `covariance` carried through one odometry `step` (in the camera frame at heading
/// `heading_rad`) to first order, `F P Fᵀ + Q`: `F` moves the step's displacement `Δ` (world
/// frame) with the heading, `F = [[1, 0, −Δy], [0, 1, Δx], [0, 0, 1]]`, so a heading error
/// sweeps the position sideways *and stays correlated with it* (a heading corrected later
/// corrects the position it swept); `Q` has σ along the motion `distance_sigma_fraction · d`
/// and the heading variance of [`step_heading_variance`] (biases added to the σ).
pub(super) fn grown(
    noise: &OdometryModel,
    covariance: [[f64; 3]; 3],
    heading_rad: f64,
    step: &Pose,
) -> [[f64; 3]; 3] {
    let d = step.position.length();
    let delta = Vec2::from_angle(heading_rad).rotate(step.position);
    let dir = delta.normalize_or_zero();
    let var_along =
        ((noise.distance_sigma_fraction + noise.distance_bias_fraction.abs()) * d).powi(2);
    let var_heading = step_heading_variance(noise, step);
    let mut c = shear(&covariance, delta);
    c[0][0] += var_along * dir.x * dir.x;
    c[0][1] += var_along * dir.x * dir.y;
    c[1][0] += var_along * dir.x * dir.y;
    c[1][1] += var_along * dir.y * dir.y;
    c[2][2] += var_heading;
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{is_positive_definite3, sub3};

    /// A heading σ of 1° and no position error, carried 2 m east.
    fn carried_heading() -> [[f64; 3]; 3] {
        let var = 1f64.to_radians().powi(2);
        let p = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, var]];
        shear(&p, Vec2::new(2.0, 0.0))
    }

    #[test]
    fn a_heading_error_sweeps_the_position_sideways_and_stays_correlated() {
        let c = carried_heading();
        let var = 1f64.to_radians().powi(2);
        // Sideways (y) by 2 m · δ, fully correlated with the heading; nothing along x.
        assert!((c[1][1] - 4.0 * var).abs() < 1e-15, "{c:?}");
        assert!((c[1][2] - 2.0 * var).abs() < 1e-15 && (c[2][1] - c[1][2]).abs() < 1e-18);
        assert!(c[0][0].abs() < 1e-18 && c[0][2].abs() < 1e-18);
        assert!((c[2][2] - var).abs() < 1e-18);
    }

    #[test]
    fn carrying_twice_is_carrying_once_over_the_sum() {
        let p = [[4e-4, 1e-5, -2e-5], [1e-5, 9e-4, 3e-5], [-2e-5, 3e-5, 3e-4]];
        let (a, b) = (Vec2::new(0.7, -0.2), Vec2::new(-1.1, 0.4));
        let twice = shear(&shear(&p, a), b);
        let once = shear(&p, a + b);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (twice[i][j] - once[i][j]).abs() < 1e-15,
                    "{twice:?} vs {once:?}"
                );
            }
        }
    }

    #[test]
    fn positive_definite_tells_a_covariance_from_a_difference_that_is_none() {
        assert!(is_positive_definite3(&floored([[0.0; 3]; 3])));
        // Fully correlated (singular) is not positive definite; floored it is.
        let c = carried_heading();
        assert!(!is_positive_definite3(&c));
        assert!(is_positive_definite3(&floored(c)));
        // A difference with a negative variance is no covariance.
        let d = sub3(&floored([[0.0; 3]; 3]), &floored(floored([[0.0; 3]; 3])));
        assert!(!is_positive_definite3(&d));
        assert!(!is_positive_definite3(&[[f64::NAN; 3]; 3]));
    }

    #[test]
    fn a_straight_step_grows_the_variance_along_it_and_a_turn_the_heading() {
        let noise = OdometryModel {
            distance_sigma_fraction: 0.02,
            rotation_sigma_rad_per_rad: 0.01,
            ..OdometryModel::default()
        };
        let drive = Pose::new(1.0, 0.0, 0.0);
        let c = grown(&noise, [[0.0; 3]; 3], std::f64::consts::FRAC_PI_2, &drive);
        // The camera faces north: the drive's 2 cm σ lies along y, nothing across or in heading.
        assert!((c[1][1] - 0.02f64.powi(2)).abs() < 1e-15, "{c:?}");
        assert!(c[0][0].abs() < 1e-15 && c[2][2].abs() < 1e-18, "{c:?}");
        let turn = Pose::new(0.0, 0.0, 2.0);
        assert!((step_heading_variance(&noise, &turn) - 0.02f64.powi(2)).abs() < 1e-15);
        let relative_turn = relative(&Pose::new(1.0, 2.0, 0.5), &Pose::new(1.0, 2.0, 2.5));
        assert!((relative_turn.heading_rad - 2.0).abs() < 1e-12);
        let undone = Pose::new(1.0, 2.0, 0.5).compose(&inverse(&Pose::new(1.0, 2.0, 0.5)));
        assert!(undone.position.length() < 1e-12 && undone.heading_rad.abs() < 1e-12);
    }
}
