//! `report.html`: written by `vantage explore`, self-contained, rebuilt identically by
//! `vantage report RUN_DIR`, and carrying one replay step per view.

mod common;

use common::{assert_clean_failure, vantage};

/// The JSON embedded in the page's data element.
fn embedded_data(html: &str) -> serde_json::Value {
    let open = r#"<script id="vantage-data" type="application/json">"#;
    let start = html.find(open).expect("data element") + open.len();
    let len = html[start..]
        .find("</script>")
        .expect("end of data element");
    serde_json::from_str(&html[start..start + len]).expect("embedded data is JSON")
}

#[test]
fn explore_writes_a_self_contained_report_that_report_rebuilds_identically() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(&["explore", "--max-moves", "8", "--out", "run"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = dir.path().join("run");
    let html = std::fs::read_to_string(run.join("report.html")).expect("report.html written");
    assert!(html.starts_with("<!DOCTYPE html>"));
    // Self-contained: nothing fetched from the network, no external scripts or styles.
    for bad in [
        "http://",
        "https://",
        "<link",
        "<script src",
        "<img src",
        "@import",
    ] {
        assert!(!html.contains(bad), "report.html contains {bad:?}");
    }
    assert!(!html.contains("__VANTAGE_DATA__"), "placeholder left in");

    // The data: one brief per row of moves.csv, one step per view.
    let data = embedded_data(&html);
    let csv = std::fs::read_to_string(run.join("moves.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    let moves = data["replay"]["moves"].as_array().unwrap();
    let steps = data["replay"]["steps"].as_array().unwrap();
    assert_eq!(moves.len(), rows.len());
    assert_eq!(steps.len(), rows.len() + 1);
    assert_eq!(data["summary"]["moves"], 8);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let area_col = header.iter().position(|h| *h == "area_seen_pct").unwrap();
    for (row, brief) in rows.iter().zip(moves) {
        let area: f64 = row.split(',').nth(area_col).unwrap().parse().unwrap();
        let got = brief["area_pct"].as_f64().unwrap();
        assert!((area - got).abs() < 1.5e-3, "area {area} vs {got}");
    }
    assert!(!data["replay"]["walls"].as_array().unwrap().is_empty());
    // The initial view builds a map: its step has features.
    assert!(!steps[0]["f"].as_array().unwrap().is_empty());

    // `vantage report` rebuilds the same bytes.
    std::fs::remove_file(run.join("report.html")).unwrap();
    let out = vantage(&["report", "run"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rebuilt = std::fs::read_to_string(run.join("report.html")).unwrap();
    assert!(rebuilt == html, "vantage report wrote a different page");
}

#[test]
fn replay_reconstructs_the_final_map() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(&["explore", "--max-moves", "6", "--out", "run"], dir.path());
    assert!(out.status.success());
    let replay: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("run/replay.json")).unwrap())
            .unwrap();
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("run/summary.json")).unwrap())
            .unwrap();
    // Apply every step's changes, as the page does.
    let mut features = std::collections::BTreeSet::new();
    let mut lines = std::collections::BTreeSet::new();
    for step in replay["steps"].as_array().unwrap() {
        for f in step["f"].as_array().into_iter().flatten() {
            features.insert(f[0].as_f64().unwrap() as u64);
        }
        for l in step["l"].as_array().into_iter().flatten() {
            lines.insert((l[0].as_f64().unwrap() as u64, l[1].as_f64().unwrap() as u64));
        }
        for r in step["r"].as_array().into_iter().flatten() {
            lines.remove(&(r[0].as_u64().unwrap(), r[1].as_u64().unwrap()));
        }
    }
    assert_eq!(features.len() as u64, summary["features"].as_u64().unwrap());
    assert_eq!(lines.len() as u64, summary["lines"].as_u64().unwrap());
}

#[test]
fn no_replay_writes_no_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(
        &["explore", "--max-moves", "2", "--no-replay", "--out", "run"],
        dir.path(),
    );
    assert!(out.status.success());
    assert!(!dir.path().join("run/report.html").exists());
    assert!(!dir.path().join("run/replay.json").exists());
    let out = vantage(&["report", "run"], dir.path());
    assert_clean_failure(&out, &["replay.json"]);
}

#[test]
fn report_of_a_missing_directory_fails_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(&["report", "nowhere"], dir.path());
    assert_clean_failure(&out, &["nowhere", "not a directory"]);
}

/// Even-odd test of `p` against the polygon `outline` (`[[x, y], …]`).
fn inside(outline: &[serde_json::Value], p: [f64; 2]) -> bool {
    let pt = |v: &serde_json::Value| [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()];
    let mut inside = false;
    for i in 0..outline.len() {
        let (a, b) = (pt(&outline[i]), pt(&outline[(i + 1) % outline.len()]));
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            inside = !inside;
        }
    }
    inside
}

#[test]
fn replay_of_a_planning_strategy_carries_its_plan_and_tour() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(
        &[
            "explore",
            "--scene",
            "basic",
            "--strategy",
            "whole-map",
            "--max-moves",
            "15",
            "--out",
            "run",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let replay: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("run/replay.json")).unwrap())
            .unwrap();
    let region = replay["region"].as_array().unwrap();
    let point = |v: &serde_json::Value| [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()];
    let (mut planned, mut toured) = (0, 0);
    for (i, m) in replay["moves"].as_array().unwrap().iter().enumerate() {
        let plan: Vec<[f64; 2]> = m["pl"]
            .as_array()
            .into_iter()
            .flatten()
            .map(point)
            .collect();
        let tour: Vec<[f64; 2]> = m["tr"]
            .as_array()
            .into_iter()
            .flatten()
            .map(point)
            .collect();
        if m["scan"].as_bool().unwrap() {
            assert!(
                plan.is_empty() && tour.is_empty(),
                "move {i}: a scan has no plan"
            );
        }
        for p in plan.iter().chain(&tour) {
            assert!(inside(region, *p), "move {i}: {p:?} outside the region");
        }
        if let Some(&last) = plan.last() {
            planned += 1;
            let target = point(&m["target"]);
            let gap = (last[0] - target[0]).hypot(last[1] - target[1]);
            assert!(gap < 0.01, "move {i}: plan ends {gap} m from the target");
        }
        if !tour.is_empty() {
            toured += 1;
            // The tour is of other targets: none is this move's.
            let target = point(&m["target"]);
            assert!(
                tour.iter()
                    .all(|t| (t[0] - target[0]).hypot(t[1] - target[1]) > 1e-3),
                "move {i}: the tour repeats the target"
            );
        }
    }
    assert!(planned >= 5, "{planned} moves with a plan");
    assert!(toured >= 1, "{toured} moves with a tour");
}

#[test]
fn replay_of_a_one_move_strategy_has_no_plan_keys() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(&["explore", "--max-moves", "6", "--out", "run"], dir.path());
    assert!(out.status.success());
    let text = std::fs::read_to_string(dir.path().join("run/replay.json")).unwrap();
    assert!(!text.contains("\"pl\"") && !text.contains("\"tr\""));
}
