//! `vantage report RUN_DIR`: rebuilds `report.html` from a run directory's `summary.json` and
//! `replay.json` (the same page `vantage explore` writes).

use anyhow::{Result, bail};
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A run directory written by `vantage explore`.
    run_dir: PathBuf,
    /// Also write the run as a Rerun recording (needs the cargo feature `rerun`).
    #[arg(long, value_name = "FILE.rrd")]
    rerun: Option<PathBuf>,
}

pub fn report(args: ReportArgs) -> Result<()> {
    if !args.run_dir.is_dir() {
        bail!("{} is not a directory", args.run_dir.display());
    }
    if let Some(rrd) = &args.rerun {
        vantage::export::check_rerun(rrd)?;
    }
    let path = vantage::report::write(&args.run_dir)?;
    outln!("{}", path.display());
    if let Some(rrd) = &args.rerun {
        let replay = vantage::export::read_replay(&args.run_dir)?;
        vantage::export::write_rerun(rrd, &replay)?;
        outln!("{}", rrd.display());
    }
    Ok(())
}
