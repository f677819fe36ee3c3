//! `vantage render`: the picture the robot's camera takes in a scene.

use anyhow::{Context, Result, bail};
use clap::Args;
use std::path::{Path, PathBuf};
use vantage::geometry::Pose;
use vantage::scene::load;
use vantage::sim::render::{RenderConfig, RgbFrame, render_frame};

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Built-in scene name (see `vantage scenes`) or path to a scene file.
    #[arg(long)]
    scene: String,
    /// Camera pose in the world: X,Y,HEADING (metres, degrees anticlockwise from +x).
    #[arg(long, allow_hyphen_values = true)]
    pose: String,
    /// Output PNG.
    #[arg(long, default_value = "view.png")]
    out: PathBuf,
    /// Seed of the pixel noise and lighting.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Frame number (selects the noise and light level of that frame).
    #[arg(long, default_value_t = 0)]
    frame: u64,
    /// Image width, pixels.
    #[arg(long, default_value_t = 320)]
    width: usize,
    /// Image height, pixels.
    #[arg(long, default_value_t = 240)]
    height: usize,
    /// Horizontal field of view, degrees.
    #[arg(long, default_value_t = 60.0)]
    fov_deg: f64,
    /// Mark the five central scan lines and the detected vertical edges (thesis Fig 2.2).
    #[arg(long)]
    mark_edges: bool,
    /// Mark the detected floor boundary: a tick per ray at the boundary row, green for a
    /// wall, blue for open floor, red for a wall nearer than the image shows.
    #[arg(long)]
    mark_floor: bool,
}

/// Parses `X,Y,HEADING_DEG` into a pose (heading in radians).
pub fn parse_pose(text: &str) -> Result<Pose> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        bail!("pose must be X,Y,HEADING (metres, degrees), got {text:?}");
    }
    let mut v = [0.0; 3];
    for (slot, p) in v.iter_mut().zip(&parts) {
        *slot = p
            .parse::<f64>()
            .with_context(|| format!("pose {text:?}: {p:?} is not a number"))?;
        if !slot.is_finite() {
            bail!("pose {text:?}: {p:?} is not finite");
        }
    }
    Ok(Pose::new(v[0], v[1], v[2].to_radians()))
}

/// A render configuration from the command-line camera options.
pub fn render_config(width: usize, height: usize, fov_deg: f64, seed: u64) -> Result<RenderConfig> {
    if !(width >= 24 && height >= 5 && fov_deg > 1.0 && fov_deg < 179.0) {
        bail!("camera: need width ≥ 24 px, height ≥ 5 px and 1° < fov < 179°");
    }
    Ok(RenderConfig {
        intrinsics: vantage::explorer::vision::CameraIntrinsics::from_fov(
            width,
            fov_deg.to_radians(),
        ),
        height_px: height,
        seed,
        ..RenderConfig::default()
    })
}

/// Writes an RGB frame as PNG.
pub fn save_frame(path: &Path, frame: &RgbFrame) -> Result<()> {
    vantage::plot::canvas::save_png(
        path,
        frame.rgb.clone(),
        frame.width_px as u32,
        frame.height_px as u32,
    )
}

pub fn render(args: RenderArgs) -> Result<()> {
    let radius = vantage::explorer::robot::RobotConfig::default().radius_m;
    let scene = load(&args.scene, radius)?;
    let pose = parse_pose(&args.pose)?;
    let config = render_config(args.width, args.height, args.fov_deg, args.seed)?;
    let mut frame = render_frame(&scene, &pose, &config, args.frame);
    if args.mark_edges {
        use vantage::explorer::vision::edges::{EdgeConfig, detect_vertical_edges};
        let lines = vantage::explorer::vision::ScanLines::from_frame(
            frame.width_px,
            frame.height_px,
            &frame.rgb,
            frame.height_px / 2,
        )?;
        let edges = detect_vertical_edges(&lines, &EdgeConfig::default());
        let w = frame.width_px;
        let centre = frame.height_px / 2;
        let mut set = |x: usize, y: usize, c: [u8; 3]| {
            if x < w && y < frame.height_px {
                let i = (y * w + x) * 3;
                frame.rgb[i..i + 3].copy_from_slice(&c);
            }
        };
        for x in 0..w {
            set(x, centre.saturating_sub(3), [255, 255, 0]);
            set(x, centre + 3, [255, 255, 0]);
        }
        for e in &edges {
            let x = e.pixel_x.round().max(0.0) as usize;
            for y in centre.saturating_sub(12)..centre + 12 {
                set(x, y, [255, 0, 0]);
            }
        }
        outln!("{} vertical edges", edges.len());
    }
    if args.mark_floor {
        mark_floor(&mut frame, &config)?;
    }
    save_frame(&args.out, &frame)?;
    outln!("{}", args.out.display());
    Ok(())
}

/// Detects the floor boundary on `frame` and draws it (see [`RenderArgs::mark_floor`]); a
/// frame the detector rejects is left unmarked and the reason printed.
fn mark_floor(frame: &mut RgbFrame, config: &RenderConfig) -> Result<()> {
    use vantage::explorer::observation::{FloorReach, GroundPlane};
    use vantage::explorer::vision::floor_boundary::detect_column_boundaries;
    use vantage::explorer::vision::{FloorBoundaryConfig, FloorImage};
    let (w, h) = (frame.width_px, frame.height_px);
    let image = FloorImage::from_frame(w, h, &frame.rgb)?;
    let v0 = (h as f64 - 1.0) / 2.0;
    let plane = GroundPlane {
        focal_px: config.intrinsics.ku_f_px,
        camera_height_m: config.camera_height_m,
        rows_below_horizon: v0,
        ..GroundPlane::default()
    };
    let found = match detect_column_boundaries(
        &image,
        &config.intrinsics,
        &plane,
        &FloorBoundaryConfig::default(),
    ) {
        Ok(found) => found,
        Err(e) => {
            outln!("floor boundary rejected: {e}");
            return Ok(());
        }
    };
    let mut counts = [0usize; 3];
    for b in &found {
        let (k, colour) = match b.ray.reach {
            FloorReach::Wall { .. } => (0, [0, 255, 0]),
            FloorReach::Open { .. } => (1, [0, 128, 255]),
            FloorReach::Near { .. } => (2, [255, 0, 0]),
        };
        counts[k] += 1;
        // The boundary is the edge between two rows: tick both (the horizon row when the
        // floor reaches it).
        let y = v0 + b.rows_below_horizon.unwrap_or(0.5);
        for row in [y - 0.5, y + 0.5] {
            let row = row.round().clamp(0.0, h as f64 - 1.0) as usize;
            for x in b.column.saturating_sub(1)..(b.column + 2).min(w) {
                let i = (row * w + x) * 3;
                frame.rgb[i..i + 3].copy_from_slice(&colour);
            }
        }
    }
    outln!(
        "floor boundary: {} rays, {} wall, {} open, {} near",
        found.len(),
        counts[0],
        counts[1],
        counts[2]
    );
    Ok(())
}
