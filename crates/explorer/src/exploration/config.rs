//! The explorer's settings, grouped by what they describe: the robot and how it moves, what its
//! sensor reports and how far to trust it, the world map and view memory, and safety.
//!
//! A robot integrator states what they know of their robot in a [`DataSheet`] (which sensor,
//! how noisy its corners and its odometry are) and gets the settings that fit from
//! [`ExplorerConfig::for_data_sheet`]: the explorer, not the harness that runs it, decides how a
//! noisy or a vision robot must behave.

use super::free_cell_m;
use super::safety::{PathRule, SafetyConfig};
use crate::localisation::OdometryModel;
use crate::observation::GroundPlane;
use crate::robot::RobotConfig;
use crate::view_memory::ViewMemoryConfig;
use crate::world_map::WorldMapConfig;
use serde::{Deserialize, Serialize};

/// Settings of the explorer.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExplorerConfig {
    /// The robot's geometry and camera.
    pub robot: RobotConfig,
    /// How the robot moves and what it believes of its odometry.
    pub motion: MotionConfig,
    /// The initial scan and what the explorer believes of its sensor.
    pub sensing: SensingConfig,
    /// The world map.
    pub map: WorldMapConfig,
    /// Resolution of the view memory (obstacle and area histograms, §4.3).
    pub memory: ViewMemoryConfig,
    /// Which paths are safe and how much clearance to keep.
    pub safety: SafetyConfig,
}

/// How the robot moves and what it believes of its odometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotionConfig {
    /// What the explorer believes about its odometry noise (see [`crate::localisation`]).
    /// Default: perfect odometry, no drift, no pose correction (the thesis setting).
    pub odometry: OdometryModel,
    /// Rotation before a drive above which a robot that doubts its odometry turns, looks and
    /// corrects its heading before it drives (see [`super::Explorer::next_move`]), radians. Default
    /// 0.1 (≈ 6°); infinity never splits a move. No effect with perfect odometry.
    pub look_before_drive_rad: f64,
    /// Largest rotation a robot that doubts its odometry makes without a view (see
    /// [`super::Explorer::next_move`]), radians. Default π/4; infinity turns in one go.
    pub rotation_step_rad: f64,
}

impl Default for MotionConfig {
    fn default() -> Self {
        Self {
            odometry: OdometryModel::default(),
            look_before_drive_rad: 0.1,
            rotation_step_rad: std::f64::consts::FRAC_PI_4,
        }
    }
}

/// The initial scan and what the explorer believes of its sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensingConfig {
    /// Views in the initial scan (§4.4: 16).
    pub scan_views: usize,
    /// Rotation between scan views, radians (§4.4: 24°).
    pub scan_step_rad: f64,
    /// Position standard deviation assumed for a corner observation when the sensor reports
    /// none, metres (the covariance floor of every observed feature). Default 0.01.
    pub observation_sigma_m: f64,
    /// σ of a corner's position, metres. Adds [`SafetyConfig::clearance_sigmas`] × this to
    /// every path's clearance. Default 0 (exact, the thesis).
    pub corner_sigma_m: f64,
    /// σ of a corner's bearing, radians. A sight line to a corner seen with it is off sideways
    /// by σ·d at distance d, so it must cross a construction line that much further inside its
    /// ends to count against it. Default 0.
    pub corner_bearing_sigma_rad: f64,
    /// The camera's geometry over the floor when it also reports the floor boundary (see
    /// [`crate::observation::floor`]); `None` for a camera that reports corners only (the
    /// thesis). Default `None`.
    pub floor: Option<GroundPlane>,
}

impl Default for SensingConfig {
    fn default() -> Self {
        Self {
            scan_views: 16,
            scan_step_rad: 24f64.to_radians(),
            observation_sigma_m: 0.01,
            corner_sigma_m: 0.0,
            corner_bearing_sigma_rad: 0.0,
            floor: None,
        }
    }
}

/// Which kind of sensor the robot carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SensorKind {
    /// A corner detector reporting the visible wall ends directly (the thesis' Ch 4–5 look-up
    /// table).
    #[default]
    Corners,
    /// Camera frames through the Chapter 2 pipeline: vertical edges, accumulator, features.
    Vision,
}

/// What a robot integrator states about their robot: its sensor and the noise of its corners
/// and odometry (standard deviations; zero for exact).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DataSheet {
    /// The sensor.
    pub sensor: SensorKind,
    /// σ of a corner's bearing, radians.
    pub corner_bearing_sigma_rad: f64,
    /// σ of a corner's range, metres.
    pub corner_range_sigma_m: f64,
    /// The odometry's noise.
    pub odometry: OdometryModel,
}

impl DataSheet {
    /// True when the sheet states any noise.
    pub fn is_noisy(&self) -> bool {
        !self.odometry.is_perfect()
            || self.corner_range_sigma_m > 0.0
            || self.corner_bearing_sigma_rad > 0.0
    }
}

/// Views of the vision sensor's initial scan, evenly round a full turn (§4.4 takes 16, 24°
/// apart).
///
/// Deviation: with 16 views a corner falls inside two or three fields of view, so at most
/// three view pairs can vote for it in the accumulator; with 32 views (11.25° apart) it is
/// inside five, and with the front end's pair window
/// ([`PAIR_WINDOW`](crate::vision::front_end::PAIR_WINDOW), where the measurements are) they
/// give up to ten pairs, the wider ones 12–15 cm apart.
pub const VISION_SCAN_VIEWS: usize = 32;

