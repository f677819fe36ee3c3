//! Replays the world-map fuzz corpus and every kept crash input (`fuzz/corpus/world_map/`,
//! `fuzz/regressions/world_map/`) through [`vantage_explorer::fuzzing::world_map`], the function
//! the fuzz target calls, so CI checks the map's invariants on them without running the fuzzer.

use std::path::{Path, PathBuf};

fn inputs(target: &str) -> Vec<PathBuf> {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let mut files = Vec::new();
    for kind in ["corpus", "regressions"] {
        if let Ok(entries) = std::fs::read_dir(fuzz.join(kind).join(target)) {
            files.extend(
                entries
                    .filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.is_file()),
            );
        }
    }
    files.sort();
    files
}

#[test]
fn every_world_map_corpus_and_crash_file_keeps_the_invariants() {
    let files = inputs("world_map");
    assert!(!files.is_empty(), "no world_map fuzz corpus");
    let failed: Vec<String> = files
        .iter()
        .filter(|path| {
            let data = std::fs::read(path).expect("corpus file reads");
            std::panic::catch_unwind(|| vantage_explorer::fuzzing::world_map(&data)).is_err()
        })
        .map(|p| p.display().to_string())
        .collect();
    assert!(
        failed.is_empty(),
        "world_map: these inputs break an invariant: {failed:#?}"
    );
    println!("world_map: {} inputs replayed", files.len());
}
