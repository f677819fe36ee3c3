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
//! where steps 3 and 4 re-decide only the lines and quadrilaterals the view can have changed,
//! with the result of re-deciding them all ([`changes`]), so a view costs what is near it;
//! and answers the planner's questions: which lines are obstacles (Co ≥ 0.7), is a straight
//! path of the robot feasible (§4.2.1), is a point visible from a position.
//!
//! Two extensions, documented where they live: the robot's own swept body is a certain
//! violation of any line it passes through ([`WorldMap::add_body_path`]), and every feature pair
//! no line of sight has crossed is kept as a possible wall for path safety ([`pairs`]), since
//! the mesh holds only a triangulation's worth of the lines between features.
//!
//! With a camera that also reports the floor boundary, free rays act as lines of sight and
//! wall faces as obstacles ([`floor`]).
//!
//! Each construction line has two sides (left and right of the line from its lower to its
//! higher feature id), which carry separate view histograms and importance (§4.4, §5.2.1).

mod association;
mod changes;
pub mod confidence;
mod config;
mod evidence;
pub mod feature;
mod floor;
mod index;
mod integrate;
pub mod mesh;
pub mod pairs;
mod queries;
pub mod seen_through;
pub mod wall_faces;

pub use association::{DUPLICATE_TOLERANCE_M, GATE_SIGMAS, MIN_GATE_M};
pub use confidence::{OBSTACLE_CO, SightLine, obstacle_confidence, sight_margin_m};
pub use config::WorldMapConfig;
pub use feature::{Covariance, FeatureId, WorldFeature, feature_confidence};
pub use floor::{FLOOR_RAY_WEIGHT, FREE_RAY_SIGMAS, free_rays};
pub use mesh::{Mesh, MeshError, Quad, edge_key};
pub use wall_faces::{WallFace, wall_faces};

use evidence::Evidence;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vantage_geometry::{Pose, Segment, Vec2};

/// Mean variance of a covariance's two axes, m².
fn mean_variance(c: &Covariance) -> f64 {
    let v = 0.5 * (c[0][0] + c[1][1]);
    if v.is_finite() { v.max(0.0) } else { 0.0 }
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
    /// Free rays and wall faces from the views' floor profiles.
    #[serde(default)]
    floor: floor::FloorLayer,
    /// Co of the current mesh edges.
    #[serde(with = "crate::serde_pairs")]
    lines: BTreeMap<(FeatureId, FeatureId), f64>,
    /// The corners whose quadrilaterals and lines the next diagonal test and line refresh
    /// must re-decide (see [`changes`]).
    #[serde(default)]
    dirty: changes::Dirty,
    /// Spatial indexes of the above (derived data, rebuilt on first use after loading).
    #[serde(skip)]
    index: std::sync::OnceLock<index::MapIndex>,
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

    /// Makes the next update re-decide every quadrilateral and line, as if everything had
    /// changed (for tests: the result must be the same as re-deciding where the map changed).
    #[doc(hidden)]
    pub fn redecide_everywhere(&mut self) {
        self.dirty = changes::Dirty::All;
    }

    /// The mesh (for inspection and tests).
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "these tests pin exact values")]
mod tests;
