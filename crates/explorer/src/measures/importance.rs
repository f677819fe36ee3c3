//! Obstacle importance Oi (thesis §5.2.1): the pioneering instinct.
//!
//! - A new obstacle side starts at 100 (§5.3: "all obstacles ... have an obstacle-importance of
//!   100").
//! - When the obstacle chosen for a move turns out more than 70 % seen from the new pose, its
//!   importance is divided by 10: an obstacle viewed well is less likely to hide anything.
//! - When a move discovers new obstacles, the importance of the obstacles found is multiplied
//!   by the surprise: the difference between the area predicted to become visible from the
//!   chosen pose and the area actually seen from it (Fig 5.1: the area ABCD), in m², taken as a
//!   factor of at least 1. What it multiplies is a choice ([`Importance::discover`]): the
//!   initial 100, or — *compounding*, our reading of how §5.3.2 reaches IJ of 10¹² — the
//!   importance of the obstacle whose view found them, so that chained discoveries multiply.
//! - The two sides of a line have separate importance (§5.2.1).
//! - Lines whose end features moved are treated like new ones: their importance is multiplied by
//!   the surprise too ("the greater the change in position ... the greater the difference").
//!
//! Values are capped at 10³⁰ so that long runs of discoveries stay finite.

use crate::view_memory::SideKey;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Importance of a side never seen before (§5.3).
pub const INITIAL_IMPORTANCE: f64 = 100.0;
/// Divisor when more than [`WELL_SEEN_FRACTION`] of the chosen obstacle is seen (§5.2.1).
pub const DECAY_DIVISOR: f64 = 10.0;
/// "More than 70 % of the obstacle is seen from the new position" (§5.2.1).
pub const WELL_SEEN_FRACTION: f64 = 0.7;
/// Ceiling on importance.
pub const MAX_IMPORTANCE: f64 = 1e30;

/// Importance of every obstacle side ever seen.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Importance {
    #[serde(with = "crate::serde_pairs")]
    values: BTreeMap<SideKey, f64>,
}

impl Importance {
    /// The importance of a side; [`INITIAL_IMPORTANCE`] when it is new.
    pub fn get(&self, key: &SideKey) -> f64 {
        self.values.get(key).copied().unwrap_or(INITIAL_IMPORTANCE)
    }

    /// True when the side has an importance on record.
    pub fn knows(&self, key: &SideKey) -> bool {
        self.values.contains_key(key)
    }

    /// Records a side first seen now, with the surprise factor of the view that found it:
    /// `parent` × surprise, where `parent` is the importance the new side starts from — the
    /// initial 100, or, compounding, the importance of the side whose view found it (at least
    /// the initial 100, so that a discovery never starts below a side never seen).
    pub fn discover(&mut self, key: SideKey, surprise: f64, parent: f64) {
        let base = if parent.is_finite() {
            parent.max(INITIAL_IMPORTANCE)
        } else {
            INITIAL_IMPORTANCE
        };
        let v = (base * surprise_factor(surprise)).min(MAX_IMPORTANCE);
        self.values.entry(key).or_insert(v);
    }

    /// Multiplies a side's importance by the surprise factor (moved features).
    pub fn amplify(&mut self, key: SideKey, surprise: f64) {
        let v = (self.get(&key) * surprise_factor(surprise)).min(MAX_IMPORTANCE);
        self.values.insert(key, v);
    }

    /// Divides a side's importance by 10 when `seen_fraction` > 0.7 (§5.2.1).
    pub fn viewed(&mut self, key: SideKey, seen_fraction: f64) {
        if seen_fraction > WELL_SEEN_FRACTION {
            let v = self.get(&key) / DECAY_DIVISOR;
            self.values.insert(key, v);
        }
    }

    /// Every side on record.
    pub fn iter(&self) -> impl Iterator<Item = (&SideKey, &f64)> {
        self.values.iter()
    }
}

/// The surprise (m² of area seen beyond, or short of, the prediction) as a multiplier ≥ 1.
pub fn surprise_factor(surprise_m2: f64) -> f64 {
    if surprise_m2.is_finite() {
        surprise_m2.abs().max(1.0)
    } else {
        1.0
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "these tests pin exact values")]
mod tests {
    use super::*;
    use crate::view_memory::Side;

    #[test]
    fn rules_of_section_5_2_1() {
        let mut imp = Importance::default();
        let k = (1, 2, Side::Left);
        assert_eq!(imp.get(&k), 100.0);
        imp.discover(k, 12.0, INITIAL_IMPORTANCE);
        assert_eq!(imp.get(&k), 1200.0);
        // Compounding: a side found through one of importance 1200 starts from it.
        let child = (3, 4, Side::Left);
        imp.discover(child, 5.0, imp.get(&k));
        assert_eq!(imp.get(&child), 6000.0);
        // Never below a side never seen, whatever the parent.
        let other = (5, 6, Side::Right);
        imp.discover(other, 2.0, 1.0);
        assert_eq!(imp.get(&other), 200.0);
        imp.viewed(k, 0.5);
        assert_eq!(imp.get(&k), 1200.0);
        imp.viewed(k, 0.8);
        assert_eq!(imp.get(&k), 120.0);
        assert_eq!(imp.get(&(1, 2, Side::Right)), 100.0);
        for _ in 0..100 {
            imp.amplify(k, 1e10);
        }
        assert!(imp.get(&k).is_finite());
    }
}
