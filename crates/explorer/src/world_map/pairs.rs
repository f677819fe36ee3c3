//! Hypothetical walls between every pair of features, for path safety.
//!
//! The mesh holds only some of the lines between features (a triangulation), and the diagonal
//! test of §4.2.2 can repair only one quadrilateral at a time. A long real wall whose two
//! ends are known may therefore be missing from the mesh when other features lie near it —
//! and a path through it looks feasible. For safety the planner also avoids every segment
//! between two features that no line of sight (of a feature with some confidence) and no
//! pass of the robot's body has ever crossed: it might be a wall.
//!
//! Pairs longer than `max_length_m` are not tracked, so a feature has pairs only with the
//! features near it; the pairs sit in a spatial index ([`super::index`]), so a path check or
//! a new line of sight costs the pairs near it.

use super::feature::FeatureId;
use super::index::BoxIndex;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;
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
    /// The open pairs by place and by feature (derived data, rebuilt on first use after
    /// loading).
    #[serde(skip)]
    index: OnceLock<PairIndex>,
}

/// The open pairs by place, and each feature's partners.
#[derive(Debug, Clone, Default)]
struct PairIndex {
    boxes: BoxIndex<(FeatureId, FeatureId)>,
    partners: BTreeMap<FeatureId, BTreeSet<FeatureId>>,
}

impl PairIndex {
    fn build(open: &BTreeMap<(FeatureId, FeatureId), Segment>) -> Self {
        let mut partners: BTreeMap<FeatureId, BTreeSet<FeatureId>> = BTreeMap::new();
        for &(a, b) in open.keys() {
            partners.entry(a).or_default().insert(b);
            partners.entry(b).or_default().insert(a);
        }
        Self {
            boxes: BoxIndex::bulk(open.iter().map(|(&k, &s)| (k, s, 0.0))),
            partners,
        }
    }
}

impl PairWalls {
    /// Tracks pairs up to `max_length_m` long.
    pub fn new(max_length_m: f64) -> Self {
        Self {
            max_length_m,
            ..Default::default()
        }
    }

    /// The longest pair tracked, metres.
    pub fn max_length_m(&self) -> f64 {
        self.max_length_m
    }

    fn index_mut(&mut self) -> &mut PairIndex {
        if self.index.get().is_none() {
            self.index = PairIndex::build(&self.open).into();
        }
        self.index
            .get_mut()
            .unwrap_or_else(|| unreachable!("the index was just built"))
    }

    fn index(&self) -> &PairIndex {
        self.index.get_or_init(|| PairIndex::build(&self.open))
    }

    fn insert(&mut self, key: (FeatureId, FeatureId), seg: Segment) {
        let index = self.index_mut();
        index.boxes.set(key, &seg, 0.0);
        index.partners.entry(key.0).or_default().insert(key.1);
        index.partners.entry(key.1).or_default().insert(key.0);
        self.open.insert(key, seg);
    }

    fn remove(&mut self, key: (FeatureId, FeatureId)) {
        let index = self.index_mut();
        index.boxes.remove(key);
        for (x, y) in [key, (key.1, key.0)] {
            if let Some(p) = index.partners.get_mut(&x) {
                p.remove(&y);
            }
        }
        self.open.remove(&key);
    }

    /// Adds the pairs of a new feature with the features `others` (every feature within
    /// `max_length_m` of it, at least), minus those `crossed(pair, other)` says a line of sight
    /// or the robot's body has already crossed.
    pub fn add_feature(
        &mut self,
        id: FeatureId,
        at: Vec2,
        others: &[(FeatureId, Vec2)],
        crossed: impl Fn(&Segment, FeatureId) -> bool,
    ) {
        for &(o, p) in others {
            if o == id || (p - at).length() > self.max_length_m || (p - at).length() < 1e-6 {
                continue;
            }
            let seg = Segment::new(at, p);
            if !crossed(&seg, o) {
                self.insert(if id < o { (id, o) } else { (o, id) }, seg);
            }
        }
    }

