//! Hypothetical walls between every pair of features, for path safety.
//!
//! The mesh holds only some of the lines between features (a triangulation), and the diagonal
//! test of §4.2.2 can repair only one quadrilateral at a time. A long real wall whose two
//! ends are known may therefore be missing from the mesh when other features lie near it —
//! and a path through it looks feasible. For safety the planner also avoids every segment
//! between two features that no line of sight (of a feature with some confidence) and no
//! pass of the robot's body has ever crossed: it might be a wall.
//!
//! Pairs longer than `max_length_m` are not tracked (the cost is quadratic in the features).

use super::feature::FeatureId;
use std::collections::BTreeMap;
use vantage_geometry::{
    Segment, Vec2, distance_point_segment, segment_capsule_clearance, segments_intersect_properly,
};

/// A sight line must come from a feature at least this confident to clear a pair.
pub const CLEARING_CONFIDENCE: f64 = 0.3;

/// The never-crossed feature pairs.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct PairWalls {
    max_length_m: f64,
    /// Uncrossed pairs (lower id first) with their segments.
    #[serde(with = "crate::serde_pairs")]
    open: BTreeMap<(FeatureId, FeatureId), Segment>,
}

impl PairWalls {
    /// Tracks pairs up to `max_length_m` long.
    pub fn new(max_length_m: f64) -> Self {
        Self {
            max_length_m,
            open: BTreeMap::new(),
        }
    }

    /// Adds the pairs of a new feature with every earlier one, minus those already crossed by
    /// `sights` (from, to-feature position, feature id) or by `bodies`.
    pub fn add_feature(
        &mut self,
        id: FeatureId,
        at: Vec2,
        others: &[(FeatureId, Vec2)],
        sights: &[(Vec2, Vec2, FeatureId, f64)],
        bodies: &[(Segment, f64)],
    ) {
        for &(o, p) in others {
            if o == id || (p - at).length() > self.max_length_m || (p - at).length() < 1e-6 {
                continue;
            }
            let seg = Segment::new(at, p);
            let crossed = sights.iter().any(|(f, t, fid, margin)| {
                *fid != id
                    && *fid != o
                    && segments_intersect_properly(&Segment::new(*f, *t), &seg, *margin)
            }) || bodies
                .iter()
                .any(|(b, r)| segment_capsule_clearance(b, &seg) < *r);
            if !crossed {
                self.open
                    .insert(if id < o { (id, o) } else { (o, id) }, seg);
            }
        }
    }

    /// Removes the pairs a new line of sight (to feature `target`) crosses at least
    /// `margin_m` inside the ends of both.
    pub fn add_sight(&mut self, from: Vec2, to: Vec2, target: FeatureId, margin_m: f64) {
        let sight = Segment::new(from, to);
        self.open.retain(|(a, b), seg| {
            *a == target || *b == target || !segments_intersect_properly(&sight, seg, margin_m)
        });
    }

    /// Removes the pairs the robot's body passed through.
    pub fn add_body(&mut self, path: &Segment, radius_m: f64) {
        self.open
            .retain(|_, seg| segment_capsule_clearance(path, seg) >= radius_m);
    }

    /// Forgets every pair touching a feature (before re-adding it at a new position).
    pub fn remove_feature(&mut self, id: FeatureId) {
        self.open.retain(|(a, b), _| *a != id && *b != id);
    }

    /// True when a disc of `radius_m` moving from `from` to `to` keeps `radius_m` from every
    /// never-crossed pair — or, for a pair already closer than `radius_m` to `from`, moves away
    /// from it (as the bumper allows, `vantage_geometry::disc_sweep_time_of_impact`).
    ///
    /// Without the second clause a pair passing between the body fraction the robot has
    /// swept (`add_body`) and `radius_m` from the robot blocks every move, and the robot is
    /// trapped where it stands (seen on real maps, `vantage bench --suite shared`). The
    /// distance from a point moving along a line to a segment is convex in the distance
    /// travelled, so it never drops below its start value exactly when its derivative at the
    /// start is not negative.
    pub fn path_is_clear(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        let path = Segment::new(from, to);
        let lo = from.min(to) - Vec2::splat(radius_m);
        let hi = from.max(to) + Vec2::splat(radius_m);
        self.open.values().all(|s| {
            let (slo, shi) = (s.a.min(s.b), s.a.max(s.b));
            shi.x < lo.x
                || shi.y < lo.y
                || slo.x > hi.x
                || slo.y > hi.y
                || segment_capsule_clearance(&path, s) >= radius_m
                || moves_away(s, from, to, radius_m)
        })
    }

    /// Number of pairs still uncrossed.
    pub fn len(&self) -> usize {
        self.open.len()
    }

    /// True when no pair is tracked.
    pub fn is_empty(&self) -> bool {
        self.open.is_empty()
    }
}

/// True when `from` is within `radius_m` of `pair` and the straight move to `to` never gets
/// closer to it than at `from` (moving away, or along it).
fn moves_away(pair: &Segment, from: Vec2, to: Vec2, radius_m: f64) -> bool {
    let start = distance_point_segment(from, pair);
    if start >= radius_m {
        return false;
    }
    let d = to - from;
    if d.length_squared() < 1e-18 {
        return true;
    }
    // The closest point of the pair to `from`, and the first-order change of distance.
    let delta = pair.delta();
    let len2 = delta.length_squared();
    let t = if len2 > 0.0 {
        ((from - pair.a).dot(delta) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let closest = pair.a + delta * t;
    let away = from - closest;
    if away.length_squared() < 1e-18 {
        return false; // on the pair: no direction is away
    }
    // Convexity: the minimum over the move is at `from` iff the derivative there is ≥ 0.
    away.dot(d) >= 0.0 && segment_capsule_clearance(&Segment::new(from, to), pair) >= start - 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pair_close_to_the_robot_blocks_moves_towards_it_only() {
        let mut p = PairWalls::new(10.0);
        let (a, b): (FeatureId, FeatureId) = (0, 1);
        p.add_feature(a, Vec2::new(-2.0, 0.27), &[], &[], &[]);
        p.add_feature(
            b,
            Vec2::new(2.0, 0.27),
            &[(a, Vec2::new(-2.0, 0.27))],
            &[],
            &[],
        );
        assert_eq!(p.len(), 1);
        let at = Vec2::ZERO;
        assert!(p.path_is_clear(at, Vec2::new(0.0, -1.0), 0.3), "away");
        assert!(
            p.path_is_clear(at, Vec2::new(1.0, -0.1), 0.3),
            "away and along"
        );
        assert!(!p.path_is_clear(at, Vec2::new(0.0, 1.0), 0.3), "through it");
        assert!(!p.path_is_clear(at, Vec2::new(1.0, 0.05), 0.3), "closer");
        assert!(
            !p.path_is_clear(Vec2::new(0.0, -1.0), Vec2::new(0.0, 0.0), 0.3),
            "arriving"
        );
    }
}
