//! `vantage mapbuild`: incremental map building from camera images (thesis §2.6, Figs 2.9–2.10).
//!
//! Two sources of images:
//! - a simulated straight traverse through a scene (`--scene`), an image every `--step` metres;
//!   `--write-sequence DIR` also writes those images to disk in the recorded-data format below;
//! - recorded data (`--frames-dir DIR`): PNG frames plus `odometry.csv`.
//!
//! The recorded-data format is [`vantage::recorded`]'s: the frames are read through the
//! explorer's `Sensor` trait, as a camera gives them. Intrinsics come from `--camera FILE.json`
//! (as written by `vantage calibrate --out`) or from `--fov-deg`.
//!
//! Outputs in `--out DIR`: `snapshot_NNN.png` (accumulator, features with 2.5σ ellipses shaded
//! by Cf, ground truth when known, path; Fig 2.9), `covariance_areas.png` (the two most-seen
//! features' 2.5σ areas per frame; Fig 2.10) and `summary.json`.
//!
//! [`recorded`] maps recorded data, [`traverse`] the simulated traverse; [`outputs`] writes what
//! either gave.

mod outputs;
mod recorded;
mod traverse;

use anyhow::{Context, Result};
use clap::Args;
use std::path::PathBuf;
use vantage::explorer::robot::RobotConfig;
use vantage::explorer::vision::accumulator::Accumulator;
use vantage::explorer::vision::{FrameOutput, MappedFeature, Mapper};
use vantage::geometry::Pose;
use vantage::scene::load;

#[derive(Debug, Args)]
pub struct MapbuildArgs {
    /// Scene to traverse (built-in name or file); with --frames-dir, the ground truth to score
    /// against (optional).
    #[arg(long)]
    scene: Option<String>,
    /// Recorded data: a directory of PNG frames with odometry.csv (see the module docs).
    #[arg(long)]
    frames_dir: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "mapbuild")]
    out: PathBuf,
    /// Number of images in the traverse.
    #[arg(long, default_value_t = 20)]
    frames: usize,
    /// Distance between images, metres (thesis §2.6: 100 mm).
    #[arg(long, default_value_t = 0.1)]
    step: f64,
    /// Robot start pose X,Y,HEADING (degrees); default 4.5,3.5,90 (basic: driving north).
    #[arg(long, allow_hyphen_values = true)]
    start: Option<String>,
    /// Camera pan relative to the robot heading, degrees (default −90: looking right).
    #[arg(long, default_value_t = -90.0, allow_hyphen_values = true)]
    pan_deg: f64,
    /// Odometry error: σ and systematic drift as a fraction of distance (e.g. 0.02).
    #[arg(long, default_value_t = 0.0)]
    noise_distance: f64,
    /// Odometry error: σ and systematic drift in degrees per radian turned (e.g. 1).
    #[arg(long, default_value_t = 0.0)]
    noise_rotation_deg_per_rad: f64,
    /// Seed of the odometry errors and image noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Do not correct the pose from map features (§2.7): odometry only.
    #[arg(long)]
    no_correction: bool,
    /// Also write the traverse's images and odometry.csv here (recorded-data format).
    #[arg(long)]
    write_sequence: Option<PathBuf>,
    /// Number of Fig 2.9 snapshots, spread over the run.
    #[arg(long, default_value_t = 4)]
    snapshots: usize,
    /// Horizontal field of view, degrees (when --camera is not given).
    #[arg(long, default_value_t = 60.0)]
    fov_deg: f64,
    /// Camera intrinsics JSON (from `vantage calibrate --out`), for --frames-dir.
    #[arg(long)]
    camera: Option<PathBuf>,
}

/// What the run keeps for pictures.
struct Snapshot {
    frame: usize,
    accumulator: Accumulator,
    features: Vec<MappedFeature>,
    path: Vec<Pose>,
}

/// The frames to snapshot: `count` spread evenly over `total`, the last frame included.
fn snapshot_frames(total: usize, count: usize) -> Vec<usize> {
    if total == 0 || count == 0 {
        return Vec::new();
    }
    let mut v: Vec<usize> = (1..=count)
        .map(|i| ((i * total) / count).saturating_sub(1))
        .collect();
    v.dedup();
    v
}

/// What mapping one source gave: every frame's output, the true camera pose where known, the
/// snapshots for Fig 2.9 and the mapper at the end.
struct Mapped {
    source: String,
    outputs: Vec<FrameOutput>,
    truths: Vec<Option<Pose>>,
    snapshots: Vec<Snapshot>,
    mapper: Mapper,
}

pub fn mapbuild(args: MapbuildArgs) -> Result<()> {
    let radius = RobotConfig::default().radius_m;
    let scene = match (&args.scene, &args.frames_dir) {
        (Some(s), _) => Some(load(s, radius)?),
        (None, None) => Some(load("basic", radius)?),
        (None, Some(_)) => None,
    };
    let mapped = match &args.frames_dir {
        Some(dir) => recorded::map_recorded(&args, dir)?,
        None => traverse::map_traverse(&args, scene.as_ref().context("a scene is needed")?)?,
    };
    outputs::write_outputs(&args, scene.as_ref(), &mapped)
}
