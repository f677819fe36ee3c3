//! How well the floor-boundary detector sees the walls of the thesis scenes: frames rendered
//! from random collision-free poses in `basic`, `hidden-room` and `complex`, one in twenty an
//! outlier (a noise burst, or the light level jumping down or up), every frame through the
//! detector, every ray scored against the true distance to the wall along it.
//!
//! Run with `cargo run --release --example floor_accuracy -- [FRAMES_PER_SCENE] [SEED]`
//! (defaults 400 and 1). Prints, for walls within 4 m, the median and 90th-percentile relative
//! range error; the share of outlier frames rejected and of good frames rejected (by reason);
//! and the share of rays classed wrongly (near, wall, open), with sub-pixel refinement on and
//! off. Then a table of steady, milder conditions (more noise, the light lower or higher in
//! every frame): the share of frames rejected and the accuracy of the rest.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use vantage::explorer::observation::GroundPlane;
use vantage::explorer::robot::RobotConfig;
use vantage::explorer::vision::floor_boundary::detect_column_boundaries;
use vantage::explorer::vision::{FloorBoundaryConfig, FloorRejection};
use vantage::scene::builtin;
use vantage::sim::floor_truth::{
    BoundaryScore, TrueReach, free_poses, ray_truth, score_boundaries,
};
use vantage::sim::render::{RenderConfig, render_floor_rows};
use vantage::stats::quantile;

/// One in this many frames is an outlier.
const OUTLIER_EVERY: usize = 20;

/// The render settings of frame `i`: the defaults, or for an outlier frame a noise burst
/// (σ 15–40 grey levels), a dark jump (exposure ×0.15–0.3) or a bright one (×2.5–4).
pub fn frame_render(i: usize, seed: u64, rng: &mut ChaCha8Rng) -> (RenderConfig, bool) {
    let good = RenderConfig {
        seed,
        ..RenderConfig::default()
    };
    if i % OUTLIER_EVERY != OUTLIER_EVERY - 1 {
        return (good, false);
    }
    let outlier = match (i / OUTLIER_EVERY) % 3 {
        0 => RenderConfig {
            noise_sigma: rng.random_range(15.0..40.0),
            ..good
        },
        1 => RenderConfig {
            exposure: rng.random_range(0.15..0.3),
            ..good
        },
        _ => RenderConfig {
            exposure: rng.random_range(2.5..4.0),
            ..good
        },
    };
    (outlier, true)
}

/// The short name of a rejection's reason.
fn reason(e: &FloorRejection) -> &'static str {
    match e {
        FloorRejection::Overexposed { .. } => "over-exposed",
        FloorRejection::TooLittleFloor { .. } => "too little floor",
        FloorRejection::TooDark { .. } => "too dark",
        FloorRejection::Noisy { .. } => "noisy",
        FloorRejection::FloorModelTooWide { .. } => "model too wide",
        _ => "inputs do not fit",
    }
}

/// What the detector made of a set of frames.
#[derive(Default)]
pub struct Tally {
    /// The rays of the frames it accepted, against the truth.
    pub score: BoundaryScore,
    /// Good (not outlier) frames.
    pub good: usize,
    /// Outlier frames.
    pub outliers: usize,
    /// Outlier frames rejected.
    pub outliers_rejected: usize,
    /// Good frames rejected, by reason.
    pub good_rejected: BTreeMap<&'static str, usize>,
    /// Good frames rejected for too little floor whose every ray truly ends nearer than the
    /// bottom row (nothing but wall in the bottom band).
    pub good_rejected_blind: usize,
}

/// How a frame is rendered: the settings and whether it is an outlier.
pub type FrameRender<'a> = &'a dyn Fn(usize, &mut ChaCha8Rng) -> (RenderConfig, bool);

/// Renders `frames` frames from free poses of each thesis scene and tallies every detector
/// configuration of `configs` on them.
pub fn measure(
    frames: usize,
    seed: u64,
    render_of: FrameRender,
    configs: &[FloorBoundaryConfig],
) -> Vec<Tally> {
    let plane = GroundPlane::default();
    let radius = RobotConfig::default().radius_m;
    let mut tallies: Vec<Tally> = configs.iter().map(|_| Tally::default()).collect();
    for (s, name) in ["basic", "hidden-room", "complex"].iter().enumerate() {
        let Some(scene) = builtin::by_name(name) else {
            eprintln!("no built-in scene {name}");
            std::process::exit(1);
        };
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ ((s as u64 + 1) << 32));
        let poses = free_poses(&scene, frames, radius, seed.wrapping_add(s as u64));
        for (i, pose) in poses.iter().enumerate() {
            let (render, outlier) = render_of(i, &mut rng);
            let k = render.intrinsics;
            let image = render_floor_rows(&scene, pose, &render, i as u64);
            for (config, t) in configs.iter().zip(tallies.iter_mut()) {
                let found = detect_column_boundaries(&image, &k, &plane, config);
                if outlier {
                    t.outliers += 1;
                    t.outliers_rejected += usize::from(found.is_err());
                    continue;
                }
                t.good += 1;
                match found {
                    Ok(found) => t
                        .score
                        .merge(score_boundaries(&scene, &k, &plane, pose, &found, 4.0)),
                    Err(e) => {
                        *t.good_rejected.entry(reason(&e)).or_default() += 1;
                        let blind = (0..k.width_px).all(|c| {
                            ray_truth(&scene, &k, &plane, pose, c).class == TrueReach::Near
                        });
                        t.good_rejected_blind += usize::from(
                            blind && matches!(e, FloorRejection::TooLittleFloor { .. }),
                        );
                    }
                }
            }
        }
    }
    tallies
}

