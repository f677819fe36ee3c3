//! Runs exported for other tools' viewers.
//!
//! - [`rerun`] (cargo feature `rerun`): a Rerun recording, `vantage explore --rerun FILE.rrd`
//!   or `vantage report RUN_DIR --rerun FILE.rrd`.
//!
//! The Rerun SDK is a large dependency (a cold build takes about 15 minutes on 2 cores), so it
//! is optional; without it the flags exist and say how to get the feature instead of being
//! unknown arguments.

use crate::run::replay::ReplayFile;
use anyhow::{Context, Result};
use std::path::Path;

#[cfg(feature = "rerun")]
pub mod rerun;

/// Reads a run directory's `replay.json`.
pub fn read_replay(run_dir: &Path) -> Result<ReplayFile> {
    let path = run_dir.join("replay.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: not a replay file (rerun `vantage explore`)",
            path.display()
        )
    })
}

/// Fails, saying how to get the feature, when this build cannot write Rerun recordings; lets a
/// command refuse `--rerun` before a long run rather than after it.
pub fn check_rerun(path: &Path) -> Result<()> {
    if cfg!(feature = "rerun") {
        Ok(())
    } else {
        anyhow::bail!(
            "--rerun {}: this vantage was built without Rerun export; rebuild with \
             `cargo build --release --features rerun` (the SDK takes about 15 minutes to build)",
            path.display()
        )
    }
}

/// Writes `replay` as a Rerun recording at `path`, or explains how to get the feature.
pub fn write_rerun(path: &Path, replay: &ReplayFile) -> Result<()> {
    check_rerun(path)?;
    #[cfg(feature = "rerun")]
    rerun::write(path, replay)?;
    #[cfg(not(feature = "rerun"))]
    let _ = replay;
    Ok(())
}
