//! Mapping recorded data (`--frames-dir DIR`): the frames in the order `odometry.csv` lists
//! them, read through the explorer's `Sensor` trait ([`vantage::recorded`], which holds the
//! format), with the camera intrinsics of `--camera FILE.json` or of `--fov-deg`.

use super::{MapbuildArgs, Mapped, Snapshot, snapshot_frames};
use anyhow::{Context, Result, bail};
use std::path::Path;
use vantage::explorer::robot::RobotConfig;
use vantage::explorer::robot_io::{Reading, Sensor};
use vantage::explorer::vision::{CameraIntrinsics, FrameOutput, Mapper, MapperConfig};
use vantage::geometry::Pose;
use vantage::recorded::RecordedFrames;

/// Maps the frames of the recorded-data directory `dir`.
pub(super) fn map_recorded(args: &MapbuildArgs, dir: &Path) -> Result<Mapped> {
    let mut outputs: Vec<FrameOutput> = Vec::new();
    let mut truths: Vec<Option<Pose>> = Vec::new();
    let mut snapshots: Vec<Snapshot> = Vec::new();
    let mut path: Vec<Pose> = Vec::new();
    let source = format!("recorded frames in {}", dir.display());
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
                Reading::Frame(lines) | Reading::FrameAndFloor(lines, _) => lines,
                Reading::Corners(_) | Reading::CornersAndFloor(..) => {
                    bail!("recorded data gives frames only")
                }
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

    Ok(Mapped {
        source,
        outputs,
        truths,
        snapshots,
        mapper,
    })
}
