//! Mapping a simulated straight traverse (`--scene`): an image rendered every `--step` metres,
//! with the odometry errors of `--noise-*`; `--write-sequence DIR` also writes those images,
//! `odometry.csv` and `truth.csv` in the recorded-data format of the parent module.

use super::super::render::{parse_pose, render_config, save_frame};
use super::{MapbuildArgs, Mapped, Snapshot, snapshot_frames};
use anyhow::{Context, Result, bail};
use std::fmt::Write as _;
use vantage::camera_mapping::run;
use vantage::explorer::localisation::OdometryModel;
use vantage::explorer::vision::{FrameOutput, Mapper, MapperConfig};
use vantage::geometry::Pose;
use vantage::scene::Scene;
use vantage::sim::camera_run::{CameraRunConfig, straight_traverse};
use vantage::sim::render::render_frame;

/// Maps the straight traverse through `scene` that `args` describes.
pub(super) fn map_traverse(args: &MapbuildArgs, scene: &Scene) -> Result<Mapped> {
    let mut outputs: Vec<FrameOutput> = Vec::new();
    let mut truths: Vec<Option<Pose>> = Vec::new();
    let mut snapshots: Vec<Snapshot> = Vec::new();
    let mut path: Vec<Pose> = Vec::new();
    let source = format!("simulated straight traverse in scene {}", scene.name);
    let start = match &args.start {
        Some(s) => parse_pose(s).context("--start")?,
        None => Pose::new(4.5, 3.5, 90f64.to_radians()),
    };
    if let Some(p) = &args.camera {
        // Silently ignoring it would let a typo in a recorded-data command go unnoticed.
        bail!(
            "--camera {} applies to --frames-dir only (the simulated traverse uses --fov-deg)",
            p.display()
        );
    }
    if !(args.step.is_finite() && args.step >= 0.0) || args.frames == 0 {
        bail!("--frames must be ≥ 1 and --step a distance ≥ 0");
    }
    let render = render_config(320, 240, args.fov_deg, args.seed)?;
    let noise = OdometryModel {
        distance_bias_fraction: args.noise_distance,
        rotation_bias_rad_per_rad: args.noise_rotation_deg_per_rad.to_radians(),
        distance_sigma_fraction: args.noise_distance,
        rotation_sigma_rad_per_rad: args.noise_rotation_deg_per_rad.to_radians(),
        heading_sigma_rad_per_m: 0.0,
    };
    let config = CameraRunConfig {
        pan_rad: args.pan_deg.to_radians(),
        render,
        noise,
        seed: args.seed,
        ..CameraRunConfig::default()
    };
    let mut mapper_config = MapperConfig {
        intrinsics: render.intrinsics,
        correct_pose: !args.no_correction,
        ..MapperConfig::default()
    };
    mapper_config.accumulator.range_m = config.robot.range_m;
    let mut mapper = Mapper::new(mapper_config);
    let wanted = snapshot_frames(args.frames, args.snapshots);
    let mut sequence_csv = String::from("frame,file,x_m,y_m,heading_deg\n");
    let mut truth_csv = String::from("frame,x_m,y_m,heading_deg\n");
    let mut write_error: Option<anyhow::Error> = None;
    let log = run(
        scene,
        start,
        &straight_traverse(args.frames, args.step),
        &config,
        &mut mapper,
        |f, m| {
            let i = f.output.frame;
            path.push(f.output.camera_in_world);
            if wanted.contains(&i) {
                snapshots.push(Snapshot {
                    frame: i,
                    accumulator: m.accumulator().clone(),
                    features: f.output.features.clone(),
                    path: path.clone(),
                });
            }
            if let Some(dir) = &args.write_sequence {
                let name = format!("frame_{i:03}.png");
                let image = render_frame(scene, &f.true_camera_in_world, &render, i as u64);
                if let Err(e) = save_frame(&dir.join(&name), &image) {
                    write_error.get_or_insert(e);
                }
                let o = f.odometry_camera_in_world;
                let t = f.true_camera_in_world;
                let _ = writeln!(
                    sequence_csv,
                    "{i},{name},{:.6},{:.6},{:.6}",
                    o.position.x,
                    o.position.y,
                    o.heading_rad.to_degrees()
                );
                let _ = writeln!(
                    truth_csv,
                    "{i},{:.6},{:.6},{:.6}",
                    t.position.x,
                    t.position.y,
                    t.heading_rad.to_degrees()
                );
            }
        },
    );
    if let Some(e) = write_error {
        return Err(e);
    }
    if let Some(dir) = &args.write_sequence {
        vantage::output::write_atomic(&dir.join("odometry.csv"), sequence_csv.as_bytes())?;
        vantage::output::write_atomic(&dir.join("truth.csv"), truth_csv.as_bytes())?;
        outln!("sequence: {}", dir.display());
    }
    for f in log {
        truths.push(Some(f.true_camera_in_world));
        outputs.push(f.output);
    }

    Ok(Mapped {
        source,
        outputs,
        truths,
        snapshots,
        mapper,
    })
}
