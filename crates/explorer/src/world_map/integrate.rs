//! Integrating one view into the world map, in the order of thesis §4.2: associate and fuse
//! (Cf votes and sightings, eq 2.13), update the mesh (Fig 4.1), add the view's visibility
//! lines and bring the never-crossed pairs and the cached crossings up to date, then the
//! diagonal test (§4.2.2) and Co of every line (eq 4.1).

use super::association::Association;
use super::confidence::{SightLine, sight_margin_m};
use super::{
    FeatureId, FeatureObservation, MapError, MapUpdate, MapView, Mesh, MeshError, WorldFeature,
    WorldMap, feature, is_covariance, pairs,
};
use crate::robot::PoseUncertainty;
use std::collections::BTreeSet;
use vantage_geometry::{
    Pose, Segment, Vec2, segment_capsule_clearance, segments_intersect_properly,
};

impl WorldMap {
    /// Integrates one view: the camera pose (estimated), its field of view and range, and the
    /// edges it saw in world coordinates.
    pub fn integrate(
        &mut self,
        camera: Pose,
        fov_rad: f64,
        range_m: f64,
        observations: &[FeatureObservation],
    ) -> Result<MapUpdate, MapError> {
        self.integrate_uncertain(
            camera,
            PoseUncertainty::default(),
            fov_rad,
            range_m,
            observations,
        )
    }

    /// [`Self::integrate`] for a view taken from a pose the robot doubts: its sight lines
    /// count against a construction line only when they cross it `doubt.margin_m(length)`
    /// inside its ends (see [`sight_margin_m`]).
    pub fn integrate_uncertain(
        &mut self,
        camera: Pose,
        doubt: PoseUncertainty,
        fov_rad: f64,
        range_m: f64,
        observations: &[FeatureObservation],
    ) -> Result<MapUpdate, MapError> {
        validate(camera, observations)?;
        // Built before any data changes, then kept up to date with each change.
        self.index_mut();
        let view_index = self.views.len() as u32;
        self.views.push(MapView { camera });
        let mut update = MapUpdate::default();
        let observed_now = self.fuse(observations, view_index, &mut update);
        let seen = self.count_sightings(&observed_now, camera, fov_rad, range_m);
        self.update_mesh(&mut update)?;
        self.add_sight_lines(&update, camera.position, doubt);
        // Cf of every feature observed or seen changed, and with it Co of the pairs its lines
        // of sight cross.
        for id in update.observed.iter().chain(&seen) {
            let pairs: Vec<_> = self
                .index()
                .crossed_by
                .get(id)
                .into_iter()
                .flatten()
                .copied()
                .filter(|key| self.crossings.contains_key(key))
                .collect();
            for key in pairs {
                self.mark_pair(key);
            }
        }
        // The diagonal test (§4.2.2), then Co of the lines.
        update.flips = self.redecide();
        Ok(update)
    }

    /// Step 1: each known feature takes at most one observation per view, nearest pairs first
    /// (deterministic: ties by index), fused by multiplying the Gaussians (V += 1); the others
    /// become new features. Returns, per feature, whether this view observed it.
    fn fuse(
        &mut self,
        observations: &[FeatureObservation],
        view_index: u32,
        update: &mut MapUpdate,
    ) -> Vec<bool> {
        let assoc = self.associate(observations);
        let mut observed_now = vec![false; self.features.len()];
        for (obs_index, target) in assoc.iter().enumerate() {
            let obs = &observations[obs_index];
            match *target {
                Association::Duplicate => {}
                Association::Known(id) => {
                    let f = &mut self.features[id as usize];
                    let (m, c) = feature::fuse_gaussians(
                        f.position,
                        &f.covariance,
                        obs.position,
                        &obs.covariance,
                    );
                    f.position = m;
                    f.covariance = c;
                    f.votes += 1;
                    f.seen_from.push(view_index);
                    if obs.confidence.is_some() {
                        f.confidence_override = obs.confidence;
                    }
                    self.index_mut().positions.set(id, &Segment::new(m, m), 0.0);
                    observed_now[id as usize] = true;
                    update.observed.push(id);
                }
                Association::New => {
                    let id = self.features.len() as FeatureId;
                    self.features.push(WorldFeature {
                        id,
                        position: obs.position,
                        covariance: obs.covariance,
                        votes: 1,
                        seen: 0,
                        seen_from: vec![view_index],
                        confidence_override: obs.confidence,
                    });
                    self.anchors.push(obs.position);
                    self.clearing.push(false);
                    let at = Segment::new(obs.position, obs.position);
                    let index = self.index_mut();
                    index.positions.set(id, &at, 0.0);
                    index.anchors.set(id, &at, 0.0);
                    index.sights_of.push(Vec::new());
                    observed_now.push(true);
                    update.new_features.push(id);
                    update.observed.push(id);
                }
            }
        }
        observed_now
    }

