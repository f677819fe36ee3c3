//! Data association (thesis §2.5.2, §4.2 step 1): which known feature, if any, each observed
//! edge of a view is. Nearest pairs within a gate go first, each feature taking at most one
//! observation per view; coincident leftovers are repeated detections and are dropped.

use super::{FeatureId, FeatureObservation, WorldMap, mean_variance};
use vantage_geometry::Vec2;

/// An unmatched observation this close to a feature is a repeated detection of it and is
/// dropped, metres (1 mm: far below any sensor's resolution, far above rounding).
pub const DUPLICATE_TOLERANCE_M: f64 = 1e-3;

/// An observation is a known feature only within this many standard deviations of their
/// combined position uncertainty (capped by `merge_radius_m`).
pub const GATE_SIGMAS: f64 = 3.0;

/// The association gate is never narrower than this, metres.
pub const MIN_GATE_M: f64 = 0.02;

/// What one observation of a view is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Association {
    /// A known feature: fuse into it.
    Known(FeatureId),
    /// A new feature.
    New,
    /// A repeated detection of a feature this view already took: dropped.
    Duplicate,
}

impl WorldMap {
    /// Data association: each observation becomes a known feature (nearest within the gate:
    /// [`GATE_SIGMAS`] of their combined uncertainty, at most the merge radius; each feature taking at most one observation per view, nearest pairs first), a
    /// new feature, or — when it coincides (within [`DUPLICATE_TOLERANCE_M`]) with a feature
    /// that took another observation, or with an earlier new one of the same view — a
    /// duplicate to drop.
    pub(super) fn associate(&self, observations: &[FeatureObservation]) -> Vec<Association> {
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
}
