//! Next-best-viewpoint planning around corners and through openings (thesis Chapter 3).
//!
//! # The idea
//!
//! The robot stands at `P` and may drive a fixed distance `r` in a straight line. Which direction
//! `θ` gives the best view *around* a corner, or *through* an opening formed by two corners? As
//! the end point `P'` moves round the circle of radius `r`, the line of sight from `P'` past a
//! corner `C` swings. With `R = |PC|`, `γ` the bearing of `C` and `φ = γ − θ`, the angle at the
//! corner in the triangle `P P' C` is (eq 3.3)
//!
//! ```text
//!     tan ψ = r sin φ / (R − r cos φ)
//! ```
//!
//! and the bearing of `C` seen from `P'` is `γ + ψ`: `ψ` is exactly how much further round the
//! corner the robot sees after the move. So:
//!
//! - **one corner** ([`one_corner`]): maximise `J1 = tan ψ` (eq 3.3); the optimum is the tangent
//!   point, `cos(γ − θ) = r/R` (eq 3.1, 3.7), `J1* = r/√(R² − r²)` (eq 3.8). Which of the two
//!   tangents is the maximum depends on the side the wall is on (§3.5.2).
//! - **one opening** ([`opening`]) between corners `C1` (anticlockwise, left) and `C2`
//!   (clockwise, right): the view angle through it grows by `ψ1 − ψ2` (eq 3.11), utility
//!   `J2 = tan(ψ1 − ψ2)` (eq 3.12), closed-form optimum eq 3.26 (equidistant) and eq 3.32
//!   (general).
//! - **N corners** ([`n_corners`]): `JN = Σ tan(ψ2i−1 − ψ2i)` (eq 3.33), maximised numerically
//!   ([`numeric`]).
//! - **which openings** ([`threshold`]): an opening stops being a candidate once the robot's path
//!   has crossed it (§3.5.3).
//! - **how stable** ([`error_analysis`]): the standard deviation σθ of the chosen direction from
//!   pose and corner errors (eq 3.35–3.41, Appendix A), checked by central differences and
//!   Monte Carlo ([`sigma_check`]).
//!
//! # Conventions (erratum E6)
//!
//! Chapter 3 measures `γ` and `θ` from the robot's current heading; Appendix A uses
//! `γ = h − atan(X/Y)`. Here **every angle is a world-frame bearing, radians, anticlockwise from
//! +x**: `γ` is the world bearing of the corner and `θ` the world direction of the move. The
//! formulas only ever use differences `γ − θ`, so they hold unchanged; the heading enters only at
//! the boundary (the command line prints `θ − heading` as well). A pose error in heading does not
//! change the planned world direction but does rotate the executed one, which is why `σh²` adds
//! straight onto `σθ²` (eq 3.38).
//!
//! Corners of an opening may be given in either order: [`OpeningGeometry::new`] numbers them as
//! the thesis does (§3.3.1, "numbered in a clockwise direction"): `C1` is the one whose bearing is
//! anticlockwise of the other, so `γ1 − γ2 ∈ [0, π]`.
//!
//! # What "the maximum" means (a deviation, on purpose)
//!
//! `tan` is increasing on (−π/2, π/2), so maximising `J2 = tan(ψ1 − ψ2)` and maximising the gain
//! in view angle `ψ1 − ψ2` pick the same `θ` whenever the gain stays below π/2. When `r` comes
//! close to `R1` or `R2` the gain can pass π/2: `tan` then has a pole, and the thesis' utility
//! "breaks into two tangential spikes" (§3.5, Fig 3.7). We always maximise the view-angle gain
//! itself (the quantity the utility stands for, eq 3.2/3.11) and report the utility as
//! [`saturated_tan`] of it, which is finite and monotone. Where the thesis' `tan` is finite and
//! below the saturation, the two are identical.
//!
//! # Erratum E2: p and q
//!
//! The thesis prints two definitions of `p` and `q` in the general opening optimum: eq 3.31
//! (`p = (R1R2 + r²)/(r(R1 + R2)) · cos μ`, `q = (R1R2 − r²)/(r(R1 − R2)) · sin μ`) and eq 3.34 /
//! A.1 (the two fractions swapped). **Eq 3.31 is right.** It follows from dividing eq 3.28 by
//! `r(R1² − R2²)` (we redid the algebra), and the test
//! `opening::tests::e2_closed_form_matches_numeric_maximum` compares both with a numerical
//! maximisation of `J2` over 10 000 random configurations: eq 3.31 agrees to 4·10⁻⁸ rad (the
//! numeric tolerance), eq 3.34 is off by more than 1° in 98.6 % of them, by up to 163° (docs/nbv.md).
//! The printed minus sign of eq 3.32 picks the maximum only when `R1 < R2`; we evaluate both roots. The appendix's σθ derivatives are built
//! on the swapped definition, so [`error_analysis`] differentiates the optimum itself instead.
//!
//! # Fallbacks (never NaN)
//!
//! Every public function returns a finite direction or `None`. `None` means: `r ≤ 0` (no move:
//! nothing to plan, the caller rotates in place), non-finite input, a corner on top of the robot,
//! or a single corner without a wall side. Where the closed form is ill-conditioned (`R1 ≈ R2`,
//! `r → R`, `λ < 1`; §3.5, §3.6.4) the numerical maximum is used; when `r ≥ min(R1, R2)` (the
//! move could pass a corner; the thesis assumes `r < R`) an opening falls back to the
//! equidistant rule eq 3.26, as §3.5 advises, and a single corner to heading straight at it
//! (the `r → R` limit of eq 3.1). [`Viewpoint::method`] says which rule produced the answer.

