//! `random-walk`: a seeded random safe move each step — the floor every strategy should beat.
//!
//! Each decision draws up to [`TRIES`] moves (direction uniform on the circle, length uniform
//! in [[`MIN_STEP_M`], [`MAX_STEP_M`]]) and takes the first that the shared safety rule
//! accepts, facing the direction of travel. The walk ends with [`Termination::NoCandidate`]
//! when no draw is safe, and with [`Termination::MaxMoves`] after its budget of moves.

use crate::exploration::Termination;
use crate::exploration::safety::path_is_safe;
use crate::exploration::strategy::{Decision, Strategy, StrategyContext};
use crate::robot::Move;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vantage_geometry::Vec2;

/// Draws per decision before giving up.
pub const TRIES: usize = 64;
/// Shortest drawn move, metres.
pub const MIN_STEP_M: f64 = 0.3;
/// Longest drawn move, metres (about the thesis' largest candidate move, 1.2 m, doubled).
pub const MAX_STEP_M: f64 = 2.5;
/// Moves of the walk when none is given.
pub const DEFAULT_BUDGET: usize = 300;

/// The random walk.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct RandomWalk {
    rng: ChaCha8Rng,
    budget: usize,
    moves: usize,
}

impl RandomWalk {
    /// A walk of at most `budget` moves drawn from `seed`.
    pub fn new(seed: u64, budget: usize) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5A11_0BAD),
            budget,
            moves: 0,
        }
    }
}

impl Strategy for RandomWalk {
    fn save_state(&self) -> Option<crate::exploration::StrategyState> {
        Some(crate::exploration::StrategyState::RandomWalk(Box::new(
            self.clone(),
        )))
    }

    fn name(&self) -> &str {
        "random-walk"
    }

    fn decide(&mut self, ctx: &StrategyContext<'_>) -> Result<Decision, Termination> {
        if self.moves >= self.budget {
            return Err(Termination::MaxMoves);
        }
        let robot = ctx.robot.position;
        let mut chosen = None;
        for _ in 0..TRIES {
            let heading = self
                .rng
                .random_range(-std::f64::consts::PI..std::f64::consts::PI);
            let r = self.rng.random_range(MIN_STEP_M..MAX_STEP_M);
            let to = robot + Vec2::from_angle(heading) * r;
            if path_is_safe(ctx, robot, to) {
                chosen = Some((heading, r, to));
                break;
            }
        }
        let Some((heading, r, to)) = chosen else {
            return Err(Termination::NoCandidate);
        };
        self.moves += 1;
        Ok(Decision {
            mv: Move::towards(&ctx.robot, heading, r, heading),
            label: "random-walk".into(),
            target: Some(to),
            candidates: 1,
            ..Decision::default()
        })
    }
}
