//! `whole-map`: next-best views over the whole known map, weighed against the time to reach
//! them (thesis §6.2), with the information terms of Chapter 5's joint improvement as the
//! gain ([`crate::planning::viewpoints`]).
//!
//! Each decision:
//! 1. feeds the last view back into obstacle importance (§5.2.1), as `joint` does, but only
//!    after a view taken at a target, the pose whose view the gain predicted;
//! 2. builds the occupancy grid and the path layer ([`crate::planning`]), with the legs it
//!    drove as steps ([`crate::planning::path_layer::Driving`]);
//! 3. scores every viewpoint anywhere reachable ([`crate::planning::viewpoints`]): obstacle
//!    sides, hypotheses (lines no sight line has tested) and the boundary of the seen area;
//! 4. orders the competitive viewpoints — utility at least
//!    [`PlannerSettings::competitive_ratio`] of the best — by an open tour from the robot
//!    (nearest neighbour and 2-opt over path lengths from the robot and straight-line
//!    distances between targets, [`crate::planning::tour`]), and heads for the tour's first
//!    stop: among targets of comparable worth the robot takes the near ones in an order, not
//!    the best one wherever it lies;
//! 5. keeps its target while it stays competitive (no oscillation between two of equal worth),
//!    gives it up after [`PATIENCE`] moves without shortening the path to it, and never
//!    chooses again a viewpoint it has stood at and looked from;
//! 6. drives the smoothed path one straight leg of at most [`PlannerSettings::max_leg_m`] a
//!    move, a view after each, and re-plans from the new map after every move.
//!
//! Steps 5–6 for one target — its first leg, or a look, a standoff view or a closed step when
//! the leg is unsafe — are [`approach`]'s.
//!
//! It ends with [`Termination::Complete`] when no viewpoint anywhere has a gain worth a trip,
//! and with [`Termination::Unreachable`] when some have but the path rule reaches none, or
//! when a frontier remains whose every reachable goal the robot has already looked from.

mod approach;

use crate::exploration::Termination;
use crate::exploration::safety::path_is_safe;
use crate::exploration::strategies::{Measure, ViewImprovement};
use crate::exploration::strategy::{
    Considered, Decision, Strategy, StrategyContext, top_considered,
};
use crate::measures::similarity::ViewPositions;
use crate::planning::anchor_cache::AnchorCache;
use crate::planning::occupancy_grid::OccupancyGrid;
use crate::planning::path_layer::{Driving, PathLayer, PlanOver, Step};
use crate::planning::tour::open_tour;
use crate::planning::viewpoints::{
    PlannerSettings, Scoring, TOUR_SIZE, Target, VISITED_RADIUS_M, Viewpoint, Visited,
    optimistic_occlusion, relative_importance,
};
use crate::robot::Move;
use approach::{ClosedStep, ProvenLayer, Towards};
use serde::{Deserialize, Serialize};
use vantage_geometry::Vec2;

/// Moves without shortening the path to the target before it is given up.
pub const PATIENCE: usize = 3;
/// Quarter turns a robot with no safe first leg to any target makes before the run ends
/// [`Termination::Unreachable`]: one full look round.
pub const LOOK_TURNS: usize = 4;
/// Shortening of the path that counts as progress, metres.
const PROGRESS_M: f64 = 0.05;
/// Radius D of eq 4.4 for the planner's Ip, metres (the thesis' 3 × 1.2 m).
const SIMILARITY_RADIUS_M: f64 = 3.6;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Commitment {
    target: Target,
    position: Vec2,
    heading_rad: f64,
    best_path_m: f64,
    stuck: usize,
    /// The last move handed out ends at the target: the next view is the target's.
    arriving: bool,
}

/// The whole-map planner.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct WholeMap {
    settings: PlannerSettings,
    /// Obstacle importance and its feedback, shared with `joint`.
    importance: ViewImprovement,
    /// Where the robot has looked from at a target.
    visited: Visited,
    committed: Option<Commitment>,
    /// Quarter turns made in a row because no target had a safe first leg.
    #[serde(default)]
    looks: usize,
    /// Steps the robot looked along and could not prove.
    #[serde(default)]
    closed: Vec<ClosedStep>,
    /// Spots of unproven floor a standoff view has been taken for.
    #[serde(default)]
    standoffs: Vec<Vec2>,
    /// Straight legs the robot drove between decisions, from and to: steps of the path layer
    /// where its grid does not join their ends ([`Driving::driven`]).
    #[serde(default)]
    driven: Vec<(Vec2, Vec2)>,
    /// Where the robot stood at the last decision.
    #[serde(default)]
    last_position: Option<Vec2>,
    /// The path layer's anchors at the last decision (found again in full after a resume).
    #[serde(skip)]
    anchors: AnchorCache,
}

