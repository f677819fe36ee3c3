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

pub use strategy::{Decision, Leg, Strategy, StrategyContext};
pub use strategy_state::StrategyState;

use crate::free_space::FreeSpace;
use crate::localisation::{Localiser, OdometryModel, observation_covariance};
use crate::observation::CornerObservation;
use crate::region::Region;
use crate::robot::{Move, PoseUncertainty, RobotConfig};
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
    /// What the explorer believes about its odometry noise (see [`crate::localisation`]).
    /// Default: perfect odometry, no drift, no pose correction (the thesis setting).
    pub odometry: OdometryModel,
    /// Standard deviations of pose uncertainty added to the robot's radius on every path
    /// check ([`crate::localisation::clearance_margin_m`]). Default 2.
    pub clearance_sigmas: f64,
    /// What the explorer believes about its corner sensor: σ of a corner's position, metres.
    /// Adds `clearance_sigmas` × this to every path's clearance. Default 0 (exact, the thesis).
    pub corner_sigma_m: f64,
    /// What the explorer believes about its corner sensor's bearings: σ, radians. A sight
    /// line to a corner seen with it is off sideways by σ·d at distance d, so it must cross a
    /// construction line that much further inside its ends to count against it. Default 0.
    pub corner_bearing_sigma_rad: f64,
    /// Which floor a path may cross. Default [`PathRule::CertifiedOrSeen`].
    pub path_rule: PathRule,
    /// Margin the free-space certificate keeps from the sides joining two corners, metres
    /// ([`FreeSpace::with_corner_side_margin`]). Default 0 (the corner sensor, whose map holds
    /// those walls as obstacle lines).
    pub free_corner_side_margin_m: f64,
    /// Growth of that margin per metre of range
    /// ([`FreeSpace::with_corner_side_margin_per_m`]). Default 0 (exact bearings).
    pub free_corner_side_margin_per_m: f64,
    /// Share of its range by which the free-space certificate pulls every corner towards the
    /// camera ([`FreeSpace::with_depth_shrink`]). Default 0 (the corner sensor's ranges).
    pub free_depth_shrink_fraction: f64,
    /// Rotation before a drive above which a robot that doubts its odometry turns, looks and
    /// corrects its heading before it drives (see [`Explorer::next_move`]), radians. Default
    /// 0.1 (≈ 6°); infinity never splits a move. No effect with perfect odometry.
    pub look_before_drive_rad: f64,
    /// Largest rotation a robot that doubts its odometry makes without a view (see
    /// [`Explorer::next_move`]), radians. Default π/4; infinity turns in one go.
    pub rotation_step_rad: f64,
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

