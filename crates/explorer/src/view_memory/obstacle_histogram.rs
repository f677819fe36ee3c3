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
    let Some(sight) = SideSight::new(line, side, camera, fov_rad, range_m) else {
        return Vec::new();
    };
    centres
        .iter()
        .enumerate()
        .filter_map(|(i, &c)| sight.bin(c, occlusion).map(|xi| (i, xi)))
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
    SideSight::new(line, side, camera, fov_rad, range_m)?.bin(centre, occlusion)
}

/// Slack of the cosine test of the field of view: far above the rounding of a dot product of
/// unit vectors, far below any angle that matters. Within it the bearing is computed exactly.
const FOV_COS_SLACK: f64 = 1e-9;

/// What seeing the bins of one side of one line from one camera shares from bin to bin: the
/// camera is on that side, the direction of the side's normal, and the field of view as a
/// cosine (so that most bins are placed in or out of view without a bearing).
struct SideSight<'a> {
    line: &'a ConstructionLine,
    camera: &'a Pose,
    fov_rad: f64,
    range_m: f64,
    normal_rad: f64,
    forward: Vec2,
    cos_half_fov: f64,
}

impl<'a> SideSight<'a> {
    /// `None` when the camera is not on `side` of the line (or on the line): it sees no bin.
    fn new(
        line: &'a ConstructionLine,
        side: Side,
        camera: &'a Pose,
        fov_rad: f64,
        range_m: f64,
    ) -> Option<Self> {
        if Side::of(line, camera.position) != side
            || line.segment.side_of(camera.position).abs() < 1e-9
        {
            return None;
        }
        let n = side.normal(line);
        Some(Self {
            line,
            camera,
            fov_rad,
            range_m,
            normal_rad: n.y.atan2(n.x),
            forward: Vec2::from_angle(camera.heading_rad),
            cos_half_fov: (fov_rad / 2.0).cos(),
        })
    }

    /// True when `centre`, `d` from the camera at distance `len`, lies within the field of
    /// view: `|bearing| ≤ fov/2`, decided by the cosine of the bearing away from the boundary
    /// (the cosine falls monotonically with |bearing| on [0, π]) and by the bearing near it.
    fn in_view(&self, centre: Vec2, d: Vec2, len: f64) -> bool {
        let half = self.fov_rad / 2.0;
        if half < std::f64::consts::PI && len > 0.0 {
            let cos = self.forward.dot(d) / len;
            if cos > self.cos_half_fov + FOV_COS_SLACK {
                return true;
            }
            if cos < self.cos_half_fov - FOV_COS_SLACK {
                return false;
            }
        }
        self.camera.bearing_to(centre).abs() <= half
    }

    /// The signed angle ξ between the side's normal and the viewline from the bin centred at
    /// `centre` to the camera, when the camera sees that bin.
    fn bin(&self, centre: Vec2, occlusion: &OcclusionGrid) -> Option<f64> {
        let d = centre - self.camera.position;
        let len = d.length();
        if len > self.range_m || !self.in_view(centre, d, len) {
            return None;
        }
        let w = self.camera.position - centre;
        let xi = angle_between(self.normal_rad, w.y.atan2(w.x));
        occlusion
            .visible(
                self.camera.position,
                centre,
                Some((self.line.a, self.line.b)),
                BIN_END_SLACK_M,
            )
            .then_some(xi)
    }
}
