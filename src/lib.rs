//! Vantage: autonomous exploration of unknown indoor scenes with one camera, after Gartshore,
//! *Autonomous Robotic Exploration of Unknown Environments* (University of Surrey, 2005), and a
//! workbench that measures exploration strategies against each other on real floor plans.
//!
//! The work is split along the thesis' pipeline (docs/design.md §1):
//!
//! | crate | side | what |
//! |---|---|---|
//! | [`geometry`] | both | poses, segments, intersections, the swept disc |
//! | [`scene`] | world | scenes (walls, region, start), their file format, built-ins, importers of real maps, [`scene::load`] |
//! | [`explorer`] | robot | observations, world map (Ch 4.2), next-best-view (Ch 3), exploration (Ch 4–5), map building (Ch 2) |
//! | [`sim`] | world | simulated robot and sensors, ground-truth metrics |
//! | this crate | user | runs, outputs, pictures and the `vantage` command |
//!
//! The explorer crate does not depend on the simulator, so nothing that plans can read ground
//! truth.

pub mod bench;
pub mod camera_mapping;
pub mod export;
pub mod named_strategy;
pub mod output;
pub mod plot;
pub mod recorded;
pub mod report;
pub mod run;
pub mod stats;

pub use vantage_explorer as explorer;
pub use vantage_geometry as geometry;
pub use vantage_scene as scene;
pub use vantage_sim as sim;
