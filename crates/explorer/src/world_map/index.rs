//! Spatial indexes of the world map: axis-aligned boxes with keys in an R*-tree (`rstar`), so
//! that integrating a view and the planner's questions (which obstacle lines, feature pairs,
//! features and sight lines lie near a path or cross a segment) cost what is near, not the
//! whole map.
//!
//! An index only narrows the search: every caller applies its exact test to the keys it gets
//! back, and the keys come back sorted, so results and their order are those of a scan over
//! the keys in ascending order. The query box is widened by [`slack_m`] so that no key whose
//! exact test could pass (within rounding) is left out.

use super::feature::FeatureId;
use super::{Segment, Vec2, WorldMap};
use rstar::{AABB, RTree, RTreeObject};
use std::collections::{BTreeMap, BTreeSet};

/// How much a query box is widened beyond the exact test's reach, metres: 1 µm plus 1e-9 of the
/// coordinates' size, far above the rounding of the segment tests, far below anything they
/// measure.
pub(super) fn slack_m(lo: Vec2, hi: Vec2) -> f64 {
    1e-6 + 1e-9 * lo.abs().max(hi.abs()).max_element()
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry<K> {
    lo: [f64; 2],
    hi: [f64; 2],
    key: K,
}

impl<K> RTreeObject for Entry<K> {
    type Envelope = AABB<[f64; 2]>;
    fn envelope(&self) -> Self::Envelope {
        AABB::from_corners(self.lo, self.hi)
    }
}

/// Keys with one box each, answering "which keys' boxes meet this box".
#[derive(Debug, Clone)]
pub(super) struct BoxIndex<K> {
    tree: RTree<Entry<K>>,
    boxes: BTreeMap<K, ([f64; 2], [f64; 2])>,
}

impl<K> Default for BoxIndex<K> {
    fn default() -> Self {
        Self {
            tree: RTree::new(),
            boxes: BTreeMap::new(),
        }
    }
}

/// The box of a segment, widened by `by` on every side.
fn segment_box(s: &Segment, by: f64) -> ([f64; 2], [f64; 2]) {
    let (lo, hi) = (
        s.a.min(s.b) - Vec2::splat(by),
        s.a.max(s.b) + Vec2::splat(by),
    );
    ([lo.x, lo.y], [hi.x, hi.y])
}

impl<K: Copy + Ord + std::fmt::Debug> BoxIndex<K> {
    /// An index of the given keys and boxes, built at once.
    pub(super) fn bulk(items: impl IntoIterator<Item = (K, Segment, f64)>) -> Self {
        let boxes: BTreeMap<K, ([f64; 2], [f64; 2])> = items
            .into_iter()
            .map(|(k, s, by)| (k, segment_box(&s, by)))
            .collect();
        let entries = boxes
            .iter()
            .map(|(&key, &(lo, hi))| Entry { lo, hi, key })
            .collect();
        Self {
            tree: RTree::bulk_load(entries),
            boxes,
        }
    }

    /// Gives `key` the box of segment `s` widened by `by` (replacing any box it had).
    pub(super) fn set(&mut self, key: K, s: &Segment, by: f64) {
        let (lo, hi) = segment_box(s, by);
        if self.boxes.get(&key) == Some(&(lo, hi)) {
            return;
        }
        self.remove(key);
        self.boxes.insert(key, (lo, hi));
        self.tree.insert(Entry { lo, hi, key });
    }

    /// Forgets `key`.
    pub(super) fn remove(&mut self, key: K) {
        if let Some((lo, hi)) = self.boxes.remove(&key) {
            self.tree.remove(&Entry { lo, hi, key });
        }
    }

    /// True when `test` holds for a key whose box meets the box of `s` widened by `by` (and by
    /// [`slack_m`]); stops at the first, in no particular order.
    pub(super) fn any_near(&self, s: &Segment, by: f64, mut test: impl FnMut(K) -> bool) -> bool {
        if !(by.is_finite() && s.a.is_finite() && s.b.is_finite()) {
            return self.boxes.keys().any(|&k| test(k));
        }
        let by = by.max(0.0) + slack_m(s.a.min(s.b), s.a.max(s.b));
        let (lo, hi) = segment_box(s, by);
        self.tree
            .locate_in_envelope_intersecting(AABB::from_corners(lo, hi))
            .any(|e| test(e.key))
    }

    /// The keys whose boxes meet the box of `s` widened by `by` (and by [`slack_m`]), ascending.
    pub(super) fn near(&self, s: &Segment, by: f64) -> Vec<K> {
        if !(by.is_finite() && s.a.is_finite() && s.b.is_finite()) {
            // No box to search: every key, for the exact test to decide.
            return self.boxes.keys().copied().collect();
        }
        let by = by.max(0.0) + slack_m(s.a.min(s.b), s.a.max(s.b));
        let (lo, hi) = segment_box(s, by);
        let mut keys: Vec<K> = self
            .tree
            .locate_in_envelope_intersecting(AABB::from_corners(lo, hi))
            .map(|e| e.key)
            .collect();
        keys.sort_unstable();
        keys
    }
}

/// The indexes the world map keeps beside its data (rebuilt from the data when missing, as
/// after deserialising; see [`WorldMap::index`]).
#[derive(Debug, Clone, Default)]
pub(super) struct MapIndex {
    /// Feature estimates (points).
    pub(super) positions: BoxIndex<FeatureId>,
    /// Feature anchors, the positions the mesh uses (points).
    pub(super) anchors: BoxIndex<FeatureId>,
    /// Current construction lines (mesh edges) by their anchors.
    pub(super) lines: BoxIndex<(FeatureId, FeatureId)>,
    /// The construction lines that are obstacles (Co at least the obstacle threshold), by their
    /// anchors: the lines most queries ask for, without looking up every line's Co.
    pub(super) obstacles: BoxIndex<(FeatureId, FeatureId)>,
    /// Sight lines, from the camera to the seen feature's anchor.
    pub(super) sights: BoxIndex<u32>,
    /// Per feature, its sight lines.
    pub(super) sights_of: Vec<Vec<u32>>,
    /// Body paths, widened by their radius.
    pub(super) bodies: BoxIndex<u32>,
    /// Feature pairs with cached crossings, by their anchors.
    pub(super) crossings: BoxIndex<(FeatureId, FeatureId)>,
    /// Per feature, the other ends of its current construction lines.
    pub(super) lines_at: BTreeMap<FeatureId, BTreeSet<FeatureId>>,
    /// Per feature, the cached pairs one of its sight lines crosses (a superset: a pair dropped
    /// from the cache may stay listed).
    pub(super) crossed_by: BTreeMap<FeatureId, BTreeSet<(FeatureId, FeatureId)>>,
}

impl MapIndex {
    /// The indexes of a map's current data.
    pub(super) fn build(map: &WorldMap) -> Self {
        let point = |p: Vec2| Segment::new(p, p);
        let line = |(a, b): (FeatureId, FeatureId)| {
            Segment::new(map.anchors[a as usize], map.anchors[b as usize])
        };
        let mut sights_of = vec![Vec::new(); map.features.len()];
        for (i, s) in map.sight_lines.iter().enumerate() {
            sights_of[s.feature as usize].push(i as u32);
        }
        let mut lines_at: BTreeMap<FeatureId, BTreeSet<FeatureId>> = BTreeMap::new();
        for &(a, b) in map.lines.keys() {
            lines_at.entry(a).or_default().insert(b);
            lines_at.entry(b).or_default().insert(a);
        }
        let mut crossed_by: BTreeMap<FeatureId, BTreeSet<(FeatureId, FeatureId)>> = BTreeMap::new();
        for (&key, evidence) in &map.crossings {
            for &s in &evidence.sights {
                let feature = map.sight_lines[s as usize].feature;
                crossed_by.entry(feature).or_default().insert(key);
            }
        }
        Self {
            positions: BoxIndex::bulk(map.features.iter().map(|f| (f.id, point(f.position), 0.0))),
            anchors: BoxIndex::bulk(
                map.anchors
                    .iter()
                    .enumerate()
                    .map(|(i, &p)| (i as FeatureId, point(p), 0.0)),
            ),
            lines: BoxIndex::bulk(map.lines.keys().map(|&k| (k, line(k), 0.0))),
            obstacles: BoxIndex::bulk(
                map.lines
                    .iter()
                    .filter(|&(_, &co)| co >= map.config.obstacle_co)
                    .map(|(&k, _)| (k, line(k), 0.0)),
            ),
            sights: BoxIndex::bulk(
                (0..map.sight_lines.len() as u32).map(|i| (i, map.sight_segment(i), 0.0)),
            ),
            sights_of,
            bodies: BoxIndex::bulk(
                map.body_paths
                    .iter()
                    .enumerate()
                    .map(|(i, &(s, r))| (i as u32, s, r)),
            ),
            crossings: BoxIndex::bulk(map.crossings.keys().map(|&k| (k, line(k), 0.0))),
            lines_at,
            crossed_by,
        }
    }
}

impl WorldMap {
    /// The spatial indexes, built from the data on first use.
    pub(super) fn index(&self) -> &MapIndex {
        self.index.get_or_init(|| MapIndex::build(self))
    }

    /// The spatial indexes, to update with a change of the data.
    pub(super) fn index_mut(&mut self) -> &mut MapIndex {
        if self.index.get().is_none() {
            let built = MapIndex::build(self);
            self.index = built.into();
        }
        self.index
            .get_mut()
            .unwrap_or_else(|| unreachable!("the index was just built"))
    }

    /// The segment of sight line `i`: from its camera to its feature's anchor.
    pub(super) fn sight_segment(&self, i: u32) -> Segment {
        let s = &self.sight_lines[i as usize];
        Segment::new(s.from, self.anchors[s.feature as usize])
    }
}
