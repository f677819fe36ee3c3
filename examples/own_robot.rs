//! Your own robot under the explorer: implement `Sensor` and `Motion`, hand the robot to
//! `robot_io::explore`. Run with `cargo run --release --example own_robot`.
//!
//! The stand-in robot stands in a hand-made 8 m × 6 m room with a free-standing wall. Its
//! "corner detector" reports every wall end inside its field of view and range that no wall
//! hides (bearing and range in the camera frame, §4.4); its wheels drive exactly and stop at
//! contact. It explores until the joint strategy's stopping rule ends the run (or 200 moves).
//! Replace `read` and `execute` with your camera and your motors; the rest stays.

use std::convert::Infallible;
use vantage::explorer::exploration::strategies::{Measure, ViewImprovement};
use vantage::explorer::exploration::{Explorer, ExplorerConfig};
use vantage::explorer::observation::CornerObservation;
use vantage::explorer::robot::{Move, RobotConfig};
use vantage::explorer::robot_io::{Explored, FrontEnd, explore};
use vantage::explorer::robot_io::{Motion, MotionReport, Reading, Sensor};
use vantage::explorer::{geometry as g, region::Region};

/// The room's four corners, then the ends of its free-standing wall, metres.
pub const CORNERS: [[f64; 2]; 6] = [[0., 0.], [8., 0.], [8., 6.], [0., 6.], [4., 1.8], [4., 4.2]];

/// A robot that knows its room's walls: a perfect corner detector on perfect wheels.
pub struct StandInRobot {
    walls: Vec<g::Segment>,
    body: RobotConfig,
    pose_in_room: g::Pose,
}

impl Sensor for StandInRobot {
    type Error = Infallible;

    fn read(&mut self) -> Result<Reading, Infallible> {
        let camera = self.body.camera_pose(&self.pose_in_room);
        // Nothing crosses the sight line to `corner` short of its ends.
        let sees = |corner: g::Vec2| {
            let sight = g::Segment::new(camera.position, corner);
            let gap = |hit: g::SegmentHit| hit.t.min(1.0 - hit.t) * sight.length() < 1e-6;
            let clear = |w| g::segments_intersection(&sight, w, 0.0).is_none_or(gap);
            self.walls.iter().all(clear)
        };
        let seen = CORNERS.map(g::Vec2::from).into_iter().filter_map(|corner| {
            let range_m = (corner - camera.position).length();
            let bearing_in_camera_rad = camera.bearing_to(corner);
            let in_view = bearing_in_camera_rad.abs() <= self.body.fov_rad / 2.0;
            (range_m <= self.body.range_m && in_view && sees(corner)).then_some(CornerObservation {
                bearing_in_camera_rad,
                range_m,
            })
        });
        Ok(Reading::Corners(seen.collect()))
    }
}

impl Motion for StandInRobot {
    type Error = Infallible;

    fn execute(&mut self, mv: &Move) -> Result<MotionReport, Infallible> {
        let (start, radius_m) = (self.pose_in_room.position, self.body.radius_m);
        let direction = g::Vec2::from_angle(self.pose_in_room.heading_rad + mv.rotate_rad);
        let contact = |w| g::disc_sweep_time_of_impact(start, direction, mv.drive_m, radius_m, w);
        let hits_m = self.walls.iter().filter_map(contact);
        let contact_m = hits_m.fold(f64::INFINITY, f64::min);
        let (bumped, mut odometry) = (contact_m < mv.drive_m, *mv);
        if bumped {
            (odometry.drive_m, odometry.turn_rad) = ((contact_m - 1e-3).max(0.0), 0.0);
        }
        self.pose_in_room = odometry.apply(&self.pose_in_room);
        Ok(MotionReport { odometry, bumped })
    }
}

/// Explores the room with the joint strategy (Ch 5) for at most `max_moves` decided moves.
pub fn explore_room(max_moves: usize) -> Result<(Explorer, Explored), Box<dyn std::error::Error>> {
    let c = CORNERS.map(g::Vec2::from);
    let sides = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5)];
    let config = ExplorerConfig::default();
    let mut robot = StandInRobot {
        walls: sides.map(|(a, b)| g::Segment::new(c[a], c[b])).to_vec(),
        body: config.robot,
        pose_in_room: g::Pose::new(1.5, 3.0, 0.0),
    };
    let mut explorer = Explorer::new(config, Region::new(c[..4].to_vec()), robot.pose_in_room);
    let mut strategy = ViewImprovement::new(Measure::Joint);
    let mut front_end = FrontEnd::corners_only();
    let (robot, front) = (&mut robot, &mut front_end);
    let explored = explore(&mut explorer, &mut strategy, robot, front, max_moves)?;
    Ok((explorer, explored))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (explorer, explored) = explore_room(200)?;
    println!("{explored:?}; the corners it mapped:");
    for f in explorer.map().features() {
        println!("({:.2}, {:.2}) m", f.position.x, f.position.y);
    }
    Ok(())
}
