//! `--rerun FILE.rrd`: the recording a run writes loads with Rerun's own decoder and holds the
//! scene, the world map, the views, the path and the curves over the `move` timeline.
//!
//! Needs the cargo feature: `cargo test --release --features rerun --test rerun_export`.
#![cfg(feature = "rerun")]

use std::process::Command;
use vantage::export::rerun::{APPLICATION_ID, inspect};

fn vantage() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vantage"))
}

#[test]
fn explore_writes_a_recording_rerun_can_read() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("basic.rrd");
    let out = vantage()
        .args(["explore", "--scene", "basic", "--max-moves", "12", "--out"])
        .arg(dir.path().join("run"))
        .arg("--rerun")
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("basic.rrd"));
    let contents = inspect(&rrd).unwrap();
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
    let run = dir.path().join("run");
    let ok = vantage()
        .args([
            "explore",
            "--scene",
            "hidden-room",
            "--max-moves",
            "3",
            "--out",
        ])
        .arg(&run)
        .status()
        .unwrap();
    assert!(ok.success());
    let rrd = dir.path().join("again.rrd");
    let out = vantage()
        .arg("report")
        .arg(&run)
        .arg("--rerun")
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(inspect(&rrd).unwrap().entities.contains("/map/lines"));

    let junk = dir.path().join("junk.rrd");
    std::fs::write(&junk, b"not a recording").unwrap();
    let err = inspect(&junk).unwrap_err();
    assert!(format!("{err:#}").contains("junk.rrd"), "{err:#}");
}
