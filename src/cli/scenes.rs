//! `vantage scenes` and `vantage scene show|export`.

use anyhow::Result;
use clap::{Args, Subcommand};
use std::path::PathBuf;
use vantage::sim::scene::{builtin, format};

#[derive(Debug, Args)]
pub struct SceneArgs {
    #[command(subcommand)]
    action: SceneAction,
}

#[derive(Debug, Subcommand)]
enum SceneAction {
    /// Draw a scene (built-in name or file) to a PNG.
    Show {
        /// Built-in name (see `vantage scenes`) or path to a scene file.
        scene: String,
        /// Output picture.
        #[arg(long, default_value = "scene.png")]
        out: PathBuf,
    },
    /// Write a scene (built-in or file) in the TOML scene format.
    Export {
        /// Built-in name or path to a scene file.
        scene: String,
        /// Output file; standard output when absent.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

pub fn list() -> Result<()> {
    for name in builtin::NAMES {
        if let Some(s) = builtin::by_name(name) {
            println!("{name:12} {}", s.description);
        }
    }
    Ok(())
}

pub fn scene(args: SceneArgs) -> Result<()> {
    let radius = vantage::explorer::robot::RobotConfig::default().radius_m;
    match args.action {
        SceneAction::Show { scene, out } => {
            let s = format::load(&scene, radius)?;
            vantage::plot::scene::draw_scene(&s, &out)?;
            println!("{}", out.display());
        }
        SceneAction::Export { scene, out } => {
            let s = format::load(&scene, radius)?;
            let text = format::to_toml(&s);
            match out {
                Some(path) => vantage::output::write_atomic(&path, text.as_bytes())?,
                None => print!("{text}"),
            }
        }
    }
    Ok(())
}
