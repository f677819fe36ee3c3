//! End-to-end runs of `vantage explore`: outputs, determinism, bad arguments.

mod common;

use common::{assert_clean_failure, vantage};

#[test]
fn explore_writes_summary_and_map() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(&["explore", "--max-moves", "5", "--out", "run"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("area seen"), "{stdout}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("run/summary.json")).unwrap())
            .unwrap();
    for field in [
        "scene",
        "strategy",
        "sensor",
        "seed",
        "moves",
        "distance_m",
        "rotation_rad",
        "area_seen_pct",
        "obstacles_seen_pct",
        "collisions",
        "terminated",
    ] {
        assert!(
            summary.get(field).is_some(),
            "summary.json lacks {field}: {summary}"
        );
    }
    assert_eq!(summary["scene"], "basic");
    assert_eq!(summary["strategy"], "joint");
    assert_eq!(summary["moves"], 5);
    assert_eq!(summary["terminated"], "max-moves");
    let png = std::fs::read(dir.path().join("run/map.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(dir.path().join("run/moves.csv").exists());
    // No temporary files left behind.
    let leftovers: Vec<_> = std::fs::read_dir(dir.path().join("run"))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn scan_only_reports_area_and_obstacles() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(
        &["explore", "--strategy", "scan-only", "--out", "scan"],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("scan/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["views"], 16);
    assert_eq!(summary["terminated"], "initial-scan");
    let area = summary["area_seen_pct"].as_f64().unwrap();
    let obstacles = summary["obstacles_seen_pct"].as_f64().unwrap();
    assert!(
        area > 20.0 && area < 100.0,
        "area seen after the scan: {area}"
    );
    assert!(
        obstacles > 0.0 && obstacles < 100.0,
        "obstacles seen after the scan: {obstacles}"
    );
}

#[test]
fn same_arguments_give_identical_summaries() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["a", "b"] {
        let out = vantage(
            &[
                "explore",
                "--scene",
                "hidden-room",
                "--max-moves",
                "25",
                "--seed",
                "7",
                "--out",
                name,
            ],
            dir.path(),
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let a = std::fs::read(dir.path().join("a/summary.json")).unwrap();
    let b = std::fs::read(dir.path().join("b/summary.json")).unwrap();
    assert_eq!(a, b);
    let ma = std::fs::read(dir.path().join("a/moves.csv")).unwrap();
    let mb = std::fs::read(dir.path().join("b/moves.csv")).unwrap();
    assert_eq!(ma, mb);
}

#[test]
fn bad_arguments_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    assert_clean_failure(
        &vantage(&["explore", "--scene", "no-such-scene"], dir.path()),
        &["no-such-scene", "built-in"],
    );
    assert_clean_failure(
        &vantage(&["explore", "--strategy", "teleport"], dir.path()),
        &["teleport", "joint"],
    );
    assert_clean_failure(
        &vantage(&["explore", "--sensor", "lidar"], dir.path()),
        &["lidar"],
    );
    assert_clean_failure(
        &vantage(&["explore", "--max-distance", "NaN"], dir.path()),
        &["max-distance"],
    );
    assert_clean_failure(
        &vantage(&["explore", "--max-moves=-3"], dir.path()),
        &["max-moves"],
    );
}

#[test]
fn vision_sensor_runs_from_images() {
    // The Chapter 2 pipeline in the loop: the summary names the sensor (the exploration
    // itself is tests/vision_explore.rs; docs/vision.md).
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(
        &[
            "explore",
            "--sensor",
            "vision",
            "--max-moves",
            "5",
            "--out",
            "v",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("v/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["sensor"], "vision");
    assert_eq!(summary["views"].as_u64().map(|v| v >= 16), Some(true));
    assert_eq!(summary["collisions"], 0);
}

/// Without the `rerun` feature, `--rerun` is refused before the run with a way to get it.
#[cfg(not(feature = "rerun"))]
#[test]
fn rerun_without_the_feature_says_how_to_get_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(
        &[
            "explore",
            "--max-moves",
            "2",
            "--out",
            "run",
            "--rerun",
            "x.rrd",
        ],
        dir.path(),
    );
    assert_clean_failure(&out, &["--features rerun"]);
    assert!(!dir.path().join("run/summary.json").exists());
    assert!(!dir.path().join("x.rrd").exists());
}
