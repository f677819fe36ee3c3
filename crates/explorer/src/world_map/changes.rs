//! Where a view changed the map, so that the diagonal test (§4.2.2) and Co of the lines
//! (eq 4.1) are re-decided only there, with the result of re-deciding everything.
//!
//! A quadrilateral of the mesh can only be decided differently from last time when one of its
//! corners changed: an edge at it was added or removed (so its triangles changed), it moved,
//! or the Co of the quadrilateral's edge or of its other diagonal changed (a new sight line,
//! body path or free ray crossed the pair, or a crossing feature's Cf changed). Each such
//! change marks the corners it reaches ([`Dirty`]). The diagonal test then visits only the
//! quadrilaterals with a marked corner, in the order a pass over all of them takes; every
//! other quadrilateral was decided before from the same corners and the same Co, and would
//! be decided the same way again. Lines are recomputed only at marked corners.
//!
//! How far a mesh operation reaches is spade's business (an insertion legalises edges around
//! the new vertex, a removal re-triangulates the hole, dropping a kept diagonal restores the
//! Delaunay property nearby), so each operation is watched ([`Mesh::watched`]): the neighbours
//! of every vertex within [`WATCH_RINGS`] edges of it are recorded before and compared after.
//! A change spreads from the operation through triangles that share edges, so it can only
//! reach past the record through a recorded vertex whose neighbours changed and that has a
//! neighbour outside the record; then the whole mesh is marked.

use super::feature::FeatureId;
use super::mesh::Mesh;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};

/// How many edges around an operation the watch records.
pub const WATCH_RINGS: usize = 3;

/// The mesh corners whose quadrilaterals and lines must be re-decided.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub(super) enum Dirty {
    /// Every corner (a new or loaded map, or a change whose reach is not known).
    #[default]
    All,
    /// These corners.
    Some(BTreeSet<FeatureId>),
}

impl Dirty {
    /// Nothing marked.
    pub(super) fn none() -> Self {
        Dirty::Some(BTreeSet::new())
    }

    /// Marks corners.
    pub(super) fn mark(&mut self, ids: impl IntoIterator<Item = FeatureId>) {
        if let Dirty::Some(set) = self {
            set.extend(ids);
        }
    }

    /// Marks what a watched operation touched.
    pub(super) fn mark_touched(&mut self, touched: Touched) {
        match touched {
            Touched::Some(ids) => self.mark(ids),
            Touched::Unknown => *self = Dirty::All,
        }
    }

    /// Adds the marks of `other`.
    pub(super) fn merge(&mut self, other: &Dirty) {
        match other {
            Dirty::All => *self = Dirty::All,
            Dirty::Some(ids) => self.mark(ids.iter().copied()),
        }
    }
}

/// The vertices whose neighbours a watched mesh operation changed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Touched {
    /// Exactly these (every added or removed edge has both ends here).
    Some(BTreeSet<FeatureId>),
    /// The change may reach beyond the watched neighbourhood.
    Unknown,
}

impl Mesh {
    /// The neighbours of every vertex within `rings` edges of `seeds`.
    fn neighbourhood(
        &self,
        seeds: &[FeatureId],
        rings: usize,
    ) -> BTreeMap<FeatureId, Vec<FeatureId>> {
        let mut out = BTreeMap::new();
        let mut layer: Vec<FeatureId> = seeds
            .iter()
            .copied()
            .filter(|&s| self.contains(s))
            .collect();
        for depth in 0..=rings {
            let mut next = Vec::new();
            for id in layer {
                if out.contains_key(&id) {
                    continue;
                }
                let n = self.neighbours(id);
                if depth < rings {
                    next.extend(n.iter().copied());
                }
                out.insert(id, n);
            }
            layer = next;
        }
        out
    }

    /// Runs `op` on the mesh and says which vertices' neighbours it changed: `seeds` are the
    /// vertices the operation starts from (for an insertion, the corners of the triangle the
    /// new vertex lands in), `new` vertices it may add.
    pub(super) fn watched<T>(
        &mut self,
        seeds: &[FeatureId],
        new: &[FeatureId],
        op: impl FnOnce(&mut Mesh) -> T,
    ) -> (T, Touched) {
        let before = self.neighbourhood(seeds, WATCH_RINGS);
        let result = op(self);
        let recorded = |id: &FeatureId| before.contains_key(id) || new.contains(id);
        let mut touched = BTreeSet::new();
        let mut check = |id: FeatureId, was: &[FeatureId], is: &[FeatureId]| -> bool {
            if was == is {
                return true;
            }
            touched.insert(id);
            was.iter().chain(is).all(recorded)
        };
        let mut within = true;
        for (&id, was) in &before {
            within &= check(id, was, &self.neighbours(id));
        }
        for &id in new.iter().filter(|id| !before.contains_key(id)) {
            within &= check(id, &[], &self.neighbours(id));
        }
        if within && !before.is_empty() {
            (result, Touched::Some(touched))
        } else {
            (result, Touched::Unknown)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use vantage_geometry::Vec2;

    /// Every edge, to compare meshes.
    fn edges(m: &Mesh) -> BTreeSet<(FeatureId, FeatureId)> {
        m.edges().into_iter().collect()
    }

    /// A watched operation names both ends of every edge it added or removed, or says it
    /// cannot.
    #[test]
    fn watched_operations_name_every_changed_edge() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut m = Mesh::new();
        let mut n: FeatureId = 0;
        let (mut known, mut unknown) = (0, 0);
        for step in 0..600 {
            let before = edges(&m);
            let touched = if step % 3 == 2 && n > 10 {
                let id = rng.random_range(0..n);
                let p = Vec2::new(rng.random_range(0.0..30.0), rng.random_range(0.0..30.0));
                let mut seeds = vec![id];
                seeds.extend(m.corners_around(p).unwrap_or_default());
                m.watched(&seeds, &[], |m| m.move_vertex(id, p)).1
            } else if step % 3 == 1 && !m.quads().is_empty() {
                let quads = m.quads();
                let q = quads[rng.random_range(0..quads.len())];
                m.watched(&[q.a, q.b, q.c, q.d], &[], |m| m.flip(&q)).1
            } else {
                let p = Vec2::new(rng.random_range(0.0..30.0), rng.random_range(0.0..30.0));
                let seeds = m.corners_around(p).unwrap_or_default();
                let id = n;
                n += 1;
                m.watched(&seeds, &[id], |m| m.insert(id, p)).1
            };
            let after = edges(&m);
            match touched {
                Touched::Some(ids) => {
                    known += 1;
                    for (a, b) in before.symmetric_difference(&after) {
                        assert!(
                            ids.contains(a) && ids.contains(b),
                            "step {step}: edge {a}–{b}"
                        );
                    }
                }
                Touched::Unknown => unknown += 1,
            }
        }
        assert!(known > 10 * unknown, "{known} known, {unknown} unknown");
    }
}
