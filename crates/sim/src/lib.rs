//! The world side of Vantage: ground truth and the simulated robot.
//!
//! | module | thesis | what |
//! |---|---|---|
//! | [`scene`] | §4.1, §4.4, §5.4, §5.5, §3.5.4 | scenes: walls, explorable region, start pose; file format and built-ins |
//!
//! The explorer (`vantage_explorer`) does not depend on this crate; it is handed observations
//! made here. Metrics read ground truth from here too, separately from the explorer.

pub mod scene;

pub use scene::{Scene, SceneError, Wall};
