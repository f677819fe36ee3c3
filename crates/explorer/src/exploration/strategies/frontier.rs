//! Frontier-based exploration (Yamauchi 1997), the way ROS `explore_lite` does it: a peer to
//! compare the thesis' view-improvement strategies with, on the same sensor, motion and safety.
//!
//! # The idea
//!
//! Keep an occupancy grid of what is known; a *frontier* is the boundary between known free
//! space and unknown space. Driving to a frontier and looking reveals new space beyond it, and
//! repeating until no frontier is left explores everything reachable.
//!
//! # On this robot
//!
//! The robot has a camera that reports vertical edges, not a range sensor, so the occupancy
//! grid is built from what the explorer itself knows (nothing from the simulator):
//! - the cells of the view memory's area histogram ([`crate::view_memory::AreaHistogram`],
//!   0.25 m) that some view has seen, or that the free-space certificate holds, are **free**,
//!   unless they lie on an obstacle line of the world map (Co ≥ 0.7), which makes them
//!   **occupied**;
//! - cells on a wall face of the floor boundary (with a camera that reports it) are **wall**,
//!   seen or not;
//! - unseen cells are **unknown**; cells outside the explorable region are outside.
//!
//! Deviation forced by the sensor: a range sensor sees walls as occupied cells, but this
//! camera only sees corners, and an unexplored opening is an obstacle line (Co ≥ 0.7) until a
//! view through it violates it. The unknown space behind any line, wall or opening, therefore
//! borders the known cells on the line, and those cells count as frontier cells too: the robot
//! goes to look, and a line that stays an obstacle is blacklisted after the look round. A wall
//! face that the floor boundary saw is not such a line: it is a wall, known, and never a
//! frontier ([`OccupancyGrid`]); as a range sensor's walls, it keeps the robot from visiting
//! every wall of a building piece by piece.
//!
//! A frontier cell is a known cell with an unknown 4-neighbour; frontier cells connected
//! through their 8-neighbours form a frontier. Frontiers shorter than
//! [`MIN_FRONTIER_SIZE_M`] are ignored (explore_lite's `min_frontier_size`, 0.75 m).
//!
//! # Choosing and reaching a frontier
//!
//! The robot plans on the shared path layer ([`crate::planning::path_layer`]): traversable
//! cells (free, a disc of the robot's radius plus the safety margin clears the map and the
//! region boundary, and covers only known cells) and Dijkstra from the robot's cell over them.
//! Each frontier's *goal* is a reachable cell within [`GOAL_REACH_M`] of the frontier;
//! frontiers with none are unreachable. With a camera that also reports the floor boundary,
//! which proves floor free to a shorter range than the camera sees, such a frontier's goal is
//! the reachable cell nearest it, if the frontier is within the floor's range from there.
//!
//! - `frontier` ([`FrontierCost::ExploreLite`]): explore_lite's cost
//!   `potential_scale · d − gain_scale · size` with its defaults `potential_scale = 3.0`,
//!   `gain_scale = 1.0`, `d` the straight-line distance from the robot to the frontier's
//!   nearest cell and `size` the frontier's length (cells × cell size, metres). The goal is
//!   the reachable cell nearest the frontier's centroid (explore_lite drives to the centroid).
//!   Deviation: explore_lite multiplies both terms by the costmap resolution once more (its `d`
//!   is already in metres); here both terms are in metres, which keeps the ratio of its
//!   defaults meaningful at our cell size.
//! - `nearest-frontier` ([`FrontierCost::Nearest`]): Yamauchi's original rule, the frontier
//!   whose goal is closest along the planned path.
//!
//! The path is executed as straight moves: each decision drives to the farthest path cell that
//! the shared safety rule ([`crate::exploration::safety::path_is_safe`], the one every
//! strategy uses) accepts, facing the direction of travel, and the plan is redone after every
//! move (explore_lite replans too), but the robot stays committed to its goal while that goal
//! still borders a frontier (without this, two frontiers of similar cost take turns and the
//! robot oscillates between them — a known explore_lite behaviour). On arrival the robot looks
//! round on the spot ([`LOOK_STEPS`] rotations of 45°, a view after each). With a 60° field of
//! view, 60° steps would leave seams between the views, which the camera's offset from the
//! turning centre widens near the robot: a corner there went unseen and the robot drove into
//! it (`tb3_sandbox`). Overlapping views close them.
//!
//! Blacklisting (explore_lite blacklists goals that make no progress): a goal is blacklisted
//! when no safe first segment towards it exists, when the robot has arrived and looked round
//! there (a frontier still chosen there cannot be revealed from there), or when
//! [`PATIENCE`] moves in a row did not shorten the remaining path. Goals within
//! [`BLACKLIST_RADIUS_M`] of a blacklisted goal are not chosen again; a frontier keeps its
//! other goal cells (a long frontier along a wall is visited piece by piece). Each look adds
//! a blacklisted disc, so the run ends. The run ends with
//! [`Termination::Converged`] when no frontier is left (explore_lite: "all frontiers
//! traversed/tried out").

