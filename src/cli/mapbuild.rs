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

use super::render::{parse_pose, render_config, save_frame};
use anyhow::{Context, Result, bail};
use clap::Args;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use vantage::explorer::localisation::OdometryModel;
use vantage::explorer::robot::RobotConfig;
use vantage::explorer::robot_io::{Reading, Sensor};
use vantage::explorer::vision::accumulator::Accumulator;
use vantage::explorer::vision::features::ellipse_area_m2;
use vantage::explorer::vision::{
    CameraIntrinsics, FrameOutput, MappedFeature, Mapper, MapperConfig,
};
use vantage::geometry::{Pose, Vec2};
use vantage::recorded::RecordedFrames;
use vantage::scene::{Scene, load};
use vantage::sim::camera_run::{
    CameraRunConfig, FeatureScore, pose_error, run, score_features, straight_traverse,
};
use vantage::sim::render::render_frame;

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

#[derive(Debug, Serialize)]
struct FrameSummary {
    frame: usize,
    camera_in_world: Pose,
    odometry_camera_in_world: Pose,
    true_camera_in_world: Option<Pose>,
    pose_corrected: bool,
    edges: usize,
    peaks: usize,
    features: usize,
    seen_feature_ids: Vec<u32>,
}

#[derive(Debug, Serialize)]
struct Summary {
    source: String,
    frames: Vec<FrameSummary>,
    features: Vec<MappedFeature>,
    score_cf_above_0: Option<FeatureScore>,
    score_cf_above_0_5: Option<FeatureScore>,
    final_position_error_m: Option<FinalErrors>,
    covariance_area_features: Vec<u32>,
}

#[derive(Debug, Serialize)]
struct FinalErrors {
    odometry_m: f64,
    corrected_m: f64,
    odometry_heading_deg: f64,
    corrected_heading_deg: f64,
}

/// What the run keeps for pictures.
struct Snapshot {
    frame: usize,
    accumulator: Accumulator,
    features: Vec<MappedFeature>,
    path: Vec<Pose>,
}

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

pub fn mapbuild(args: MapbuildArgs) -> Result<()> {
    let radius = RobotConfig::default().radius_m;
    let scene = match (&args.scene, &args.frames_dir) {
        (Some(s), _) => Some(load(s, radius)?),
        (None, None) => Some(load("basic", radius)?),
        (None, Some(_)) => None,
    };
    let mut outputs: Vec<FrameOutput> = Vec::new();
    let mut truths: Vec<Option<Pose>> = Vec::new();
    let mut snapshots: Vec<Snapshot> = Vec::new();
    let mut path: Vec<Pose> = Vec::new();
    let source;
    let final_mapper;

    if let Some(dir) = &args.frames_dir {
        source = format!("recorded frames in {}", dir.display());
        let mut recording = RecordedFrames::open(dir)?;
        let rows = recording.frames().to_vec();
        let Reading::Frame(first) = recording.read()? else {
            bail!("{}: recorded data gives frames only", dir.display());
        };
        let intrinsics = match &args.camera {
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .with_context(|| format!("cannot read {}", p.display()))?;
                let k: CameraIntrinsics = serde_json::from_str(&text)
                    .with_context(|| format!("{}: not camera intrinsics JSON", p.display()))?;
                k
            }
            None => CameraIntrinsics::from_fov(first.width_px(), args.fov_deg.to_radians()),
        };
        if !intrinsics.is_valid() || intrinsics.width_px != first.width_px() {
            bail!(
                "camera intrinsics do not fit the {} px wide images",
                first.width_px()
            );
        }
        let mut config = MapperConfig {
            intrinsics,
            correct_pose: !args.no_correction,
            ..MapperConfig::default()
        };
        config.accumulator.range_m = RobotConfig::default().range_m;
        let mut mapper = Mapper::new(config);
        let wanted = snapshot_frames(rows.len(), args.snapshots);
        for (i, frame) in rows.iter().enumerate() {
            let lines = match i {
                0 => first.clone(),
                _ => match recording.read()? {
                    Reading::Frame(lines) => lines,
                    Reading::Corners(_) => bail!("recorded data gives frames only"),
                },
            };
            if lines.width_px() != intrinsics.width_px {
                bail!(
                    "{}: width differs from the first frame",
                    frame.file.display()
                );
            }
            let out = mapper.process_frame(&lines, frame.odometry_camera_in_world);
            path.push(out.camera_in_world);
            if wanted.contains(&i) {
                snapshots.push(Snapshot {
                    frame: i,
                    accumulator: mapper.accumulator().clone(),
                    features: out.features.clone(),
                    path: path.clone(),
                });
            }
            outputs.push(out);
            truths.push(None);
        }
        final_mapper = mapper;
    } else {
        let scene = scene.as_ref().context("a scene is needed")?;
        source = format!("simulated straight traverse in scene {}", scene.name);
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
        final_mapper = mapper;
    }

    write_outputs(
        &args,
        &source,
        scene.as_ref(),
        &outputs,
        &truths,
        &snapshots,
        &final_mapper,
    )
}

