//! Wall faces from a floor profile: straight pieces of wall fitted to the points where the
//! floor meets it.
//!
//! One column's wall point has a range σ that grows with range² (eq F.3 of
//! [`crate::observation::floor`]: 5.5 cm at 3.3 m), while adjacent columns are a few
//! centimetres apart on the wall — so joining neighbours would draw a zigzag as deep as the
//! noise, and its 2σ band would eat into the free floor in front of the wall. Instead the
//! profile is cut into *runs* of columns whose floor ends on one continuous surface, and each
//! run is split at its point farthest from the chord between its ends while that point lies
//! more than [`SPLIT_SIGMAS`] σ off it (an inner corner: two walls in one run), the iterative
//! end-point fit of line extraction from range scans; each piece is then fitted with a line by
//! total least squares.
//!
//! A fitted face runs between the projections of its first and last points. Its σ across the
//! wall is that of a line fitted to n points of σ_max at its ends, `2σ_max/√n` (the variance
//! of a least-squares line at the end of n evenly spread points is `σ²(1/n + 3/n)`), plus the
//! pose doubt at its far end. Faces come only from walls within [`FACE_MAX_RANGE_M`], and need
//! [`MIN_FACE_POINTS`] points of their own: the split point both pieces of a split keep
//! counts for neither, since at a jump in range it lies on one side only.

use crate::observation::{FloorProfile, FloorReach};
use crate::robot::PoseUncertainty;
use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Segment, Vec2};

/// Walls farther than this give no faces, metres (σ of 7 cm a point at 4 m with the default
/// camera).
pub const FACE_MAX_RANGE_M: f64 = 4.0;

/// Two adjacent wall points lie on one surface when their ranges differ by at most 3σ of the
/// difference plus this share of the nearer range (a wall seen at down to about 6° of
/// incidence with 64 rays over 60°).
pub const FACE_SLOPE: f64 = 0.1;

/// A run is split at its worst point while that point lies more than this many of its σ off
/// the fitted line.
pub const SPLIT_SIGMAS: f64 = 3.0;

/// Fewest wall points a face is fitted to.
pub const MIN_FACE_POINTS: usize = 3;

/// One straight piece of wall seen on the floor boundary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallFace {
    /// The fitted piece of wall (map frame).
    pub segment: Segment,
    /// σ of its position across the wall, metres.
    pub sigma_m: f64,
}

/// A wall point: where, its range σ, its range.
#[derive(Debug, Clone, Copy)]
struct WallPoint {
    at: Vec2,
    sigma_m: f64,
    range_m: f64,
}

/// The wall faces of `profile` seen from `camera` (map frame), with the pose doubt `doubt`.
pub fn wall_faces(profile: &FloorProfile, camera: &Pose, doubt: &PoseUncertainty) -> Vec<WallFace> {
    let points: Vec<Option<WallPoint>> = profile
        .rays()
        .iter()
        .map(|r| match r.reach {
            FloorReach::Wall { range_m, sigma_m } if range_m <= FACE_MAX_RANGE_M => {
                let b = camera.heading_rad + r.bearing_in_camera_rad;
                Some(WallPoint {
                    at: camera.position + Vec2::from_angle(b) * range_m,
                    sigma_m,
                    range_m,
                })
            }
            _ => None,
        })
        .collect();
    let mut faces = Vec::new();
    let mut run: Vec<WallPoint> = Vec::new();
    for p in points.iter().copied().chain(std::iter::once(None)) {
        let continues = match (p, run.last()) {
            (Some(p), Some(q)) => {
                (p.range_m - q.range_m).abs()
                    <= 3.0 * p.sigma_m.hypot(q.sigma_m) + FACE_SLOPE * p.range_m.min(q.range_m)
            }
            _ => false,
        };
        if !continues {
            fit_run(&run, Ends::default(), doubt, &mut faces);
            run.clear();
        }
        if let Some(p) = p {
            run.push(p);
        }
    }
    faces
}

/// Which ends of a piece of a run are split points it shares with the piece beside it.
#[derive(Debug, Clone, Copy, Default)]
struct Ends {
    first_shared: bool,
    last_shared: bool,
}