impl Default for ExplorerConfig {
    fn default() -> Self {
        Self {
            robot: RobotConfig::default(),
            map: WorldMapConfig::default(),
            scan_views: 16,
            scan_step_rad: 24f64.to_radians(),
            observation_sigma_m: 0.01,
            odometry: OdometryModel::default(),
            clearance_sigmas: 2.0,
            corner_sigma_m: 0.0,
            corner_bearing_sigma_rad: 0.0,
            path_rule: PathRule::CertifiedOrSeen,
            free_corner_side_margin_m: 0.0,
            free_corner_side_margin_per_m: 0.0,
            free_depth_shrink_fraction: 0.0,
            look_before_drive_rad: 0.1,
            rotation_step_rad: std::f64::consts::FRAC_PI_4,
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
}

impl Explorer {
    /// An explorer that believes it starts at `start` (the origin of its map frame) in `region`.
    pub fn new(config: ExplorerConfig, region: Region, start: Pose) -> Self {
        let mut free = FreeSpace::new(&region, FREE_CELL_M, 0.0)
            .with_corner_side_margin(config.free_corner_side_margin_m)
            .with_corner_side_margin_per_m(config.free_corner_side_margin_per_m)
            .with_depth_shrink(config.free_depth_shrink_fraction);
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
            localiser: Localiser::new(),
            commanded: None,
            bumps: Vec::new(),
            pending_move: None,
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
            &self.config.odometry,
            self.config.observation_sigma_m,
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
        self.correct_pose(corners);
        let camera = self.camera_estimate();
        let in_world = place_corners(corners, camera);
        let doubt = self.localiser.doubt(&self.config.odometry);
        let pose_doubt = doubt.unwrap_or_default();
        self.free.add_station_view(
            crate::free_space::StationView {
                robot: self.robot_estimate.position,
                camera: camera.position,
                heading_rad: camera.heading_rad,
                fov_rad: self.config.robot.fov_rad,
                range_m: self.config.robot.range_m,
                body_radius_m: self.config.robot.radius_m,
                doubt_m: 2.0 * pose_doubt.position_sigma_m,
                doubt_rad: 2.0 * pose_doubt.heading_sigma_rad,
            },
            &in_world,
        );
        let sigma2 = self.config.observation_sigma_m.powi(2);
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
                .hypot(self.config.corner_bearing_sigma_rad.max(0.0)),
        };
        let update = self.map.integrate_uncertain(
            camera,
            sight_doubt,
            self.config.robot.fov_rad,
            self.config.robot.range_m,
            &observations,
        )?;
        self.localiser.observed(&update.observed, doubt);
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
            let noise_m = 4.0 * self.config.odometry.distance_sigma_fraction * commanded.drive_m;
            if measured.drive_m < commanded.drive_m - noise_m.max(0.02) {
                let after = measured.apply(&self.robot_estimate);
                let heading = self.robot_estimate.heading_rad + measured.rotate_rad;
                self.bumps
                    .push(after.position + Vec2::from_angle(heading) * self.config.robot.radius_m);
            }
        }
        if measured.is_valid() {
            self.robot_estimate = measured.apply(&self.robot_estimate);
            self.localiser.moved(measured, &self.config.odometry);
        }
        if (self.robot_estimate.position - before).length() > 1e-9 || self.path.len() == 1 {
            self.map.add_body_path(
                before,
                self.robot_estimate.position,
                self.config.robot.radius_m * BODY_FRACTION,
            );
            // The floor the body swept is free, up to where the estimate may be wrong.
            let certain_m = self.config.robot.radius_m
                - self.config.clearance_sigmas * self.localiser.uncertainty().position_sigma_m;
            if certain_m > 0.0 {
                self.free
                    .add_disc_path(before, self.robot_estimate.position, certain_m);
            }
        }
        self.path.push(self.robot_estimate);
    }

    /// The next move: the rest of the initial scan, then whatever `strategy` decides. `None`
    /// ends the exploration, with the reason.
    ///
    /// A robot that doubts its odometry executes a decided move in legs, each followed by a
    /// view that corrects its pose. Deviation from the thesis, whose moves are rotate, drive,
    /// turn, then one view:
    /// - **It looks before it drives.** A rotation's error (σ per radian turned) grows into a
    ///   sideways error of σ·|ρ|·r over the drive that follows, and this is where the noisy
    ///   runs met walls (`basic`, 1 cm and 2 %, seed 1: a 126° rotation 2.9 σ off became
    ///   0.15 m sideways over 1.2 m). A rotation above
    ///   [`ExplorerConfig::look_before_drive_rad`] is executed and looked at first.
    /// - **It turns in steps.** A rotation or final turn above
    ///   [`ExplorerConfig::rotation_step_rad`] is made in steps of at most that, so the
    ///   heading doubt a view must resolve stays small: at 5 % a 155° turn is 7.7° of σ, whose
    ///   wide matching gate paired corners wrongly and lost the robot (4 m off, `basic`, seed
    ///   2).
    ///
    /// The first leg ([`Leg::First`]) is the decision; every later leg ([`Leg::Continued`])
    /// is planned again from the corrected estimate towards the same target pose, a drive only
    /// while its path still passes the map's checks with the corrected uncertainty — if not,
    /// or after [`MAX_LEGS`] legs, the strategy decides afresh.
    pub fn next_move(&mut self, strategy: &mut dyn Strategy) -> Result<Decision, Termination> {
        if self.scan_remaining > 0 {
            self.scan_remaining -= 1;
            let decision = initial_scan::next_scan_move(self.config.scan_step_rad);
            self.commanded = Some(decision.mv);
            return Ok(decision);
        }
        if let Some(pending) = self.pending_move.take()
            && let Some(leg) = self.next_leg(pending)
        {
            self.commanded = Some(leg.mv);
            return Ok(leg);
        }
        let ctx = self.context();
        let mut decision = strategy.decide(&ctx)?;
        let mv = decision.mv;
        let step = self.config.rotation_step_rad;
        if !self.config.odometry.is_perfect()
            && ((mv.drive_m > 0.0 && mv.rotate_rad.abs() > self.config.look_before_drive_rad)
                || mv.rotate_rad.abs() > step
                || mv.turn_rad.abs() > step)
        {
            let mut rest = decision.clone();
            rest.considered = Vec::new();
            let first = PendingMove {
                decision: rest,
                target: mv.apply(&self.robot_estimate),
                legs: 0,
            };
            if let Some(leg) = self.next_leg(first) {
                decision.mv = leg.mv;
                decision.leg = strategy::Leg::First;
            }
        }
        self.commanded = Some(decision.mv);
        Ok(decision)
    }

