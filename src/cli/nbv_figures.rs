//! `vantage nbv-figures`: reproduces Fig 3.7, Fig 3.22 and Fig 3.23 of the thesis and the Monte
//! Carlo check of σθ, as PNGs and a markdown table (the pictures of docs/nbv.md).

use anyhow::Result;
use clap::Args;
use std::fmt::Write as _;
use std::path::PathBuf;
use vantage::explorer::nbv::error_analysis::{
    self, FIG_3_21_OPENING, in_regular_region, opening_sigma_theta_as_printed,
};
use vantage::explorer::nbv::opening::OpeningGeometry;
use vantage::explorer::nbv::{
    CornerErrors, PoseErrors, monte_carlo_sigma_theta, opening_sigma_theta, opening_viewpoint,
};
use vantage::geometry::Vec2;
use vantage::plot::nbv::{Curve, Field, draw_curves, draw_field};
use vantage::stats::{quantile, quantile_of_sorted, sorted_finite};

#[derive(Debug, Args)]
pub struct NbvFiguresArgs {
    /// Output directory.
    #[arg(long, default_value = "docs/figures")]
    out: PathBuf,
    /// Monte Carlo samples per test position.
    #[arg(long, default_value_t = 20_000)]
    samples: usize,
    /// Grid step of the Monte Carlo comparison, metres.
    #[arg(long, default_value_t = 0.5)]
    mc_step: f64,
    /// Grid step of the θ and σθ maps, metres.
    #[arg(long, default_value_t = 0.1)]
    map_step: f64,
    /// Move distance r for the test area, metres (the thesis does not print it).
    #[arg(long = "r", default_value_t = 2.0)]
    r_m: f64,
}

/// The test area of Fig 3.21 (our reading: the thesis prints only the corners).
const AREA_LO: Vec2 = Vec2::new(-8.0, 1.0);
const AREA_HI: Vec2 = Vec2::new(12.0, 12.0);

const POSE: PoseErrors = error_analysis::THESIS_POSE_ERRORS;
const NO_CORNER: [CornerErrors; 2] = error_analysis::NO_CORNER_ERRORS;
const C2_30MM: [CornerErrors; 2] = error_analysis::THESIS_C2_ERRORS;

fn grid(step: f64) -> (usize, usize) {
    let nx = ((AREA_HI.x - AREA_LO.x) / step).round() as usize + 1;
    let ny = ((AREA_HI.y - AREA_LO.y) / step).round() as usize + 1;
    (nx, ny)
}

fn field(step: f64, f: impl Fn(Vec2) -> Option<f64>) -> Field {
    let (nx, ny) = grid(step);
    Field {
        x0: AREA_LO.x,
        y0: AREA_LO.y,
        step,
        values: (0..ny)
            .map(|iy| {
                (0..nx)
                    .map(|ix| f(AREA_LO + Vec2::new(ix as f64, iy as f64) * step))
                    .collect()
            })
            .collect(),
    }
}

fn defined(robot: Vec2, r_m: f64) -> bool {
    (FIG_3_21_OPENING.a - robot).length() > r_m && (FIG_3_21_OPENING.b - robot).length() > r_m
}

/// One Monte Carlo comparison point.
struct Comparison {
    robot: Vec2,
    linear: f64,
    printed: f64,
    monte_carlo: f64,
}

impl Comparison {
    fn rel(&self) -> f64 {
        self.linear / self.monte_carlo - 1.0
    }
    fn rel_printed(&self) -> f64 {
        self.printed / self.monte_carlo - 1.0
    }
    fn margin(&self, r_m: f64) -> f64 {
        let r1 = (FIG_3_21_OPENING.a - self.robot).length();
        let r2 = (FIG_3_21_OPENING.b - self.robot).length();
        r1.min(r2) - r_m
    }
    fn range_difference(&self) -> f64 {
        ((FIG_3_21_OPENING.a - self.robot).length() - (FIG_3_21_OPENING.b - self.robot).length())
            .abs()
    }
}

fn summary_row(name: &str, rows: &[&Comparison], printed: bool) -> String {
    if rows.is_empty() {
        return format!("| {name} | 0 | – | – | – |\n");
    }
    let abs: Vec<f64> = rows
        .iter()
        .map(|c| if printed { c.rel_printed() } else { c.rel() }.abs())
        .collect();
    let within = abs.iter().filter(|&&a| a <= 0.10).count();
    let abs = sorted_finite(&abs);
    let median = quantile_of_sorted(&abs, 0.5).unwrap_or(0.0);
    let max = abs.last().copied().unwrap_or(0.0);
    format!(
        "| {name} | {} | {:.2} % | {:.2} % | {} of {} |\n",
        rows.len(),
        100.0 * median,
        100.0 * max,
        within,
        rows.len()
    )
}