    /// Removes the pairs a new line of sight (to feature `target`) crosses at least
    /// `margin_m` inside the ends of both.
    pub fn add_sight(&mut self, from: Vec2, to: Vec2, target: FeatureId, margin_m: f64) {
        let sight = Segment::new(from, to);
        let crossed: Vec<_> = self
            .index()
            .boxes
            .near(&sight, 0.0)
            .into_iter()
            .filter(|&(a, b)| {
                a != target
                    && b != target
                    && segments_intersect_properly(&sight, &self.open[&(a, b)], margin_m)
            })
            .collect();
        for key in crossed {
            self.remove(key);
        }
    }

    /// Removes the pairs the robot's body passed through.
    pub fn add_body(&mut self, path: &Segment, radius_m: f64) {
        let crossed: Vec<_> = self
            .index()
            .boxes
            .near(path, radius_m)
            .into_iter()
            .filter(|k| segment_capsule_clearance(path, &self.open[k]) < radius_m)
            .collect();
        for key in crossed {
            self.remove(key);
        }
    }

    /// Forgets every pair touching a feature (before re-adding it at a new position).
    pub fn remove_feature(&mut self, id: FeatureId) {
        let partners: Vec<FeatureId> = self
            .index()
            .partners
            .get(&id)
            .map(|p| p.iter().copied().collect())
            .unwrap_or_default();
        for o in partners {
            self.remove(if id < o { (id, o) } else { (o, id) });
        }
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
        self.index()
            .boxes
            .near(&path, radius_m)
            .into_iter()
            .all(|k| {
                let s = &self.open[&k];
                let (slo, shi) = (s.a.min(s.b), s.a.max(s.b));
                shi.x < lo.x
                    || shi.y < lo.y
                    || slo.x > hi.x
                    || slo.y > hi.y
                    || segment_capsule_clearance(&path, s) >= radius_m
                    || moves_away(s, from, to, radius_m)
            })
    }

    /// True when a disc of `radius_m` standing at `p` keeps `radius_m` from every
    /// never-crossed pair. No pair is exempt: a disc standing still moves away from nothing
    /// (the exemption of [`Self::path_is_clear`] is for a move leaving a pair behind).
    pub fn disc_is_clear(&self, p: Vec2, radius_m: f64) -> bool {
        let at = Segment::new(p, p);
        self.index()
            .boxes
            .near(&at, radius_m)
            .into_iter()
            .all(|k| distance_point_segment(p, &self.open[&k]) >= radius_m)
    }

    /// The segments of the pairs still uncrossed, in key order.
    pub fn segments(&self) -> impl Iterator<Item = Segment> + '_ {
        self.open.values().copied()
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
pub(super) fn moves_away(pair: &Segment, from: Vec2, to: Vec2, radius_m: f64) -> bool {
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
        p.add_feature(a, Vec2::new(-2.0, 0.27), &[], |_, _| false);
        p.add_feature(
            b,
            Vec2::new(2.0, 0.27),
            &[(a, Vec2::new(-2.0, 0.27))],
            |_, _| false,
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

    #[test]
    fn a_disc_standing_near_a_pair_is_not_clear_whichever_side_the_pair_lies() {
        // The pair runs north–south 0.27 m west of the disc: a move east leaves it behind,
        // but the disc where it stands is within its radius.
        let mut p = PairWalls::new(10.0);
        p.add_feature(0, Vec2::new(-0.27, -2.0), &[], |_, _| false);
        p.add_feature(
            1,
            Vec2::new(-0.27, 2.0),
            &[(0, Vec2::new(-0.27, -2.0))],
            |_, _| false,
        );
        let at = Vec2::ZERO;
        assert!(
            p.path_is_clear(at, at + Vec2::X * 1e-6, 0.3),
            "a move east leaves it"
        );
        assert!(!p.disc_is_clear(at, 0.3), "the disc overlaps it");
        assert!(p.disc_is_clear(Vec2::new(0.05, 0.0), 0.3), "0.32 m off");
    }
}
