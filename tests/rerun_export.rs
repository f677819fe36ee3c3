//! `--rerun FILE.rrd`: the recording a run writes loads with Rerun's own decoder and holds the
//! scene, the world map, the views, the path and the curves over the `move` timeline.
//!
//! Needs the cargo feature: `cargo test --release --features rerun --test rerun_export`.
#![cfg(feature = "rerun")]

mod common;

use common::vantage;
use std::process::Output;
use vantage::export::rerun::{APPLICATION_ID, inspect};

fn assert_success(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn explore_writes_a_recording_rerun_can_read() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(
        &[
            "explore",
            "--scene",
            "basic",
            "--max-moves",
            "12",
            "--out",
            "run",
            "--rerun",
            "basic.rrd",
        ],
        dir.path(),
    );
    assert_success(&out);
    assert!(String::from_utf8_lossy(&out.stdout).contains("basic.rrd"));
    let contents = inspect(&dir.path().join("basic.rrd")).unwrap();
    assert!(
        contents.applications.contains(APPLICATION_ID),
        "{contents:?}"
    );
    for entity in [
        "/scene/walls",
        "/scene/region",
        "/map/lines",
        "/map/features",
        "/robot/view",
        "/robot/fov",
        "/robot/path",
        "/curves/area_pct",
        "/curves/obstacles_pct",
    ] {
        assert!(
            contents.entities.contains(entity),
            "{entity} missing: {contents:?}"
        );
    }
    assert!(contents.timelines.contains("move"), "{contents:?}");
    assert!(contents.timelines.contains("distance_m"), "{contents:?}");
    // The initial scan's views plus 12 moves: the last view is logged at move ≥ 12.
    let replay = vantage::export::read_replay(&dir.path().join("run")).unwrap();
    assert_eq!(contents.last_move, Some(replay.steps.len() as i64 - 1));
    assert!(contents.last_move.unwrap() >= 12);
    // No temporary file left beside it.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
}

#[test]
fn report_exports_an_existing_run_and_rejects_a_non_recording() {
    let dir = tempfile::tempdir().unwrap();
    assert_success(&vantage(
        &[
            "explore",
            "--scene",
            "hidden-room",
            "--max-moves",
            "3",
            "--out",
            "run",
        ],
        dir.path(),
    ));
    assert_success(&vantage(
        &["report", "run", "--rerun", "again.rrd"],
        dir.path(),
    ));
    let contents = inspect(&dir.path().join("again.rrd")).unwrap();
    assert!(contents.entities.contains("/map/lines"), "{contents:?}");

    let junk = dir.path().join("junk.rrd");
    std::fs::write(&junk, b"not a recording").unwrap();
    let err = inspect(&junk).unwrap_err();
    assert!(format!("{err:#}").contains("junk.rrd"), "{err:#}");
}
