//! Obstacle confidence Co of construction lines (thesis §4.2.1, eq 4.1).
//!
//! Manessis' visibility constraint: a line of sight from the camera to a feature it sees cannot
//! be crossed by an obstacle. Every such *visibility line* that crosses a construction line is a
//! violation; weighted by the confidence Cf of the feature seen, the line's confidence of being
//! a real obstacle is
//!
//! ```text
//! Co = Π_{i=1..N} (1 − Cf_i)        (eq 4.1)
//! ```
//!
//! over its N violations, assuming independent features. A line nothing has crossed has Co = 1
//! (§4.2.1: "when first created, each construction line has Co = 1"). Co never rises with more
//! violations, since every factor is in [0, 1].

use super::feature::FeatureId;
use crate::robot::PoseUncertainty;
use serde::{Deserialize, Serialize};
use vantage_geometry::{Segment, Vec2, segments_intersect_properly};

/// Co at or above which a construction line blocks a path (§4.2.1).
pub const OBSTACLE_CO: f64 = 0.7;

/// A crossing must lie at least this far (metres) from the ends of both lines to count: a line
/// of sight that ends at, or grazes the end of, a construction line does not violate it.
pub const CROSSING_MARGIN_M: f64 = 0.01;

/// A visibility line: from the camera position of one view to a feature seen from it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SightLine {
    /// The camera position (as estimated when the view was taken), metres.
    pub from: Vec2,
    /// The feature seen.
    pub feature: FeatureId,
    /// How far inside a construction line's ends this line must cross it to count, metres:
    /// the doubt about where the line really ran (see [`sight_margin_m`]); the map's own
    /// `crossing_margin_m` when larger.
    #[serde(default)]
    pub margin_m: f64,
}

/// The crossing margin of a sight line `range_m` long drawn from a pose the robot doubted by
/// `doubt`: 2σ of its sideways error at its far end, `2(σp + σθ·d)`. A line that seems to
/// cross a wall just inside its end may have passed beside it, and counting it would lower
/// the wall's Co (with odometry noise in `basic`, walls opened this way and the planner
/// drove into them with the pose right to 1 cm). Zero for a certain pose; never NaN.
pub fn sight_margin_m(doubt: &PoseUncertainty, range_m: f64) -> f64 {
    let m = 2.0 * (doubt.position_sigma_m.max(0.0) + doubt.heading_sigma_rad.max(0.0) * range_m);
    if m.is_finite() { m } else { 0.0 }
}

/// Eq 4.1: Co from the confidences of the features whose visibility lines cross the line.
pub fn obstacle_confidence(crossing_confidences: impl IntoIterator<Item = f64>) -> f64 {
    crossing_confidences
        .into_iter()
        .map(|cf| 1.0 - cf.clamp(0.0, 1.0))
        .product::<f64>()
        .clamp(0.0, 1.0)
}

/// True when the visibility line `sight` (from its camera to `to`, the feature's position)
/// violates the construction line `line` between features `a` and `b`.
///
/// A visibility line to one of the line's own end features never violates it.
pub fn violates(
    sight_from: Vec2,
    sight_feature: FeatureId,
    to: Vec2,
    line: &Segment,
    a: FeatureId,
    b: FeatureId,
) -> bool {
    violates_with_margin(sight_from, sight_feature, to, line, a, b, CROSSING_MARGIN_M)
}

/// [`violates`] with the crossing margin given: a sight line must pass at least `margin_m`
/// inside the line's ends to count (wider with a noisy sensor, whose sight lines graze the
/// ends of real walls).
pub fn violates_with_margin(
    sight_from: Vec2,
    sight_feature: FeatureId,
    to: Vec2,
    line: &Segment,
    a: FeatureId,
    b: FeatureId,
    margin_m: f64,
) -> bool {
    if sight_feature == a || sight_feature == b {
        return false;
    }
    segments_intersect_properly(&Segment::new(sight_from, to), line, margin_m)
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "these tests pin exact values")]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn untouched_line_is_an_obstacle() {
        assert_eq!(obstacle_confidence([]), 1.0);
        assert!((obstacle_confidence([0.5, 0.5]) - 0.25).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn co_in_range_and_never_rises(cfs in proptest::collection::vec(0.0f64..=1.0, 0..20), extra in 0.0f64..=1.0) {
            let co = obstacle_confidence(cfs.iter().copied());
            prop_assert!((0.0..=1.0).contains(&co));
            let more = obstacle_confidence(cfs.iter().copied().chain([extra]));
            prop_assert!(more <= co + 1e-15);
        }
    }
}
