//! Angle arithmetic. All angles are radians, anticlockwise positive.

use std::f64::consts::{PI, TAU};

/// Wraps an angle into (−π, π].
///
/// Non-finite input is returned unchanged so that callers' own checks see it (we never invent
/// a finite angle from NaN).
pub fn wrap_angle(angle_rad: f64) -> f64 {
    if !angle_rad.is_finite() {
        return angle_rad;
    }
    let mut a = angle_rad.rem_euclid(TAU);
    if a > PI {
        a -= TAU;
    }
    a
}

/// Wraps an angle into [0, 2π).
pub fn wrap_angle_positive(angle_rad: f64) -> f64 {
    if !angle_rad.is_finite() {
        return angle_rad;
    }
    let a = angle_rad.rem_euclid(TAU);
    if a >= TAU { 0.0 } else { a }
}

/// The signed smallest rotation from `from_rad` to `to_rad`, in (−π, π].
pub fn angle_between(from_rad: f64, to_rad: f64) -> f64 {
    wrap_angle(to_rad - from_rad)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn wraps_known_values() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-12);
        assert!((wrap_angle_positive(-0.5) - (TAU - 0.5)).abs() < 1e-12);
        assert!((angle_between(PI - 0.1, -PI + 0.1) - 0.2).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn wrap_is_in_range_and_equivalent(a in -1e4f64..1e4) {
            let w = wrap_angle(a);
            prop_assert!(w > -PI - 1e-12 && w <= PI + 1e-12);
            prop_assert!((w.sin() - a.sin()).abs() < 1e-6);
            prop_assert!((w.cos() - a.cos()).abs() < 1e-6);
        }
    }
}