use crate::exploration::Termination;
use crate::exploration::safety::path_is_safe;
use crate::exploration::strategy::{Decision, Strategy, StrategyContext};
use crate::planning::occupancy_grid::OccupancyGrid;
use crate::planning::path_layer::{COST_PER_M, PathLayer, PlanOver};
use crate::robot::Move;
use crate::view_memory::ViewMemory;
use vantage_geometry::Vec2;

/// Frontiers shorter than this are ignored, metres (explore_lite `min_frontier_size` 0.75).
pub const MIN_FRONTIER_SIZE_M: f64 = 0.75;
/// A frontier's goal must lie within this distance of one of its cells, metres (our choice:
/// the camera sees 8 m, but the robot should stand at the frontier to look past it).
pub const GOAL_REACH_M: f64 = 1.0;
/// Goals closer than this to a blacklisted goal are skipped, metres.
pub const BLACKLIST_RADIUS_M: f64 = 1.0;
/// Rotations of the look round on arrival (each 360° / LOOK_STEPS).
pub const LOOK_STEPS: usize = 8;
/// Moves without shortening the remaining path before the goal is blacklisted.
pub const PATIENCE: usize = 3;
/// Shortening of the remaining path that counts as progress, metres.
const PROGRESS_M: f64 = 0.05;
/// Straight segments longer than this are not tried (bounds the safety checks), metres.
const MAX_SEGMENT_M: f64 = 5.0;

/// How frontiers are ranked.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum FrontierCost {
    /// explore_lite: `potential_scale · distance − gain_scale · size`, lowest first.
    ExploreLite {
        /// Weight of the distance to the frontier (explore_lite default 3.0).
        potential_scale: f64,
        /// Weight of the frontier's size (explore_lite default 1.0).
        gain_scale: f64,
    },
    /// Yamauchi 1997: the frontier closest along the planned path.
    Nearest,
}

impl FrontierCost {
    /// explore_lite's defaults.
    pub const EXPLORE_LITE: Self = Self::ExploreLite {
        potential_scale: 3.0,
        gain_scale: 1.0,
    };
}

/// A frontier with its goal, as ranked.
#[derive(Debug, Clone, PartialEq)]
pub struct RankedFrontier {
    /// Frontier cells.
    pub cells: Vec<usize>,
    /// Centroid of the cells, metres.
    pub centroid: Vec2,
    /// The goal cell.
    pub goal: usize,
    /// Cost (lower is better).
    pub cost: f64,
    /// How far the goal lies from the frontier's nearest cell, at least [`GOAL_REACH_M`],
    /// metres: while a frontier lies this near the goal, the goal still borders it.
    pub reach_m: f64,
}

/// The frontier strategies `frontier` and `nearest-frontier`.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FrontierStrategy {
    cost: FrontierCost,
    blacklist: Vec<Vec2>,
    look_remaining: usize,
    goal: Option<(Vec2, f64, usize)>,
    /// The current goal's [`RankedFrontier::reach_m`].
    #[serde(default = "goal_reach_default")]
    goal_reach_m: f64,
}

fn goal_reach_default() -> f64 {
    GOAL_REACH_M
}

impl FrontierStrategy {
    /// A frontier strategy ranking frontiers by `cost`.
    pub fn new(cost: FrontierCost) -> Self {
        Self {
            cost,
            blacklist: Vec::new(),
            look_remaining: 0,
            goal: None,
            goal_reach_m: GOAL_REACH_M,
        }
    }

    /// Goals blacklisted so far.
    pub fn blacklist(&self) -> &[Vec2] {
        &self.blacklist
    }

    fn blacklisted(&self, p: Vec2) -> bool {
        self.blacklist
            .iter()
            .any(|b| (*b - p).length() < BLACKLIST_RADIUS_M)
    }

