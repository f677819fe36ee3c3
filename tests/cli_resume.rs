//! Crash safety end to end: a run killed with SIGKILL and resumed from its checkpoint ends
//! exactly like the run that was never interrupted; a bench killed mid-way and rerun ends with
//! the same summary.

mod common;

use common::{assert_clean_failure, vantage};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Starts `vantage args` in `cwd` without waiting.
fn spawn(args: &[&str], cwd: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_vantage"))
        .args(args)
        .current_dir(cwd)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the vantage binary starts")
}

/// Waits until `ready()` holds (or the child exits, or a minute passes), then kills the child
/// with SIGKILL. Returns whether the child was still running when killed.
fn kill_when(child: &mut Child, ready: impl Fn() -> bool) -> bool {
    let started = Instant::now();
    while !ready() {
        if child.try_wait().expect("child status").is_some() {
            return false;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "the condition never held"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    // `Child::kill` sends SIGKILL on Unix: no destructor, no flush, no clean-up runs.
    let running = child.try_wait().expect("child status").is_none();
    child.kill().expect("kill");
    child.wait().expect("reap");
    running
}

fn ok(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A noisy run, so that the random-number generators of both noise models are mid-stream at
/// the checkpoint.
const RUN: [&str; 10] = [
    "explore",
    "--scene",
    "basic",
    "--corner-noise",
    "0.5,0.01",
    "--odometry-noise",
    "0.01,0.01",
    "--max-moves",
    "60",
    "--seed=3",
];

#[test]
fn explore_killed_and_resumed_matches_the_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let mut full = RUN.to_vec();
    full.extend(["--out", "full"]);
    ok(&vantage(&full, dir.path()));

    let mut cut = RUN.to_vec();
    cut.extend(["--out", "cut", "--checkpoint-every", "4"]);
    let mut child = spawn(&cut, dir.path());
    let checkpoint = dir.path().join("cut/checkpoint.json");
    let killed = kill_when(&mut child, || checkpoint.exists());
    assert!(killed, "the run ended before it could be killed");
    assert!(
        !dir.path().join("cut/summary.json").exists(),
        "killed before the end"
    );
    let saved: serde_json::Value = serde_json::from_slice(&read(&checkpoint)).unwrap();
    let at = saved["state"]["strategy_moves"].as_u64().unwrap();
    assert!(
        at > 0 && at < 60 && at.is_multiple_of(4),
        "checkpoint at move {at}"
    );

    ok(&vantage(&["explore", "--resume", "cut"], dir.path()));
    for file in ["summary.json", "moves.csv", "replay.json"] {
        assert!(
            read(&dir.path().join("cut").join(file)) == read(&dir.path().join("full").join(file)),
            "{file} differs between the resumed and the uninterrupted run"
        );
    }
    assert!(
        !checkpoint.exists(),
        "a finished run removes its checkpoint"
    );
    assert!(dir.path().join("cut/report.html").exists());
}

#[test]
fn resume_refuses_what_it_cannot_do() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("empty")).unwrap();
    assert_clean_failure(
        &vantage(&["explore", "--resume", "empty"], dir.path()),
        &["checkpoint.json", "--checkpoint-every"],
    );
    std::fs::write(dir.path().join("empty/checkpoint.json"), "{\"format\": 1").unwrap();
    assert_clean_failure(
        &vantage(&["explore", "--resume", "empty"], dir.path()),
        &["not a readable checkpoint"],
    );
    assert_clean_failure(
        &vantage(&["explore", "--resume", "empty", "--seed", "2"], dir.path()),
        &["--seed"],
    );
    assert_clean_failure(
        &vantage(&["explore", "--checkpoint-every", "0"], dir.path()),
        &["--checkpoint-every"],
    );
    assert_clean_failure(
        &vantage(
            &["explore", "--checkpoint-every", "5", "--sensor", "vision"],
            dir.path(),
        ),
        &["--sensor corners"],
    );
}

/// The report with the decision-time column blanked: wall-clock times differ between any two
/// runs.
fn without_decision_times(summary: &str) -> String {
    let mut column = None;
    summary
        .lines()
        .map(|line| {
            let mut cells: Vec<&str> = line.split('|').collect();
            if column.is_none() {
                column = cells.iter().position(|c| c.trim() == "decision ms");
            }
            if let Some(i) = column
                && cells.len() > i
            {
                cells[i] = " … ";
            }
            cells.join("|")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

const BENCH: [&str; 11] = [
    "bench",
    "--suite",
    "thesis",
    "--strategies",
    "random-walk",
    "--max-moves",
    "8",
    "--seeds",
    "2",
    "--jobs",
    "1",
];

#[test]
fn bench_killed_and_rerun_ends_with_the_same_summary() {
    let dir = tempfile::tempdir().unwrap();
    let mut full = BENCH.to_vec();
    full.extend(["--out", "full"]);
    ok(&vantage(&full, dir.path()));

    let mut cut = BENCH.to_vec();
    cut.extend(["--out", "cut"]);
    let results = dir.path().join("cut/results.jsonl");
    let mut child = spawn(&cut, dir.path());
    let killed = kill_when(&mut child, || {
        std::fs::read_to_string(&results).is_ok_and(|t| t.lines().count() >= 1)
    });
    assert!(killed, "the bench ended before it could be killed");
    assert!(!dir.path().join("cut/summary.md").exists());
    // A kill can also land in the middle of an append: simulate the torn last line.
    let mut text = std::fs::read_to_string(&results).unwrap();
    let done = text.lines().count();
    assert!(done < 6, "{done} of 6 runs done before the kill");
    text.push_str("{\"scene\":\"basic\",\"strat");
    std::fs::write(&results, text).unwrap();

    ok(&vantage(&cut, dir.path()));
    let summary = |d: &str| {
        without_decision_times(
            &String::from_utf8(read(&dir.path().join(d).join("summary.md"))).unwrap(),
        )
    };
    assert_eq!(summary("cut"), summary("full"));
    let lines = std::fs::read_to_string(&results).unwrap().lines().count();
    assert_eq!(lines, 6, "every run recorded exactly once");
}
