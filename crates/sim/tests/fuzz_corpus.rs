//! Replays the fuzz corpus and every kept crash input (`fuzz/corpus/<target>/`,
//! `fuzz/regressions/<target>/`) through the functions the fuzz targets call
//! ([`vantage_scene::fuzzing`] for the parsers and importers, [`vantage_explorer::fuzzing`] for
//! the world map), so CI checks them on stable without running the fuzzer. Each file must be
//! handled without a panic: rejected cleanly, or accepted as a scene (or map) that keeps its
//! invariants. The world map's replay lives here because this crate depends on the explorer.

use std::path::{Path, PathBuf};

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz")
}

/// Every file of `fuzz/corpus/<target>` and `fuzz/regressions/<target>`, sorted.
fn inputs(target: &str) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for kind in ["corpus", "regressions"] {
        if let Ok(entries) = std::fs::read_dir(fuzz_dir().join(kind).join(target)) {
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
fn every_corpus_and_crash_file_replays_without_panic() {
    let world_map: vantage_scene::fuzzing::Target = vantage_explorer::fuzzing::world_map;
    let targets = vantage_scene::fuzzing::TARGETS
        .into_iter()
        .chain([("world_map", world_map)]);
    for (target, run) in targets {
        let files = inputs(target);
        assert!(
            !files.is_empty(),
            "no corpus for fuzz target {target} under {}",
            fuzz_dir().display()
        );
        let failed: Vec<String> = files
            .iter()
            .filter(|path| {
                let data = std::fs::read(path).expect("corpus file reads");
                std::panic::catch_unwind(|| run(&data)).is_err()
            })
            .map(|p| p.display().to_string())
            .collect();
        assert!(
            failed.is_empty(),
            "{target}: these inputs panic: {failed:#?}"
        );
        println!("{target}: {} inputs replayed", files.len());
    }
}
