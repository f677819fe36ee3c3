//! Planning over the whole known map (thesis §6.2): where the robot can go, how long it takes,
//! and which viewpoint anywhere reachable is worth the trip.
//!
//! | module | what |
//! |---|---|
//! | [`motion`] | the motion model: seconds per move (drive speed, turn rate, time per view) |

pub mod motion;

pub use motion::MotionModel;