fn compare(step: f64, r_m: f64, corners: &[CornerErrors; 2], samples: usize) -> Vec<Comparison> {
    let (nx, ny) = grid(step);
    let mut out = Vec::new();
    for iy in 0..ny {
        for ix in 0..nx {
            let robot = AREA_LO + Vec2::new(ix as f64, iy as f64) * step;
            if !defined(robot, r_m) {
                continue;
            }
            let o = &FIG_3_21_OPENING;
            let (Some(linear), Some(printed), Some(mc)) = (
                opening_sigma_theta(robot, o, r_m, &POSE, corners),
                opening_sigma_theta_as_printed(robot, o, r_m, &POSE, corners),
                // A seed per position, so the sampling noise is independent between positions.
                monte_carlo_sigma_theta(
                    robot,
                    o,
                    r_m,
                    &POSE,
                    corners,
                    samples,
                    2005 + (iy * nx + ix) as u64,
                ),
            ) else {
                continue;
            };
            if mc.sigma_rad > 0.0 {
                out.push(Comparison {
                    robot,
                    linear,
                    printed,
                    monte_carlo: mc.sigma_rad,
                });
            }
        }
    }
    out
}

fn table(title: &str, rows: &[Comparison], r_m: f64) -> String {
    let mut s = format!(
        "### {title}\n\n| region | positions | median \\|lin/MC − 1\\| | max \\|lin/MC − 1\\| | within 10 % |\n|---|---|---|---|---|\n"
    );
    let regular: Vec<&Comparison> = rows
        .iter()
        .filter(|c| in_regular_region(c.robot, &FIG_3_21_OPENING, r_m))
        .collect();
    let near_corner: Vec<&Comparison> = rows.iter().filter(|c| c.margin(r_m) <= 0.5).collect();
    let near_equal: Vec<&Comparison> = rows
        .iter()
        .filter(|c| c.margin(r_m) > 0.5 && c.range_difference() <= 0.5)
        .collect();
    s += &summary_row(
        "regular: R1, R2 > r + 0.5 m and \\|R1 − R2\\| > 0.5 m",
        &regular,
        false,
    );
    s += &summary_row(
        "near a corner: min(R1, R2) − r ≤ 0.5 m",
        &near_corner,
        false,
    );
    s += &summary_row(
        "near R1 = R2: \\|R1 − R2\\| ≤ 0.5 m (away from corners)",
        &near_equal,
        false,
    );
    for (lo, hi) in [
        (0.0, 0.1),
        (0.1, 0.25),
        (0.25, 0.5),
        (0.5, 1.0),
        (1.0, 2.0),
        (2.0, f64::INFINITY),
    ] {
        let band: Vec<&Comparison> = rows
            .iter()
            .filter(|c| c.margin(r_m) > lo && c.margin(r_m) <= hi)
            .collect();
        s += &summary_row(&format!("min(R1, R2) − r in ({lo}, {hi}] m"), &band, false);
    }
    s += &summary_row("regular, Py term as printed in eq 3.38", &regular, true);
    s += "\n";
    s
}

