//! The explorer: the robot's loop of observe → update the world map → decide the next move
//! (thesis Figure 1.1, Chapters 4 and 5).
//!
//! The explorer sees only what a sensor reports ([`crate::observation`]) and its own odometry;
//! it keeps its pose estimate, the world map and its history, and asks a [`Strategy`] for each
//! move after the initial scan (§4.4: 16 views 24° apart, rotating on the spot; the camera's
//! offset from the rotation centre gives the baseline).

pub mod candidates;
pub mod config;
pub mod initial_scan;
mod legs;

pub use legs::MAX_LEGS;
use legs::PendingMove;
pub mod safety;
pub mod stopping;
pub mod strategies;
pub mod strategy;
pub mod strategy_state;

pub use config::{DataSheet, ExplorerConfig, MotionConfig, SensingConfig, SensorKind};
pub use safety::{PathRule, SafetyConfig};
pub use strategy::{Decision, Leg, Strategy, StrategyContext};
pub use strategy_state::StrategyState;

use crate::free_space::FreeSpace;
use crate::localisation::{Localiser, VIEW_DOUBT_SIGMAS, doubt_margin, observation_covariance};
use crate::observation::{CornerObservation, FloorProfile};
use crate::region::Region;
use crate::robot::{Move, PoseUncertainty};
use crate::view_memory::ViewMemory;
use crate::world_map::{FeatureObservation, MapError, MapUpdate, WorldMap};
use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2};

/// Share of the robot's radius taken as certainly free along its path (the rest allows for
/// odometry error).
pub const BODY_FRACTION: f64 = 0.5;

/// Cell of the free-space certificate, metres.
pub const FREE_CELL_M: f64 = 0.05;

/// Cell of the free-space certificate with the floor boundary, metres. The certificate keeps
/// a cell's diagonal from a wall's face, and a certified path a cell's diagonal more, so
/// with 0.05 m cells a robot of 0.25 m radius needs a door of about 0.85 m; with 0.025 m
/// about 0.7 m. The floor lemma certifies cells right up to the faces, where the corner
/// lemmas' margins from sight lines dwarf the cell; their finer grid would cost without
/// gain.
pub const FLOOR_FREE_CELL_M: f64 = 0.025;

/// The free-space cell for `sensing`: [`FLOOR_FREE_CELL_M`] with the floor boundary, else
/// [`FREE_CELL_M`].
pub fn free_cell_m(sensing: &SensingConfig) -> f64 {
    if sensing.floor.is_some() {
        FLOOR_FREE_CELL_M
    } else {
        FREE_CELL_M
    }
}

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
    /// The time budget was reached (seconds of the run's motion model).
    MaxTime,
    /// No viewpoint anywhere in the map had a gain worth a trip (the whole-map planner).
    Complete,
    /// Viewpoints with gain remain, but the path rule reaches none of them (the whole-map
    /// planner).
    Unreachable,
}

/// The explorer's state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Explorer {
    config: ExplorerConfig,
    region: Region,
    map: WorldMap,
    free: FreeSpace,
    /// What has been seen and from where (§4.3), kept current with the map and the views.
    memory: ViewMemory,
    robot_estimate: Pose,
    /// Camera poses (estimated) of every view taken, in order.
    views: Vec<Pose>,
    /// Robot poses (estimated) after every move, starting with the start.
    path: Vec<Pose>,
    scan_remaining: usize,
    /// The pose uncertainty, each feature's anchor doubt, and the corrections made.
    localiser: Localiser,
    /// The move last handed out, to compare with what the odometry reports.
    #[serde(default)]
    commanded: Option<Move>,
    /// Where the robot's front touched something it did not have in its map (map frame).
    #[serde(default)]
    bumps: Vec<Vec2>,
    /// The rest of a move split into legs by [`Explorer::next_move`].
    #[serde(default)]
    pending_move: Option<PendingMove>,
    /// The floor profile of the latest view, when the camera reports one.
    #[serde(default)]
    last_floor: Option<FloorProfile>,
}

