//! The explorer: the robot's loop of observe → update the world map → decide the next move
//! (thesis Figure 1.1, Chapters 4 and 5).
//!
//! The explorer sees only what a sensor reports ([`crate::observation`]) and its own odometry;
//! it keeps its pose estimate, the world map and its history, and asks a [`Strategy`] for each
//! move after the initial scan (§4.4: 16 views 24° apart, rotating on the spot; the camera's
//! offset from the rotation centre gives the baseline).

pub mod candidates;
pub mod initial_scan;
pub mod stopping;
pub mod strategies;
pub mod strategy;
pub mod strategy_state;

pub use strategy::{Decision, Strategy, StrategyContext};
pub use strategy_state::StrategyState;

use crate::free_space::FreeSpace;
use crate::observation::CornerObservation;
use crate::region::Region;
use crate::robot::{Move, RobotConfig};
use crate::world_map::{FeatureObservation, MapError, MapUpdate, WorldMap, WorldMapConfig};
use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2};

/// Settings of the explorer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExplorerConfig {
    /// The robot's geometry and camera.
    pub robot: RobotConfig,
    /// The world map.
    pub map: WorldMapConfig,
    /// Views in the initial scan (§4.4: 16).
    pub scan_views: usize,
    /// Rotation between scan views, radians (§4.4: 24°).
    pub scan_step_rad: f64,
    /// Position standard deviation assumed for a corner observation when the sensor reports
    /// none, metres (the covariance floor of every observed feature). Default 0.01.
    pub observation_sigma_m: f64,
}

impl Default for ExplorerConfig {
    fn default() -> Self {
        Self {
            robot: RobotConfig::default(),
            map: WorldMapConfig::default(),
            scan_views: 16,
            scan_step_rad: 24f64.to_radians(),
            observation_sigma_m: 0.01,
        }
    }
}

/// Share of the robot's radius taken as certainly free along its path (the rest allows for
/// odometry error).
pub const BODY_FRACTION: f64 = 0.5;

/// Cell of the free-space certificate, metres.
pub const FREE_CELL_M: f64 = 0.05;

/// Why an exploration ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Termination {
    /// Only the initial scan was asked for.
    InitialScan,
    /// The best score stayed below the strategy's ε for its patience (the plateau rule).
    Converged,
    /// No feasible candidate was left.
    NoCandidate,
    /// The move budget was reached.
    MaxMoves,
    /// The distance budget was reached.
    MaxDistance,
}

/// The explorer's state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Explorer {
    config: ExplorerConfig,
    region: Region,
    map: WorldMap,
    free: FreeSpace,
    robot_estimate: Pose,
    /// Camera poses (estimated) of every view taken, in order.
    views: Vec<Pose>,
    /// Robot poses (estimated) after every move, starting with the start.
    path: Vec<Pose>,
    scan_remaining: usize,
}

impl Explorer {
    /// An explorer that believes it starts at `start` (the origin of its map frame) in `region`.
    pub fn new(config: ExplorerConfig, region: Region, start: Pose) -> Self {
        let mut free = FreeSpace::new(&region, FREE_CELL_M, 0.0);
        free.add_disc_path(start.position, start.position, config.robot.radius_m);
        Self {
            config,
            region,
            free,
            map: WorldMap::new(config.map),
            robot_estimate: start,
            views: Vec::new(),
            path: vec![start],
            scan_remaining: config.scan_views.saturating_sub(1),
        }
    }

    /// The settings.
    pub fn config(&self) -> &ExplorerConfig {
        &self.config
    }

    /// The world map.
    pub fn map(&self) -> &WorldMap {
        &self.map
    }

    /// The certified free space.
    pub fn free_space(&self) -> &FreeSpace {
        &self.free
    }

    /// The explorable region.
    pub fn region(&self) -> &Region {
        &self.region
    }

    /// The robot's pose estimate.
    pub fn robot_estimate(&self) -> Pose {
        self.robot_estimate
    }

    /// The camera's pose estimate.
    pub fn camera_estimate(&self) -> Pose {
        self.config.robot.camera_pose(&self.robot_estimate)
    }

    /// Camera poses of every view so far.
    pub fn views(&self) -> &[Pose] {
        &self.views
    }

    /// Robot poses after every move.
    pub fn path(&self) -> &[Pose] {
        &self.path
    }

    /// True while the initial scan is not finished.
    pub fn scanning(&self) -> bool {
        self.scan_remaining > 0
    }

    /// Integrates what the camera reported from the current pose.
    pub fn observe(&mut self, corners: &[CornerObservation]) -> Result<MapUpdate, MapError> {
        let camera = self.camera_estimate();
        let sigma2 = self.config.observation_sigma_m.powi(2);
        let in_world: Vec<Vec2> = corners
            .iter()
            .filter(|c| c.range_m.is_finite() && c.bearing_in_camera_rad.is_finite())
            .map(|c| camera.transform_point(c.point_in_camera()))
            .collect();
        self.free.add_view(camera.position, &in_world);
        let observations: Vec<FeatureObservation> = in_world
            .into_iter()
            .filter(|p| self.region.accepts_feature(*p))
            .map(|position| FeatureObservation {
                position,
                covariance: [[sigma2, 0.0], [0.0, sigma2]],
                confidence: None,
            })
            .collect();
        self.views.push(camera);
        self.map.integrate(
            camera,
            self.config.robot.fov_rad,
            self.config.robot.range_m,
            &observations,
        )
    }

    /// Updates the pose estimate with the move the odometry measured, and tells the world map
    /// where the robot's body has been (see [`WorldMap::add_body_path`]).
    pub fn apply_odometry(&mut self, measured: &Move) {
        let before = self.robot_estimate.position;
        if measured.is_valid() {
            self.robot_estimate = measured.apply(&self.robot_estimate);
        }
        if (self.robot_estimate.position - before).length() > 1e-9 || self.path.len() == 1 {
            self.map.add_body_path(
                before,
                self.robot_estimate.position,
                self.config.robot.radius_m * BODY_FRACTION,
            );
        }
        self.path.push(self.robot_estimate);
    }

    /// The next move: the rest of the initial scan, then whatever `strategy` decides. `None`
    /// ends the exploration, with the reason.
    pub fn next_move(&mut self, strategy: &mut dyn Strategy) -> Result<Decision, Termination> {
        if self.scan_remaining > 0 {
            self.scan_remaining -= 1;
            return Ok(initial_scan::next_scan_move(self.config.scan_step_rad));
        }
        let ctx = StrategyContext {
            config: &self.config,
            region: &self.region,
            map: &self.map,
            free: &self.free,
            robot: self.robot_estimate,
            views: &self.views,
            path: &self.path,
        };
        strategy.decide(&ctx)
    }
}