fn write_outputs(
    args: &MapbuildArgs,
    source: &str,
    scene: Option<&Scene>,
    outputs: &[FrameOutput],
    truths: &[Option<Pose>],
    snapshots: &[Snapshot],
    mapper: &Mapper,
) -> Result<()> {
    let last = outputs.last().context("no frames were processed")?;
    let features = last.features.clone();
    // Bounds: the scene, or what was mapped and travelled.
    let bounds = match scene {
        Some(s) => s.bounds(),
        None => {
            let pts: Vec<Vec2> = features
                .iter()
                .map(|f| f.position)
                .chain(outputs.iter().map(|o| o.camera_in_world.position))
                .collect();
            let lo = pts
                .iter()
                .fold(Vec2::splat(f64::INFINITY), |a, p| a.min(*p));
            let hi = pts
                .iter()
                .fold(Vec2::splat(f64::NEG_INFINITY), |a, p| a.max(*p));
            (lo - Vec2::splat(0.5), hi + Vec2::splat(0.5))
        }
    };
    for s in snapshots {
        let out = args.out.join(format!("snapshot_{:03}.png", s.frame));
        vantage::plot::vision::draw_snapshot(
            &out,
            &format!(
                "frame {}: accumulator, features (2.5σ, darker = higher Cf)",
                s.frame
            ),
            bounds,
            scene,
            &s.accumulator,
            &s.features,
            &s.path,
        )?;
    }
    // Fig 2.10: the two most frequently seen features.
    let mut seen_count: BTreeMap<u32, usize> = BTreeMap::new();
    for o in outputs {
        for id in &o.seen_feature_ids {
            *seen_count.entry(*id).or_default() += 1;
        }
    }
    let mut ranked: Vec<(u32, usize)> = seen_count.into_iter().collect();
    ranked.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let chosen: Vec<u32> = ranked.iter().take(2).map(|(id, _)| *id).collect();
    let series: Vec<(u32, Vec<(usize, f64)>)> = chosen
        .iter()
        .map(|id| {
            let s = outputs
                .iter()
                .filter_map(|o| {
                    o.features
                        .iter()
                        .find(|f| f.id == *id)
                        .map(|f| (o.frame, ellipse_area_m2(&f.covariance, 2.5)))
                })
                .collect();
            (*id, s)
        })
        .collect();
    vantage::plot::vision::draw_covariance_areas(
        &args.out.join("covariance_areas.png"),
        "2.5σ covariance area of the two most-seen features",
        &series,
    )?;

    let final_errors = match truths.last().copied().flatten() {
        Some(truth) => {
            let (om, oh) = pose_error(&last.odometry_camera_in_world, &truth);
            let (cm, ch) = pose_error(&last.camera_in_world, &truth);
            Some(FinalErrors {
                odometry_m: om,
                corrected_m: cm,
                odometry_heading_deg: oh.to_degrees(),
                corrected_heading_deg: ch.to_degrees(),
            })
        }
        None => None,
    };
    let summary = Summary {
        source: source.to_string(),
        frames: outputs
            .iter()
            .zip(truths)
            .map(|(o, t)| FrameSummary {
                frame: o.frame,
                camera_in_world: o.camera_in_world,
                odometry_camera_in_world: o.odometry_camera_in_world,
                true_camera_in_world: *t,
                pose_corrected: o.pose_estimate.is_some(),
                edges: o.edges.len(),
                peaks: o.peaks,
                features: o.features.len(),
                seen_feature_ids: o.seen_feature_ids.clone(),
            })
            .collect(),
        score_cf_above_0: scene.map(|s| score_features(s, &features, 0.0)),
        score_cf_above_0_5: scene.map(|s| score_features(s, &features, 0.5)),
        final_position_error_m: final_errors,
        covariance_area_features: chosen,
        features,
    };
    vantage::output::write_json(&args.out.join("summary.json"), &summary)?;
    let mapped = summary.features.iter().filter(|f| f.cf > 0.0).count();
    outln!(
        "{source}: {} frames, {mapped} features with Cf > 0, {} accumulator cells",
        outputs.len(),
        mapper.accumulator().len()
    );
    if let Some(s) = &summary.score_cf_above_0 {
        outln!(
            "error against true corners: RMS {:.3} m, max {:.3} m over {} features",
            s.rms_error_m,
            s.max_error_m,
            s.features
        );
    }
    if let Some(e) = &summary.final_position_error_m {
        outln!(
            "final camera position error: odometry {:.3} m, used for mapping {:.3} m",
            e.odometry_m,
            e.corrected_m
        );
    }
    outln!("{}", args.out.display());
    Ok(())
}
