//! The world map (thesis §4.2): world features connected in a triangular mesh whose edges —
//! construction lines — carry the confidence Co of being a real obstacle.
//!
//! Each view updates the map in the order the thesis gives:
//! 1. associate the observed edges with known features (nearest within `merge_radius_m`) and
//!    fuse their positions, or add new features; count votes V and sightings S for Cf (eq 2.13);
//! 2. insert new features into the mesh (§4.2, Fig 4.1), move features whose estimate moved;
//! 3. add the view's visibility lines and recompute Co of every construction line (eq 4.1);
//! 4. test the diagonals of every quadrilateral and keep the more likely obstacle (§4.2.2);
//!
//! and answers the planner's questions: which lines are obstacles (Co ≥ 0.7), is a straight
//! path of the robot feasible (§4.2.1), is a point visible from a position.
//!
//! Two extensions, documented where they live: the robot's own swept body is a certain
//! violation of any line it passes through ([`WorldMap::add_body_path`]), and every feature pair
//! no line of sight has crossed is kept as a possible wall for path safety ([`pairs`]), since
//! the mesh holds only a triangulation's worth of the lines between features.
//!
//! Each construction line has two sides (left and right of the line from its lower to its
//! higher feature id), which carry separate view histograms and importance (§4.4, §5.2.1).

pub mod confidence;
pub mod feature;
pub mod mesh;
pub mod pairs;

pub use confidence::{OBSTACLE_CO, SightLine, obstacle_confidence, sight_margin_m};
pub use feature::{Covariance, FeatureId, WorldFeature, feature_confidence};
pub use mesh::{Mesh, MeshError, Quad, edge_key};

use crate::robot::PoseUncertainty;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vantage_geometry::{
    Pose, Segment, Vec2, segment_capsule_clearance, segments_intersect_properly,
};

/// An unmatched observation this close to a feature is a repeated detection of it and is
/// dropped, metres (1 mm: far below any sensor's resolution, far above rounding).
pub const DUPLICATE_TOLERANCE_M: f64 = 1e-3;

/// An observation is a known feature only within this many standard deviations of their
/// combined position uncertainty (capped by `merge_radius_m`).
pub const GATE_SIGMAS: f64 = 3.0;

/// The association gate is never narrower than this, metres.
pub const MIN_GATE_M: f64 = 0.02;

/// Mean variance of a covariance's two axes, m².
fn mean_variance(c: &Covariance) -> f64 {
    let v = 0.5 * (c[0][0] + c[1][1]);
    if v.is_finite() { v.max(0.0) } else { 0.0 }
}

/// Settings of the world map. Defaults are documented per field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorldMapConfig {
    /// The widest association gate, metres: an observation further than this from a feature
    /// is never that feature, however uncertain both are (the gate itself is
    /// [`GATE_SIGMAS`] of their combined uncertainty). Default 0.2 m.
    pub merge_radius_m: f64,
    /// Narrow the association gate to [`GATE_SIGMAS`] of the observation's and feature's
    /// combined uncertainty (at least [`MIN_GATE_M`], at most `merge_radius_m`). Default
    /// true: with an exact sensor corners a few centimetres apart stay apart. A robot that
    /// knows it is noisy turns it off (its covariances are floors, not its noise).
    pub covariance_gate: bool,
    /// Co at or above which a construction line is an obstacle (§4.2.1: 0.7).
    pub obstacle_co: f64,
    /// A feature's mesh vertex follows its estimate once it has moved this far, metres.
    pub anchor_move_m: f64,
    /// Most passes of the diagonal test per update (each pass tests every quadrilateral).
    pub max_diagonal_passes: usize,
    /// Inner margin of the field of view when counting S (a feature at the very edge of the
    /// view may be missed by any sensor), radians.
    pub seen_fov_margin_rad: f64,
    /// Longest feature pair tracked as a possible wall for path safety, metres. Default 15.
    pub max_pair_length_m: f64,
    /// A visibility line violates a construction line only when it crosses it at least this
    /// far inside its ends, metres (default [`confidence::CROSSING_MARGIN_M`]; a noisy sensor
    /// needs a wider margin, see [`crate::localisation`]).
    pub crossing_margin_m: f64,
}

