//! Settings of the world map (thesis §4.2): the association gate, the obstacle threshold
//! Co ≥ 0.7 of §4.2.1, the diagonal test's passes (§4.2.2) and the pair tracking for path
//! safety ([`super::pairs`]).

use super::confidence::{self, OBSTACLE_CO};
use serde::{Deserialize, Serialize};

/// Settings of the world map. Defaults are documented per field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorldMapConfig {
    /// The widest association gate, metres: an observation further than this from a feature
    /// is never that feature, however uncertain both are (the gate itself is
    /// [`GATE_SIGMAS`](super::GATE_SIGMAS) of their combined uncertainty). Default 0.2 m.
    pub merge_radius_m: f64,
    /// Narrow the association gate to [`GATE_SIGMAS`](super::GATE_SIGMAS) of the observation's and feature's
    /// combined uncertainty (at least [`MIN_GATE_M`](super::MIN_GATE_M), at most `merge_radius_m`). Default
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
