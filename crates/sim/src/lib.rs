//! The world side of Vantage: the simulated robot and sensors on a scene's ground truth.
//!
//! Scenes themselves — walls, region, start, their file format, the built-ins and the importers
//! of real maps — are the `vantage_scene` crate; this one moves a robot through them and
//! measures what it saw.
//!
//! | module | thesis | what |
//! |---|---|---|
//! | [`camera_run`] | Ch 2 | a simulated camera run (frames and poses, for the explorer's map builder to map), and the ground-truth scores of a vision map |
//! | [`floor_truth`] | — (ours), eq F.1 | the floor boundary's ground truth per ray, scores, random free poses |
//! | [`render`] | §2.2–2.3 | what the camera sees: central scan lines or full RGB frames, seeded noise |
//! | [`sensor`] | §1.4, §4.4, §2.2 | the corner look-up-table sensor, line of sight, the rendering camera |
//! | [`robot`] | §2.2, §3.1 | the simulated robot: moves, bumper, odometry noise |
//! | [`robot_io`] | Fig 1.1 | the simulated robot behind the explorer's `Sensor` and `Motion` traits |
//! | [`metrics`] | docs/design.md §5 | available area, area seen, obstacles seen |
//! | [`oracle`] | — | the known-map bound of the benchmark (sees the whole map) |
//! | [`index`] | — | a uniform-grid index of wall segments, so clearance and line-of-sight queries cost the walls nearby |
//!
//! The explorer (`vantage_explorer`) does not depend on this crate; it is handed observations
//! (corners or pixels) made here, through its `robot_io` traits. Metrics read the scene's
//! ground truth directly, separately from the explorer.

pub mod camera_run;
pub mod floor_truth;
pub mod index;
pub mod metrics;
pub mod oracle;
pub mod render;
pub mod robot;
pub mod robot_io;
pub mod sensor;
