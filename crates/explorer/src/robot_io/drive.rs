//! The exploration loop on a robot: look, decide, move, look again (Figure 1.1), through the
//! [`Sensor`] and [`Motion`] traits only.
//!
//! The initial scan's rotations and the later legs of a move split into legs
//! ([`Leg::Continued`]) do not count against the move budget: it counts decisions of the
//! strategy, as the simulator's runs do.

use super::{FrontEnd, LookError, Motion, Sensor, look};
use crate::exploration::{Explorer, Leg, Strategy, Termination};
use crate::robot::Move;

/// How an exploration on a robot ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Explored {
    /// Why it stopped.
    pub termination: Termination,
    /// Moves decided by the strategy (after the initial scan).
    pub strategy_moves: usize,
    /// Drives the bumper stopped.
    pub bumps: usize,
}

/// Why an exploration on a robot failed.
#[derive(Debug, thiserror::Error)]
pub enum RobotError<S, M> {
    /// A look failed.
    #[error(transparent)]
    Look(#[from] LookError<S>),
    /// The body could not execute a move.
    #[error("motion: {0}")]
    Motion(M),
    /// The strategy produced a move that is not finite or drives backwards.
    #[error("the strategy produced an invalid move {0:?}")]
    InvalidMove(Move),
}

/// Explores with `robot` until the strategy's stopping rule ends the run or `max_moves`
/// moves have been decided; the first view is taken here.
pub fn explore<R: Sensor + Motion + ?Sized>(
    explorer: &mut Explorer,
    strategy: &mut dyn Strategy,
    robot: &mut R,
    front_end: &mut FrontEnd,
    max_moves: usize,
) -> Result<Explored, RobotError<<R as Sensor>::Error, <R as Motion>::Error>> {
    look(explorer, robot, front_end)?;
    let mut explored = Explored {
        termination: Termination::MaxMoves,
        strategy_moves: 0,
        bumps: 0,
    };
    loop {
        let scanning = explorer.scanning();
        if !scanning && explored.strategy_moves >= max_moves {
            return Ok(explored);
        }
        let decision = match explorer.next_move(strategy) {
            Ok(d) => d,
            Err(termination) => {
                return Ok(Explored {
                    termination,
                    ..explored
                });
            }
        };
        if !decision.mv.is_valid() {
            return Err(RobotError::InvalidMove(decision.mv));
        }
        let report = robot.execute(&decision.mv).map_err(RobotError::Motion)?;
        explorer.apply_odometry(&report.odometry);
        if !scanning && decision.leg != Leg::Continued {
            explored.strategy_moves += 1;
        }
        explored.bumps += usize::from(report.bumped);
        look(explorer, robot, front_end)?;
    }
}