impl Default for WholeMap {
    fn default() -> Self {
        Self::new(PlannerSettings::default())
    }
}

impl WholeMap {
    /// A planner with `settings`.
    pub fn new(settings: PlannerSettings) -> Self {
        Self {
            settings,
            importance: ViewImprovement::new(Measure::Joint),
            visited: Visited::default(),
            committed: None,
            looks: 0,
            closed: Vec::new(),
            standoffs: Vec::new(),
            driven: Vec::new(),
            last_position: None,
            anchors: AnchorCache::default(),
        }
    }

    /// The settings.
    pub fn settings(&self) -> &PlannerSettings {
        &self.settings
    }

    /// The viewpoints in the order to try them: the committed target if still competitive,
    /// then the tour through the competitive ones, then the rest by utility.
    fn preference(&self, informative: &[Viewpoint]) -> Vec<usize> {
        let mut by_utility: Vec<usize> = (0..informative.len()).collect();
        by_utility.sort_by(|&a, &b| informative[b].utility.total_cmp(&informative[a].utility));
        let Some(&best) = by_utility.first() else {
            return Vec::new();
        };
        let floor = informative[best].utility * self.settings.competitive_ratio;
        let competitive: Vec<usize> = by_utility
            .iter()
            .copied()
            .take_while(|&i| informative[i].utility >= floor)
            .take(TOUR_SIZE)
            .collect();
        let cost = |a: usize, b: usize| -> f64 {
            let p = |k: usize| informative[competitive[k - 1]].position;
            match (a, b) {
                (0, 0) => 0.0,
                (0, k) | (k, 0) => informative[competitive[k - 1]].path_m,
                (i, j) => (p(i) - p(j)).length(),
            }
        };
        let tour: Vec<usize> = open_tour(competitive.len(), cost)
            .into_iter()
            .map(|k| competitive[k])
            .collect();
        let mut order = Vec::with_capacity(informative.len());
        if let Some(c) = self.committed
            && let Some(i) = competitive.iter().copied().find(|&i| {
                informative[i].target == c.target
                    && (informative[i].position - c.position).length() < VISITED_RADIUS_M
            })
        {
            order.push(i);
        }
        for i in tour.into_iter().chain(by_utility) {
            if !order.contains(&i) {
                order.push(i);
            }
        }
        order
    }
}

impl Strategy for WholeMap {
    fn name(&self) -> &str {
        "whole-map"
    }

    fn save_state(&self) -> Option<crate::exploration::StrategyState> {
        Some(crate::exploration::StrategyState::WholeMap(Box::new(
            self.clone(),
        )))
    }

