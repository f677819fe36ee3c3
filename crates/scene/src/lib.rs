//! Scenes: the ground truth a robot explores, where it comes from, and what it must satisfy.
//!
//! A scene is walls (polylines, metres), the explorable region (thesis §4.1) and the start pose.
//! This crate reads, writes, builds and checks them; it depends on the geometry crate only, so
//! the simulator, the benchmark and any tool that only needs floor plans can share it without
//! pulling in the explorer or the simulator.
//!
//! | module | thesis | what |
//! |---|---|---|
//! | [`scene`] | §4.1, §1.4, §4.4 | the [`Scene`] type: walls, region, start; its segments and vertices |
//! | [`error`] | — | [`SceneError`]: the source, the field and the reason |
//! | [`validate`] | — | what every accepted scene satisfies |
//! | [`format`](mod@format) | — | the TOML scene file format, read and written |
//! | [`builtin`] | §4.4, §5.4, §5.5, §3.5.4 | the thesis scenes, designed after its figures |
//! | [`import`] | — | importers of real maps (ROS/nav2, HouseExpo, bare images) and a generator of office plans |
//! | [`load`](mod@load) | — | [`load()`]: a scene by name: built-in, `generated:SEED`, map file or scene file |
//! | [`fuzzing`] | — | the fuzz targets' entry points for every reader of user files |
//!
//! Dependencies between the modules point one way: `scene` and `error` ← `validate` ← `format`,
//! `builtin`, `import` ← `load` (and `fuzzing`).

pub mod builtin;
pub mod error;
pub mod format;
pub mod fuzzing;
pub mod import;
pub mod load;
pub mod scene;
pub mod validate;

pub use error::SceneError;
pub use load::load;
pub use scene::{SAME_VERTEX_M, Scene, Wall, WallSegment};
