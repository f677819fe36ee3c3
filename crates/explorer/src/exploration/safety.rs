//! Safety: which straight paths the robot may drive, and how much clearance it keeps.
//!
//! Every strategy and every leg of a move goes through [`path_is_safe`], so one rule decides
//! what is safe. Besides the thesis' test against obstacle lines (§4.2.1: a path is feasible
//! unless it crosses a line with Co ≥ 0.7), a path must
//! - stay inside the explorable region, clear of its boundary by the robot's radius;
//! - pass every mapped corner and every bump point clear (each is a vertical edge of
//!   something solid);
//! - cross only floor the corners seen prove empty ([`crate::free_space`]) or, under
//!   [`PathRule::CertifiedOrSeen`], area the camera has already seen — the field of view is
//!   limited, and a wall whose corners were never seen is not in the map (§5.5.1).
//!
//! The clearance is the robot's radius, plus [`SafetyConfig::margin_m`], plus
//! [`SafetyConfig::clearance_sigmas`] standard deviations of what the robot doubts: its pose
//! since the last correction ([`clearance_margin_m`]) and its corner sensor.

use super::strategy::StrategyContext;
use crate::free_space::FreeSpace;
use serde::{Deserialize, Serialize};
use vantage_geometry::Vec2;

/// How the explorer keeps clear of what it may not know.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SafetyConfig {
    /// Which floor a path may cross. Default [`PathRule::CertifiedOrSeen`].
    pub path_rule: PathRule,
    /// Extra clearance beyond the robot's radius on every path, metres. Default 0.05.
    pub margin_m: f64,
    /// Standard deviations of pose and corner uncertainty added to the robot's radius on
    /// every path check ([`clearance_margin_m`]). Default 2.
    pub clearance_sigmas: f64,
    /// Margin the free-space certificate keeps from the sides joining two corners, metres
    /// ([`FreeSpace::with_corner_side_margin`]). Default 0 (the corner sensor, whose map holds
    /// those walls as obstacle lines).
    ///
    /// [`FreeSpace::with_corner_side_margin`]: crate::free_space::FreeSpace::with_corner_side_margin
    pub free_corner_side_margin_m: f64,
    /// Growth of that margin per metre of range
    /// ([`FreeSpace::with_corner_side_margin_per_m`]). Default 0 (exact bearings).
    ///
    /// [`FreeSpace::with_corner_side_margin_per_m`]: crate::free_space::FreeSpace::with_corner_side_margin_per_m
    pub free_corner_side_margin_per_m: f64,
    /// Share of its range by which the free-space certificate pulls every corner towards the
    /// camera ([`FreeSpace::with_depth_shrink`]). Default 0 (the corner sensor's ranges).
    ///
    /// [`FreeSpace::with_depth_shrink`]: crate::free_space::FreeSpace::with_depth_shrink
    pub free_depth_shrink_fraction: f64,
    /// Corners whose bearings from one camera differ by less than this, radians, are one
    /// bearing to the free-space certificate, which keeps only the nearest of them
    /// ([`FreeSpace::with_bearing_ties`]). Default 0 (the corner sensor's bearings).
    ///
    /// [`FreeSpace::with_bearing_ties`]: crate::free_space::FreeSpace::with_bearing_ties
    pub free_bearing_tie_rad: f64,
    /// Whether a view's fan leaves out the triangles that hold a corner the map knows but the
    /// view did not report ([`FreeSpace::add_station_view_cut`]). Default false (the corner
    /// sensor reports every corner in view).
    ///
    /// [`FreeSpace::add_station_view_cut`]: crate::free_space::FreeSpace::add_station_view_cut
    pub free_cut_at_mapped_corners: bool,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        Self {
            path_rule: PathRule::CertifiedOrSeen,
            margin_m: 0.05,
            clearance_sigmas: 2.0,
            free_corner_side_margin_m: 0.0,
            free_corner_side_margin_per_m: 0.0,
            free_depth_shrink_fraction: 0.0,
            free_bearing_tie_rad: 0.0,
            free_cut_at_mapped_corners: false,
        }
    }
}

/// Which floor the planner trusts a path over, besides keeping clear of the world map's
/// obstacle lines, never-crossed feature pairs, mapped corners and bump points.
///
/// A corner camera cannot see a wall's face, only its ends: a long wall whose ends are out of
/// range or out of every view is invisible (§5.5.1). [`crate::free_space`] proves floor empty
/// from the corners seen; area merely inside a field of view proves nothing about such walls.
/// The choice is a trade between a guarantee and how far the robot gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PathRule {
    /// Only certified free space: no collision with a wall the corners seen rule out, at the
    /// cost of not entering corridors whose walls show no corner within range.
    Certified,
    /// Certified free space, or else area the camera has seen (the seen-area histogram, with
    /// the map's known obstacles occluding). Explores much further; may meet a wall whose
    /// ends were never seen.
    #[default]
    CertifiedOrSeen,
}