    fn look(&mut self, frontiers: usize) -> Decision {
        self.look_remaining = self.look_remaining.saturating_sub(1);
        Decision {
            mv: Move::rotate(std::f64::consts::TAU / LOOK_STEPS as f64),
            label: format!("{}-look", self.name()),
            candidates: frontiers,
            ..Decision::default()
        }
    }
}

impl Strategy for FrontierStrategy {
    fn save_state(&self) -> Option<crate::exploration::StrategyState> {
        Some(crate::exploration::StrategyState::Frontier(Box::new(
            self.clone(),
        )))
    }

    fn name(&self) -> &str {
        match self.cost {
            FrontierCost::ExploreLite { .. } => "frontier",
            FrontierCost::Nearest => "nearest-frontier",
        }
    }

    fn decide(&mut self, ctx: &StrategyContext<'_>) -> Result<Decision, Termination> {
        self.decide_with(ctx, ctx.memory)
    }
}

/// With a camera that reports the floor boundary, the goal of a frontier no reachable cell
/// lies within [`GOAL_REACH_M`] of: the reachable cell nearest the frontier, when the frontier
/// lies within the floor boundary's range `floor_m` of it (ties to the lower cell).
///
/// The camera sees to its range, but proves the floor free only to the floor boundary's range
/// less a few σ, so the edge of the seen area (the frontier) can lie beyond every cell the
/// robot may plan over. A depth sensor's costmap has no such gap: what it marks free is what
/// it has ray-traced. From the nearest proven cell the robot looks at the frontier with the
/// floor in range, proving the floor up to it.
fn nearest_goal_in_floor_range(
    reachable: &[usize],
    centre: impl Fn(usize) -> Vec2,
    near: impl Fn(Vec2) -> f64,
    floor_m: f64,
    blacklisted: impl Fn(Vec2) -> bool,
) -> Option<usize> {
    reachable
        .iter()
        .map(|&g| (near(centre(g)), g))
        .filter(|&(d, g)| d <= floor_m && !blacklisted(centre(g)))
        .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
        .map(|(_, g)| g)
}

