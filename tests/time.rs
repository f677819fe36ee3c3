//! Time as a metric of every run: `time_s` in `summary.json` and `moves.csv` is the motion
//! model's time of the moves, the time budget `--max-time` ends a run, and budgets combine.

mod common;

use common::vantage;
use std::path::Path;

/// `moves.csv` as a header and rows of named fields.
struct Moves {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Moves {
    fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        Self { header, rows }
    }

    fn column(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("moves.csv has no {name} column: {:?}", self.header))
    }

    fn value(&self, row: usize, name: &str) -> f64 {
        self.rows[row][self.column(name)].parse().unwrap()
    }
}

fn summary(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn explore(dir: &Path, out: &str, extra: &[&str]) -> (serde_json::Value, Moves) {
    let mut args = vec!["explore", "--scene", "basic", "--no-replay", "--out", out];
    args.extend(extra);
    let o = vantage(&args, dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let run = dir.join(out);
    (
        summary(&run.join("summary.json")),
        Moves::read(&run.join("moves.csv")),
    )
}

#[test]
fn time_is_the_motion_models_time_of_every_move() {
    let dir = tempfile::tempdir().unwrap();
    // A motion model other than the default, so that the test sees the one asked for.
    let (drive_mps, turn_dps, view_s) = (0.5, 30.0, 0.25);
    let (s, moves) = explore(
        dir.path(),
        "run",
        &[
            "--max-moves",
            "6",
            "--motion",
            "drive=0.5,turn=30,view=0.25",
        ],
    );
    assert_eq!(
        moves.column("time_s"),
        moves.column("distance_m") + 1,
        "time_s follows distance_m"
    );
    // Independently: every move's turns at the turn rate, its drive at the speed, one view.
    // moves.csv rounds r to mm and the angles to millidegrees: allow that per move.
    let mut sum = 0.0;
    let mut slack = 0.0;
    for k in 0..moves.rows.len() {
        let rotate = moves.value(k, "theta_deg").abs();
        let turn = moves.value(k, "view_deg").abs();
        let drive = moves.value(k, "r_m");
        sum += (rotate + turn) / turn_dps + drive / drive_mps + view_s;
        slack += 2.0 * 0.0005 / turn_dps + 0.0005 / drive_mps;
        let cumulative = moves.value(k, "time_s");
        assert!(
            (cumulative - sum).abs() <= slack + 1e-4,
            "move {k}: time_s {cumulative} against {sum}"
        );
    }
    let scan = moves
        .rows
        .iter()
        .filter(|r| r[moves.column("scan")] == "1")
        .count();
    assert!(
        scan > 0 && moves.rows.len() > scan,
        "scan and strategy moves"
    );
    let total = s["time_s"].as_f64().unwrap();
    assert!((total - sum).abs() <= slack + 1e-4, "{total} against {sum}");
    let last = moves.value(moves.rows.len() - 1, "time_s");
    assert!((total - last).abs() < 1e-9, "{total} against {last}");
    // The same run with the default model takes another time over the same moves.
    let (d, _) = explore(dir.path(), "default", &["--max-moves", "6"]);
    assert_eq!(d["distance_m"], s["distance_m"]);
    assert_ne!(d["time_s"], s["time_s"]);
    assert!(d["time_to_pct"].is_object(), "{d}");
}

#[test]
fn max_time_ends_the_run_right_after_the_budget() {
    let dir = tempfile::tempdir().unwrap();
    let budget = 60.0;
    let (s, moves) = explore(
        dir.path(),
        "run",
        &["--max-moves", "500", "--max-time", "60"],
    );
    assert_eq!(s["terminated"], "max-time", "{s}");
    let total = s["time_s"].as_f64().unwrap();
    assert!(total >= budget, "{total}");
    let n = moves.rows.len();
    assert_eq!(
        moves.rows[n - 1][moves.column("scan")],
        "0",
        "ends after the scan"
    );
    let before = moves.value(n - 2, "time_s");
    assert!(
        before < budget,
        "the move before the last already reached it: {before}"
    );
    // Budgets combine: the first reached ends the run.
    let (s, moves) = explore(
        dir.path(),
        "both",
        &[
            "--max-moves",
            "500",
            "--max-time",
            "100000",
            "--max-distance",
            "3",
        ],
    );
    assert_eq!(s["terminated"], "max-distance", "{s}");
    let n = moves.rows.len();
    assert!(moves.value(n - 1, "distance_m") >= 3.0);
    assert!(moves.value(n - 2, "distance_m") < 3.0);
}

#[test]
fn time_to_pct_is_the_time_the_area_first_reached_each_threshold() {
    let dir = tempfile::tempdir().unwrap();
    let (s, moves) = explore(dir.path(), "run", &["--max-moves", "60"]);
    for t in ["90", "95", "99"] {
        let threshold: f64 = t.parse().unwrap();
        let first = (0..moves.rows.len())
            .find(|&k| moves.value(k, "area_seen_pct") >= threshold)
            .map(|k| moves.value(k, "time_s"));
        match (first, s["time_to_pct"][t].as_f64()) {
            (Some(a), Some(b)) => assert!((a - b).abs() < 1e-3, "{t} %: {a} against {b}"),
            (None, None) => {}
            other => panic!("{t} %: {other:?}"),
        }
    }
    assert!(
        s["time_to_pct"]["90"].is_number(),
        "basic reaches 90 % in 60 moves: {s}"
    );
}
