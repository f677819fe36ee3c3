//! Mapping recorded data (`--frames-dir DIR`): the PNG frames in the order `odometry.csv` lists
//! them, each one's central rows read as scan lines (§2.3), with the camera intrinsics of
//! `--camera FILE.json` or of `--fov-deg`. The format is described in the parent module.

use super::{MapbuildArgs, Mapped, Snapshot, snapshot_frames};
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use vantage::explorer::robot::RobotConfig;
use vantage::explorer::vision::{CameraIntrinsics, FrameOutput, Mapper, MapperConfig, ScanLines};
use vantage::geometry::Pose;

/// Maps the frames of the recorded-data directory `dir`.
pub(super) fn map_recorded(args: &MapbuildArgs, dir: &Path) -> Result<Mapped> {
    let mut outputs: Vec<FrameOutput> = Vec::new();
    let mut truths: Vec<Option<Pose>> = Vec::new();
    let mut snapshots: Vec<Snapshot> = Vec::new();
    let mut path: Vec<Pose> = Vec::new();
    let source = format!("recorded frames in {}", dir.display());
    let rows = read_odometry(dir)?;
    let first = load_scan_lines(&rows[0].0)?;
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
    for (i, (file, odo)) in rows.iter().enumerate() {
        let lines = if i == 0 {
            first.clone()
        } else {
            load_scan_lines(file)?
        };
        if lines.width_px() != intrinsics.width_px {
            bail!("{}: width differs from the first frame", file.display());
        }
        let out = mapper.process_frame(&lines, *odo);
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

/// The rows of `dir/odometry.csv`: each frame's image file and reported camera pose.
fn read_odometry(dir: &Path) -> Result<Vec<(PathBuf, Pose)>> {
    let path = dir.join("odometry.csv");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("frame") {
            continue;
        }
        let parts: Vec<&str> = line.split(',').map(str::trim).collect();
        if parts.len() != 5 {
            bail!(
                "{} line {}: expected frame,file,x_m,y_m,heading_deg",
                path.display(),
                n + 1
            );
        }
        let num = |s: &str| -> Result<f64> {
            let v: f64 = s.parse().with_context(|| {
                format!("{} line {}: {s:?} is not a number", path.display(), n + 1)
            })?;
            if !v.is_finite() {
                bail!("{} line {}: {s:?} is not finite", path.display(), n + 1);
            }
            Ok(v)
        };
        rows.push((
            dir.join(parts[1]),
            Pose::new(num(parts[2])?, num(parts[3])?, num(parts[4])?.to_radians()),
        ));
    }
    if rows.is_empty() {
        bail!("{}: no frames", path.display());
    }
    Ok(rows)
}

/// The scan lines of one frame: the central rows of the image at `path`.
fn load_scan_lines(path: &Path) -> Result<ScanLines> {
    let img = image::open(path)
        .with_context(|| format!("cannot read image {}", path.display()))?
        .to_rgb8();
    let (w, h) = (img.width() as usize, img.height() as usize);
    Ok(ScanLines::from_frame(w, h, img.as_raw(), h / 2)?)
}