impl FrontierStrategy {
    fn decide_with(
        &mut self,
        ctx: &StrategyContext<'_>,
        memory: &ViewMemory,
    ) -> Result<Decision, Termination> {
        if self.look_remaining > 0 {
            return Ok(self.look(0));
        }
        let area = memory.area();
        let grid = OccupancyGrid::build(ctx, area);
        let robot = ctx.robot.position;
        let Some(layer) = PathLayer::build(ctx, area, &grid, robot, PlanOver::ProvenFloor) else {
            return Err(Termination::NoCandidate);
        };
        let start = layer.start();
        let cell_m = area.cell_m();
        let cost_to = |i: usize| layer.cost_units(i);
        let reachable = layer.reachable();

        let all = grid.frontiers();
        let mut ranked: Vec<RankedFrontier> = Vec::new();
        for cells in all {
            let size_m = cells.len() as f64 * cell_m;
            if size_m < MIN_FRONTIER_SIZE_M {
                continue;
            }
            let centres: Vec<Vec2> = cells.iter().map(|&i| area.centre(i)).collect();
            let centroid = centres.iter().copied().sum::<Vec2>() / centres.len() as f64;
            let near = |g: Vec2| {
                centres
                    .iter()
                    .map(|c| (*c - g).length())
                    .fold(f64::INFINITY, f64::min)
            };
            let goals = reachable.iter().copied().filter(|&g| {
                let p = area.centre(g);
                near(p) <= GOAL_REACH_M && !self.blacklisted(p)
            });
            let goal = match self.cost {
                FrontierCost::ExploreLite { .. } => goals.min_by(|&a, &b| {
                    (area.centre(a) - centroid)
                        .length()
                        .total_cmp(&(area.centre(b) - centroid).length())
                        .then(a.cmp(&b))
                }),
                FrontierCost::Nearest => goals.min_by_key(|&g| (cost_to(g).unwrap_or(u64::MAX), g)),
            };
            let goal = goal.or_else(|| {
                let floor_m = ctx.config.sensing.floor.as_ref()?.max_range_m;
                nearest_goal_in_floor_range(
                    reachable,
                    |g| area.centre(g),
                    near,
                    floor_m,
                    |p| self.blacklisted(p),
                )
            });
            let Some(goal) = goal else { continue };
            let cost = match self.cost {
                FrontierCost::ExploreLite {
                    potential_scale,
                    gain_scale,
                } => potential_scale * near(robot) - gain_scale * size_m,
                FrontierCost::Nearest => cost_to(goal).unwrap_or(u64::MAX) as f64 / COST_PER_M,
            };
            let reach_m = near(area.centre(goal)).max(GOAL_REACH_M);
            ranked.push(RankedFrontier {
                cells,
                centroid,
                goal,
                cost,
                reach_m,
            });
        }
        ranked.sort_by(|a, b| a.cost.total_cmp(&b.cost).then(a.goal.cmp(&b.goal)));
        let frontier_count = ranked.len();
        // Commitment: keep driving to the current goal while it still borders a frontier
        // (replanning every move otherwise lets two frontiers of similar cost take turns, and
        // the robot oscillates between them). A goal borders a frontier as near as the one it
        // was chosen for (with the floor camera, up to the floor's range).
        let reach_m = self.goal_reach_m;
        if let Some((g, _, _)) = self.goal
            && let Some(gi) = area.cell_of(g)
            && cost_to(gi).is_some()
            && !self.blacklisted(g)
            && let Some(f) = ranked.iter().find(|f| {
                f.cells
                    .iter()
                    .any(|&c| (area.centre(c) - g).length() <= reach_m)
            })
        {
            let committed = RankedFrontier {
                goal: gi,
                reach_m,
                ..f.clone()
            };
            ranked.insert(0, committed);
        }

        // What the replay shows as this move's candidates: the frontiers' goals, best first.
        let considered = crate::exploration::strategy::top_considered(
            ranked
                .iter()
                .map(|f| {
                    let g = area.centre(f.goal);
                    let d = g - robot;
                    crate::exploration::strategy::Considered {
                        target: g,
                        heading_rad: d.y.atan2(d.x),
                        score: -f.cost,
                        obstacle: None,
                    }
                })
                .collect(),
        );
        for f in &ranked {
            let goal_p = area.centre(f.goal);
            let path = layer.cells_to(f.goal);
            let remaining_m = cost_to(f.goal).unwrap_or(0) as f64 / COST_PER_M;
            if f.goal == start || (goal_p - robot).length() < 0.5 * cell_m {
                // Arrived: look round here, and never come back for this goal.
                self.blacklist.push(goal_p);
                self.goal = None;
                self.look_remaining = LOOK_STEPS;
                return Ok(self.look(frontier_count));
            }
            // No progress on the same goal for PATIENCE moves: blacklist it.
            if let Some((g, best, stuck)) = self.goal
                && (g - goal_p).length() < BLACKLIST_RADIUS_M
            {
                let stuck = if remaining_m < best - PROGRESS_M {
                    0
                } else {
                    stuck + 1
                };
                if stuck >= PATIENCE {
                    self.blacklist.push(goal_p);
                    self.goal = None;
                    continue;
                }
                self.goal = Some((g, best.min(remaining_m), stuck));
            } else {
                self.goal = Some((goal_p, remaining_m, 0));
                self.goal_reach_m = f.reach_m;
            }
            let waypoint = path.iter().enumerate().rev().find_map(|(k, &c)| {
                let w = layer.centre(c);
                let d = (w - robot).length();
                (d > 1e-3 && d <= MAX_SEGMENT_M && path_is_safe(ctx, robot, w)).then_some((k, w))
            });
            let Some((k, w)) = waypoint else {
                self.blacklist.push(goal_p);
                self.goal = None;
                continue;
            };
            if k + 1 == path.len() {
                // This move reaches the goal: look round after it.
                self.blacklist.push(goal_p);
                self.goal = None;
                self.look_remaining = LOOK_STEPS;
            }
            let d = w - robot;
            let heading = d.y.atan2(d.x);
            return Ok(Decision {
                mv: Move::towards(&ctx.robot, heading, d.length(), heading),
                label: self.name().to_string(),
                obstacle: None,
                target: Some(w),
                score: -f.cost,
                parts: vec![
                    ("cost".into(), f.cost),
                    ("frontier_m".into(), f.cells.len() as f64 * cell_m),
                    ("goal_x".into(), goal_p.x),
                    ("goal_y".into(), goal_p.y),
                ],
                candidates: frontier_count,
                considered,
                leg: Default::default(),
                plan: Vec::new(),
                tour: Vec::new(),
            });
        }
        Err(Termination::Converged)
    }
}
