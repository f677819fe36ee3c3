//! The evidence against each construction line (thesis §4.2.1, eq 4.1) and the diagonal test
//! of §4.2.2.
//!
//! For every pair of features the map has evaluated (mesh edges and tested diagonals) it caches
//! the visibility lines that cross it and whether the robot's body has been through it; Co
//! follows from the crossing features' current Cf. The cache is extended with each view's new
//! sight lines and body paths; when a feature's mesh vertex moves, the entries of the pairs at
//! it and near its lines of sight are dropped (sight lines end at feature positions).

use super::changes::Dirty;
use super::confidence::{self, obstacle_confidence};
use super::{FeatureId, WorldMap, edge_key};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use vantage_geometry::{Segment, Vec2, segment_capsule_clearance, segments_intersect_properly};

/// What crosses one feature pair: the visibility lines (indices into the map's list, ascending)
/// and whether the robot's body has been through it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Evidence {
    pub(super) sights: Vec<u32>,
    pub(super) body: bool,
    /// Free rays of the floor boundary that cross the pair (see [`super::floor`]).
    #[serde(default)]
    pub(super) floor: u32,
}

impl WorldMap {
    /// True when sight line `sight` violates the pair `a–b` (§4.2.1).
    pub(super) fn sight_crosses(&self, sight: u32, (a, b): (FeatureId, FeatureId)) -> bool {
        let s = self.sight_lines[sight as usize];
        let line = Segment::new(self.anchors[a as usize], self.anchors[b as usize]);
        confidence::violates_with_margin(
            s.from,
            s.feature,
            self.anchors[s.feature as usize],
            &line,
            a,
            b,
            s.margin_m.max(self.config.crossing_margin_m),
        )
    }

    /// True when a body path (segment, radius) passes through the pair `a–b`.
    fn body_crosses(&self, path: &(Segment, f64), (a, b): (FeatureId, FeatureId)) -> bool {
        let line = Segment::new(self.anchors[a as usize], self.anchors[b as usize]);
        segment_capsule_clearance(&path.0, &line) < path.1
    }

    /// The segment between the anchors of a feature pair.
    pub(super) fn pair_segment(&self, (a, b): (FeatureId, FeatureId)) -> Segment {
        Segment::new(self.anchors[a as usize], self.anchors[b as usize])
    }

    /// Fills the cache of what crosses `key`: the sight lines (ascending) and body paths near
    /// the pair (from the spatial index) that pass the exact tests.
    fn add_evidence(&mut self, key: (FeatureId, FeatureId)) {
        let line = self.pair_segment(key);
        let index = self.index();
        let sights: Vec<u32> = index
            .sights
            .near(&line, 0.0)
            .into_iter()
            .filter(|&s| self.sight_crosses(s, key))
            .collect();
        let body = index
            .bodies
            .near(&line, 0.0)
            .into_iter()
            .any(|p| self.body_crosses(&self.body_paths[p as usize], key));
        let floor = self
            .floor
            .rays_crossing(&line, self.config.crossing_margin_m);
        let features: Vec<FeatureId> = sights
            .iter()
            .map(|&s| self.sight_lines[s as usize].feature)
            .collect();
        self.crossings.insert(
            key,
            Evidence {
                sights,
                body,
                floor,
            },
        );
        let index = self.index_mut();
        index.crossings.set(key, &line, 0.0);
        for f in features {
            index.crossed_by.entry(f).or_default().insert(key);
        }
    }

    /// Eq 4.1 for the pair `a–b` (a mesh edge or a candidate diagonal), with current Cf values
    /// and each crossing free ray weighted by [`super::FLOOR_RAY_WEIGHT`]; 0 for a line the robot's own body has been through (see [`WorldMap::add_body_path`]).
    fn co_of(&mut self, a: FeatureId, b: FeatureId) -> f64 {
        let key = edge_key(a, b);
        let evidence = match self.crossings.get(&key) {
            Some(e) => e,
            None => {
                self.add_evidence(key);
                &self.crossings[&key]
            }
        };
        if evidence.body {
            return 0.0;
        }
        obstacle_confidence(
            evidence
                .sights
                .iter()
                .map(|&s| self.features[self.sight_lines[s as usize].feature as usize].confidence())
                .chain((0..evidence.floor).map(|_| super::FLOOR_RAY_WEIGHT)),
        )
    }

    /// Records that the robot's body (a disc of `radius_m`) travelled from `from` to `to`.
    ///
    /// An extension of the visibility constraint of §4.2.1 (not in the thesis): no obstacle can
    /// pass through a place the robot has occupied, so a construction line closer than
    /// `radius_m` to the robot's path is violated with certainty (Co = 0). Without it a line
    /// through the robot's own position — a mesh diagonal no line of sight ever crosses, since
    /// the offset camera always looks from the features' side — traps the robot (as in the
    /// `complex` scene's Area 1). Callers pass a radius smaller than the body's to allow for
    /// odometry error.
    pub fn add_body_path(&mut self, from: Vec2, to: Vec2, radius_m: f64) {
        if !(from.is_finite() && to.is_finite() && radius_m.is_finite() && radius_m > 0.0) {
            return;
        }
        let path = (Segment::new(from, to), radius_m);
        let keys = self.index().crossings.near(&path.0, radius_m);
        for key in keys {
            if self.body_crosses(&path, key)
                && let Some(e) = self.crossings.get_mut(&key)
                && !e.body
            {
                e.body = true;
                self.mark_pair(key);
            }
        }
        self.pairs.add_body(&path.0, path.1);
        let i = self.body_paths.len() as u32;
        self.body_paths.push(path);
        self.index_mut().bodies.set(i, &path.0, radius_m);
        self.redecide();
    }

