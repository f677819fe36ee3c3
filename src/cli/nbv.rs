//! `vantage nbv`: the next-best viewpoint for a pose and a few corners (thesis Ch 3).
//!
//! One corner (with its wall side) → eq 3.1; two corners → one opening, eq 3.32; more → the
//! summed utility of eq 3.33, where corners with a wall side count as single corners and the
//! others are paired into openings in the order given. Prints JSON.

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;
use vantage::explorer::nbv::{
    self, Corner, CornerErrors, Method, Opening, PoseErrors, ViewTarget, Viewpoint, WallSide,
};
use vantage::geometry::{Vec2, wrap_angle};
use vantage::plot::nbv::{Curve, draw_curves};

#[derive(Debug, Args)]
pub struct NbvArgs {
    /// Robot pose `X,Y,HEADING`: metres, degrees anticlockwise from +x.
    #[arg(long, allow_hyphen_values = true)]
    pose: String,
    /// A corner `X,Y[,left|right]` in metres; the wall side (as the robot sees it) is needed
    /// for a single corner. Repeat for an opening (two) or N corners.
    #[arg(long = "corner", allow_hyphen_values = true)]
    corners: Vec<String>,
    /// Move distance r, metres (> 0).
    #[arg(long = "r", allow_hyphen_values = true)]
    r_m: String,
    /// Pose standard deviations `SX,SY[,SH]`: metres, metres, degrees. Prints σθ.
    #[arg(long, allow_hyphen_values = true)]
    sigma_pose: Option<String>,
    /// Corner standard deviations `SX,SY` in metres: once for all corners, or once per corner in
    /// order. Prints σθ.
    #[arg(long = "sigma-corner", allow_hyphen_values = true)]
    sigma_corners: Vec<String>,
    /// Draw the utility curve over θ to this PNG.
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
struct Output {
    /// "one_corner", "opening" or "n_corners".
    case: &'static str,
    method: Method,
    /// Chosen direction, world frame, degrees anticlockwise from +x.
    theta_world_deg: f64,
    /// The same relative to the current heading, degrees in (−180, 180].
    theta_relative_deg: f64,
    target: [f64; 2],
    utility: f64,
    r_m: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    sigma_theta_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    plot: Option<String>,
}

fn numbers(text: &str, what: &str, min: usize, max: usize) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() < min || parts.len() > max {
        let count = if min == max {
            format!("{min}")
        } else {
            format!("{min} to {max}")
        };
        bail!("{what}: expected {count} comma-separated numbers, got {text:?}");
    }
    parts
        .iter()
        .map(|p| {
            let v: f64 = p
                .parse()
                .map_err(|_| anyhow!("{what}: {p:?} is not a number (in {text:?})"))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(anyhow!("{what}: {p:?} is not finite"))
            }
        })
        .collect()
}

/// `X,Y,HEADING_DEG` → position and heading in radians.
pub fn parse_pose(text: &str) -> Result<(Vec2, f64)> {
    let v = numbers(text, "--pose X,Y,HEADING", 3, 3)?;
    Ok((Vec2::new(v[0], v[1]), v[2].to_radians()))
}

/// `X,Y[,left|right]` → a corner.
pub fn parse_corner(text: &str) -> Result<Corner> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let (xy, wall) = match parts.len() {
        2 => (text.to_string(), None),
        3 => {
            let wall = match parts[2].to_ascii_lowercase().as_str() {
                "left" | "l" => WallSide::Left,
                "right" | "r" => WallSide::Right,
                other => bail!("--corner {text:?}: wall side must be left or right, got {other:?}"),
            };
            (format!("{},{}", parts[0], parts[1]), Some(wall))
        }
        _ => bail!("--corner: expected X,Y or X,Y,left|right, got {text:?}"),
    };
    let v = numbers(&xy, "--corner X,Y", 2, 2)?;
    Ok(Corner {
        position: Vec2::new(v[0], v[1]),
        wall,
    })
}

