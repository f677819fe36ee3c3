//! Determinism: the same inputs and seed give byte-identical outputs, across two runs and
//! across `vantage bench --jobs 1` and `--jobs 2`.
//!
//! Excluded, because they are wall-clock measurements that differ between identical runs (and
//! are documented as such where they are written):
//! - `timing.json` of `vantage explore` (decision times);
//! - in `results.jsonl`, the fields `planning_ms_median`, `planning_ms_p99` and `wall_s`;
//! - in `summary.md`, the "decision ms" column (the median of those decision times).
//!
//! `joint` (the slowest strategy) is covered by the explore test; the bench test keeps to two
//! cheap strategies so that it stays well under a minute.
//!
//! Everything else — summaries, move logs, replays, pictures, the report page, results lines
//! (compared sorted: parallel runs finish in any order) — must match byte for byte.

mod common;

use common::vantage;
use std::path::Path;

/// Fields of a bench results line that are wall-clock times.
const TIMING_FIELDS: [&str; 3] = ["planning_ms_median", "planning_ms_p99", "wall_s"];

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn ok(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn explore_twice_gives_identical_files() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["a", "b"] {
        ok(&vantage(
            &[
                "explore",
                "--scene",
                "complex",
                "--max-moves",
                "12",
                "--seed",
                "5",
                "--corner-noise",
                "0.5,0.03",
                "--odometry-noise",
                "0.02,0.017",
                "--out",
                name,
            ],
            dir.path(),
        ));
    }
    let mut files: Vec<String> = std::fs::read_dir(dir.path().join("a"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .filter(|f| f != "timing.json")
        .collect();
    files.sort();
    for must in [
        "summary.json",
        "moves.csv",
        "replay.json",
        "map.png",
        "report.html",
    ] {
        assert!(files.iter().any(|f| f == must), "no {must} in {files:?}");
    }
    for f in &files {
        assert!(
            read(&dir.path().join("a").join(f)) == read(&dir.path().join("b").join(f)),
            "{f} differs between two identical runs"
        );
    }
}

/// A results line without its timing fields, re-serialised (serde_json keeps key order).
fn without_timing(line: &str) -> String {
    let mut v: serde_json::Value = serde_json::from_str(line).expect("results line is JSON");
    let obj = v.as_object_mut().expect("results line is an object");
    for f in TIMING_FIELDS {
        assert!(
            obj.remove(f).is_some(),
            "results line has no {f}: the exclusions are stale"
        );
    }
    v.to_string()
}

/// `summary.md` with the "decision ms" column removed from every table that has one.
fn summary_without_timing(text: &str) -> String {
    let mut out = Vec::new();
    let mut drop: Option<usize> = None;
    for line in text.lines() {
        if !line.starts_with('|') {
            drop = None;
            out.push(line.to_string());
            continue;
        }
        let cells: Vec<&str> = line.split('|').collect();
        if drop.is_none() {
            drop = cells.iter().position(|c| c.trim() == "decision ms");
        }
        match drop {
            Some(i) => out.push(
                cells
                    .iter()
                    .enumerate()
                    .filter(|&(k, _)| k != i)
                    .map(|(_, c)| *c)
                    .collect::<Vec<_>>()
                    .join("|"),
            ),
            None => out.push(line.to_string()),
        }
    }
    out.join("\n")
}

#[test]
fn bench_jobs_1_and_2_give_identical_results() {
    let dir = tempfile::tempdir().unwrap();
    for jobs in ["1", "2"] {
        ok(&vantage(
            &[
                "bench",
                "--suite",
                "thesis",
                "--strategies",
                "nearest-frontier,random-walk",
                "--seeds",
                "1",
                "--max-moves",
                "4",
                "--jobs",
                jobs,
                "--out",
                &format!("jobs{jobs}"),
            ],
            dir.path(),
        ));
    }
    let results = |jobs: &str| {
        let text = String::from_utf8(read(&dir.path().join(format!("jobs{jobs}/results.jsonl"))))
            .expect("UTF-8");
        let mut lines: Vec<String> = text.lines().map(without_timing).collect();
        lines.sort();
        lines
    };
    let (one, two) = (results("1"), results("2"));
    assert_eq!(one.len(), 3 * 2, "3 scenes × 2 strategies");
    assert_eq!(
        one, two,
        "results.jsonl differs between --jobs 1 and --jobs 2"
    );
    let summary = |jobs: &str| {
        summary_without_timing(
            &String::from_utf8(read(&dir.path().join(format!("jobs{jobs}/summary.md"))))
                .expect("UTF-8"),
        )
    };
    let s1 = summary("1");
    assert!(
        !s1.contains("decision ms"),
        "the timing column was not removed"
    );
    assert_eq!(
        s1,
        summary("2"),
        "summary.md differs between --jobs 1 and 2"
    );
    assert!(
        read(&dir.path().join("jobs1/coverage.png"))
            == read(&dir.path().join("jobs2/coverage.png")),
        "coverage.png differs between --jobs 1 and --jobs 2"
    );
}

#[test]
fn summary_timing_column_is_removed() {
    let md = "# T\n\n| a | decision ms | b |\n|---|---|---|\n| 1 | 0.53 | 2 |\n\ntext\n| x | y |\n";
    assert_eq!(
        summary_without_timing(md),
        "# T\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\ntext\n| x | y |"
    );
}