    /// Step 2, S of eq 2.13: every feature whose place was in view (observed, or in the field
    /// of view, in range and not hidden behind a known obstacle) was "seen" once more. Returns
    /// those features.
    fn count_sightings(
        &mut self,
        observed_now: &[bool],
        camera: Pose,
        fov_rad: f64,
        range_m: f64,
    ) -> Vec<FeatureId> {
        let mut seen = Vec::new();
        let half = (fov_rad / 2.0 - self.config.seen_fov_margin_rad).max(0.0);
        for (id, &observed) in observed_now.iter().enumerate() {
            let in_view = observed || {
                let p = self.features[id].position;
                let d = (p - camera.position).length();
                d <= range_m
                    && camera.bearing_to(p).abs() <= half
                    && self.is_visible(camera.position, p, Some(id as FeatureId))
            };
            if in_view {
                self.features[id].seen += 1;
                seen.push(id as FeatureId);
            }
        }
        seen
    }

    /// Step 3, the mesh (Fig 4.1): move features whose estimate moved, insert new ones.
    fn update_mesh(&mut self, update: &mut MapUpdate) -> Result<(), MapError> {
        for id in 0..self.features.len() {
            let fid = id as FeatureId;
            let is_new = update.new_features.contains(&fid);
            let p = self.features[id].position;
            if is_new {
                let seeds = self.mesh.corners_around(p).unwrap_or_default();
                let (inserted, touched) = self.mesh.watched(&seeds, &[fid], |m| m.insert(fid, p));
                self.dirty.mark_touched(touched);
                if let Err(MeshError::OutOfRange(..)) = inserted {
                    return Err(MapError::NonFinite("feature position"));
                }
            } else if (p - self.anchors[id]).length() > self.config.anchor_move_m {
                let mut seeds = vec![fid];
                seeds.extend(self.mesh.corners_around(p).unwrap_or_default());
                let (moved, touched) = self.mesh.watched(&seeds, &[], |m| m.move_vertex(fid, p));
                self.dirty.mark_touched(touched);
                // A move the mesh refuses (the estimate landed exactly on another feature)
                // keeps the old anchor; the next view that moves the estimate tries again.
                if moved.is_ok() {
                    // Visibility lines end at feature positions: the cached crossings of the
                    // pairs at this feature and near its lines of sight, before and after the
                    // move, may change.
                    self.forget_crossings_at(fid);
                    self.dirty.mark([fid]);
                    self.anchors[id] = p;
                    update.moved.push(fid);
                    self.reindex_anchor(fid);
                    self.forget_crossings_at(fid);
                }
            }
        }
        Ok(())
    }

    /// Drops the cached crossings of the pairs at feature `id` and of those near its lines of
    /// sight (both as the anchor stands now), marking their ends.
    fn forget_crossings_at(&mut self, id: FeatureId) {
        let at = self.anchors[id as usize];
        let index = self.index();
        let mut keys: BTreeSet<(FeatureId, FeatureId)> = index
            .crossings
            .near(&Segment::new(at, at), 0.0)
            .into_iter()
            .filter(|&(a, b)| a == id || b == id)
            .collect();
        for &s in &index.sights_of[id as usize] {
            keys.extend(index.crossings.near(&self.sight_segment(s), 0.0));
        }
        for key in keys {
            if self.crossings.remove(&key).is_some() {
                self.index_mut().crossings.remove(key);
                self.mark_pair(key);
            }
        }
    }

    /// Brings the indexes up to date with a feature's new anchor: its point and its sight
    /// lines, which end there.
    fn reindex_anchor(&mut self, id: FeatureId) {
        let p = self.anchors[id as usize];
        let sights: Vec<(u32, Segment)> = self.index().sights_of[id as usize]
            .iter()
            .map(|&s| (s, self.sight_segment(s)))
            .collect();
        let index = self.index_mut();
        index.anchors.set(id, &Segment::new(p, p), 0.0);
        for (s, segment) in sights {
            index.sights.set(s, &segment, 0.0);
        }
    }

    /// Step 4: the visibility lines of this view (from the camera at `from` to every feature
    /// it observed), the never-crossed pairs they clear, and the cached crossings they add to.
    fn add_sight_lines(&mut self, update: &MapUpdate, from: Vec2, doubt: PoseUncertainty) {
        let first_new_sight = self.sight_lines.len();
        for &id in &update.observed {
            let length_m = (self.anchors[id as usize] - from).length();
            let s = self.sight_lines.len() as u32;
            self.sight_lines.push(SightLine {
                from,
                feature: id,
                margin_m: sight_margin_m(&doubt, length_m),
            });
            let segment = self.sight_segment(s);
            let index = self.index_mut();
            index.sights.set(s, &segment, 0.0);
            index.sights_of[id as usize].push(s);
        }
        self.update_pairs(update, first_new_sight);
        // Each cached pair the new lines cross takes them in ascending order, as a fresh
        // evidence list would.
        for s in first_new_sight as u32..self.sight_lines.len() as u32 {
            let keys = self.index().crossings.near(&self.sight_segment(s), 0.0);
            for key in keys {
                if self.sight_crosses(s, key)
                    && let Some(list) = self.crossings.get_mut(&key)
                {
                    list.sights.push(s);
                    let feature = self.sight_lines[s as usize].feature;
                    self.mark_pair(key);
                    self.index_mut()
                        .crossed_by
                        .entry(feature)
                        .or_default()
                        .insert(key);
                }
            }
        }
    }

