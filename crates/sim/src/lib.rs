//! The world side of Vantage: ground truth and the simulated robot.
//!
//! | module | thesis | what |
//! |---|---|---|
//! | [`import`] | — | importers of real maps (ROS/nav2, HouseExpo, bare images) and a generator of office plans |
//! | [`camera_run`] | Ch 2 | a simulated camera run through the vision map builder, and its ground-truth scores |
//! | [`render`] | §2.2–2.3 | what the camera sees: central scan lines or full RGB frames, seeded noise |
//! | [`scene`] | §4.1, §4.4, §5.4, §5.5, §3.5.4 | scenes: walls, explorable region, start pose; file format and built-ins |
//! | [`sensor`] | §1.4, §4.4, §2.2 | the corner look-up-table sensor, line of sight, the rendering camera |
//! | [`robot`] | §2.2, §3.1 | the simulated robot: moves, bumper, odometry noise |
//! | [`robot_io`] | Fig 1.1 | the simulated robot behind the explorer's `Sensor` and `Motion` traits |
//! | [`metrics`] | DESIGN.md §5 | available area, area seen, obstacles seen |
//! | [`oracle`] | — | the known-map bound of the benchmark (sees the whole map) |
//!
//! The explorer (`vantage_explorer`) does not depend on this crate; it is handed observations
//! (corners or pixels) made here, through its `robot_io` traits. Metrics read ground truth from
//! here too, separately from the explorer.

pub mod camera_run;
pub mod fuzzing;
pub mod import;
pub mod index;
pub mod metrics;
pub mod oracle;
pub mod render;
pub mod robot;
pub mod robot_io;
pub mod scene;
pub mod sensor;

pub use scene::{Scene, SceneError, Wall};
