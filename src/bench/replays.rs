//! The per-run replays of a bench: `runs/NAME/` holds one run's `summary.json` and
//! `report.html` (the page of `vantage explore`), named by [`run_dir_name`]; merging shards
//! copies them so that the merged directory stands alone.

use super::record::BenchRecord;
use anyhow::{Context, Result};
use std::path::Path;

/// The directory, inside the bench directory, of the per-run replays.
pub const RUNS_DIR: &str = "runs";

/// The directory name of one run's replay: `SCENE-STRATEGY-sSEED` with every character other
/// than a letter, digit, `-`, `_` or `.` replaced by `_` (a generated scene is `generated:3`).
pub fn run_dir_name(scene: &str, strategy: &str, seed: u64) -> String {
    format!("{scene}-{strategy}-s{seed}")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Writes one run's replay into `bench_dir/runs/NAME/`: `summary.json` and `report.html`.
/// Not `replay.json`: the page embeds the same data, and a bench of hundreds of runs would
/// store it twice (rerun the one run with `vantage explore` to get its files).
pub fn write_run_replay(
    bench_dir: &Path,
    spec: &crate::run::RunSpec,
    result: &crate::run::RunResult,
) -> Result<()> {
    let Some(replay) = crate::run::replay::ReplayFile::from_run(spec, result) else {
        return Ok(());
    };
    let s = &result.summary;
    let dir =
        bench_dir
            .join(RUNS_DIR)
            .join(run_dir_name(&s.scene, &s.strategy, spec.settings.seed));
    std::fs::create_dir_all(&dir)?;
    crate::output::write_json(&dir.join("summary.json"), &result.summary)?;
    let summary = serde_json::to_value(&result.summary)?;
    let html = crate::report::render(&summary, &replay)?;
    crate::output::write_atomic(&dir.join(crate::report::REPORT_FILE), html.as_bytes())?;
    Ok(())
}

/// Copies each record's replay (`runs/NAME/`) from the first shard directory that has it into
/// `out`, so that the merged report links every replay and the merged directory stands alone.
pub fn copy_replays(dirs: &[&Path], out: &Path, records: &[BenchRecord]) -> Result<()> {
    for r in records {
        let name = run_dir_name(&r.scene, &r.strategy, r.seed);
        let target = out.join(RUNS_DIR).join(&name);
        let Some(source) = dirs
            .iter()
            .map(|d| d.join(RUNS_DIR).join(&name))
            .find(|d| d.join(crate::report::REPORT_FILE).is_file())
        else {
            continue;
        };
        if source == target {
            continue;
        }
        std::fs::create_dir_all(&target)
            .with_context(|| format!("cannot create {}", target.display()))?;
        for entry in std::fs::read_dir(&source)
            .with_context(|| format!("cannot read {}", source.display()))?
        {
            let path = entry?.path();
            if path.is_file()
                && let Some(file) = path.file_name()
            {
                let bytes = std::fs::read(&path)
                    .with_context(|| format!("cannot read {}", path.display()))?;
                crate::output::write_atomic(&target.join(file), &bytes)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_names_are_safe_paths() {
        assert_eq!(
            run_dir_name("generated:3", "joint", 2),
            "generated_3-joint-s2"
        );
        assert_eq!(run_dir_name("../x", "a b", 1), ".._x-a_b-s1");
        assert!(!run_dir_name("a/b\\c", "s", 1).contains(['/', '\\']));
    }
}
