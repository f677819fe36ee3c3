//! The staleness rule shared by the strategies: stop after `limit` decisions in a row that found
//! no new feature and did not grow the area the explorer believes it has seen. The thesis leaves
//! stopping to an operator (§4.4); this is the "amount of new information being added to the
//! map" criterion it suggests.

/// Counts decisions without progress.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Staleness {
    stale: usize,
    best_seen_cells: usize,
    last_features: usize,
}

impl Staleness {
    /// Records the state at a decision; true when `limit` decisions in a row made no progress.
    pub fn stalled(&mut self, seen_cells: usize, features: usize, limit: usize) -> bool {
        if seen_cells > self.best_seen_cells || features > self.last_features {
            self.stale = 0;
        } else {
            self.stale += 1;
        }
        self.best_seen_cells = self.best_seen_cells.max(seen_cells);
        self.last_features = features;
        self.stale >= limit
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stalls_only_without_progress() {
        let mut s = Staleness::default();
        assert!(!s.stalled(10, 2, 2));
        assert!(!s.stalled(10, 2, 2));
        assert!(s.stalled(10, 2, 2));
        assert!(!s.stalled(11, 2, 2));
        assert!(!s.stalled(9, 3, 2));
    }
}
