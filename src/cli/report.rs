//! `vantage report RUN_DIR`: rebuilds `report.html` from a run directory's `summary.json` and
//! `replay.json` (the same page `vantage explore` writes).

use anyhow::{Result, bail};
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A run directory written by `vantage explore`.
    run_dir: PathBuf,
}

pub fn report(args: ReportArgs) -> Result<()> {
    if !args.run_dir.is_dir() {
        bail!("{} is not a directory", args.run_dir.display());
    }
    let path = vantage::report::write(&args.run_dir)?;
    outln!("{}", path.display());
    Ok(())
}
