//! The robot's side of Vantage — everything the explorer knows and decides.
//!
//! This crate follows the pipeline of the thesis (Gartshore 2005, Figure 1.1) from observations
//! to the next move:
//!
//! | module | thesis | what |
//! |---|---|---|
//! | [`observation`] | §1.4, §4.4; F.1–F.3 | what a sensor hands the explorer: vertical edges seen from a pose, and where the floor meets the walls |
//! | [`robot`] | §2.2, §3.1 | the robot's own geometry (radius, camera offset, field of view, range) and its moves |
//! | [`robot_io`] | Fig 1.1 | the seams a robot implements: [`robot_io::Sensor`] (corners or frames, with or without the floor) and [`robot_io::Motion`] |
//! | [`region`] | §4.1 | the explorable region, the mission's one restriction |
//! | [`vision`] | Ch 2 | map building from camera images: edges, camera model, accumulator, features, pose |
//! | [`world_map`] | §4.2, eq 2.13, eq 4.1 | world features, the triangulated mesh, construction lines and Co; free rays and wall faces of the floor boundary |
//! | [`free_space`] | — (ours) | floor proven free by the fans of lines of sight and by the floor boundary, for safe paths |
//! | [`view_memory`] | §4.3.1, §4.3.2 | obstacle histograms and the seen-area histogram |
//! | [`measures`] | eq 4.2–4.4, eq 5.1, §5.2.1 | Io, Ia, Ip, joint improvement IJ, obstacle importance Oi |
//! | [`exploration`] | §4.4, Ch 5 | the explorer loop: initial scan, candidates, strategies, stopping |
//! | [`nbv`] | Ch 3, eq 3.1–3.41, App. A | next-best viewpoint round a corner, through openings; σθ |
//! | [`planning`] | §6.2 | the whole-map planner: a path layer over the floor the path rule lets the robot cross, the motion model, viewpoints anywhere reachable weighed against the time to reach them |
//!
//! The crate has no dependency on the simulator or the scenes: ground truth
//! (`vantage_scene::Scene`) cannot be named here, so no planner can read it by accident. A real
//! robot plugs in by implementing [`robot_io::Sensor`] (corner observations or camera frames)
//! and [`robot_io::Motion`] (executing [`robot::Move`]s), and hands them to
//! [`robot_io::explore`].

pub mod exploration;
pub mod free_space;
pub mod fuzzing;
pub mod linalg;
pub mod localisation;
pub mod measures;
pub mod nbv;
pub mod observation;
pub mod planning;
pub mod region;
pub mod robot;
pub mod robot_io;
pub mod serde_pairs;
pub mod view_memory;
pub mod vision;
pub mod world_map;

pub use vantage_geometry as geometry;