impl Explorer {
    /// An explorer that believes it starts at `start` (the origin of its map frame) in `region`.
    pub fn new(config: ExplorerConfig, region: Region, start: Pose) -> Self {
        let cell_m = free_cell_m(&config.sensing);
        let mut free = FreeSpace::new(&region, cell_m, 0.0)
            .with_corner_side_margin(config.safety.free_corner_side_margin_m)
            .with_corner_side_margin_per_m(config.safety.free_corner_side_margin_per_m)
            .with_depth_shrink(config.safety.free_depth_shrink_fraction)
            .with_bearing_ties(config.safety.free_bearing_tie_rad);
        if config.sensing.floor.is_some() {
            // The floor lemma closes the slivers the sight band closes for the corner sensor,
            // and certifies the floor up to a cell's diagonal from walls: the fans keep that
            // margin from their corner-to-corner sides too, so that no cell a wall crosses
            // is certified from both of its sides.
            let diagonal_m = cell_m * std::f64::consts::SQRT_2;
            free = free
                .without_sight_band()
                .with_corner_side_margin(config.safety.free_corner_side_margin_m.max(diagonal_m));
        }
        free.add_disc_path(start.position, start.position, config.robot.radius_m);
        Self {
            config,
            free,
            map: WorldMap::new(config.map),
            memory: ViewMemory::new(config.memory, &region),
            robot_estimate: start,
            views: Vec::new(),
            path: vec![start],
            scan_remaining: config.sensing.scan_views.saturating_sub(1),
            localiser: Localiser::new(),
            commanded: None,
            bumps: Vec::new(),
            pending_move: None,
            last_floor: None,
            region,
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

    /// The floor profile of the latest view, in its camera's frame (the camera pose is the
    /// last of [`Self::views`]); `None` when the camera reports no floor.
    pub fn last_floor(&self) -> Option<&FloorProfile> {
        self.last_floor.as_ref()
    }

    /// The view memory: obstacle and area histograms of every view so far (§4.3).
    pub fn memory(&self) -> &ViewMemory {
        &self.memory
    }

    /// Brings the view memory up to date with the map and the views: a cheap check when
    /// neither the obstacles nor the views changed since the last update.
    fn refresh_memory(&mut self) {
        self.memory
            .update(&self.region, &self.map, &self.views, &self.config.robot);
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

    /// The pose uncertainty since the last correction.
    pub fn uncertainty(&self) -> PoseUncertainty {
        self.localiser.uncertainty()
    }

    /// Contact points of drives the bumper stopped (map frame).
    pub fn bumps(&self) -> &[Vec2] {
        &self.bumps
    }

    /// Pose corrections made against the map so far.
    pub fn corrections(&self) -> usize {
        self.localiser.corrections()
    }

    /// The localiser: pose uncertainty, anchor doubts and corrections.
    pub fn localiser(&self) -> &Localiser {
        &self.localiser
    }

    /// Corrects the pose estimate against the map from the corners of the coming view (see
    /// [`Localiser::correct`]); true when it did. Only with an imperfect odometry model.
    fn correct_pose(&mut self, corners: &[CornerObservation]) -> bool {
        let robot = self.robot_estimate;
        let camera = self.camera_estimate();
        let observed = place_corners(corners, camera);
        let Some(corrected) = self.localiser.correct(
            &self.config.motion.odometry,
            self.config.sensing.observation_sigma_m,
            &self.map,
            robot,
            camera,
            &observed,
        ) else {
            return false;
        };
        self.robot_estimate = corrected;
        if let Some(last) = self.path.last_mut() {
            *last = self.robot_estimate;
        }
        true
    }

    /// True while the initial scan is not finished.
    pub fn scanning(&self) -> bool {
        self.scan_remaining > 0
    }

    /// Integrates what the camera reported from the current pose.
    pub fn observe(&mut self, corners: &[CornerObservation]) -> Result<MapUpdate, MapError> {
        self.observe_with_floor(corners, None)
    }

    /// Integrates the corners and, when the camera reports it, the floor boundary seen from
    /// the current pose: the floor lemma certifies the floor in front of the walls
    /// ([`FreeSpace::add_floor_view`]), and the free rays and wall faces enter the world map
    /// ([`WorldMap::integrate_floor`]) after the corners.
    pub fn observe_with_floor(
        &mut self,
        corners: &[CornerObservation],
        floor: Option<&FloorProfile>,
    ) -> Result<MapUpdate, MapError> {
        self.correct_pose(corners);
        let camera = self.camera_estimate();
        let in_world = place_corners(corners, camera);
        let doubt = self.localiser.doubt(&self.config.motion.odometry);
        let pose_doubt = doubt.unwrap_or_default();
        let view_margin = doubt_margin(&pose_doubt, VIEW_DOUBT_SIGMAS);
        let mapped: Vec<Vec2> = if self.config.safety.free_cut_at_mapped_corners {
            let range = self.config.robot.range_m;
            self.map
                .features_near_path(camera.position, camera.position, range)
                .map(|id| self.map.anchor(id))
                .collect()
        } else {
            Vec::new()
        };
        self.free.add_station_view_cut(
            crate::free_space::StationView {
                robot: self.robot_estimate.position,
                camera: camera.position,
                heading_rad: camera.heading_rad,
                fov_rad: self.config.robot.fov_rad,
                range_m: self.config.robot.range_m,
                body_radius_m: self.config.robot.radius_m,
                doubt_m: view_margin.position_m,
                doubt_rad: view_margin.heading_rad,
            },
            &in_world,
            &mapped,
        );
        if let Some(floor) = floor {
            self.free.add_floor_view(
                &camera,
                floor,
                &in_world,
                view_margin.position_m,
                view_margin.heading_rad,
            );
        }
        let sigma2 = self.config.sensing.observation_sigma_m.powi(2);
        let observations: Vec<FeatureObservation> = in_world
            .into_iter()
            .filter(|p| self.region.accepts_feature(*p))
            .map(|position| FeatureObservation {
                position,
                covariance: match doubt {
                    Some(u) => observation_covariance(sigma2, &u, camera.position, position),
                    None => [[sigma2, 0.0], [0.0, sigma2]],
                },
                confidence: None,
            })
            .collect();
        self.views.push(camera);
        // A sight line is off sideways by the heading doubt and the bearing's own error alike.
        let sight_doubt = PoseUncertainty {
            position_sigma_m: pose_doubt.position_sigma_m,
            heading_sigma_rad: pose_doubt
                .heading_sigma_rad
                .hypot(self.config.sensing.corner_bearing_sigma_rad.max(0.0)),
        };
        let update = self.map.integrate_uncertain(
            camera,
            sight_doubt,
            self.config.robot.fov_rad,
            self.config.robot.range_m,
            &observations,
        )?;
        if let Some(floor) = floor {
            self.map.integrate_floor(&camera, floor, &pose_doubt);
        }
        self.last_floor = floor.cloned();
        self.localiser.observed(&update.observed, doubt);
        self.refresh_memory();
        Ok(update)
    }

    /// Updates the pose estimate with the move the odometry measured, and tells the world map
    /// where the robot's body has been (see [`WorldMap::add_body_path`]).
    pub fn apply_odometry(&mut self, measured: &Move) {
        let before = self.robot_estimate.position;
        if let Some(commanded) = self.commanded.take()
            && measured.is_valid()
            && commanded.drive_m > 0.0
        {
            // A drive the wheels cut short, beyond what odometry noise explains, ended at
            // contact: the bumper. Remember the contact point so no plan drives there again.
            let noise_m =
                4.0 * self.config.motion.odometry.distance_sigma_fraction * commanded.drive_m;
            if measured.drive_m < commanded.drive_m - noise_m.max(0.02) {
                let after = measured.apply(&self.robot_estimate);
                let heading = self.robot_estimate.heading_rad + measured.rotate_rad;
                self.bumps
                    .push(after.position + Vec2::from_angle(heading) * self.config.robot.radius_m);
            }
        }
        if measured.is_valid() {
            self.robot_estimate = measured.apply(&self.robot_estimate);
            self.localiser.moved(measured, &self.config.motion.odometry);
        }
        if (self.robot_estimate.position - before).length() > 1e-9 || self.path.len() == 1 {
            self.map.add_body_path(
                before,
                self.robot_estimate.position,
                self.config.robot.radius_m * BODY_FRACTION,
            );
            // The floor the body swept is free, up to where the estimate may be wrong.
            let certain_m = self.config.robot.radius_m
                - doubt_margin(
                    &self.localiser.uncertainty(),
                    self.config.safety.clearance_sigmas,
                )
                .position_m;
            if certain_m > 0.0 {
                self.free
                    .add_disc_path(before, self.robot_estimate.position, certain_m);
            }
        }
        self.path.push(self.robot_estimate);
    }
}

/// The corners reported with a finite range and bearing, placed in the map frame from
/// `camera`.
fn place_corners(corners: &[CornerObservation], camera: Pose) -> Vec<Vec2> {
    corners
        .iter()
        .filter(|c| c.range_m.is_finite() && c.bearing_in_camera_rad.is_finite())
        .map(|c| camera.transform_point(c.point_in_camera()))
        .collect()
}
