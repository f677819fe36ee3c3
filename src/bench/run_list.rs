//! The run list of a bench: every (scene, strategy, seed) in a fixed order, and a shard's share
//! of it. The order is deterministic, so `--shard I/N` on N machines covers each run exactly once.

use serde::{Deserialize, Serialize};

/// A shard: the `index`-th (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("shard {s:?}: expected I/N"))?;
        let index: usize = i.parse().map_err(|_| format!("shard {s:?}: bad I"))?;
        let count: usize = n.parse().map_err(|_| format!("shard {s:?}: bad N"))?;
        if count == 0 || index == 0 || index > count {
            return Err(format!("shard {s:?}: need 1 ≤ I ≤ N"));
        }
        Ok(Self { index, count })
    }
}

/// One run of a bench.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RunKey {
    /// Scene name.
    pub scene: String,
    /// Strategy name.
    pub strategy: String,
    /// Seed.
    pub seed: u64,
}

/// The run list: scenes × strategies × seeds 1..=K, in that nesting order, then the shard's
/// share of it.
pub fn run_list(
    scenes: &[String],
    strategies: &[String],
    seeds: u64,
    shard: Option<Shard>,
) -> Vec<RunKey> {
    let mut keys = Vec::new();
    for scene in scenes {
        for strategy in strategies {
            for seed in 1..=seeds {
                keys.push(RunKey {
                    scene: scene.clone(),
                    strategy: strategy.clone(),
                    seed,
                });
            }
        }
    }
    match shard {
        Some(s) => keys
            .into_iter()
            .enumerate()
            .filter(|(k, _)| k % s.count == s.index - 1)
            .map(|(_, key)| key)
            .collect(),
        None => keys,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::suite::suite_scenes;

    #[test]
    fn shards_partition_the_run_list() {
        let scenes = suite_scenes("generated:3").unwrap();
        let strategies = vec!["a".to_string(), "b".to_string()];
        let all = run_list(&scenes, &strategies, 2, None);
        assert_eq!(all.len(), 12);
        let mut union: Vec<RunKey> = (1..=5)
            .flat_map(|i| run_list(&scenes, &strategies, 2, Some(Shard { index: i, count: 5 })))
            .collect();
        union.sort();
        let mut sorted = all.clone();
        sorted.sort();
        assert_eq!(union, sorted);
    }

    #[test]
    fn shard_parsing() {
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        assert!("0/3".parse::<Shard>().is_err());
        assert!("4/3".parse::<Shard>().is_err());
    }
}
