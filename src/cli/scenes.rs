//! `vantage scenes` and `vantage scene show|export|import|import-all|generate`.

use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use std::path::PathBuf;
use vantage::scene::import::{self, ImportOptions, generate, survey};
use vantage::scene::{builtin, format, load};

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
    /// Import a map (ROS .yaml, HouseExpo .json, or a bare .png/.pgm with --resolution) as a
    /// TOML scene.
    Import {
        /// The map file.
        file: PathBuf,
        /// Metres per pixel, for a bare image without YAML.
        #[arg(long)]
        resolution: Option<f64>,
        /// Start pose `X,Y,HEADING` (metres, degrees); automatic (widest free spot) when absent.
        #[arg(long, allow_hyphen_values = true)]
        start: Option<String>,
        /// Output scene file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Import every map under a folder and write a Markdown report.
    ImportAll {
        /// Folder searched recursively for .yaml, .json and bare images.
        dir: PathBuf,
        /// Metres per pixel assumed for bare images (they are rejected without it).
        #[arg(long)]
        resolution: Option<f64>,
        /// Report file (Markdown); standard output when absent.
        #[arg(long)]
        report: Option<PathBuf>,
    },
    /// Generate an office-like floor plan (also loadable as `generated:SEED[:ROOMS]`).
    Generate {
        /// Random seed.
        #[arg(long)]
        seed: u64,
        /// Number of rooms.
        #[arg(long, default_value_t = generate::DEFAULT_ROOMS)]
        rooms: usize,
        /// Output file; standard output when absent.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Parses `X,Y,HEADING` (metres, metres, degrees anticlockwise from +x).
fn parse_pose(text: &str) -> Result<vantage::geometry::Pose> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [x, y, h] = parts.as_slice() else {
        anyhow::bail!("--start: expected X,Y,HEADING (metres, degrees), got {text:?}");
    };
    let num = |s: &str| -> Result<f64> {
        let v: f64 = s
            .parse()
            .with_context(|| format!("--start: {s:?} is not a number"))?;
        anyhow::ensure!(v.is_finite(), "--start: {s:?} is not a finite number");
        Ok(v)
    };
    Ok(vantage::geometry::Pose::new(
        num(x)?,
        num(y)?,
        num(h)?.to_radians(),
    ))
}

pub fn list() -> Result<()> {
    for name in builtin::NAMES {
        if let Some(s) = builtin::by_name(name) {
            outln!("{name:12} {}", s.description);
        }
    }
    outln!(
        "{:12} a generated office plan ({} rooms unless given); also map files: .yaml (ROS), .json (HouseExpo), .png@RES / .pgm@RES",
        "generated:SEED[:ROOMS]",
        generate::DEFAULT_ROOMS
    );
    Ok(())
}

pub fn scene(args: SceneArgs) -> Result<()> {
    let radius = vantage::explorer::robot::RobotConfig::default().radius_m;
    match args.action {
        SceneAction::Show { scene, out } => {
            let s = load(&scene, radius)?;
            vantage::plot::scene::draw_scene(&s, &out)?;
            outln!("{}", out.display());
        }
        SceneAction::Export { scene, out } => {
            let s = load(&scene, radius)?;
            let text = format::to_toml(&s);
            match out {
                Some(path) => vantage::output::write_atomic(&path, text.as_bytes())?,
                None => {
                    use std::io::Write as _;
                    let _ = std::io::stdout().write_all(text.as_bytes());
                }
            }
        }
        SceneAction::Import {
            file,
            resolution,
            start,
            out,
        } => {
            let mut opts = ImportOptions::new(radius);
            opts.resolution_m = resolution;
            opts.start = start.as_deref().map(parse_pose).transpose()?;
            let t0 = std::time::Instant::now();
            let imported = import::import_path(&file, &opts)?;
            let s = &imported.scene;
            vantage::output::write_atomic(&out, format::to_toml(s).as_bytes())?;
            outln!(
                "{}: {} walls, {} segments, region {:.1} m², start ({:.2}, {:.2}) in {:.0} ms",
                out.display(),
                s.walls.len(),
                s.segments().len(),
                s.region_area_m2(),
                s.start.position.x,
                s.start.position.y,
                t0.elapsed().as_secs_f64() * 1e3
            );
        }
        SceneAction::ImportAll {
            dir,
            resolution,
            report,
        } => {
            anyhow::ensure!(dir.is_dir(), "{}: not a folder", dir.display());
            let mut opts = ImportOptions::new(radius);
            opts.resolution_m = resolution;
            let rows = survey::survey(&dir, &opts);
            let mut command = format!("vantage scene import-all {}", dir.display());
            if let Some(r) = resolution {
                command += &format!(" --resolution {r}");
            }
            if let Some(p) = &report {
                command += &format!(" --report {}", p.display());
            }
            let text = survey::survey_markdown(&rows, &command);
            let ok = rows.iter().filter(|r| r.outcome.is_ok()).count();
            match report {
                Some(path) => {
                    vantage::output::write_atomic(&path, text.as_bytes())?;
                    outln!("{}: {ok} of {} maps import", path.display(), rows.len());
                }
                None => {
                    use std::io::Write as _;
                    let _ = std::io::stdout().write_all(text.as_bytes());
                }
            }
        }
        SceneAction::Generate { seed, rooms, out } => {
            let s = load(&format!("generated:{seed}:{rooms}"), radius)?;
            let text = format::to_toml(&s);
            match out {
                Some(path) => vantage::output::write_atomic(&path, text.as_bytes())?,
                None => {
                    use std::io::Write as _;
                    let _ = std::io::stdout().write_all(text.as_bytes());
                }
            }
        }
    }
    Ok(())
}