pub mod error_analysis;
pub mod n_corners;
pub mod numeric;
pub mod one_corner;
pub mod opening;
pub mod sigma_check;
pub mod threshold;

pub use error_analysis::{CornerErrors, PoseErrors, corner_sigma_theta, opening_sigma_theta};
pub use n_corners::{ViewTarget, openings_viewpoint, targets_viewpoint, utility_curve};
pub use one_corner::{corner_viewpoint, dummy_opening};
pub use opening::{OpeningGeometry, opening_viewpoint};
pub use sigma_check::{finite_difference_sigma_theta, monte_carlo_sigma_theta};
pub use threshold::{candidate_openings, path_crossed_opening};

use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;
use vantage_geometry::Vec2;

/// The largest view-angle gain the utility is evaluated at, radians: `tan` of it is about 1000.
///
/// Gains beyond it (only possible when `r` is close to a corner's range) are clamped so the
/// utility stays finite and monotone; see the module doc.
pub const MAX_GAIN_RAD: f64 = FRAC_PI_2 - 1e-3;

/// Smallest range to a corner, metres, for it to define a bearing.
pub const MIN_RANGE_M: f64 = 1e-9;

/// On which side of a single corner its wall lies, as the robot at its current position sees the
/// corner (§3.5.2).
///
/// `Left`: the wall runs off to the left of the corner (anticlockwise of its bearing), so the
/// unseen space is behind the wall on the left and the robot must move to the *right* to look
/// round it (Fig 3.2(a): the tangent point `Q`). `Right` is the mirror image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallSide {
    /// The wall extends anticlockwise (to the left) of the corner.
    Left,
    /// The wall extends clockwise (to the right) of the corner.
    Right,
}

impl WallSide {
    /// +1 for `Left`, −1 for `Right`: the sign that turns `ψ` into the gain of view round the
    /// corner.
    pub fn sign(self) -> f64 {
        match self {
            WallSide::Left => 1.0,
            WallSide::Right => -1.0,
        }
    }
}

/// An obstacle corner in the world frame, with the side its wall is on (needed for single
/// corners only; ignored when the corner is one end of an [`Opening`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Corner {
    /// Corner position in the world, metres.
    pub position: Vec2,
    /// Wall side relative to the robot's view, for single corners.
    pub wall: Option<WallSide>,
}

/// An opening between two corners, world frame, metres. The order of `a` and `b` does not matter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Opening {
    /// One end.
    pub a: Vec2,
    /// The other end.
    pub b: Vec2,
}

/// Which rule produced a [`Viewpoint`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Closed form: eq 3.1 (one corner) or eq 3.32 with p, q of eq 3.31 (one opening).
    ClosedForm,
    /// Equidistant rule eq 3.26: head for the middle of the opening (exact when `R1 = R2`; the
    /// §3.5 fallback when `r ≥ min(R1, R2)`).
    Equidistant,
    /// Numerical maximisation over θ ([`numeric`]).
    Numeric,
    /// A single corner within one move (`r ≥ R`): head straight at it, the `r → R` limit of
    /// eq 3.1. The caller must check the path for collisions.
    RangeBeyondCorner,
}

