//! Deciding the next move and executing it in legs: the rest of the initial scan, the
//! strategy's decision, and — for a robot that doubts its odometry — the decision split into
//! legs, each planned again from the pose the view after the previous leg corrected.

use super::strategy::{Decision, Leg, Strategy, StrategyContext};
use super::{Explorer, Termination, initial_scan, safety};
use crate::robot::Move;
use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2};

impl Explorer {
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
            let decision = initial_scan::next_scan_move(self.config.sensing.scan_step_rad);
            self.commanded = Some(decision.mv);
            return Ok(decision);
        }
        if let Some(pending) = self.pending_move.take()
            && let Some(leg) = self.next_leg(pending)
        {
            self.commanded = Some(leg.mv);
            return Ok(leg);
        }
        // The body's path may have cleared lines since the last view.
        self.refresh_memory();
        let ctx = self.context();
        let mut decision = strategy.decide(&ctx)?;
        let mv = decision.mv;
        let step = self.config.motion.rotation_step_rad;
        if !self.config.motion.odometry.is_perfect()
            && ((mv.drive_m > 0.0
                && mv.rotate_rad.abs() > self.config.motion.look_before_drive_rad)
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
                decision.leg = Leg::First;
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
            memory: &self.memory,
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
        let step = self.config.motion.rotation_step_rad.max(1e-3);
        let clamp = |a: f64| a.clamp(-step, step);
        let d = target.position - robot.position;
        let drive_m = d.length();
        // The first leg drives whatever the strategy decided; later ones skip what is left of
        // a drive the correction has all but done.
        let arrived_m = if pending.legs == 0 { 1e-9 } else { ARRIVED_M };
        let (mv, done) = if drive_m > arrived_m {
            let direction = d.y.atan2(d.x);
            let rotate = angle_between(robot.heading_rad, direction);
            if rotate.abs() > self.config.motion.look_before_drive_rad {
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
        decision.leg = Leg::Continued;
        if !done {
            self.pending_move = Some(PendingMove {
                legs: pending.legs + 1,
                ..pending
            });
        }
        Some(decision)
    }

    /// True when a drive from `from` to `to` is safe now ([`safety::path_is_safe`]): the
    /// strategy found it safe when it decided, but the pose has been corrected since.
    fn drive_passes(&self, from: Vec2, to: Vec2) -> bool {
        safety::path_is_safe(&self.context(), from, to)
    }
}

/// The rest of a decided move executed in legs (see [`Explorer::next_move`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct PendingMove {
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
