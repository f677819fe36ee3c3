//! Where the recorded views stand, for "which views are near this place" questions: an
//! R*-tree (`rstar`) of view positions with their index in view order.
//!
//! The view memory asks it for the views whose range can reach a changed obstacle, and for
//! the views that can see an obstacle being recorded again; both answers come back in view
//! order, which is the order every histogram keeps its views in.

use rstar::primitives::GeomWithData;
use rstar::{AABB, RTree};
use vantage_geometry::{Segment, Vec2, distance_point_segment};

type Entry = GeomWithData<[f64; 2], usize>;

/// The positions of the first views, indexed.
#[derive(Debug, Clone, Default)]
pub struct ViewIndex {
    tree: RTree<Entry>,
}

impl ViewIndex {
    /// An index of `positions`, numbered in order.
    pub fn new(positions: impl IntoIterator<Item = Vec2>) -> Self {
        let entries = positions
            .into_iter()
            .enumerate()
            .map(|(i, p)| Entry::new([p.x, p.y], i))
            .collect();
        Self {
            tree: RTree::bulk_load(entries),
        }
    }

    /// Number of views indexed.
    pub fn len(&self) -> usize {
        self.tree.size()
    }

    /// True when no view is indexed.
    pub fn is_empty(&self) -> bool {
        self.tree.size() == 0
    }

    /// Adds the next view.
    pub fn push(&mut self, p: Vec2) {
        let i = self.tree.size();
        self.tree.insert(Entry::new([p.x, p.y], i));
    }

    /// The views within `radius_m` of `segment` (distance to the segment, ends included), in
    /// view order.
    pub fn near_segment(&self, segment: &Segment, radius_m: f64) -> Vec<usize> {
        let lo = segment.a.min(segment.b) - Vec2::splat(radius_m);
        let hi = segment.a.max(segment.b) + Vec2::splat(radius_m);
        let mut found: Vec<usize> = self
            .tree
            .locate_in_envelope(AABB::from_corners([lo.x, lo.y], [hi.x, hi.y]))
            .filter(|e| {
                let p = Vec2::new(e.geom()[0], e.geom()[1]);
                distance_point_segment(p, segment) <= radius_m
            })
            .map(|e| e.data)
            .collect();
        found.sort_unstable();
        found
    }

    /// The views in the box `lo..hi` widened by `radius_m` on every side (all views within
    /// `radius_m` of the box, and some a little farther), in view order.
    pub fn near_box(&self, lo: Vec2, hi: Vec2, radius_m: f64) -> Vec<usize> {
        let (lo, hi) = (lo - Vec2::splat(radius_m), hi + Vec2::splat(radius_m));
        let mut found: Vec<usize> = self
            .tree
            .locate_in_envelope(AABB::from_corners([lo.x, lo.y], [hi.x, hi.y]))
            .map(|e| e.data)
            .collect();
        found.sort_unstable();
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_near_a_segment_come_in_view_order() {
        let ps = [(5.0, 0.0), (0.0, 1.0), (9.0, 9.0), (2.0, -1.5), (0.0, 0.0)];
        let mut index = ViewIndex::new(ps[..3].iter().map(|&(x, y)| Vec2::new(x, y)));
        for &(x, y) in &ps[3..] {
            index.push(Vec2::new(x, y));
        }
        let s = Segment::new(Vec2::ZERO, Vec2::new(2.0, 0.0));
        let brute: Vec<usize> = (0..ps.len())
            .filter(|&i| distance_point_segment(Vec2::new(ps[i].0, ps[i].1), &s) <= 1.5)
            .collect();
        assert_eq!(index.near_segment(&s, 1.5), brute);
        assert_eq!(brute, [1, 3, 4]);
    }
}