impl PathRule {
    /// Every rule, by its name on the command line.
    pub const NAMES: [(&'static str, PathRule); 2] = [
        ("certified", PathRule::Certified),
        ("certified-or-seen", PathRule::CertifiedOrSeen),
    ];

    /// The rule's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            PathRule::Certified => "certified",
            PathRule::CertifiedOrSeen => "certified-or-seen",
        }
    }
}

impl std::str::FromStr for PathRule {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::NAMES
            .iter()
            .find(|(name, _)| *name == s)
            .map(|(_, rule)| *rule)
            .ok_or_else(|| format!("unknown path rule {s:?} (certified, certified-or-seen)"))
    }
}

impl std::fmt::Display for PathRule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What the floor of a path must be, besides clear of what the map holds: the path rule read
/// for the camera the robot has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FloorTrust {
    /// [`PathRule::Certified`]: floor the certificate proves free.
    Certified,
    /// [`PathRule::CertifiedOrSeen`] with a camera that reports the floor boundary: floor
    /// certified, or seen by a floor ray ([`crate::free_space::FreeSpace::path_is_seen`]).
    RaySeen,
    /// [`PathRule::CertifiedOrSeen`] with the corner camera: floor certified, or inside a
    /// field of view with the map's known obstacles occluding (the seen-area histogram).
    InView,
}

impl FloorTrust {
    /// The trust of the context's rule and camera.
    pub fn of(ctx: &StrategyContext<'_>) -> Self {
        match ctx.config.safety.path_rule {
            PathRule::Certified => FloorTrust::Certified,
            PathRule::CertifiedOrSeen if ctx.config.sensing.floor.is_some() => FloorTrust::RaySeen,
            PathRule::CertifiedOrSeen => FloorTrust::InView,
        }
    }

    /// True when only a view aimed at the floor makes it trusted, so a planner looks along
    /// a path before it drives it: the floor a path may cross is what views proved or saw
    /// on the ground, not merely what lay inside a field of view.
    pub fn needs_looking(self) -> bool {
        self != FloorTrust::InView
    }

    /// True when the cell of `p` is trusted floor by the views alone (always for
    /// [`FloorTrust::InView`], whose floor is the area histogram's).
    pub fn is_trusted(self, free: &FreeSpace, p: Vec2) -> bool {
        match self {
            FloorTrust::Certified => free.is_free(p),
            FloorTrust::RaySeen => free.is_seen(p),
            FloorTrust::InView => true,
        }
    }

    /// True when a disc of `radius_m` at `p` lies on trusted floor by the views alone (see
    /// [`Self::is_trusted`]).
    pub fn disc_is_trusted(self, free: &FreeSpace, p: Vec2, radius_m: f64) -> bool {
        match self {
            FloorTrust::Certified => free.disc_is_free(p, radius_m),
            FloorTrust::RaySeen => free.disc_is_seen(p, radius_m),
            FloorTrust::InView => true,
        }
    }
}

/// What the map alone says of a straight path (see [`path_check`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathCheck {
    /// It passes too near a wall, corner or bump point, or leaves the region.
    Blocked,
    /// It crosses only floor the corners seen prove empty.
    Certified,
    /// Nothing known is in the way, but the floor is not proven empty: only
    /// [`PathRule::CertifiedOrSeen`] may take it, over floor the camera has seen.
    Unproven,
}

/// The tests of [`path_is_safe`] that need no view memory: the region, the world map's
/// obstacle lines, the mapped corners, the bump points and the certified free space, all with
/// the robot's radius plus [`SafetyConfig::margin_m`] plus [`clearance_margin_m`].
pub fn path_check(ctx: &StrategyContext<'_>, from: Vec2, to: Vec2) -> PathCheck {
    if (to - from).length() < 1e-9 && from == ctx.robot.position {
        // Turning on the spot moves no part of a round body. Without this a robot whose pose
        // doubt had grown since it stopped near a wall found its own position inside the
        // widened clearance, refused even to turn and look, and ended the run
        // (`NoCandidate` at 77 % in hidden-room at 1 % odometry noise, seed 2).
        return PathCheck::Certified;
    }
    let uncertainty_m = clearance_margin_m(ctx, from, to);
    let radius = ctx.config.robot.radius_m + ctx.config.safety.margin_m + uncertainty_m;
    if !ctx.region.contains(to) || ctx.region.boundary_distance(to) < radius {
        return PathCheck::Blocked;
    }
    if (to - from).length() < 1e-9 {
        return PathCheck::Certified;
    }
    if !ctx.map.path_is_safe(from, to, radius) {
        return PathCheck::Blocked;
    }
    let path = vantage_geometry::Segment::new(from, to);
    // Every feature is a vertical edge of something solid: the body must pass it clear.
    if ctx
        .map
        .features_near_path(from, to, radius)
        .any(|id| (ctx.map.anchor(id) - from).length() >= radius)
    {
        return PathCheck::Blocked;
    }
    if ctx
        .bumps
        .iter()
        .any(|b| vantage_geometry::distance_point_segment(*b, &path) < radius)
    {
        return PathCheck::Blocked;
    }
    if ctx
        .free
        .path_is_free(from, to, ctx.config.robot.radius_m + uncertainty_m)
    {
        PathCheck::Certified
    } else {
        PathCheck::Unproven
    }
}