pub fn nbv_figures(args: NbvFiguresArgs) -> Result<()> {
    let out = &args.out;
    let r = args.r_m;
    let mut report =
        String::from("<!-- written by `vantage nbv-figures`; do not edit by hand -->\n\n");

    // Fig 3.7: J2 over θ for increasing r.
    let g = OpeningGeometry::from_bearings(80f64.to_radians(), 50f64.to_radians(), 10.0, 15.0);
    let mut curves = Vec::new();
    let mut gains = Vec::new();
    let _ = writeln!(
        report,
        "## Fig 3.7: optimum for γ1 = 80°, γ2 = 50°, R1 = 10 m, R2 = 15 m\n"
    );
    report += "| r (m) | θ* (deg) | rule | gain ψ1 − ψ2 (deg) | J2 = tan(ψ1 − ψ2) |\n|---|---|---|---|---|\n";
    for rr in [1.0, 3.0, 5.0, 7.0, 9.0, 9.9] {
        let points: Vec<(f64, f64)> = (0..=3600)
            .map(|k| {
                let deg = -180.0 + 0.1 * k as f64;
                (deg, g.utility_as_printed(deg.to_radians(), rr))
            })
            .collect();
        let mut marks = Vec::new();
        let mut gain_marks = Vec::new();
        if let Some((theta, method)) = g.optimum(rr) {
            let deg = vantage::geometry::wrap_angle(theta).to_degrees();
            let gain = g.gain_rad(theta, rr);
            marks.push((deg, gain.tan()));
            gain_marks.push((deg, gain.to_degrees()));
            let _ = writeln!(
                report,
                "| {rr} | {deg:.3} | {method:?} | {:.3} | {:.4} |",
                gain.to_degrees(),
                gain.tan()
            );
        }
        gains.push(Curve {
            label: format!("r = {rr} m"),
            points: points
                .iter()
                .map(|&(deg, _)| (deg, g.gain_rad(deg.to_radians(), rr).to_degrees()))
                .collect(),
            marks: gain_marks,
        });
        curves.push(Curve {
            label: format!("r = {rr} m"),
            points,
            marks,
        });
    }
    report += "\n";
    draw_curves(
        &out.join("nbv_fig_3_7.png"),
        "Fig 3.7: J2 = tan(ψ1 − ψ2), γ1 = 80°, γ2 = 50°, R1 = 10 m, R2 = 15 m (dots: our optimum)",
        "θ (degrees from the heading)",
        "J2 (eq 3.12, as printed; clipped)",
        &curves,
        (-180.0, 180.0),
        (-1.0, 3.0),
    )?;
    draw_curves(
        &out.join("nbv_fig_3_7_gain.png"),
        "Fig 3.7, the quantity J2 stands for: view gain ψ1 − ψ2 (dots: our optimum)",
        "θ (degrees from the heading)",
        "ψ1 − ψ2 (degrees)",
        &gains,
        (-180.0, 180.0),
        (-60.0, 130.0),
    )?;

    // Fig 3.22 (a): θ over the test area; (b) σθ from pose errors; Fig 3.23: plus C2 errors.
    let corners = [
        (FIG_3_21_OPENING.a.x, FIG_3_21_OPENING.a.y, "C1"),
        (FIG_3_21_OPENING.b.x, FIG_3_21_OPENING.b.y, "C2"),
    ];
    let theta = field(args.map_step, |p| {
        defined(p, r)
            .then(|| opening_viewpoint(p, &FIG_3_21_OPENING, r))
            .flatten()
            // (−90°, 270°]: the robot is below the opening, so the map has no cut.
            .map(|v| {
                270.0
                    - (270f64.to_radians() - v.direction_rad)
                        .rem_euclid(std::f64::consts::TAU)
                        .to_degrees()
            })
    });
    let all = sorted_finite(
        &theta
            .values
            .iter()
            .flatten()
            .flatten()
            .copied()
            .collect::<Vec<_>>(),
    );
    let (lo, hi) = (
        quantile_of_sorted(&all, 0.0).unwrap_or(0.0),
        quantile_of_sorted(&all, 1.0).unwrap_or(0.0),
    );
    draw_field(
        &out.join("nbv_fig_3_22_theta.png"),
        &format!("Fig 3.22(a): θ (world, degrees from +x), r = {r} m; grey: R1 or R2 ≤ r"),
        "θ (deg)",
        &theta,
        (lo, hi),
        false,
        &corners,
    )?;
    for (name, title, errs) in [
        (
            "nbv_fig_3_22_sigma.png",
            "Fig 3.22(b): σθ (deg), eq 3.38, σPx = σPy = 30 mm",
            NO_CORNER,
        ),
        (
            "nbv_fig_3_23_sigma.png",
            "Fig 3.23: σθ (deg), eq 3.41, robot 30 mm and C2 30 mm",
            C2_30MM,
        ),
    ] {
        let sigma = field(args.map_step, |p| {
            defined(p, r)
                .then(|| opening_sigma_theta(p, &FIG_3_21_OPENING, r, &POSE, &errs))
                .flatten()
                .map(f64::to_degrees)
        });
        let all: Vec<f64> = sigma.values.iter().flatten().flatten().copied().collect();
        let top = quantile(&all, 0.95).unwrap_or(0.0);
        draw_field(
            &out.join(name),
            &format!("{title}; colour clipped at the 95th percentile"),
            "σθ (deg)",
            &sigma,
            (0.0, top),
            false,
            &corners,
        )?;
    }

    // Monte Carlo against the linearisation.
    report += &format!(
        "## σθ: linearised (eq 3.38 / 3.41) against Monte Carlo\n\nr = {r} m, test area x ∈ [{}, {}] m, y ∈ [{}, {}] m, grid step {} m, {} samples per position, corners C1 = (−2, 13), C2 = (6, 13). `lin/MC − 1` > 0: the linearisation overestimates.\n\n",
        AREA_LO.x, AREA_HI.x, AREA_LO.y, AREA_HI.y, args.mc_step, args.samples
    );
    for (name, title, errs) in [
        (
            "nbv_mc_pose.png",
            "pose errors only (§3.6.2, eq 3.38)",
            NO_CORNER,
        ),
        (
            "nbv_mc_pose_corner.png",
            "pose and C2 errors (§3.6.4, eq 3.41)",
            C2_30MM,
        ),
    ] {
        let rows = compare(args.mc_step, r, &errs, args.samples);
        report += &table(title, &rows, r);
        let (nx, ny) = grid(args.mc_step);
        let mut values = vec![vec![None; nx]; ny];
        for c in &rows {
            let ix = ((c.robot.x - AREA_LO.x) / args.mc_step).round() as usize;
            let iy = ((c.robot.y - AREA_LO.y) / args.mc_step).round() as usize;
            if iy < ny && ix < nx {
                values[iy][ix] = Some(c.rel());
            }
        }
        draw_field(
            &out.join(name),
            &format!("linear σθ / Monte Carlo σθ − 1, {title}"),
            "lin/MC − 1",
            &Field {
                x0: AREA_LO.x,
                y0: AREA_LO.y,
                step: args.mc_step,
                values,
            },
            (-0.2, 0.2),
            true,
            &corners,
        )?;
    }
    let md = out.join("nbv_monte_carlo.md");
    vantage::output::write_atomic(&md, report.as_bytes())?;
    print!("{report}");
    outln!("wrote {}", out.display());
    Ok(())
}
