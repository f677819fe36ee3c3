//! `vantage calibrate`: `Ku·f` and `U0` from chart observations (thesis §2.4.1, eq 2.7).
//!
//! Input format (CSV, one chart match per line, `#` comments and one header line allowed):
//!
//! ```text
//! camera_x_m,camera_y_m,camera_heading_deg,world_x_m,world_y_m,pixel_x
//! 0.0,0.0,0.0,1.5,0.31,101.7
//! ```
//!
//! the camera pose the image was taken from (chart frame, metres and degrees anticlockwise from
//! +x), the chart feature's known position, and the pixel column where its vertical edge was
//! detected (pixel centres at integers). Several camera poses may be mixed.

use anyhow::{Context, Result, bail};
use clap::Args;
use rand::SeedableRng;
use std::fmt::Write as _;
use std::path::PathBuf;
use vantage::explorer::vision::CameraIntrinsics;
use vantage::explorer::vision::calibration::{
    CalibrationConfig, ChartMatch, calibrate as run_calibration, synthetic_chart,
};
use vantage::geometry::{Pose, Vec2};

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Chart observations to calibrate from (CSV, see `vantage calibrate --help` and the docs).
    #[arg(long, required_unless_present = "synthesize")]
    chart: Option<PathBuf>,
    /// Instead of calibrating, write a synthetic chart observation file here.
    #[arg(long)]
    synthesize: Option<PathBuf>,
    /// Image width, pixels.
    #[arg(long, default_value_t = 320)]
    width: usize,
    /// Write the result as JSON here.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Synthetic: true Ku·f, pixels (default: 60° field of view).
    #[arg(long)]
    ku_f: Option<f64>,
    /// Synthetic: true U0, pixels (default: the image centre).
    #[arg(long)]
    u0: Option<f64>,
    /// Synthetic: number of matches.
    #[arg(long, default_value_t = 60)]
    count: usize,
    /// Synthetic: σ of the pixel noise.
    #[arg(long, default_value_t = 0.5)]
    noise_px: f64,
    /// Synthetic: fraction of wrong matches.
    #[arg(long, default_value_t = 0.2)]
    outliers: f64,
    /// Synthetic: seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

fn parse_chart(text: &str) -> Result<Vec<ChartMatch>> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("camera_x") {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|p| p.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .with_context(|| format!("chart line {}: not six numbers: {line:?}", n + 1))?;
        if v.len() != 6 || v.iter().any(|x| !x.is_finite()) {
            bail!(
                "chart line {}: expected six finite numbers, got {line:?}",
                n + 1
            );
        }
        out.push(ChartMatch {
            camera_in_world: Pose::new(v[0], v[1], v[2].to_radians()),
            point_in_world: Vec2::new(v[3], v[4]),
            pixel_x: v[5],
        });
    }
    Ok(out)
}

fn chart_csv(matches: &[ChartMatch]) -> String {
    let mut s =
        String::from("camera_x_m,camera_y_m,camera_heading_deg,world_x_m,world_y_m,pixel_x\n");
    for m in matches {
        let _ = writeln!(
            s,
            "{:.6},{:.6},{:.6},{:.6},{:.6},{:.4}",
            m.camera_in_world.position.x,
            m.camera_in_world.position.y,
            m.camera_in_world.heading_rad.to_degrees(),
            m.point_in_world.x,
            m.point_in_world.y,
            m.pixel_x
        );
    }
    s
}

pub fn calibrate(args: CalibrateArgs) -> Result<()> {
    if let Some(path) = &args.synthesize {
        let default = CameraIntrinsics::from_fov(args.width, 60f64.to_radians());
        let truth = CameraIntrinsics {
            ku_f_px: args.ku_f.unwrap_or(default.ku_f_px),
            u0_px: args.u0.unwrap_or(default.u0_px),
            width_px: args.width,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(args.seed);
        let matches = synthetic_chart(&truth, args.count, args.noise_px, args.outliers, &mut rng);
        vantage::output::write_atomic(path, chart_csv(&matches).as_bytes())?;
        outln!(
            "{}: {} matches, true Ku·f {:.3} px, U0 {:.3} px",
            path.display(),
            matches.len(),
            truth.ku_f_px,
            truth.u0_px
        );
        return Ok(());
    }
    let Some(chart) = &args.chart else {
        bail!("give --chart FILE (or --synthesize FILE)");
    };
    let text = std::fs::read_to_string(chart)
        .with_context(|| format!("cannot read {}", chart.display()))?;
    let matches = parse_chart(&text).with_context(|| chart.display().to_string())?;
    let config = CalibrationConfig {
        width_px: args.width,
        ..CalibrationConfig::default()
    };
    let cal = run_calibration(&matches, &config).with_context(|| chart.display().to_string())?;
    outln!(
        "Ku·f = {:.3} px, U0 = {:.3} px ({} of {} matches inliers, RMS residual {:.3} px)",
        cal.ku_f_px,
        cal.u0_px,
        cal.inliers,
        matches.len(),
        cal.rms_residual_px
    );
    if let Some(out) = &args.out {
        vantage::output::write_json(out, &cal.intrinsics(args.width))?;
        outln!("{}", out.display());
    }
    Ok(())
}