impl Default for WorldMapConfig {
    fn default() -> Self {
        Self {
            merge_radius_m: 0.2,
            covariance_gate: true,
            obstacle_co: OBSTACLE_CO,
            anchor_move_m: 0.01,
            max_diagonal_passes: 8,
            seen_fov_margin_rad: 1f64.to_radians(),
            max_pair_length_m: 15.0,
            crossing_margin_m: confidence::CROSSING_MARGIN_M,
        }
    }
}

/// One edge seen in a view, already in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FeatureObservation {
    /// Position in the world, metres.
    pub position: Vec2,
    /// Its covariance, m².
    pub covariance: Covariance,
    /// A confidence computed by the sensor itself (vision accumulator), if any.
    pub confidence: Option<f64>,
}

/// What a view changed in the map.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MapUpdate {
    /// Features created by this view.
    pub new_features: Vec<FeatureId>,
    /// Features observed in this view (new or known).
    pub observed: Vec<FeatureId>,
    /// Known features whose estimate moved enough to move their mesh vertex.
    pub moved: Vec<FeatureId>,
    /// How many diagonals the test of §4.2.2 changed.
    pub flips: usize,
}

/// A construction line as the planner sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstructionLine {
    /// Lower feature id.
    pub a: FeatureId,
    /// Higher feature id.
    pub b: FeatureId,
    /// The segment between the two features' positions.
    pub segment: Segment,
    /// Obstacle confidence (eq 4.1).
    pub co: f64,
}

/// A view the map was updated from: the camera pose as estimated then.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MapView {
    /// Camera pose in the world (estimated), metres / radians.
    pub camera: Pose,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
struct Evidence {
    sights: Vec<u32>,
    body: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Association {
    Known(FeatureId),
    New,
    Duplicate,
}

/// The world map.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct WorldMap {
    config: WorldMapConfig,
    features: Vec<WorldFeature>,
    anchors: Vec<Vec2>,
    mesh: Mesh,
    sight_lines: Vec<SightLine>,
    views: Vec<MapView>,
    /// Visibility-line indices crossing each evaluated pair (mesh edges and tested diagonals),
    /// and whether the robot's own body has been through it.
    #[serde(with = "crate::serde_pairs")]
    crossings: BTreeMap<(FeatureId, FeatureId), Evidence>,
    /// Straight stretches the robot's centre has travelled, with the body radius that swept
    /// them (metres): free space the robot has occupied.
    body_paths: Vec<(Segment, f64)>,
    /// Never-crossed feature pairs (possible walls the mesh may lack), for path safety.
    pairs: pairs::PairWalls,
    /// Per feature: confident enough that its lines of sight clear pairs.
    clearing: Vec<bool>,
    /// Co of the current mesh edges.
    #[serde(with = "crate::serde_pairs")]
    lines: BTreeMap<(FeatureId, FeatureId), f64>,
}

/// Errors of the world map.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapError {
    /// An observation or pose was not finite.
    #[error("non-finite {0} given to the world map")]
    NonFinite(&'static str),
    /// An observation lay farther from the origin than the mesh can hold
    /// ([`Mesh::MAX_COORDINATE_M`]).
    #[error(
        "an observation lies beyond {} m from the origin",
        Mesh::MAX_COORDINATE_M
    )]
    OutOfRange,
    /// An observation's covariance was not symmetric positive semi-definite.
    #[error("observation covariance {0:?} is not symmetric positive semi-definite")]
    NotCovariance(Covariance),
}

/// True when `c` is a covariance: symmetric and positive semi-definite (within a relative
/// tolerance of 1e-9 for rounding). Fusing with anything else (a negative variance) can throw
/// the fused estimate arbitrarily far, which the `world_map` fuzz target found.
pub fn is_covariance(c: &Covariance) -> bool {
    let scale = c[0][0].abs().max(c[1][1].abs()).max(f64::MIN_POSITIVE);
    let tol = 1e-9 * scale;
    (c[0][1] - c[1][0]).abs() <= tol
        && c[0][0] >= 0.0
        && c[1][1] >= 0.0
        && c[0][0] * c[1][1] - c[0][1] * c[1][0] >= -tol * scale
}

impl WorldMap {
    /// An empty map.
    pub fn new(config: WorldMapConfig) -> Self {
        Self {
            config,
            pairs: pairs::PairWalls::new(config.max_pair_length_m),
            ..Default::default()
        }
    }