    /// Brings the never-crossed pairs up to date with a view whose lines of sight start at
    /// index `first_new_sight`.
    fn update_pairs(&mut self, update: &MapUpdate, first_new_sight: usize) {
        let threshold = pairs::CLEARING_CONFIDENCE;
        for &id in update.new_features.iter().chain(&update.moved) {
            self.pairs.remove_feature(id);
        }
        // Features that became confident enough now clear with all their lines of sight;
        // already-confident ones with the newest.
        let newly_confident: Vec<FeatureId> = update
            .observed
            .iter()
            .copied()
            .filter(|&id| {
                self.features[id as usize].confidence() >= threshold && !self.clearing[id as usize]
            })
            .collect();
        for &id in &newly_confident {
            self.clearing[id as usize] = true;
        }
        let sight = |s: &SightLine| {
            let margin = s.margin_m.max(self.config.crossing_margin_m);
            (s.from, self.anchors[s.feature as usize], s.feature, margin)
        };
        // Only new or moved features and newly confident ones need every line of sight near
        // them; a view that brings neither costs only its own lines.
        let mut pairs = std::mem::take(&mut self.pairs);
        for &id in update.new_features.iter().chain(&update.moved) {
            let at = self.anchors[id as usize];
            let others: Vec<(FeatureId, Vec2)> = self
                .index()
                .anchors
                .near(&Segment::new(at, at), pairs.max_length_m())
                .into_iter()
                .map(|o| (o, self.anchors[o as usize]))
                .collect();
            pairs.add_feature(id, at, &others, |pair, o| self.pair_is_crossed(pair, id, o));
        }
        for &id in &newly_confident {
            for &s in &self.index().sights_of[id as usize] {
                let (from, to, fid, margin) = sight(&self.sight_lines[s as usize]);
                pairs.add_sight(from, to, fid, margin);
            }
        }
        self.pairs = pairs;
        let fresh: Vec<(Vec2, Vec2, FeatureId, f64)> = self.sight_lines[first_new_sight..]
            .iter()
            .filter(|s| self.clearing[s.feature as usize] && !newly_confident.contains(&s.feature))
            .map(sight)
            .collect();
        for (from, to, fid, margin) in fresh {
            self.pairs.add_sight(from, to, fid, margin);
        }
    }
}

/// Everything that can make a view fail, checked before the map changes, so a rejected view
/// leaves the map as it was (found by the `world_map` fuzz target: a finite but huge position
/// used to be added as a feature the mesh then refused).
fn validate(camera: Pose, observations: &[FeatureObservation]) -> Result<(), MapError> {
    if !camera.is_finite() {
        return Err(MapError::NonFinite("camera pose"));
    }
    if observations
        .iter()
        .any(|o| !o.position.is_finite() || o.covariance.iter().flatten().any(|c| !c.is_finite()))
    {
        return Err(MapError::NonFinite("observation"));
    }
    if observations
        .iter()
        .any(|o| o.position.abs().max_element() > Mesh::MAX_COORDINATE_M)
    {
        return Err(MapError::OutOfRange);
    }
    if let Some(o) = observations.iter().find(|o| !is_covariance(&o.covariance)) {
        return Err(MapError::NotCovariance(o.covariance));
    }
    Ok(())
}

impl WorldMap {
    /// True when a line of sight of a clearing feature other than `a` and `b`, a pass of the
    /// robot's body or a free ray of the floor boundary has crossed the pair `a–b` (segment `pair`).
    fn pair_is_crossed(&self, pair: &Segment, a: FeatureId, b: FeatureId) -> bool {
        let index = self.index();
        let crossing_margin_m = self.config.crossing_margin_m;
        index.sights.any_near(pair, 0.0, |s| {
            let line = &self.sight_lines[s as usize];
            self.clearing[line.feature as usize]
                && line.feature != a
                && line.feature != b
                && segments_intersect_properly(
                    &self.sight_segment(s),
                    pair,
                    line.margin_m.max(crossing_margin_m),
                )
        }) || index.bodies.any_near(pair, 0.0, |i| {
            let (path, radius_m) = &self.body_paths[i as usize];
            segment_capsule_clearance(path, pair) < *radius_m
        }) || self.floor.any_ray_crosses(pair, crossing_margin_m)
    }
}
