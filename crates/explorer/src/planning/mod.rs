//! Planning over the whole known map (thesis §6.2): where the robot can go, how long it takes,
//! and which viewpoint anywhere reachable is worth the trip.
//!
//! | module | what |
//! |---|---|
//! | [`motion`] | the motion model: seconds per move (drive speed, turn rate, time per view) |
//! | [`occupancy_grid`] | free, unknown and occupied cells of what the explorer knows, and the frontiers between them |
//! | [`path_layer`] | traversable cells, shortest paths (Dijkstra) and paths smoothed to safe straight legs |
//! | [`viewpoints`] | viewpoints anywhere reachable, their gain (IJ, eq 5.1) and utility against the time to reach them |
//! | [`frontier_viewpoints`] | the viewpoints on the boundary of the seen area |
//! | [`hypotheses`] | obstacle lines no view has confirmed, and the occlusion views are predicted with |
//! | [`standoff`] | where to look from to prove floor too near the camera for it to see |
//! | [`settings`] | the planner's settings and their defaults |
//! | [`visited`] | where the robot has looked from, so that no viewpoint is chosen twice |
//! | [`tour`] | an order through several targets: nearest neighbour and 2-opt |
//!
//! The strategy that uses them is [`crate::exploration::strategies::whole_map`].

pub mod anchor_cache;
pub mod frontier_viewpoints;
pub mod hypotheses;
pub mod motion;
pub mod occupancy_grid;
pub mod path_layer;
pub mod settings;
pub mod standoff;
pub mod tour;
pub mod viewpoints;
pub mod visited;

pub use motion::MotionModel;