    /// The never-crossed feature pairs.
    pub fn pair_walls(&self) -> &pairs::PairWalls {
        &self.pairs
    }

    /// The settings.
    pub fn config(&self) -> &WorldMapConfig {
        &self.config
    }

    /// Every feature, indexed by id.
    pub fn features(&self) -> &[WorldFeature] {
        &self.features
    }

    /// The views integrated so far.
    pub fn views(&self) -> &[MapView] {
        &self.views
    }

    /// The visibility lines so far.
    pub fn sight_lines(&self) -> &[SightLine] {
        &self.sight_lines
    }

    /// The position of a feature as used by the mesh (its anchor).
    pub fn anchor(&self, id: FeatureId) -> Vec2 {
        self.anchors[id as usize]
    }

    /// Every construction line (mesh edge) with its Co, in a deterministic order.
    pub fn lines(&self) -> impl Iterator<Item = ConstructionLine> + '_ {
        self.lines.iter().map(|(&(a, b), &co)| ConstructionLine {
            a,
            b,
            segment: Segment::new(self.anchors[a as usize], self.anchors[b as usize]),
            co,
        })
    }

    /// The construction lines that are obstacles (Co ≥ the obstacle threshold).
    pub fn obstacles(&self) -> impl Iterator<Item = ConstructionLine> + '_ {
        let t = self.config.obstacle_co;
        self.lines().filter(move |l| l.co >= t)
    }

    /// Co of the mesh edge `a–b`, if it is one.
    pub fn line_co(&self, a: FeatureId, b: FeatureId) -> Option<f64> {
        self.lines.get(&edge_key(a, b)).copied()
    }

    /// The mesh (for inspection and tests).
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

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
        if !camera.is_finite() {
            return Err(MapError::NonFinite("camera pose"));
        }
        if observations.iter().any(|o| {
            !o.position.is_finite() || o.covariance.iter().flatten().any(|c| !c.is_finite())
        }) {
            return Err(MapError::NonFinite("observation"));
        }
        // Everything that can make the view fail is checked before the map changes, so a
        // rejected view leaves the map as it was (found by the `world_map` fuzz target: a
        // finite but huge position used to be added as a feature the mesh then refused).
        if observations
            .iter()
            .any(|o| o.position.abs().max_element() > Mesh::MAX_COORDINATE_M)
        {
            return Err(MapError::OutOfRange);
        }
        if let Some(o) = observations.iter().find(|o| !is_covariance(&o.covariance)) {
            return Err(MapError::NotCovariance(o.covariance));
        }
        let view_index = self.views.len() as u32;
        self.views.push(MapView { camera });
        let mut update = MapUpdate::default();

        // 1. Associate: each known feature takes at most one observation per view, nearest
        //    pairs first (deterministic: ties by index).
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
                    observed_now.push(true);
                    update.new_features.push(id);
                    update.observed.push(id);
                }
            }
        }

        // 2. S: every feature whose place was in view (observed, or in the field of view,
        //    in range and not hidden behind a known obstacle) was "seen" once more.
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
            }
        }

        // 3. Mesh: move features whose estimate moved, insert new ones.
        for id in 0..self.features.len() {
            let is_new = update.new_features.contains(&(id as FeatureId));
            let p = self.features[id].position;
            if is_new {
                if let Err(MeshError::OutOfRange(..)) = self.mesh.insert(id as FeatureId, p) {
                    return Err(MapError::NonFinite("feature position"));
                }
            } else if (p - self.anchors[id]).length() > self.config.anchor_move_m
                && self.mesh.move_vertex(id as FeatureId, p).is_ok()
            {
                // A move the mesh refuses (the estimate landed exactly on another feature)
                // keeps the old anchor; the next view that moves the estimate tries again.
                self.anchors[id] = p;
                update.moved.push(id as FeatureId);
            }
        }
        if !update.moved.is_empty() {
            // Visibility lines end at feature positions: when one moves, every cached crossing
            // may change.
            self.crossings.clear();
        }

        // 4. Visibility lines of this view.
        let first_new_sight = self.sight_lines.len();
        for &id in &update.observed {
            let length_m = (self.anchors[id as usize] - camera.position).length();
            self.sight_lines.push(SightLine {
                from: camera.position,
                feature: id,
                margin_m: sight_margin_m(&doubt, length_m),
            });
        }
        let new_sights: Vec<u32> =
            (first_new_sight as u32..self.sight_lines.len() as u32).collect();
        self.update_pairs(&update, first_new_sight);
        let keys: Vec<_> = self.crossings.keys().copied().collect();
        for key in keys {
            let extra: Vec<u32> = new_sights
                .iter()
                .copied()
                .filter(|&s| self.sight_crosses(s, key))
                .collect();
            if let Some(list) = self.crossings.get_mut(&key) {
                list.sights.extend(extra);
            }
        }

        // 5. The diagonal test (§4.2.2), then Co of every line.
        update.flips = self.test_diagonals();
        self.refresh_lines();
        Ok(update)
    }

    /// Data association: each observation becomes a known feature (nearest within the gate:
    /// [`GATE_SIGMAS`] of their combined uncertainty, at most the merge radius; each feature taking at most one observation per view, nearest pairs first), a
    /// new feature, or — when it coincides (within [`DUPLICATE_TOLERANCE_M`]) with a feature
    /// that took another observation, or with an earlier new one of the same view — a
    /// duplicate to drop.
    fn associate(&self, observations: &[FeatureObservation]) -> Vec<Association> {
        let r = self.config.merge_radius_m;
        let mut pairs: Vec<(f64, usize, FeatureId)> = Vec::new();
        for (i, o) in observations.iter().enumerate() {
            let var_o = mean_variance(&o.covariance);
            for f in &self.features {
                let d = (f.position - o.position).length();
                // A fixed radius fused distinct corners a few centimetres apart (raster maps
                // have many), and the fused position, off both walls, let lines of sight
                // "cross" real walls: the gate follows the uncertainty instead.
                let gate = if self.config.covariance_gate {
                    (GATE_SIGMAS * (var_o + mean_variance(&f.covariance)).sqrt())
                        .clamp(MIN_GATE_M, r.max(MIN_GATE_M))
                } else {
                    r
                };
                if d < gate.min(r) {
                    pairs.push((d, i, f.id));
                }
            }
        }
        pairs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
        let mut out = vec![Association::New; observations.len()];
        let mut taken = std::collections::BTreeSet::new();
        for (_, i, id) in pairs {
            if out[i] == Association::New && !taken.contains(&id) {
                out[i] = Association::Known(id);
                taken.insert(id);
            }
        }
        // An observation left over on top of a known feature (which took another observation
        // of this view), or of an earlier new one, is a repeated detection, not a new feature:
        // the mesh cannot hold two vertices at one point (found by the `world_map` fuzz
        // target). Only coincident ones are dropped: two real corners closer than the merge
        // radius (a door jamb beside a wall end) are both kept — dropping those left walls out
        // of the map and let the robot drive into them on the shared maps.
        let tol = DUPLICATE_TOLERANCE_M;
        let mut fresh: Vec<Vec2> = Vec::new();
        for (i, o) in observations.iter().enumerate() {
            if out[i] == Association::New {
                let near_known = self
                    .features
                    .iter()
                    .any(|f| (f.position - o.position).length() < tol);
                if near_known || fresh.iter().any(|p| (*p - o.position).length() < tol) {
                    out[i] = Association::Duplicate;
                } else {
                    fresh.push(o.position);
                }
            }
        }
        out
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
        let changed = !(update.new_features.is_empty() && update.moved.is_empty());
        if changed || !newly_confident.is_empty() {
            // Only new or moved features and newly confident ones need every line of sight;
            // a view that brings neither costs only its own lines (before, every view went
            // through all of them, and a run of thousands of moves slowed down with its
            // length).
            let sights: Vec<(Vec2, Vec2, FeatureId, f64)> = self
                .sight_lines
                .iter()
                .filter(|s| self.clearing[s.feature as usize])
                .map(sight)
                .collect();
            if changed {
                let others: Vec<(FeatureId, Vec2)> = (0..self.features.len())
                    .map(|i| (i as FeatureId, self.anchors[i]))
                    .collect();
                for &id in update.new_features.iter().chain(&update.moved) {
                    self.pairs.add_feature(
                        id,
                        self.anchors[id as usize],
                        &others,
                        &sights,
                        &self.body_paths,
                    );
                }
            }
            for &(from, to, fid, margin) in &sights {
                if newly_confident.contains(&fid) {
                    self.pairs.add_sight(from, to, fid, margin);
                }
            }
        }
        let fresh: Vec<(Vec2, Vec2, FeatureId, f64)> = self.sight_lines[first_new_sight..]
            .iter()
            .filter(|s| self.clearing[s.feature as usize] && !newly_confident.contains(&s.feature))
            .map(sight)
            .collect();
        for (from, to, fid, margin) in fresh {
            self.pairs.add_sight(from, to, fid, margin);
        }
    }

    /// §4.2.1 plus the pair check: a straight move of a disc is safe when it passes no obstacle
    /// line and keeps clear of every never-crossed feature pair (see [`pairs`]).
    pub fn path_is_safe(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        self.path_is_feasible(from, to, radius_m) && self.pairs.path_is_clear(from, to, radius_m)
    }

    fn sight_crosses(&self, sight: u32, (a, b): (FeatureId, FeatureId)) -> bool {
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

    fn body_crosses(&self, path: &(Segment, f64), (a, b): (FeatureId, FeatureId)) -> bool {
        let line = Segment::new(self.anchors[a as usize], self.anchors[b as usize]);
        segment_capsule_clearance(&path.0, &line) < path.1
    }

    fn evidence_of(&mut self, key: (FeatureId, FeatureId)) -> &Evidence {
        if !self.crossings.contains_key(&key) {
            let sights: Vec<u32> = (0..self.sight_lines.len() as u32)
                .filter(|&s| self.sight_crosses(s, key))
                .collect();
            let body = self.body_paths.iter().any(|p| self.body_crosses(p, key));
            self.crossings.insert(key, Evidence { sights, body });
        }
        &self.crossings[&key]
    }

    /// Eq 4.1 for the pair `a–b` (a mesh edge or a candidate diagonal), with current Cf values;
    /// 0 for a line the robot's own body has been through (see [`WorldMap::add_body_path`]).
    fn co_of(&mut self, a: FeatureId, b: FeatureId) -> f64 {
        let key = edge_key(a, b);
        let evidence = self.evidence_of(key).clone();
        if evidence.body {
            return 0.0;
        }
        obstacle_confidence(
            evidence.sights.iter().map(|&s| {
                self.features[self.sight_lines[s as usize].feature as usize].confidence()
            }),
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
        let keys: Vec<_> = self.crossings.keys().copied().collect();
        for key in keys {
            if self.body_crosses(&path, key)
                && let Some(e) = self.crossings.get_mut(&key)
            {
                e.body = true;
            }
        }
        self.pairs.add_body(&path.0, path.1);
        self.body_paths.push(path);
        self.test_diagonals();
        self.refresh_lines();
    }

    /// §4.2.2: for each quadrilateral, keep as its diagonal the line more likely to be an
    /// obstacle (higher Co); ties keep the current (Delaunay) one. Returns the flips made.
    fn test_diagonals(&mut self) -> usize {
        let mut flips = 0;
        for _ in 0..self.config.max_diagonal_passes {
            let mut changed = false;
            for quad in self.mesh.quads() {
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
                if co_cd > co_ab + 1e-9 && self.mesh.flip(&quad) {
                    flips += 1;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        flips
    }

    fn refresh_lines(&mut self) {
        let edges = self.mesh.edges();
        let mut lines = BTreeMap::new();
        for (a, b) in edges {
            let co = self.co_of(a, b);
            lines.insert((a, b), co);
        }
        self.lines = lines;
    }

    /// True when the segment from `from` to `point` crosses no obstacle line (Co ≥ threshold),
    /// ignoring lines that end at feature `target` (the feature being looked at).
    pub fn is_visible(&self, from: Vec2, point: Vec2, target: Option<FeatureId>) -> bool {
        let sight = Segment::new(from, point);
        self.obstacles().all(|l| {
            Some(l.a) == target
                || Some(l.b) == target
                || !segments_intersect_properly(&sight, &l.segment, self.config.crossing_margin_m)
        })
    }

    /// §4.2.1: a straight move of a disc of `radius_m` from `from` to `to` is feasible when it
    /// passes no obstacle line (Co ≥ threshold) closer than the radius.
    pub fn path_is_feasible(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        let path = Segment::new(from, to);
        self.obstacles()
            .all(|l| segment_capsule_clearance(&path, &l.segment) >= radius_m)
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "these tests pin exact values")]
mod tests;
