//! The explorer's own pose uncertainty: how far odometry may have carried it from the truth,
//! how it corrects the drift against the world map, and how much clearance the planner keeps
//! for what is left.
//!
//! **Drift** ([`odometry`]). The thesis' corner experiments (Ch 4–5) assume perfect
//! odometry. A real robot's wheels report each drive with an error proportional to its length
//! and each rotation with an error proportional to its angle ([`OdometryModel`], the robot's
//! data sheet; the simulator draws its noise from the same model). Integrated move after
//! move, the heading error grows with the square root of the rotations, and every metre
//! driven with a wrong heading moves the position sideways.
//!
//! **Correction (our addition: Chapter 2's pose estimation, in the corner sensor's terms).**
//! The camera re-observes corners that are already in the map (established: seen at least
//! twice). Placed with the odometry pose, each lies a little away from its feature; the pose
//! correction is the maximum a posteriori estimate given the odometry prediction and those
//! residuals ([`update::map_update`]: one iterated extended-Kalman update of the pose, the
//! map held fixed). Matching comes first, and is where a naive corrector goes wrong:
//!
//! * **Rich views** (three or more corners): every pair of observations paired with two
//!   features as far apart proposes a rigid motion; the one that brings most observations
//!   onto distinct features wins ([`robust_fit::hypothesis_fit`], two-point RANSAC,
//!   exhaustive and so deterministic). Nearest-neighbour matching fails at a heading error of
//!   a few degrees, which moves a corner 3 m away past its neighbours.
//! * **Poor views** (one or two corners, most views of a 60° camera in `basic`): each
//!   observation is matched when exactly one feature lies within the 99 % Mahalanobis gate of
//!   its predicted residual, and no other observation claims it
//!   ([`matching::compatible_matches`]). A single corner then still fixes what it can — its
//!   own position — and leaves the rest to the prior. With corrections only from three
//!   corners, 60 % of views would go uncorrected and the heading error reach 20° after a few
//!   unobserved half-turns.
//!
//! A correction is refused when it is one the prior does not allow (χ² of 3 degrees of
//! freedom, 99.9 %) or when a match disagrees with the corrected pose beyond its own gate.
//! The posterior covariance becomes the new uncertainty. The residual covariance holds the
//! feature's own covariance, and a feature placed from a doubted pose carries that doubt
//! ([`observation_covariance`]: the position σ in every direction and the heading σ times
//! the range across the ray), so a correction against a feature mapped late in a drift does
//! not claim the accuracy of one mapped at the start. The map is not re-optimised (no SLAM
//! back end): drift accumulated before a corner was first seen stays in that corner.
//! [`Localiser`] holds the state: the uncertainty, each feature's anchor doubt, and the
//! corrections made.
//!
//! With a perfect odometry model (σd = σr = 0, the thesis setting and the default) the
//! explorer believes its odometry and never corrects: its results are those of the thesis
//! experiments, bit for bit.
//!
//! **Clearance** ([`clearance`]). A path is checked with the robot's radius, the fixed safety
//! margin, and `k` standard deviations of where the robot may really be at the end of the
//! move ([`clearance_margin_m`]). What `k` σ of doubt means in metres is one function,
//! [`doubt_margin`], which the free-space certificates of the views ask too.

pub mod clearance;
mod localiser;
pub mod matching;
pub mod odometry;
pub mod robust_fit;
pub mod update;

pub use crate::robot::PoseUncertainty;
pub use clearance::{DoubtMargin, VIEW_DOUBT_SIGMAS, clearance_margin_m, doubt_margin};
pub use localiser::{Localiser, observation_covariance};
pub use odometry::OdometryModel;
