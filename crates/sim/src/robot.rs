//! The simulated robot: executes moves in the scene, with a bumper and odometry noise.
//!
//! A move is rotate, drive straight, turn (thesis §3.1). Rotations in place cannot hit anything
//! (the footprint is a disc). The drive is checked against every wall with the robot's radius;
//! a drive that would hit a wall stops at contact and counts as a collision (§5.5.1 notes a
//! limited field of view can lead a plan into an unseen obstacle). The odometry reports what the
//! wheels did, with the errors of the robot's [`OdometryModel`] (its data sheet, the same
//! model the explorer believes), drawn here with the robot's seeded random numbers.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, StandardNormal};
use serde::{Deserialize, Serialize};
use vantage_explorer::localisation::OdometryModel;
use vantage_explorer::robot::Move;
use vantage_geometry::{Pose, Vec2, disc_sweep_time_of_impact, wrap_angle};
use vantage_scene::Scene;

/// What executing a move did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveOutcome {
    /// The move as the wheel encoders measured it (what the explorer is told).
    pub odometry: Move,
    /// The move that really happened (drive shortened at a collision).
    pub executed: Move,
    /// True when the drive stopped at a wall.
    pub collided: bool,
}

/// The robot in the simulated world.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SimRobot {
    pose: Pose,
    radius_m: f64,
    noise: OdometryModel,
    rng: ChaCha8Rng,
}

/// A robot stopped at a wall stays this far short of contact, metres.
const CONTACT_GAP_M: f64 = 1e-4;

impl SimRobot {
    /// A robot at `start` (true pose).
    pub fn new(start: Pose, radius_m: f64, noise: OdometryModel, seed: u64) -> Self {
        Self {
            pose: start,
            radius_m,
            noise,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// The true pose (ground truth: for the simulator and metrics only).
    pub fn true_pose(&self) -> Pose {
        self.pose
    }

    /// Executes a move in the scene.
    pub fn execute(&mut self, scene: &Scene, mv: &Move) -> MoveOutcome {
        let heading = wrap_angle(self.pose.heading_rad + mv.rotate_rad);
        let dir = Vec2::from_angle(heading);
        let mut drive = mv.drive_m.max(0.0);
        let mut collided = false;
        if drive > 0.0 {
            let contact = scene
                .segments()
                .iter()
                .filter_map(|w| {
                    disc_sweep_time_of_impact(
                        self.pose.position,
                        dir,
                        drive,
                        self.radius_m,
                        &w.segment,
                    )
                })
                .fold(f64::INFINITY, f64::min);
            if contact < drive {
                drive = (contact - CONTACT_GAP_M).max(0.0);
                collided = true;
            }
        }
        let executed = Move {
            rotate_rad: mv.rotate_rad,
            drive_m: drive,
            turn_rad: if collided { 0.0 } else { mv.turn_rad },
        };
        self.pose = executed.apply(&self.pose);
        let odometry = self.measure(&executed);
        MoveOutcome {
            odometry,
            executed,
            collided,
        }
    }

    /// What the wheel encoders report for the executed move `m`: each component with a
    /// Gaussian error of the model's σ (none for a zero component), the biases divided out
    /// (the robot really moves `1 + bias` times what it reports), and the heading slip of the
    /// drive added to the turn.
    fn measure(&mut self, m: &Move) -> Move {
        let mut noisy = |value: f64, sigma: f64| -> f64 {
            if sigma > 0.0 && value != 0.0 {
                Normal::new(0.0, sigma)
                    .map(|n| value + n.sample(&mut self.rng))
                    .unwrap_or(value)
            } else {
                value
            }
        };
        let n = self.noise;
        let r = n.rotation_sigma_rad_per_rad.max(0.0);
        let d = n.distance_sigma_fraction.max(0.0);
        let bias_r = 1.0 + n.rotation_bias_rad_per_rad;
        let bias_d = 1.0 + n.distance_bias_fraction;
        let rotate_rad = noisy(m.rotate_rad / bias_r, r * m.rotate_rad.abs());
        let drive_m = noisy(m.drive_m / bias_d, d * m.drive_m).max(0.0);
        let mut turn_rad = noisy(m.turn_rad / bias_r, r * m.turn_rad.abs());
        let slip = n.heading_sigma_rad_per_m.max(0.0) * m.drive_m;
        if slip > 0.0 {
            turn_rad = noisy(turn_rad, slip);
        }
        Move {
            rotate_rad,
            drive_m,
            turn_rad,
        }
    }
}

/// The move a robot with odometry `model` really executes when `commanded` is asked for and
/// odometry reports `commanded` (a camera run's robot, which drives blind): the biases
/// applied, and one standard normal draw from `rng` per error term, scaled by the model's σ.
pub fn executed_with_errors<R: rand::Rng>(
    model: &OdometryModel,
    commanded: &Move,
    rng: &mut R,
) -> Move {
    let mut n = || -> f64 { StandardNormal.sample(rng) };
    let d = commanded.drive_m;
    let bias_d = 1.0 + model.distance_bias_fraction;
    let bias_r = 1.0 + model.rotation_bias_rad_per_rad;
    Move {
        rotate_rad: commanded.rotate_rad * bias_r
            + n() * model.rotation_sigma_rad_per_rad * commanded.rotate_rad.abs(),
        drive_m: (d * bias_d + n() * model.distance_sigma_fraction * d).max(0.0),
        turn_rad: commanded.turn_rad * bias_r
            + n() * model.rotation_sigma_rad_per_rad * commanded.turn_rad.abs()
            + n() * model.heading_sigma_rad_per_m * d,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_scene::builtin;

    #[test]
    fn drive_into_wall_stops_at_contact() {
        let scene = builtin::basic(builtin::BASIC_SEED);
        let mut robot = SimRobot::new(
            Pose::new(1.0, 0.8, -std::f64::consts::FRAC_PI_2),
            0.25,
            OdometryModel::default(),
            1,
        );
        let out = robot.execute(
            &scene,
            &Move {
                rotate_rad: 0.0,
                drive_m: 2.0,
                turn_rad: 0.0,
            },
        );
        assert!(out.collided);
        assert!((robot.true_pose().position.y - 0.25).abs() < 1e-3);
        assert!(scene.clearance(robot.true_pose().position) >= 0.25 - 1e-9);
        let free = robot.execute(
            &scene,
            &Move {
                rotate_rad: std::f64::consts::PI,
                drive_m: 1.0,
                turn_rad: 0.0,
            },
        );
        assert!(!free.collided);
        assert_eq!(free.odometry, free.executed);
    }

    #[test]
    fn zero_noise_changes_nothing() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let m = Move {
            rotate_rad: 0.3,
            drive_m: 0.1,
            turn_rad: -0.2,
        };
        assert_eq!(
            executed_with_errors(&OdometryModel::default(), &m, &mut rng),
            m
        );
    }
}