fn pct(x: Option<f64>) -> String {
    x.map_or("–".to_string(), |v| format!("{:.2} %", 100.0 * v))
}

fn share(a: usize, b: usize) -> f64 {
    100.0 * a as f64 / b.max(1) as f64
}

fn report(label: &str, t: &Tally) {
    let e = &t.score.relative_errors;
    println!("\n{label}:");
    println!(
        "  walls within 4 m: {} rays, relative range error median {}, 90th percentile {}, max {}",
        e.len(),
        pct(quantile(e, 0.5)),
        pct(quantile(e, 0.9)),
        pct(quantile(e, 1.0))
    );
    println!(
        "  outlier frames rejected: {} of {} ({:.1} %)",
        t.outliers_rejected,
        t.outliers,
        share(t.outliers_rejected, t.outliers)
    );
    let rejected: usize = t.good_rejected.values().sum();
    println!(
        "  good frames rejected: {rejected} of {} ({:.1} %; {} of them see no floor at all){}",
        t.good,
        share(rejected, t.good),
        t.good_rejected_blind,
        t.good_rejected
            .iter()
            .map(|(r, n)| format!(", {r}: {n}"))
            .collect::<String>()
    );
    let [mn, mw, mo] = t.score.misclassified;
    let [bn, bw, bo] = t.score.by_class;
    println!(
        "  rays misclassified: {:.2} % of {} (true near {mn} of {bn}, true wall {mw} of {bw}, true open {mo} of {bo}); {} rays straddling a wall end not scored",
        share(mn + mw + mo, t.score.classified),
        t.score.classified,
        t.score.wall_ends
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let frames: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(400);
    let seed: u64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let default = FloorBoundaryConfig::default();
    let configs = [
        default,
        FloorBoundaryConfig {
            subpixel: false,
            ..default
        },
    ];
    println!(
        "floor boundary over basic, hidden-room, complex: {frames} frames each, seed {seed}, 1 in {OUTLIER_EVERY} an outlier"
    );
    let with_outliers = |i: usize, rng: &mut ChaCha8Rng| frame_render(i, seed, rng);
    let tallies = measure(frames, seed, &with_outliers, &configs);
    report("sub-pixel on", &tallies[0]);
    report("sub-pixel off", &tallies[1]);
    // Every frame under one steady condition, milder than the outliers: is the frame still
    // read right, or rejected?
    println!(
        "\nsteady conditions, {} frames each scene, no outliers:",
        frames / 4
    );
    println!(
        "| condition | frames rejected | median error | p90 error | rays misclassified (near, wall, open) |"
    );
    println!("|---|---|---|---|---|");
    let conditions = [
        ("noise σ 4", 4.0, 1.0),
        ("noise σ 6", 6.0, 1.0),
        ("noise σ 8", 8.0, 1.0),
        ("exposure ×0.5", 2.0, 0.5),
        ("exposure ×0.7", 2.0, 0.7),
        ("exposure ×1.5", 2.0, 1.5),
        ("exposure ×1.9", 2.0, 1.9),
    ];
    for (label, noise_sigma, exposure) in conditions {
        let steady = move |_: usize, _: &mut ChaCha8Rng| {
            let render = RenderConfig {
                noise_sigma,
                exposure,
                seed,
                ..RenderConfig::default()
            };
            (render, false)
        };
        let t = &measure(frames / 4, seed, &steady, &[default])[0];
        let rejected: usize = t.good_rejected.values().sum();
        let e = &t.score.relative_errors;
        let reasons: Vec<String> = t
            .good_rejected
            .iter()
            .map(|(r, n)| format!("{r} {n}"))
            .collect();
        println!(
            "| {label} | {:.1} % ({}) | {} | {} | {:.2} % {:?} |",
            share(rejected, t.good),
            reasons.join(", "),
            pct(quantile(e, 0.5)),
            pct(quantile(e, 0.9)),
            share(t.score.misclassified.iter().sum(), t.score.classified),
            t.score.misclassified
        );
    }
}
