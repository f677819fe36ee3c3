//! The simulated robot behind the explorer's seams: [`Sensor`] and [`Motion`] implemented on
//! ground truth.
//!
//! [`SimRobotIo`] borrows the scene, the simulated robot and its camera for as long as the
//! explorer talks to them. Reading the sensor looks from the robot's *true* camera pose;
//! executing a move drives the true robot (bumper, odometry noise). What crosses to the
//! explorer is only what a real robot would report: corner observations or pixels, and the
//! odometry-measured move. The truth of the last move stays here
//! ([`SimRobotIo::last_outcome`]), for the metrics that watch the run.

use crate::robot::{MoveOutcome, SimRobot};
use crate::sensor::{CornerSensor, FloorSensor, FrameCamera};
use std::convert::Infallible;
use vantage_explorer::robot::{Move, RobotConfig};
use vantage_explorer::robot_io::{Motion, MotionReport, Reading, Sensor};
use vantage_scene::Scene;

/// The camera a simulated robot carries.
#[derive(Debug)]
pub enum SimCamera<'a> {
    /// The look-up table of Chapters 4–5: corners.
    Corners(&'a mut CornerSensor),
    /// The look-up table and the floor boundary of the same view.
    CornersAndFloor(&'a mut CornerSensor, &'a mut FloorSensor),
    /// The rendered images of Chapter 2: frames.
    Frames(&'a mut FrameCamera),
    /// Frames with their rows below the horizon, for the floor boundary too.
    FramesAndFloor(&'a mut FrameCamera),
}

/// A simulated robot in its scene, as the explorer sees a robot.
#[derive(Debug)]
pub struct SimRobotIo<'a> {
    scene: &'a Scene,
    robot: &'a mut SimRobot,
    camera: SimCamera<'a>,
    body: RobotConfig,
    last_outcome: Option<MoveOutcome>,
}

impl<'a> SimRobotIo<'a> {
    /// `robot` in `scene` with `camera` mounted as `body` says (camera offset).
    pub fn new(
        scene: &'a Scene,
        robot: &'a mut SimRobot,
        camera: SimCamera<'a>,
        body: RobotConfig,
    ) -> Self {
        Self {
            scene,
            robot,
            camera,
            body,
            last_outcome: None,
        }
    }

    /// What the last executed move really did (ground truth: for metrics only).
    pub fn last_outcome(&self) -> Option<MoveOutcome> {
        self.last_outcome
    }
}

impl Sensor for SimRobotIo<'_> {
    type Error = Infallible;

    fn read(&mut self) -> Result<Reading, Infallible> {
        let camera_in_world = self.body.camera_pose(&self.robot.true_pose());
        Ok(match &mut self.camera {
            SimCamera::Corners(c) => Reading::Corners(c.observe(self.scene, &camera_in_world)),
            SimCamera::CornersAndFloor(c, f) => Reading::CornersAndFloor(
                c.observe(self.scene, &camera_in_world),
                f.observe(self.scene, &camera_in_world),
            ),
            SimCamera::Frames(c) => Reading::Frame(c.capture(self.scene, &camera_in_world)),
            SimCamera::FramesAndFloor(c) => {
                let (lines, floor) = c.capture_with_floor(self.scene, &camera_in_world);
                Reading::FrameAndFloor(lines, floor)
            }
        })
    }
}

impl Motion for SimRobotIo<'_> {
    type Error = Infallible;

    fn execute(&mut self, mv: &Move) -> Result<MotionReport, Infallible> {
        let outcome = self.robot.execute(self.scene, mv);
        self.last_outcome = Some(outcome);
        Ok(MotionReport {
            odometry: outcome.odometry,
            bumped: outcome.collided,
        })
    }
}