    /// The diagonal test (§4.2.2) and then Co of the lines (eq 4.1), re-decided where the map
    /// changed since last time ([`super::changes`]). Returns the flips made.
    pub(super) fn redecide(&mut self) -> usize {
        let (flips, touched, undecided) = self.test_diagonals();
        self.refresh_lines(&touched);
        self.dirty = undecided;
        flips
    }

    /// Marks the ends of a pair whose Co may have changed.
    pub(super) fn mark_pair(&mut self, (a, b): (FeatureId, FeatureId)) {
        self.dirty.mark([a, b]);
    }

    /// §4.2.2: for each quadrilateral, keep as its diagonal the line more likely to be an
    /// obstacle (higher Co); ties keep the current (Delaunay) one. Passes over the
    /// quadrilaterals in a fixed order until one flips nothing; each pass visits those with a
    /// corner marked dirty or touched by the previous pass, and those whose flip the mesh
    /// refused (a pass over all of them would try those again).
    ///
    /// Returns the flips made, the corners to refresh the lines at (everything marked or
    /// touched), and the corners the next test must visit again (touched by the last pass, or
    /// of a refused flip).
    fn test_diagonals(&mut self) -> (usize, Dirty, Dirty) {
        let mut flips = 0;
        let mut scope = self.dirty.clone();
        let mut touched_all = self.dirty.clone();
        let mut undecided = Dirty::none();
        for _ in 0..self.config.max_diagonal_passes {
            let quads = match &scope {
                Dirty::All => self.mesh.quads(),
                Dirty::Some(ids) => self.mesh.quads_touching(ids),
            };
            let mut touched = Dirty::none();
            let mut changed = false;
            for quad in quads {
                if !self.mesh.has_edge(quad.a, quad.b) {
                    continue; // an earlier flip in this pass removed it
                }
                let ab = Segment::new(self.anchors[quad.a as usize], self.anchors[quad.b as usize]);
                let cd = Segment::new(self.anchors[quad.c as usize], self.anchors[quad.d as usize]);
                if !segments_intersect_properly(&ab, &cd, 1e-9) {
                    continue; // not convex: the other diagonal would leave the quadrilateral
                }
                let co_ab = self.co_of(quad.a, quad.b);
                let co_cd = self.co_of(quad.c, quad.d);
                if co_cd > co_ab + 1e-9 {
                    let corners = [quad.a, quad.b, quad.c, quad.d];
                    let (done, reach) = self.mesh.watched(&corners, &[], |m| m.flip(&quad));
                    touched.mark_touched(reach);
                    if done {
                        flips += 1;
                        changed = true;
                    } else {
                        touched.mark(corners);
                    }
                }
            }
            touched_all.merge(&touched);
            undecided = touched.clone();
            if !changed {
                break;
            }
            scope = touched;
        }
        (flips, touched_all, undecided)
    }

    /// Co of every mesh edge with an end in `at` (eq 4.1), lines that left the mesh there
    /// dropped, and the line index brought up to date.
    fn refresh_lines(&mut self, at: &Dirty) {
        let keys: BTreeSet<(FeatureId, FeatureId)> = match at {
            Dirty::All => self
                .lines
                .keys()
                .copied()
                .chain(self.mesh.edges())
                .collect(),
            Dirty::Some(ids) => {
                let mut keys = BTreeSet::new();
                for &v in ids {
                    if let Some(old) = self.index().lines_at.get(&v) {
                        keys.extend(old.iter().map(|&u| edge_key(v, u)));
                    }
                    keys.extend(self.mesh.neighbours(v).into_iter().map(|u| edge_key(v, u)));
                }
                keys
            }
        };
        for key in keys {
            if self.mesh.has_edge(key.0, key.1) {
                let co = self.co_of(key.0, key.1);
                self.lines.insert(key, co);
                let segment = self.pair_segment(key);
                let obstacle = co >= self.config.obstacle_co;
                let index = self.index_mut();
                index.lines.set(key, &segment, 0.0);
                if obstacle {
                    index.obstacles.set(key, &segment, 0.0);
                } else {
                    index.obstacles.remove(key);
                }
                index.lines_at.entry(key.0).or_default().insert(key.1);
                index.lines_at.entry(key.1).or_default().insert(key.0);
            } else if self.lines.remove(&key).is_some() {
                let index = self.index_mut();
                index.lines.remove(key);
                index.obstacles.remove(key);
                for (v, u) in [key, (key.1, key.0)] {
                    if let Some(set) = index.lines_at.get_mut(&v) {
                        set.remove(&u);
                    }
                }
            }
        }
    }
}
