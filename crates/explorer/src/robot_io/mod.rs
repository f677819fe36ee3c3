//! The robot's seams: what the explorer needs from a robot, as two traits.
//!
//! The explorer of Figure 1.1 needs two things from the machine it drives: what the camera
//! sees from where the robot stands ([`Sensor`]), and a body that executes a move and says how
//! far it really went ([`Motion`]). Everything else — the world map, free space, the pose
//! estimate, the strategies — lives in [`crate::exploration::Explorer`], which never learns
//! whether it is driving a simulator, a recorded data set or a real robot.
//!
//! ```text
//!            ┌──────────── Reading ────────────┐
//!  Sensor ───┤ Corners(bearing, range)         ├──► FrontEnd ──corners──► Explorer::observe
//!            │ Frame(scan lines) ─► VisionFrontEnd (Chapter 2)            │
//!            └─────────────────────────────────┘                         ▼
//!  Motion ◄──────────── Move (rotate, drive, turn; §3.1) ◄──── Explorer::next_move
//!     └──── MotionReport (odometry, bumper) ──────────────────► Explorer::apply_odometry
//! ```
//!
//! A [`Sensor`] reports either what the thesis' Chapters 4–5 assume — the obstacle corners
//! visible from the camera as a bearing and a range in the camera frame (§1.4, §4.4; a corner
//! detector on a real camera, or a laser scanner's line ends) — or raw camera frames, which the
//! explorer's own Chapter 2 front end ([`crate::vision::VisionFrontEnd`]) turns into such
//! corners. A camera that also finds where the floor meets the walls adds the view's floor
//! profile ([`Reading::CornersAndFloor`]): wall faces and free floor, from the same image. Frames carry no pose: the front end places them at the camera pose the explorer
//! believes in, which is the only pose a real robot has.
//!
//! # Implementing a robot
//!
//! 1. Describe its body and camera in [`crate::robot::RobotConfig`] (radius, camera offset,
//!    field of view, range) and start an [`Explorer`](crate::exploration::Explorer) with it.
//! 2. Implement [`Sensor::read`]: grab what the camera sees now and return
//!    [`Reading::Corners`] (bearings anticlockwise from the optical axis, ranges from the
//!    camera centre) or [`Reading::Frame`] (the image's central rows, §2.3).
//! 3. Implement [`Motion::execute`]: rotate by `rotate_rad`, drive `drive_m` straight, turn by
//!    `turn_rad`, stopping if the bumper touches something, and report the move as the wheel
//!    encoders measured it.
//! 4. Hand both to [`explore`], which loops look → decide → move → look until the strategy's
//!    stopping rule or a move budget ends the run (or call [`look`] and the explorer's
//!    `next_move` / `apply_odometry` yourself, to interleave your own bookkeeping).
//!
//! `examples/own_robot.rs` does this for a stand-in robot in a hand-made room.

mod drive;
mod perception;

pub use drive::{Explored, RobotError, explore};
pub use perception::{FrontEnd, FrontEndError, LookError, look};

use crate::observation::{CornerObservation, FloorProfile};
use crate::robot::Move;
use crate::vision::{FloorImage, ScanLines};

/// What a camera gives from the robot's current pose.
#[derive(Debug, Clone, PartialEq)]
pub enum Reading {
    /// The vertical edges (obstacle corners) in view, in the camera frame.
    Corners(Vec<CornerObservation>),
    /// The corners and the floor boundary of the same view (see
    /// [`crate::observation::floor`]).
    CornersAndFloor(Vec<CornerObservation>, FloorProfile),
    /// One image's central scan lines, for the Chapter 2 front end.
    Frame(ScanLines),
    /// One image's central scan lines and its rows below the horizon, for the Chapter 2
    /// front end and the floor-boundary detector.
    FrameAndFloor(ScanLines, FloorImage),
}

/// The robot's camera: what it sees from where the robot stands now.
pub trait Sensor {
    /// Why a reading failed (a dropped frame, a disconnected camera, an unreadable file).
    type Error: std::error::Error + Send + Sync + 'static;

    /// One reading from the current pose. The explorer calls it once at the start and once
    /// after every executed move.
    fn read(&mut self) -> Result<Reading, Self::Error>;
}

/// What executing a move did, as the robot itself measured it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionReport {
    /// The move as the wheel encoders measured it, in the robot frame: rotation and turn in
    /// radians anticlockwise, drive in metres.
    pub odometry: Move,
    /// True when the bumper stopped the drive short (the explorer also reads this from a
    /// drive shorter than commanded).
    pub bumped: bool,
}

/// The robot's body: executes moves and reports odometry.
pub trait Motion {
    /// Why a move could not be executed (motors off, emergency stop).
    type Error: std::error::Error + Send + Sync + 'static;

    /// Rotates by `mv.rotate_rad`, drives `mv.drive_m` straight ahead (stopping at contact),
    /// then turns by `mv.turn_rad` (thesis §3.1), and reports what odometry measured.
    fn execute(&mut self, mv: &Move) -> Result<MotionReport, Self::Error>;
}
