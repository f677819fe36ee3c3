//! End-to-end `vantage bench`: results file, resume, shards and merge, report files.

mod common;

use common::{assert_clean_failure, vantage};

fn lines(path: &std::path::Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

const SMALL: [&str; 8] = [
    "bench",
    "--suite",
    "thesis",
    "--strategies",
    "random-walk,nearest-frontier",
    "--max-moves",
    "4",
    "--jobs",
];

#[test]
fn bench_writes_results_resumes_and_merges_shards() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = SMALL.to_vec();
    args.extend(["2", "--seeds", "2", "--out", "all"]);
    let out = vantage(&args, dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let all = lines(&dir.path().join("all/results.jsonl"));
    assert_eq!(all.len(), 3 * 2 * 2);
    for r in &all {
        assert_eq!(r["collisions"], 0, "{r}");
        assert!(r["moves"].as_u64().unwrap() <= 4, "{r}");
        assert!(r["error"].is_null(), "{r}");
    }
    let summary = std::fs::read_to_string(dir.path().join("all/summary.md")).unwrap();
    assert!(summary.contains("| random-walk |"), "{summary}");
    assert!(summary.contains("| nearest-frontier |"), "{summary}");
    assert!(dir.path().join("all/coverage.png").exists());

    // Resume: a second call finds every run done and appends nothing.
    let again = vantage(&args, dir.path());
    assert!(again.status.success());
    assert_eq!(
        lines(&dir.path().join("all/results.jsonl")).len(),
        all.len()
    );

    // Another path rule into the same directory would mix two benches: refused.
    let mut other = args.clone();
    other.extend(["--path-rule", "certified"]);
    assert_clean_failure(
        &vantage(&other, dir.path()),
        &["--path-rule certified-or-seen", "use another --out"],
    );
    assert!(
        summary.contains("Path rule: certified-or-seen."),
        "{summary}"
    );

    // Two shards cover the same runs; merged they give the same records (bar wall time).
    for (i, name) in [(1, "s1"), (2, "s2")] {
        let shard = format!("{i}/2");
        let mut a = SMALL.to_vec();
        a.extend(["1", "--seeds", "2", "--out", name, "--shard", &shard]);
        let o = vantage(&a, dir.path());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(lines(&dir.path().join(name).join("results.jsonl")).len(), 6);
    }
    let merged = vantage(
        &["bench", "merge", "s1", "s2", "--out", "merged"],
        dir.path(),
    );
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    let key = |r: &serde_json::Value| {
        (
            r["scene"].to_string(),
            r["strategy"].to_string(),
            r["seed"].as_u64(),
            r["distance_m"].to_string(),
        )
    };
    let mut a: Vec<_> = all.iter().map(key).collect();
    let mut b: Vec<_> = lines(&dir.path().join("merged/results.jsonl"))
        .iter()
        .map(key)
        .collect();
    a.sort();
    b.sort();
    assert_eq!(a, b);
    assert!(dir.path().join("merged/summary.md").exists());
    // The merged report links every run's replay, copied from the shards.
    let report = std::fs::read_to_string(dir.path().join("merged/report.html")).unwrap();
    let replay = "runs/basic-nearest-frontier-s1/report.html";
    assert!(report.contains(&format!("href=\"{replay}\"")), "{report}");
    assert!(dir.path().join("merged").join(replay).is_file());
    assert_eq!(report.matches(">replay</a>").count(), 12);
}

#[test]
fn bench_rejects_bad_arguments() {
    let dir = tempfile::tempdir().unwrap();
    assert_clean_failure(
        &vantage(&["bench", "--suite", "nope"], dir.path()),
        &["unknown suite"],
    );
    assert_clean_failure(
        &vantage(&["bench", "--strategies", "nope"], dir.path()),
        &["unknown strategy"],
    );
    assert_clean_failure(
        &vantage(&["bench", "--shard", "3/2"], dir.path()),
        &["I ≤ N"],
    );
}

#[test]
fn bench_budgets_of_distance_and_time_end_runs() {
    let dir = tempfile::tempdir().unwrap();
    let bench = |budget: &[&str], out: &str| {
        let mut args = vec![
            "bench",
            "--suite",
            "thesis",
            "--strategies",
            "nearest-frontier",
            "--max-moves",
            "400",
            "--jobs",
            "2",
            "--no-replays",
            "--out",
            out,
        ];
        args.extend(budget);
        let o = vantage(&args, dir.path());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        lines(&dir.path().join(out).join("results.jsonl"))
    };
    for r in bench(&["--max-distance", "3"], "distance") {
        assert_eq!(r["terminated"], "MaxDistance", "{r}");
        let d = r["distance_m"].as_f64().unwrap();
        assert!(d >= 3.0, "{r}");
        // The run stopped at the first move past the budget.
        let curve = r["curve"].as_array().unwrap();
        let before = curve[curve.len() - 2][0].as_f64().unwrap();
        assert!(before < 3.0, "{r}");
        assert!(r["time_s"].as_f64().unwrap() > 0.0, "{r}");
    }
    for r in bench(&["--max-time", "40", "--motion", "drive=0.6"], "time") {
        assert_eq!(r["terminated"], "MaxTime", "{r}");
        assert!(r["time_s"].as_f64().unwrap() >= 40.0, "{r}");
        assert_eq!(r["motion"]["drive_mps"], 0.6, "{r}");
        for k in ["time_to_90", "time_to_95", "time_to_99"] {
            assert!(r.get(k).is_some(), "{k}: {r}");
        }
    }
    let summary = std::fs::read_to_string(dir.path().join("time/summary.md")).unwrap();
    for column in [
        "d→95 %",
        "t→90 %",
        "t→95 %",
        "t→99 %",
        "Median time to 95 % per scene",
    ] {
        assert!(summary.contains(column), "{column}: {summary}");
    }
    assert!(
        summary.contains("Motion model: 0.6 m/s, 45 °/s, 1 s per view."),
        "{summary}"
    );
    // Times of another motion model into the same directory would mix two benches: refused.
    let o = vantage(
        &[
            "bench",
            "--suite",
            "thesis",
            "--strategies",
            "nearest-frontier",
            "--out",
            "time",
        ],
        dir.path(),
    );
    assert_clean_failure(&o, &["motion model", "0.6 m/s", "--motion"]);
}