/// Where the floor of a straight path from `from` to `to` that [`path_check`] finds
/// [`PathCheck::Unproven`] is not trusted (the first such point in driving order): what a
/// view must see to prove the path. Under [`FloorTrust::RaySeen`] that is floor no floor ray
/// has seen, otherwise floor the certificate does not hold. `None` when the path is blocked,
/// certified, or (under [`FloorTrust::RaySeen`]) seen.
pub fn unproven_point(ctx: &StrategyContext<'_>, from: Vec2, to: Vec2) -> Option<Vec2> {
    if path_check(ctx, from, to) != PathCheck::Unproven {
        return None;
    }
    let radius_m = ctx.config.robot.radius_m + clearance_margin_m(ctx, from, to);
    match FloorTrust::of(ctx) {
        FloorTrust::RaySeen => ctx.free.first_unseen(from, to, radius_m),
        FloorTrust::Certified | FloorTrust::InView => ctx.free.first_unproven(from, to, radius_m),
    }
}

/// True when the robot may drive straight from `from` to `to`: [`path_check`], and under
/// [`PathRule::CertifiedOrSeen`] floor that is not certified but the camera has seen: the
/// seen-area histogram for the corner camera, the floor its rays reached for a camera that
/// reports the floor boundary ([`crate::free_space::FreeSpace::path_is_seen`]).
pub fn path_is_safe(ctx: &StrategyContext<'_>, from: Vec2, to: Vec2) -> bool {
    match path_check(ctx, from, to) {
        PathCheck::Blocked => return false,
        PathCheck::Certified => return true,
        PathCheck::Unproven => {}
    }
    match FloorTrust::of(ctx) {
        FloorTrust::Certified => false,
        // A camera that reports the floor has seen the floor its rays reached, and no more:
        // not the floor behind a wall whose face is out of the map, nor along a ray whose
        // wall stood nearer than the image shows.
        FloorTrust::RaySeen => ctx.free.path_is_seen(
            from,
            to,
            ctx.config.robot.radius_m + clearance_margin_m(ctx, from, to),
        ),
        FloorTrust::InView => path_is_in_view(ctx, from, to),
    }
}

/// True when the disc's samples along a straight path lie in cells of the seen-area histogram
/// (the corner camera's floor under [`PathRule::CertifiedOrSeen`]), except the robot's own
/// footprint, which the camera never sees.
fn path_is_in_view(ctx: &StrategyContext<'_>, from: Vec2, to: Vec2) -> bool {
    let area = ctx.memory.area();
    let d = to - from;
    let len = d.length();
    let dir = d / len;
    let lateral = dir.perp() * ctx.config.robot.radius_m;
    let n = (len / 0.1).ceil() as usize;
    (0..=n).all(|k| {
        let p = from + dir * (len * k as f64 / n as f64);
        [
            p,
            p + lateral,
            p - lateral,
            p + dir * ctx.config.robot.radius_m,
        ]
        .into_iter()
        .all(|q| {
            (q - from).length() < ctx.config.robot.radius_m + area.cell_m()
                || area.cell_of(q).is_some_and(|i| area.is_seen(i))
        })
    })
}

/// Clearance for what the robot doubts on a straight path from `from` to `to`, metres, added
/// to its radius: [`SafetyConfig::clearance_sigmas`] standard deviations of the corner
/// sensor's position σ, plus the pose doubt's sweep along the path
/// ([`crate::localisation::clearance_margin_m`], which turns the doubt into metres through
/// the localiser's [`crate::localisation::doubt_margin`]). Zero for a robot without noise.
pub fn clearance_margin_m(ctx: &StrategyContext<'_>, from: Vec2, to: Vec2) -> f64 {
    let k = ctx.config.safety.clearance_sigmas.max(0.0);
    let map_m = if ctx.config.sensing.corner_sigma_m.is_finite() {
        k * ctx.config.sensing.corner_sigma_m.max(0.0)
    } else {
        0.0
    };
    map_m
        + crate::localisation::clearance_margin_m(
            &ctx.uncertainty,
            &ctx.config.motion.odometry,
            ctx.config.safety.clearance_sigmas,
            from,
            to,
            ctx.robot.heading_rad,
            (from - ctx.robot.position).length() < 1e-9,
        )
}
