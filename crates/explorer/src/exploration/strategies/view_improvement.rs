//! The view-improvement strategies of Chapters 4 and 5: score every candidate viewpoint with
//! one of the measures (or their joint form with obstacle importance) and execute the best.
//!
//! Each decision:
//! 1. bring the view memory up to date with the map (re-assessing it when obstacles changed);
//! 2. feed back the last move's outcome into obstacle importance (§5.2.1): the surprise
//!    between the area predicted from the chosen pose and the area actually seen there, the
//!    discovery of new obstacle sides, the ÷10 decay of the chosen obstacle when well seen;
//! 3. generate candidates (§4.4) and score them;
//! 4. pick the best; ties go to the first candidate in generation order (obstacle line by
//!    feature ids, left side before right, r ascending, orientation: middle, then ends), so a
//!    run is repeatable (§6.1);
//! 5. stop by the stopping rule (the thesis leaves stopping to an operator, §4.4).

use crate::exploration::Termination;
use crate::exploration::candidates::{self, Candidate, CandidateConfig};
use crate::exploration::strategy::{Considered, top_considered};
use crate::exploration::strategy::{Decision, Strategy, StrategyContext};
use crate::measures::area_view::area_view_improvement;
use crate::measures::importance::Importance;
use crate::measures::joint::{Normalisation, joint_improvement};
use crate::measures::obstacle_view::obstacle_view_improvement;
use crate::view_memory::obstacle_histogram::{bin_centres, visible_bins};
use crate::view_memory::{ObstacleHistogram, Side, SideKey, ViewMemory};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vantage_geometry::Vec2;

/// Which measure a strategy maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Measure {
    /// Max Io (§4.4.1).
    ObstacleView,
    /// Max Ia (§4.4.2).
    AreaView,
    /// Min Ip (§4.4.3).
    Similarity,
    /// Max IJ = Oi · (Ĩo + Ĩa + 1 − Ĩp) (eq 5.1, E5).
    Joint,
}

impl Measure {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Measure::ObstacleView => "obstacle-view",
            Measure::AreaView => "area-view",
            Measure::Similarity => "similarity",
            Measure::Joint => "joint",
        }
    }
}

/// When to stop (the thesis leaves it to an operator, §4.4). Defaults are documented per field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StoppingRule {
    /// Joint strategy: stop when the best IJ has stayed below this for `patience` moves.
    /// Default 0.05 (a fully explored obstacle has Oi ≤ 0.01 after four ÷10 decays).
    pub joint_epsilon: f64,
    /// Moves the best IJ must stay below ε. Default 25.
    pub patience: usize,
    /// Every strategy: stop when `stale_moves` moves in a row found no new feature and did not
    /// grow the area the explorer believes it has seen. Default 100.
    pub stale_moves: usize,
}

