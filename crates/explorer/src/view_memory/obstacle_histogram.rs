//! Obstacle histograms (thesis §4.3.1, Fig 4.5): for each side of each obstacle, a 1D
//! histogram along its length of the angles it was seen from.
//!
//! A visible bin `l[i]` stores the angle ξ between the obstacle's normal (on the side seen) and
//! the viewline from the bin centre to the camera. We store ξ itself, signed, rather than
//! `n·w = cos ξ` as eq 4.2 writes it: cos ξ cannot tell a view from 30° left of the normal from
//! its mirror 30° right, which look behind the obstacle in different places (docs/design.md, E3 lets
//! us choose).

use super::occlusion::OcclusionGrid;
use crate::world_map::ConstructionLine;
use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2, angle_between};

/// One side of a construction line: left or right of the line from its lower feature id to its
/// higher one (the thesis' clockwise / counter-clockwise orientations, Fig 4.8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Side {
    /// Left of a → b (counter-clockwise about the line).
    Left,
    /// Right of a → b (clockwise).
    Right,
}

impl Side {
    /// The side of `line` that `p` is on (points on the line count as left).
    pub fn of(line: &ConstructionLine, p: Vec2) -> Side {
        if line.segment.side_of(p) >= 0.0 {
            Side::Left
        } else {
            Side::Right
        }
    }

    /// The unit normal of `line` pointing into this side.
    pub fn normal(self, line: &ConstructionLine) -> Vec2 {
        let n = line.segment.left_normal();
        match self {
            Side::Left => n,
            Side::Right => -n,
        }
    }
}

/// The view angles stored along one side of one obstacle.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ObstacleHistogram {
    /// Per bin, the angles ξ (radians, in (−π/2, π/2)) it was seen from.
    pub bins: Vec<Vec<f64>>,
}

/// Bin centres of a line divided into `ceil(length / bin_m)` equal bins (at least one).
pub fn bin_centres(line: &ConstructionLine, bin_m: f64) -> Vec<Vec2> {
    let n = bin_count(line, bin_m);
    (0..n)
        .map(|i| line.segment.point_at((i as f64 + 0.5) / n as f64))
        .collect()
}

/// Number of bins of a line.
pub fn bin_count(line: &ConstructionLine, bin_m: f64) -> usize {
    ((line.segment.length() / bin_m.max(1e-3)).ceil() as usize).clamp(1, 10_000)
}

/// The signed angle ξ between the normal of `side` and the viewline from `bin` to `camera`,
/// when the camera is on that side; `None` otherwise.
pub fn view_angle(line: &ConstructionLine, side: Side, bin: Vec2, camera: Vec2) -> Option<f64> {
    if Side::of(line, camera) != side || line.segment.side_of(camera).abs() < 1e-9 {
        return None;
    }
    let n = side.normal(line);
    let w = camera - bin;
    Some(angle_between(n.y.atan2(n.x), w.y.atan2(w.x)))
}

/// Length of a viewline's end, before the bin centre, that occlusion does not test, metres.
///
/// A bin centre lies on its own line, and the raster draws every line with a plus-shaped
/// footprint a quarter cell wide: a neighbouring line that meets this one at a shared corner,
/// or one that crosses it, fills raster cells around the bin, and would hide a bin the camera
/// sees. The slack is one and a half cells of the default occlusion raster (0.1 m): enough to
/// clear the footprint of a line meeting this one, short enough that a wall in front of the
/// obstacle still hides it.
pub const BIN_END_SLACK_M: f64 = 0.15;

/// For a camera pose, the bins of `side` it sees (in field of view and range, unoccluded) and
/// the angle ξ of each.
pub fn visible_bins(
    line: &ConstructionLine,
    side: Side,
    centres: &[Vec2],
    camera: &Pose,
    fov_rad: f64,
    range_m: f64,
    occlusion: &OcclusionGrid,
) -> Vec<(usize, f64)> {
    centres
        .iter()
        .enumerate()
        .filter_map(|(i, &c)| {
            bin_view(line, side, c, camera, fov_rad, range_m, occlusion).map(|xi| (i, xi))
        })
        .collect()
}

/// The angle ξ a camera pose sees the bin centred at `centre` of `side` from, when it sees it
/// (in field of view and range, unoccluded).
pub fn bin_view(
    line: &ConstructionLine,
    side: Side,
    centre: Vec2,
    camera: &Pose,
    fov_rad: f64,
    range_m: f64,
    occlusion: &OcclusionGrid,
) -> Option<f64> {
    let d = (centre - camera.position).length();
    if d > range_m || camera.bearing_to(centre).abs() > fov_rad / 2.0 {
        return None;
    }
    let xi = view_angle(line, side, centre, camera.position)?;
    occlusion
        .visible(
            camera.position,
            centre,
            Some((line.a, line.b)),
            BIN_END_SLACK_M,
        )
        .then_some(xi)
}