/// Share of its range by which the vision sensor's corners are pulled towards the camera
/// before they certify free floor ([`FreeSpace::with_depth_shrink`]): a triangulated corner's
/// depth error grows with its range, and one placed too deep carries the certificate past its
/// wall. Measured on the seven `basic` layouts, `hidden-room` and `complex` (docs/vision.md).
///
/// [`FreeSpace::with_depth_shrink`]: crate::free_space::FreeSpace::with_depth_shrink
pub const VISION_DEPTH_SHRINK: f64 = 0.1;

/// Bearings of the vision sensor's corners closer than this are one bearing to the free-space
/// certificate, radians (1°, about five pixels of the 320-pixel image): a far corner seen just
/// past the end of a near wall can swap order with that end under a pixel of error, and the
/// fan triangle to it then spans the wall's face (`basic:2`, move 220: the end at 111.0°
/// reported at 111.4°, past a far corner at 111.2°).
pub const VISION_BEARING_TIE_RAD: f64 = 1.0 * std::f64::consts::PI / 180.0;

impl ExplorerConfig {
    /// The default settings made to fit `sheet` (see [`Self::apply_data_sheet`]).
    pub fn for_data_sheet(sheet: &DataSheet) -> Self {
        let mut config = Self::default();
        config.apply_data_sheet(sheet);
        config
    }

    /// Makes these settings fit `sheet`. With the corner sensor and no noise nothing changes
    /// (the thesis setting).
    ///
    /// **Vision.** An initial scan of [`VISION_SCAN_VIEWS`] views; paths over certified free
    /// space only ([`PathRule::Certified`]): the vision map holds only the corners the
    /// accumulator has confirmed (`Cf > 0`, eq 2.13), far fewer than the corner sensor
    /// reports, so the seen-area rule, which trusts floor merely inside a field of view unless
    /// a *mapped* wall occludes it, drives through walls the map lacks. The certificate keeps a
    /// cell's diagonal from every side joining two corners (such a side may be a wall the map
    /// lacks) and pulls every corner [`VISION_DEPTH_SHRINK`] of its range towards the camera.
    ///
    /// **Noise.** The odometry noise becomes the explorer's belief (it then tracks its pose
    /// uncertainty, corrects against the map and keeps clearance for it). Corner noise becomes
    /// a corner position σ — the range σ and the bearing σ taken at a typical 3 m — kept as
    /// clearance and used as the observations' σ; sight lines must cross a construction line
    /// 2σ inside its ends, plus 2σ of the bearing times their length, to count against it.
    /// A noisy robot associates observations by the merge radius alone
    /// ([`WorldMapConfig::covariance_gate`]): a gate of a few σ of the covariance floor split
    /// noisy re-observations into duplicate features. It drives only over floor its corners
    /// prove empty, since the floor merely *seen* is placed from poses and sight lines it
    /// doubts, and its certificate keeps a cell's diagonal, plus 2σ of range and 2σ of bearing
    /// per metre, from every side joining two corners: such a side may be a thin wall its map
    /// lacks. Measurements: docs/reliability.md.
    ///
    /// A camera that also reports the floor boundary ([`SensingConfig::floor`]) drives only
    /// over floor it has proven free, whatever its noise (docs/floor.md).
    ///
    /// An explicit choice made after this call (a `--path-rule`, say) overrides it.
    pub fn apply_data_sheet(&mut self, sheet: &DataSheet) {
        let cell_diagonal_m = free_cell_m(&self.sensing) * std::f64::consts::SQRT_2;
        if sheet.sensor == SensorKind::Vision {
            self.sensing.scan_views = VISION_SCAN_VIEWS;
            self.sensing.scan_step_rad = std::f64::consts::TAU / VISION_SCAN_VIEWS as f64;
            self.safety.path_rule = PathRule::Certified;
            self.safety.free_corner_side_margin_m = cell_diagonal_m;
            self.safety.free_depth_shrink_fraction = VISION_DEPTH_SHRINK;
            self.safety.free_bearing_tie_rad = VISION_BEARING_TIE_RAD;
            self.safety.free_cut_at_mapped_corners = true;
        }
        if self.sensing.floor.is_some() {
            // With the floor boundary every path can be checked against floor the camera has
            // proven free, with margins from the ranges' σ and the pose's doubt. The other rule
            // then trusts floor a ray has seen, without those margins (docs/floor.md).
            self.safety.path_rule = PathRule::Certified;
        }
        self.motion.odometry = sheet.odometry;
        if sheet.is_noisy() {
            self.map.covariance_gate = false;
            self.safety.path_rule = PathRule::Certified;
            self.safety.free_corner_side_margin_m =
                self.safety.free_corner_side_margin_m.max(cell_diagonal_m);
        }
        let (range_sigma_m, bearing_sigma_rad) =
            (sheet.corner_range_sigma_m, sheet.corner_bearing_sigma_rad);
        let sigma_m = range_sigma_m.hypot(3.0 * bearing_sigma_rad);
        if sigma_m.is_finite() && sigma_m > 0.0 {
            self.sensing.corner_sigma_m = sigma_m;
            self.sensing.corner_bearing_sigma_rad = bearing_sigma_rad.max(0.0);
            self.sensing.observation_sigma_m = self.sensing.observation_sigma_m.max(sigma_m);
            self.map.crossing_margin_m = self.map.crossing_margin_m.max(2.0 * sigma_m);
            self.safety.free_corner_side_margin_m = self
                .safety
                .free_corner_side_margin_m
                .max(cell_diagonal_m + 2.0 * range_sigma_m);
            self.safety.free_corner_side_margin_per_m = self
                .safety
                .free_corner_side_margin_per_m
                .max(2.0 * bearing_sigma_rad);
        }
    }
}
