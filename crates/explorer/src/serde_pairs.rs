//! Maps with non-string keys (feature pairs, obstacle sides) serialised as lists of
//! `[key, value]` pairs.
//!
//! JSON object keys must be strings, so `serde_json` refuses a `BTreeMap<(FeatureId,
//! FeatureId), _>`. Used as `#[serde(with = "crate::serde_pairs")]`, this module writes such a
//! map as a sequence in key order (deterministic, like the map itself) and reads it back into
//! a map. It is `serde_with`'s `Vec<(_, _)>` adapter, written out to avoid its proc-macro
//! dependencies for two small functions.

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeMap;

/// Writes `map` as a sequence of `(key, value)` pairs in key order.
pub fn serialize<S, K, V>(map: &BTreeMap<K, V>, serializer: S) -> Result<S::Ok, S::Error>
where
    S: Serializer,
    K: Serialize,
    V: Serialize,
{
    serializer.collect_seq(map.iter())
}

/// Reads a sequence of `(key, value)` pairs into a map (a repeated key keeps the last value).
pub fn deserialize<'de, D, K, V>(deserializer: D) -> Result<BTreeMap<K, V>, D::Error>
where
    D: Deserializer<'de>,
    K: Deserialize<'de> + Ord,
    V: Deserialize<'de>,
{
    Ok(Vec::<(K, V)>::deserialize(deserializer)?
        .into_iter()
        .collect())
}