fn non_negative(v: &[f64], what: &str) -> Result<()> {
    if v.iter().any(|&s| s < 0.0) {
        bail!("{what}: standard deviations must not be negative");
    }
    Ok(())
}

/// What the command plans for: one corner, one opening, or N targets.
enum Case {
    One(Corner),
    Opening(Opening),
    Many(Vec<ViewTarget>),
}

fn case_of(corners: &[Corner]) -> Result<Case> {
    match corners {
        [] => bail!("give at least one --corner"),
        [c] => {
            if c.wall.is_none() {
                bail!("a single corner needs its wall side: --corner X,Y,left or X,Y,right");
            }
            Ok(Case::One(*c))
        }
        [a, b] => Ok(Case::Opening(Opening {
            a: a.position,
            b: b.position,
        })),
        many => {
            let mut targets = Vec::new();
            let mut pending: Option<Vec2> = None;
            for c in many {
                if c.wall.is_some() {
                    targets.push(ViewTarget::Corner(*c));
                } else if let Some(a) = pending.take() {
                    targets.push(ViewTarget::Opening(Opening { a, b: c.position }));
                } else {
                    pending = Some(c.position);
                }
            }
            if pending.is_some() {
                bail!(
                    "with more than two corners, corners without a wall side are paired into \
                     openings in order; one is left over: give it a wall side or a partner"
                );
            }
            Ok(Case::Many(targets))
        }
    }
}

pub fn nbv(args: NbvArgs) -> Result<()> {
    let (robot, heading_rad) = parse_pose(&args.pose)?;
    let r_m = numbers(&args.r_m, "--r", 1, 1)?[0];
    if r_m <= 0.0 {
        bail!("--r must be a positive distance in metres, got {r_m}");
    }
    let corners = args
        .corners
        .iter()
        .map(|c| parse_corner(c))
        .collect::<Result<Vec<_>>>()?;
    if let Some(c) = corners
        .iter()
        .find(|c| (c.position - robot).length() < 1e-6)
    {
        bail!("corner {:?} is on the robot", c.position.to_array());
    }
    let pose_errors = match &args.sigma_pose {
        Some(text) => {
            let v = numbers(text, "--sigma-pose SX,SY[,SH]", 2, 3)?;
            non_negative(&v, "--sigma-pose")?;
            Some(PoseErrors {
                sigma_x_m: v[0],
                sigma_y_m: v[1],
                sigma_heading_rad: v.get(2).copied().unwrap_or(0.0).to_radians(),
            })
        }
        None => None,
    };
    let corner_errors: Vec<CornerErrors> = args
        .sigma_corners
        .iter()
        .map(|t| {
            let v = numbers(t, "--sigma-corner SX,SY", 2, 2)?;
            non_negative(&v, "--sigma-corner")?;
            Ok(CornerErrors {
                sigma_x_m: v[0],
                sigma_y_m: v[1],
            })
        })
        .collect::<Result<_>>()?;
    let corner_errors: Vec<CornerErrors> = match corner_errors.len() {
        0 => vec![CornerErrors::default(); corners.len()],
        1 => vec![corner_errors[0]; corners.len()],
        n if n == corners.len() => corner_errors,
        n => bail!(
            "--sigma-corner given {n} times for {} corners: give it once or once per corner",
            corners.len()
        ),
    };
    let want_sigma = pose_errors.is_some() || !args.sigma_corners.is_empty();
    let pose_errors = pose_errors.unwrap_or_default();

    let case = case_of(&corners)?;
    let (name, viewpoint, sigma, targets): (&str, Option<Viewpoint>, Option<f64>, Vec<ViewTarget>) =
        match &case {
            Case::One(c) => (
                "one_corner",
                nbv::corner_viewpoint(robot, c, r_m),
                want_sigma
                    .then(|| {
                        nbv::corner_sigma_theta(robot, c, r_m, &pose_errors, &corner_errors[0])
                    })
                    .flatten(),
                vec![ViewTarget::Corner(*c)],
            ),
            Case::Opening(o) => (
                "opening",
                nbv::opening_viewpoint(robot, o, r_m),
                want_sigma
                    .then(|| {
                        nbv::opening_sigma_theta(
                            robot,
                            o,
                            r_m,
                            &pose_errors,
                            &[corner_errors[0], corner_errors[1]],
                        )
                    })
                    .flatten(),
                vec![ViewTarget::Opening(*o)],
            ),
            Case::Many(targets) => {
                let positions: Vec<Vec2> = corners.iter().map(|c| c.position).collect();
                let rebuild = |p: Vec2, moved: &[Vec2]| -> Option<f64> {
                    let rebuilt = rebuild_targets(&corners, moved)?;
                    nbv::targets_viewpoint(p, &rebuilt, r_m).map(|v| v.direction_rad)
                };
                (
                    "n_corners",
                    nbv::targets_viewpoint(robot, targets, r_m),
                    want_sigma
                        .then(|| {
                            nbv::finite_difference_sigma_theta(
                                rebuild,
                                robot,
                                &positions,
                                &pose_errors,
                                &corner_errors,
                                1e-3,
                            )
                        })
                        .flatten(),
                    targets.clone(),
                )
            }
        };
    let viewpoint = viewpoint.ok_or_else(|| anyhow!("no viewpoint exists for this input"))?;
    if want_sigma && sigma.is_none() {
        bail!("σθ is not defined here (the optimum is degenerate)");
    }

    let plot = match &args.plot {
        Some(path) => {
            draw_utility(path, robot, &targets, r_m, &viewpoint)
                .with_context(|| format!("cannot draw {}", path.display()))?;
            Some(path.display().to_string())
        }
        None => None,
    };
    let out = Output {
        case: name,
        method: viewpoint.method,
        theta_world_deg: viewpoint.direction_rad.to_degrees(),
        theta_relative_deg: wrap_angle(viewpoint.direction_rad - heading_rad).to_degrees(),
        target: viewpoint.target.to_array(),
        utility: viewpoint.utility,
        r_m,
        sigma_theta_deg: sigma.map(f64::to_degrees),
        plot,
    };
    outln!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}