/// Fits `run` with faces, splitting it at its worst point while that lies off the chord.
///
/// Both pieces of a split keep the split point as an end: at an inner corner it lies on both
/// walls. At a jump in range that the run's slope allowance let through (a door's jamb in
/// front of the wall behind it), it lies on one of them only, and a piece of two points and
/// the split point draws a face across the jump. So a piece is a face only with
/// [`MIN_FACE_POINTS`] points besides the split points it shares.
fn fit_run(run: &[WallPoint], ends: Ends, doubt: &PoseUncertainty, faces: &mut Vec<WallFace>) {
    let shared = usize::from(ends.first_shared) + usize::from(ends.last_shared);
    if run.len() < MIN_FACE_POINTS + shared {
        return;
    }
    // Split at the point farthest off the chord from the first to the last point (the
    // iterative end-point fit), while it lies off by more than its σ allows.
    let chord = Segment::new(run[0].at, run[run.len() - 1].at);
    let worst = run[1..run.len() - 1]
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let off = vantage_geometry::distance_point_segment(p.at, &chord);
            (i + 1, off / p.sigma_m.max(1e-6))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((k, off)) = worst
        && off > SPLIT_SIGMAS
    {
        let before = Ends {
            last_shared: true,
            ..ends
        };
        let after = Ends {
            first_shared: true,
            ..ends
        };
        fit_run(&run[..=k], before, doubt, faces);
        fit_run(&run[k..], after, doubt, faces);
        return;
    }
    let n = run.len() as f64;
    let centroid = run.iter().map(|p| p.at).sum::<Vec2>() / n;
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in run {
        let d = p.at - centroid;
        sxx += d.x * d.x;
        syy += d.y * d.y;
        sxy += d.x * d.y;
    }
    // Total least squares: the line through the centroid along the principal axis.
    let dir = Vec2::from_angle(0.5 * (2.0 * sxy).atan2(sxx - syy));
    let along = |p: &WallPoint| centroid + dir * (p.at - centroid).dot(dir);
    let sigma_max = run.iter().map(|p| p.sigma_m).fold(0.0, f64::max);
    let far_m = run.iter().map(|p| p.range_m).fold(0.0, f64::max);
    let pose_m = doubt.position_sigma_m.max(0.0) + doubt.heading_sigma_rad.max(0.0) * far_m;
    let sigma_m = 2.0 * sigma_max / n.sqrt() + pose_m;
    let segment = Segment::new(along(&run[0]), along(&run[run.len() - 1]));
    if sigma_m.is_finite() && segment.a.is_finite() && segment.b.is_finite() {
        faces.push(WallFace { segment, sigma_m });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observation::FloorRay;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    /// Rays from the origin looking along +x at walls: `range(bearing)` gives each true range.
    fn profile(range: impl Fn(f64) -> f64, sigma_m: f64, seed: u64) -> FloorProfile {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let noise = Normal::new(0.0, sigma_m).unwrap();
        FloorProfile::new(
            crate::observation::column_bearings(60f64.to_radians(), 64)
                .into_iter()
                .map(|b| FloorRay {
                    bearing_in_camera_rad: b,
                    reach: FloorReach::Wall {
                        range_m: range(b) + noise.sample(&mut rng),
                        sigma_m,
                    },
                })
                .collect(),
        )
        .unwrap()
    }

    #[test]
    fn a_noisy_flat_wall_gives_one_face_much_tighter_than_its_points() {
        let p = profile(|b| 3.0 / b.cos(), 0.05, 1);
        let faces = wall_faces(&p, &Pose::new(0.0, 0.0, 0.0), &PoseUncertainty::default());
        assert_eq!(faces.len(), 1, "{faces:?}");
        let f = faces[0];
        assert!((f.segment.a.x - 3.0).abs() < 0.05 && (f.segment.b.x - 3.0).abs() < 0.05);
        assert!(f.sigma_m < 0.02, "{}", f.sigma_m);
        assert!((f.segment.a.y - f.segment.b.y).abs() > 3.0);
    }

    #[test]
    fn a_jump_the_slope_allowance_lets_through_draws_no_face_across_it() {
        // Two columns see a wall 3.6 m ahead, the next ten a jamb's face 0.3 m nearer, each
        // point with the σ of 5 cm it has at that range: a jump within the allowance for a
        // wall seen at a grazing angle, so one run, and three points across the jump fit one
        // line within their σ.
        let bearings = crate::observation::column_bearings(60f64.to_radians(), 64);
        let first = bearings.iter().position(|&b| b >= -0.15).unwrap();
        let rays = bearings[first - 2..first + 10]
            .iter()
            .map(|&b| FloorRay {
                bearing_in_camera_rad: b,
                reach: FloorReach::Wall {
                    range_m: if b < -0.15 { 3.6 } else { 3.3 } / b.cos(),
                    sigma_m: 0.05,
                },
            })
            .collect();
        let p = FloorProfile::new(rays).unwrap();
        let faces = wall_faces(&p, &Pose::default(), &PoseUncertainty::default());
        assert!(!faces.is_empty());
        for f in &faces {
            assert!(
                (f.segment.a.x - 3.3).abs() < 0.02 && (f.segment.b.x - 3.3).abs() < 0.02,
                "a face across the jump: {f:?}"
            );
        }
    }

    #[test]
    fn an_inner_corner_splits_and_a_jump_or_a_far_wall_breaks_the_run() {
        // A corner: the wall x = 2 right of the bearing towards (2, 0.3), y = 0.3 left of it.
        let split = 0.3f64.atan2(2.0);
        let corner = profile(
            |b| {
                if b < split {
                    2.0 / b.cos()
                } else {
                    0.3 / b.sin()
                }
            },
            0.002,
            2,
        );
        let faces = wall_faces(&corner, &Pose::default(), &PoseUncertainty::default());
        assert_eq!(faces.len(), 2, "{faces:?}");
        // A pillar in front of a wall: a jump of 1.5 m, and the wall past 4 m gives nothing.
        let jump = profile(|b| if b.abs() < 0.1 { 2.0 } else { 4.5 }, 0.01, 3);
        let faces = wall_faces(&jump, &Pose::default(), &PoseUncertainty::default());
        assert_eq!(faces.len(), 1, "{faces:?}");
        assert!(faces[0].segment.a.x < 2.1);
    }
}