impl Default for StoppingRule {
    fn default() -> Self {
        Self {
            joint_epsilon: 0.05,
            patience: 25,
            stale_moves: 100,
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Pending {
    side: SideKey,
    predicted_cells: usize,
    features_before: usize,
}

/// A view-improvement strategy.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ViewImprovement {
    measure: Measure,
    candidates: CandidateConfig,
    stopping: StoppingRule,
    importance: Importance,
    #[serde(with = "crate::serde_pairs")]
    geometry: BTreeMap<SideKey, (Vec2, Vec2)>,
    pending: Option<Pending>,
    below_epsilon: usize,
    staleness: crate::exploration::stopping::Staleness,
    frontier_weight: bool,
    #[serde(default)]
    compound_importance: bool,
}

impl ViewImprovement {
    /// A strategy with default settings.
    pub fn new(measure: Measure) -> Self {
        Self {
            measure,
            candidates: CandidateConfig::default(),
            stopping: StoppingRule::default(),
            importance: Importance::default(),
            geometry: BTreeMap::new(),
            pending: None,
            below_epsilon: 0,
            staleness: Default::default(),
            frontier_weight: false,
            compound_importance: false,
        }
    }

    /// Weights obstacle importance by the unseen area hidden behind the obstacle (default off,
    /// the thesis' importance). An extension in the direction of §6.2
    /// (docs/design.md, E7): Oi of §5.2.1 only learns about hidden area after a surprise; weighting
    /// by `1 + unseen m²` in a 1 m band behind the obstacle points the robot at the obstacles
    /// most likely to hide something before it is surprised.
    pub fn with_frontier_weight(mut self, on: bool) -> Self {
        self.frontier_weight = on;
        self
    }

    /// Compounds obstacle importance (default off, the thesis' rule as printed): a side
    /// discovered by a move starts from the importance of the side that move viewed, times the
    /// surprise, instead of from the initial 100 (see [`crate::measures::importance`]).
    pub fn with_compound_importance(mut self, on: bool) -> Self {
        self.compound_importance = on;
        self
    }

    /// Replaces the stopping rule.
    pub fn with_stopping(mut self, rule: StoppingRule) -> Self {
        self.stopping = rule;
        self
    }

    /// Replaces the candidate settings.
    pub fn with_candidates(mut self, config: CandidateConfig) -> Self {
        self.candidates = config;
        self
    }

    /// Obstacle importance as of the last decision.
    pub fn importance(&self) -> &Importance {
        &self.importance
    }

    /// §5.2.1: feed the outcome of the last move into obstacle importance.
    pub(crate) fn feed_back(&mut self, ctx: &StrategyContext<'_>, memory: &ViewMemory) {
        let robot = &ctx.config.robot;
        let cell_area = memory.area().cell_m().powi(2);
        let mut surprise_m2 = 0.0;
        let mut parent = crate::measures::importance::INITIAL_IMPORTANCE;
        if let (Some(p), Some(camera)) = (self.pending.take(), ctx.views.last()) {
            if self.compound_importance {
                parent = self.importance.get(&p.side);
            }
            let actual = memory
                .area()
                .visible_cells(camera, robot.fov_rad, robot.range_m, memory.occlusion())
                .len();
            if ctx.map.features().len() > p.features_before {
                surprise_m2 = (actual as f64 - p.predicted_cells as f64) * cell_area;
            }
            // The chosen obstacle, if it still exists: divided by 10 when > 70 % seen.
            if let Some(line) = ctx
                .map
                .obstacles()
                .find(|l| (l.a, l.b) == (p.side.0, p.side.1))
            {
                let centres = bin_centres(&line, memory.config().obstacle_bin_m);
                let seen = visible_bins(
                    &line,
                    p.side.2,
                    &centres,
                    camera,
                    robot.fov_rad,
                    robot.range_m,
                    memory.occlusion(),
                )
                .len();
                self.importance
                    .viewed(p.side, seen as f64 / centres.len() as f64);
            }
        }
        // New sides get the initial importance times the surprise; moved lines are amplified.
        // (The memory holds exactly the sides of the current obstacles, in this order.)
        for line in ctx.map.obstacles() {
            for key in [Side::Left, Side::Right].map(|side| (line.a, line.b, side)) {
                let key = &key;
                let geom = (line.segment.a, line.segment.b);
                if !self.importance.knows(key) {
                    self.importance.discover(*key, surprise_m2, parent);
                } else if let Some(old) = self.geometry.get(key)
                    && ((old.0 - geom.0).length() > 0.05 || (old.1 - geom.1).length() > 0.05)
                {
                    self.importance.amplify(*key, surprise_m2);
                }
                self.geometry.insert(*key, geom);
            }
        }
    }

    /// Expects the next view to look at `side` and see `predicted_cells` area cells, for the
    /// feedback of §5.2.1 after it.
    pub(crate) fn expect(&mut self, side: SideKey, predicted_cells: usize, features_before: usize) {
        self.pending = Some(Pending {
            side,
            predicted_cells,
            features_before,
        });
    }

    fn score(&self, c: &Candidate, memory: &ViewMemory, norm: &Normalisation) -> Scored {
        let empty = ObstacleHistogram::default();
        let hist = memory.obstacle(&c.side).unwrap_or(&empty);
        let io = obstacle_view_improvement(hist, &c.visible_bins);
        let ia = area_view_improvement(memory.area(), c.camera.position, &c.visible_cells);
        let ip = c.similarity;
        let (io_n, ia_n, ip_n) = norm.apply(io, ia, ip);
        let oi = self.importance.get(&c.side);
        let hidden = if self.frontier_weight {
            hidden_behind(memory, c)
        } else {
            0.0
        };
        let ij = joint_improvement(oi * (1.0 + hidden), io_n, ia_n, ip_n);
        let score = match self.measure {
            Measure::ObstacleView => io,
            Measure::AreaView => ia,
            Measure::Similarity => -ip,
            Measure::Joint => ij,
        };
        Scored {
            score,
            io,
            ia,
            ip,
            io_n,
            ia_n,
            ip_n,
            oi,
            ij,
            hidden,
        }
    }
}

/// Depth of the band behind an obstacle searched for unseen area, metres.
pub const HIDDEN_BAND_M: f64 = 1.0;

/// Unseen area (m²) in the band behind the candidate's obstacle, as seen from its side.
fn hidden_behind(memory: &ViewMemory, c: &Candidate) -> f64 {
    let front = c.side.2.normal(&c.line);
    memory
        .area()
        .unseen_behind(&c.line.segment, front, HIDDEN_BAND_M)
}

#[derive(Debug, Clone, Copy)]
struct Scored {
    score: f64,
    io: f64,
    ia: f64,
    ip: f64,
    io_n: f64,
    ia_n: f64,
    ip_n: f64,
    oi: f64,
    ij: f64,
    hidden: f64,
}

impl Strategy for ViewImprovement {
    fn save_state(&self) -> Option<crate::exploration::StrategyState> {
        Some(crate::exploration::StrategyState::ViewImprovement(
            Box::new(self.clone()),
        ))
    }

    fn name(&self) -> &str {
        self.measure.name()
    }

    fn decide(&mut self, ctx: &StrategyContext<'_>) -> Result<Decision, Termination> {
        let robot = ctx.config.robot;
        let memory = ctx.memory;
        self.feed_back(ctx, memory);

        // Staleness: no new feature and no growth of the believed-seen area.
        let features = ctx.map.features().len();
        if self.staleness.stalled(
            memory.area().seen_cells(),
            features,
            self.stopping.stale_moves,
        ) {
            return Err(Termination::Converged);
        }

        let candidates = candidates::generate(ctx, memory, &self.candidates);
        let norm = Normalisation::for_camera(
            robot.fov_rad,
            robot.range_m,
            memory.config().obstacle_bin_m,
            memory.config().area_cell_m,
        );
        let mut best: Option<(usize, Scored)> = None;
        let mut considered = Vec::with_capacity(candidates.len());
        for (i, c) in candidates.iter().enumerate() {
            let s = self.score(c, memory, &norm);
            if !s.score.is_finite() {
                continue;
            }
            considered.push(Considered {
                target: c.target,
                heading_rad: c.view_rad,
                score: s.score,
                obstacle: Some((c.side.0, c.side.1)),
            });
            if best.is_none_or(|(_, b)| s.score > b.score) {
                best = Some((i, s));
            }
        }
        let Some((index, s)) = best else {
            return Err(Termination::NoCandidate);
        };
        if self.measure == Measure::Joint {
            if s.ij < self.stopping.joint_epsilon {
                self.below_epsilon += 1;
            } else {
                self.below_epsilon = 0;
            }
            if self.below_epsilon >= self.stopping.patience {
                return Err(Termination::Converged);
            }
        }
        let c = &candidates[index];
        self.pending = Some(Pending {
            side: c.side,
            predicted_cells: c.visible_cells.len(),
            features_before: features,
        });
        let decision = Decision {
            mv: c.mv,
            label: self.measure.name().to_string(),
            obstacle: Some((c.side.0, c.side.1)),
            target: Some(c.target),
            score: s.score,
            parts: vec![
                ("IJ".into(), s.ij),
                ("Io".into(), s.io),
                ("Ia".into(), s.ia),
                ("Ip".into(), s.ip),
                ("Io_n".into(), s.io_n),
                ("Ia_n".into(), s.ia_n),
                ("Ip_n".into(), s.ip_n),
                ("Oi".into(), s.oi),
                ("hidden_m2".into(), s.hidden),
                ("r".into(), c.r_m),
            ],
            candidates: candidates.len(),
            considered: top_considered(considered),
            leg: Default::default(),
            plan: Vec::new(),
            tour: Vec::new(),
        };
        Ok(decision)
    }
}