    fn decide(&mut self, ctx: &StrategyContext<'_>) -> Result<Decision, Termination> {
        let memory = ctx.memory;
        if let Some(c) = self.committed
            && c.arriving
        {
            // The last view was the target's: it is done, whatever it showed.
            self.importance.feed_back(ctx, memory);
            self.visited.push(c.position, c.heading_rad);
            self.committed = None;
        }
        let here = ctx.robot.position;
        if let Some(from) = self.last_position.replace(here)
            && (here - from).length() > 1e-6
            && here.is_finite()
            && from.is_finite()
        {
            self.driven.push((from, here));
        }
        let area = memory.area();
        let occupancy = OccupancyGrid::build(ctx, area);
        // A closed step opens again once the map and the proven floor let it be driven.
        self.closed.retain(|c| !path_is_safe(ctx, c.from, c.to));
        let closed: Vec<Step> = self.closed.iter().map(|c| c.step).collect();
        let Some(layer) = PathLayer::build_cached(
            ctx,
            area,
            &occupancy,
            ctx.robot.position,
            Driving {
                closed: &closed,
                driven: &self.driven,
            },
            &mut self.anchors,
        ) else {
            return Err(Termination::NoCandidate);
        };
        let views = ViewPositions::new(ctx.views.iter());
        let importance = self.importance.importance().clone();
        let oi = move |k: &crate::view_memory::SideKey| relative_importance(importance.get(k));
        let occlusion = optimistic_occlusion(ctx, memory, &oi);
        let scoring = Scoring {
            ctx,
            memory,
            layer: &layer,
            importance: &oi,
            settings: &self.settings,
            views: &views,
            similarity_radius_m: SIMILARITY_RADIUS_M,
            occlusion: &occlusion,
        };
        let found = scoring.generate(&occupancy, &self.visited);
        let informative: Vec<Viewpoint> = found
            .reachable
            .into_iter()
            .filter(|v| v.informative)
            .collect();
        if informative.is_empty() {
            return Err(if found.unreachable > 0 {
                Termination::Unreachable
            } else {
                Termination::Complete
            });
        }
        let considered = top_considered(
            informative
                .iter()
                .map(|v| Considered {
                    target: v.position,
                    heading_rad: v.heading_rad,
                    score: v.utility,
                    obstacle: match v.target {
                        Target::Side((a, b, _)) => Some((a, b)),
                        Target::Frontier(_) | Target::Here(_) => None,
                    },
                })
                .collect(),
        );
        let order = self.preference(&informative);
        let build = || {
            PathLayer::build(
                ctx,
                area,
                &occupancy,
                ctx.robot.position,
                PlanOver::ProvenFloor,
            )
        };
        let proven = ProvenLayer {
            cell: std::cell::OnceCell::new(),
            build: &build,
        };
        for (rank, &i) in order.iter().enumerate() {
            let v = &informative[i];
            if self.visited.excludes(v.position, v.heading_rad) {
                continue;
            }
            // Progress on the committed target.
            let same = self.committed.is_some_and(|c| {
                c.target == v.target && (c.position - v.position).length() < VISITED_RADIUS_M
            });
            let (best_path_m, stuck) = match self.committed {
                Some(c) if same => {
                    let stuck = if v.path_m < c.best_path_m - PROGRESS_M {
                        0
                    } else {
                        c.stuck + 1
                    };
                    (c.best_path_m.min(v.path_m), stuck)
                }
                _ => (v.path_m, 0),
            };
            if stuck >= PATIENCE {
                self.visited.push(v.position, v.heading_rad);
                self.committed = None;
                continue;
            }
            let Some(Towards {
                mv,
                plan,
                arriving,
                detour,
            }) = self.move_towards(ctx, &layer, &proven, v)
            else {
                self.visited.push(v.position, v.heading_rad);
                continue;
            };
            // After a detour the path is measured afresh from where it leaves the robot.
            let (best_path_m, stuck) = if detour {
                (f64::MAX, 0)
            } else {
                (best_path_m, stuck)
            };
            self.committed = Some(Commitment {
                target: v.target,
                position: v.position,
                heading_rad: v.heading_rad,
                best_path_m,
                stuck,
                arriving,
            });
            if arriving && let Target::Side(side) = v.target {
                self.importance
                    .expect(side, v.predicted_cells, ctx.map.features().len());
            }
            // The stops after the target, each place once: targets seen from one cell at
            // other headings are one stop.
            let mut tour: Vec<Vec2> = Vec::with_capacity(TOUR_SIZE - 1);
            for &k in order.iter().skip(rank + 1) {
                let p = informative[k].position;
                if tour.len() < TOUR_SIZE - 1
                    && (p - v.position).length() > 1e-9
                    && tour.iter().all(|q| (*q - p).length() > 1e-9)
                {
                    tour.push(p);
                }
            }
            self.looks = 0;
            return Ok(Decision {
                mv,
                label: self.name().to_string(),
                obstacle: match v.target {
                    Target::Side((a, b, _)) => Some((a, b)),
                    Target::Frontier(_) | Target::Here(_) => None,
                },
                target: Some(v.position),
                score: v.utility,
                parts: vec![
                    ("IJ".into(), v.gain),
                    ("Io".into(), v.io),
                    ("Ia".into(), v.ia),
                    ("Ip".into(), v.ip),
                    ("Io_n".into(), v.io_n),
                    ("Ia_n".into(), v.ia_n),
                    ("Ip_n".into(), v.ip_n),
                    ("Oi".into(), v.oi_rel),
                    ("new_m2".into(), v.new_m2),
                    ("untested".into(), f64::from(u8::from(v.untested))),
                    ("time_s".into(), v.time_s),
                    ("path_m".into(), v.path_m),
                    ("goal_x".into(), v.position.x),
                    ("goal_y".into(), v.position.y),
                ],
                candidates: informative.len(),
                considered,
                leg: Default::default(),
                plan,
                tour,
            });
        }
        // No target has a safe first leg from here. Turning is always safe, and a view in a
        // new direction proves more floor free and may show a way: look round in quarter
        // turns before giving up.
        if self.looks < LOOK_TURNS {
            self.looks += 1;
            return Ok(Decision {
                mv: Move::rotate(std::f64::consts::FRAC_PI_2),
                label: format!("{}-look", self.name()),
                candidates: informative.len(),
                considered,
                ..Decision::default()
            });
        }
        Err(Termination::Unreachable)
    }
}