/// A planned move: the direction to drive `r` in, where it ends, and the utility there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Viewpoint {
    /// Direction of the move, world frame, radians in (−π, π].
    pub direction_rad: f64,
    /// End point of the move, `robot + r·(cos θ, sin θ)`, world frame, metres.
    pub target: Vec2,
    /// The utility (J1, J2 or JN) at the optimum, saturated (see [`saturated_tan`]).
    pub utility: f64,
    /// The rule that produced it.
    pub method: Method,
}

impl Viewpoint {
    /// A viewpoint for direction `direction_rad`, driving `r_m` from `robot`.
    pub(crate) fn new(
        robot: Vec2,
        direction_rad: f64,
        r_m: f64,
        utility: f64,
        method: Method,
    ) -> Self {
        let direction_rad = vantage_geometry::wrap_angle(direction_rad);
        Self {
            direction_rad,
            target: robot + Vec2::from_angle(direction_rad) * r_m,
            utility,
            method,
        }
    }
}

/// `tan` of a view-angle gain clamped to ±[`MAX_GAIN_RAD`]: the thesis' utility where it is
/// finite and monotone, and a finite, still increasing stand-in past the pole.
pub fn saturated_tan(gain_rad: f64) -> f64 {
    if gain_rad.is_nan() {
        return f64::NEG_INFINITY;
    }
    gain_rad.clamp(-MAX_GAIN_RAD, MAX_GAIN_RAD).tan()
}

/// The angle `ψ` at a corner in the triangle `P P' C` (eq 3.3), radians, signed: positive when
/// the move goes clockwise of the corner's bearing (`φ = γ − θ > 0`) and the corner then appears
/// further anticlockwise.
///
/// Computed as `atan2(r sin φ, R − r cos φ)`, which equals `atan` of eq 3.3 for `r < R` and stays
/// defined (in (−π, π]) for `r ≥ R`.
pub fn corner_angle_psi(phi_rad: f64, range_m: f64, r_m: f64) -> f64 {
    let (s, c) = phi_rad.sin_cos();
    (r_m * s).atan2(range_m - r_m * c)
}

/// [`corner_angle_psi`] from unit vectors: the move along `direction = (cos θ, sin θ)`, the corner
/// at bearing `unit = (cos γ, sin γ)`, so `sin φ = direction × unit` and `cos φ = direction · unit`.
/// Saves the `sin_cos` per corner when one direction is tried against many corners.
pub fn corner_angle_psi_unit(direction: Vec2, unit: Vec2, range_m: f64, r_m: f64) -> f64 {
    (r_m * direction.perp_dot(unit)).atan2(range_m - r_m * direction.dot(unit))
}

/// `tan ψ` of eq 3.3 without trigonometry, `r sin φ / (R − r cos φ)` from unit vectors as in
/// [`corner_angle_psi_unit`], when `R − r cos φ > 0` (then `ψ ∈ (−π/2, π/2)` and this is exactly
/// `tan` of it); `None` otherwise.
pub fn corner_tan_psi_unit(direction: Vec2, unit: Vec2, range_m: f64, r_m: f64) -> Option<f64> {
    let den = range_m - r_m * direction.dot(unit);
    (den > 0.0).then(|| r_m * direction.perp_dot(unit) / den)
}

/// `dψ/dφ` (eq 3.6): `(R r cos φ − r²)/(R² + r² − 2 R r cos φ)`.
pub fn corner_angle_psi_derivative(phi_rad: f64, range_m: f64, r_m: f64) -> f64 {
    let c = phi_rad.cos();
    let d = range_m * range_m + r_m * r_m - 2.0 * range_m * r_m * c;
    if d <= 0.0 {
        return 0.0;
    }
    (range_m * r_m * c - r_m * r_m) / d
}

/// True for a usable move distance: finite and positive.
pub(crate) fn valid_move(r_m: f64) -> bool {
    r_m.is_finite() && r_m > 0.0
}

/// Range and world bearing from `robot` to `point`, or `None` if they coincide or are not finite.
pub(crate) fn range_bearing(robot: Vec2, point: Vec2) -> Option<(f64, f64)> {
    let d = point - robot;
    let range = d.length();
    if !range.is_finite() || range < MIN_RANGE_M {
        return None;
    }
    Some((range, d.y.atan2(d.x)))
}