/// The targets of [`case_of`] again, with corners moved to `moved` (same order).
fn rebuild_targets(corners: &[Corner], moved: &[Vec2]) -> Option<Vec<ViewTarget>> {
    let shifted: Vec<Corner> = corners
        .iter()
        .zip(moved)
        .map(|(c, p)| Corner {
            position: *p,
            wall: c.wall,
        })
        .collect();
    match case_of(&shifted).ok()? {
        Case::Many(t) => Some(t),
        _ => None,
    }
}

fn draw_utility(
    path: &std::path::Path,
    robot: Vec2,
    targets: &[ViewTarget],
    r_m: f64,
    viewpoint: &Viewpoint,
) -> Result<()> {
    let curve = nbv::utility_curve(robot, targets, r_m, 1440);
    let points: Vec<(f64, f64)> = curve.iter().map(|&(t, j)| (t.to_degrees(), j)).collect();
    let lo = points
        .iter()
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min)
        .max(-10.0);
    let hi = points
        .iter()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max)
        .min(10.0);
    let pad = ((hi - lo) * 0.08).max(1e-3);
    let best = (
        vantage::geometry::wrap_angle_positive(viewpoint.direction_rad).to_degrees(),
        viewpoint.utility,
    );
    draw_curves(
        path,
        &format!("utility over the move direction θ (r = {r_m} m)"),
        "θ, world frame (degrees anticlockwise from +x)",
        "utility J",
        &[Curve {
            label: format!("J; optimum θ = {:.2}°", best.0),
            points,
            marks: vec![best],
        }],
        (0.0, 360.0),
        (lo - pad, hi + pad),
    )
}