    /// What a strategy may see now.
    fn context(&self) -> StrategyContext<'_> {
        StrategyContext {
            config: &self.config,
            region: &self.region,
            map: &self.map,
            free: &self.free,
            robot: self.robot_estimate,
            views: &self.views,
            path: &self.path,
            uncertainty: self.localiser.uncertainty(),
            bumps: &self.bumps,
        }
    }

    /// The next leg of `pending` from the current (corrected) estimate, keeping the rest
    /// pending; `None` when nothing is left, the legs are used up, or the drive's path no
    /// longer passes the map's checks.
    fn next_leg(&mut self, pending: PendingMove) -> Option<Decision> {
        use vantage_geometry::angle_between;
        if pending.legs >= MAX_LEGS {
            return None;
        }
        let robot = self.robot_estimate;
        let target = pending.target;
        let step = self.config.rotation_step_rad.max(1e-3);
        let clamp = |a: f64| a.clamp(-step, step);
        let d = target.position - robot.position;
        let drive_m = d.length();
        // The first leg drives whatever the strategy decided; later ones skip what is left of
        // a drive the correction has all but done.
        let arrived_m = if pending.legs == 0 { 1e-9 } else { ARRIVED_M };
        let (mv, done) = if drive_m > arrived_m {
            let direction = d.y.atan2(d.x);
            let rotate = angle_between(robot.heading_rad, direction);
            if rotate.abs() > self.config.look_before_drive_rad {
                (Move::rotate(clamp(rotate)), false)
            } else {
                if !self.drive_passes(robot.position, target.position) {
                    return None;
                }
                let turn = angle_between(direction, target.heading_rad);
                let last = turn.abs() <= step;
                let mv = Move {
                    rotate_rad: rotate,
                    drive_m,
                    turn_rad: if last { turn } else { 0.0 },
                };
                (mv, last)
            }
        } else {
            let turn = angle_between(robot.heading_rad, target.heading_rad);
            if turn.abs() < 1e-9 {
                return None;
            }
            (Move::rotate(clamp(turn)), turn.abs() <= step)
        };
        if !mv.is_valid() {
            return None;
        }
        let mut decision = pending.decision.clone();
        decision.mv = mv;
        decision.leg = strategy::Leg::Continued;
        if !done {
            self.pending_move = Some(PendingMove {
                legs: pending.legs + 1,
                ..pending
            });
        }
        Some(decision)
    }

    /// True when a drive from `from` to `to` passes the map's checks now (the strategy found
    /// it safe when it decided; the pose has been corrected since).
    fn drive_passes(&self, from: Vec2, to: Vec2) -> bool {
        let safety_margin_m = candidates::CandidateConfig::default().safety_margin_m;
        match candidates::path_check(&self.context(), safety_margin_m, from, to) {
            candidates::PathCheck::Blocked => false,
            candidates::PathCheck::Certified => true,
            // The strategy found the floor seen when it planned; what is seen stays seen.
            candidates::PathCheck::Unproven => self.config.path_rule == PathRule::CertifiedOrSeen,
        }
    }
}

/// The rest of a decided move executed in legs (see [`Explorer::next_move`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct PendingMove {
    /// The decision, handed out again with each leg.
    decision: Decision,
    /// The robot pose the decision aims at (map frame).
    target: Pose,
    /// Legs handed out so far after the first.
    legs: usize,
}

/// Most legs after the first one decision is executed in (a correction could otherwise keep
/// moving the goal).
pub const MAX_LEGS: usize = 8;

/// A leg's target this close counts as reached, metres: what is left is only the turn.
const ARRIVED_M: f64 = 0.02;

/// The corners reported with a finite range and bearing, placed in the map frame from
/// `camera`.
fn place_corners(corners: &[CornerObservation], camera: Pose) -> Vec<Vec2> {
    corners
        .iter()
        .filter(|c| c.range_m.is_finite() && c.bearing_in_camera_rad.is_finite())
        .map(|c| camera.transform_point(c.point_in_camera()))
        .collect()
}
