//! `replay.json`: enough of a run to step through it move by move in `report.html`.
//!
//! The world map after a view is its features (anchors, the positions the mesh uses) and its
//! construction lines (mesh edges with their obstacle confidence Co, eq 4.1). Storing the whole
//! map after each of 10,000 moves would take hundreds of megabytes, so each step stores only
//! what changed since the step before:
//!
//! ```text
//! state(k) = state(k-1) + step(k).features (new or moved anchors)
//!                       + step(k).lines    (new edges, or edges whose Co changed)
//!                       − step(k).removed  (edges flipped away)
//! ```
//!
//! Coordinates are rounded to millimetres and Co to 10⁻³ before comparing, so jitter below
//! what a picture can show does not count as a change. A reader rebuilds state `k` by applying
//! steps `0..=k` in order; the report's JavaScript keeps checkpoints to seek backwards quickly.
//!
//! Step 0 is the initial view (before any move); step `k ≥ 1` is the view after move `k − 1`.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vantage_explorer::world_map::WorldMap;
use vantage_geometry::Pose;

/// Millimetres: the resolution of positions in the replay.
const POSITION_STEP_M: f64 = 1e-3;
/// The resolution of Co in the replay.
const CO_STEP: f64 = 1e-3;

fn mm(v: f64) -> i64 {
    (v / POSITION_STEP_M).round() as i64
}

fn milli_co(co: f64) -> i64 {
    (co / CO_STEP).round() as i64
}

/// One view's changes to the world map, and where it was taken from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayStep {
    /// True camera pose of the view: `[x_m, y_m, heading_rad]`.
    pub view: [f64; 3],
    /// Features new or moved since the previous step: `[id, x_m, y_m]` of the anchor.
    #[serde(rename = "f", default, skip_serializing_if = "Vec::is_empty")]
    pub features: Vec<[f64; 3]>,
    /// Construction lines new or with a changed Co: `[a, b, co]` (feature ids).
    #[serde(rename = "l", default, skip_serializing_if = "Vec::is_empty")]
    pub lines: Vec<[f64; 3]>,
    /// Construction lines gone since the previous step: `[a, b]`.
    #[serde(rename = "r", default, skip_serializing_if = "Vec::is_empty")]
    pub removed: Vec<[u32; 2]>,
}

/// Records the world map's changes view by view.
#[derive(Debug, Clone, Default)]
pub struct ReplayRecorder {
    features: BTreeMap<u32, (i64, i64)>,
    lines: BTreeMap<(u32, u32), i64>,
    steps: Vec<ReplayStep>,
}

impl ReplayRecorder {
    /// An empty recording.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records the map after a view taken from `camera` (true pose).
    pub fn record(&mut self, map: &WorldMap, camera: &Pose) {
        let round = |v: f64| mm(v) as f64 * POSITION_STEP_M;
        let mut step = ReplayStep {
            view: [
                round(camera.position.x),
                round(camera.position.y),
                (camera.heading_rad * 1e4).round() / 1e4,
            ],
            features: Vec::new(),
            lines: Vec::new(),
            removed: Vec::new(),
        };
        for f in map.features() {
            let p = map.anchor(f.id);
            let key = (mm(p.x), mm(p.y));
            if self.features.insert(f.id, key) != Some(key) {
                step.features.push([
                    f64::from(f.id),
                    key.0 as f64 * POSITION_STEP_M,
                    key.1 as f64 * POSITION_STEP_M,
                ]);
            }
        }
        let mut now: BTreeMap<(u32, u32), i64> = BTreeMap::new();
        for line in map.lines() {
            let co = milli_co(line.co);
            now.insert((line.a, line.b), co);
            if self.lines.get(&(line.a, line.b)) != Some(&co) {
                step.lines
                    .push([f64::from(line.a), f64::from(line.b), co as f64 * CO_STEP]);
            }
        }
        step.removed = self
            .lines
            .keys()
            .filter(|k| !now.contains_key(k))
            .map(|&(a, b)| [a, b])
            .collect();
        self.lines = now;
        self.steps.push(step);
    }

    /// The steps recorded so far.
    pub fn finish(self) -> Vec<ReplayStep> {
        self.steps
    }
}

/// What the report needs of one move besides the map: the decision and the coverage after it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MoveBrief {
    /// An initial-scan rotation.
    pub scan: bool,
    /// The strategy or phase that chose the move.
    pub label: String,
    /// The chosen obstacle (construction line `a–b`), if any.
    pub obstacle: Option<[u32; 2]>,
    /// The target position of the robot, metres.
    pub target: Option<[f64; 2]>,
    /// Cumulative distance after the move, metres (10⁻⁴).
    pub distance_m: f64,
    /// Area seen after the move, percent (10⁻³, as in `moves.csv`).
    pub area_pct: f64,
    /// Obstacles seen after the move, percent (10⁻³).
    pub obstacles_pct: f64,
    /// The chosen candidate's joint utility IJ, where the strategy has one.
    pub ij: Option<f64>,
    /// The score the strategy maximised.
    pub score: f64,
}

/// The contents of `replay.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayFile {
    /// Format version of this file.
    pub format: u32,
    /// Scene name.
    pub scene: String,
    /// Ground-truth wall segments `[x1, y1, x2, y2]`, metres.
    pub walls: Vec<[f64; 4]>,
    /// The explorable region's outline, metres.
    pub region: Vec<[f64; 2]>,
    /// Camera field of view, radians.
    pub fov_rad: f64,
    /// Camera range, metres.
    pub range_m: f64,
    /// Robot radius, metres.
    pub radius_m: f64,
    /// Camera centre in the robot frame (x forward, y left), metres.
    pub camera_offset_m: [f64; 2],
    /// Co at and above which a construction line is an obstacle.
    pub obstacle_co: f64,
    /// One per move, in order (as the rows of `moves.csv`).
    pub moves: Vec<MoveBrief>,
    /// One per view: step 0 is the initial view, step `k + 1` follows move `k`.
    pub steps: Vec<ReplayStep>,
}

fn round_to(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}

impl ReplayFile {
    /// Assembles the file from a run that recorded its replay; `None` if it did not.
    pub fn from_run(spec: &super::RunSpec, result: &super::RunResult) -> Option<Self> {
        let steps = result.replay.clone()?;
        let scene = &spec.scene;
        let robot = spec.explorer.robot;
        let moves = result
            .moves
            .iter()
            .map(|m| {
                let part = |name: &str| m.decision.part(name);
                MoveBrief {
                    scan: m.scan,
                    label: m.decision.label.clone(),
                    obstacle: m.decision.obstacle.map(|(a, b)| [a, b]),
                    target: m
                        .decision
                        .target
                        .map(|t| [round_to(t.x, 3), round_to(t.y, 3)]),
                    distance_m: round_to(m.distance_m, 4),
                    area_pct: round_to(m.area_seen_pct, 3),
                    obstacles_pct: round_to(m.obstacles_seen_pct, 3),
                    ij: part("IJ").filter(|v| v.is_finite()).map(|v| round_to(v, 6)),
                    score: if m.decision.score.is_finite() {
                        round_to(m.decision.score, 6)
                    } else {
                        0.0
                    },
                }
            })
            .collect();
        Some(Self {
            format: 1,
            scene: scene.name.clone(),
            walls: scene
                .segments()
                .iter()
                .map(|s| {
                    let (a, b) = (s.segment.a, s.segment.b);
                    [a.x, a.y, b.x, b.y].map(|v| round_to(v, 4))
                })
                .collect(),
            region: scene
                .region
                .iter()
                .map(|p| [round_to(p.x, 4), round_to(p.y, 4)])
                .collect(),
            fov_rad: robot.fov_rad,
            range_m: robot.range_m,
            radius_m: robot.radius_m,
            camera_offset_m: robot.camera_offset_m,
            obstacle_co: result.explorer.map().config().obstacle_co,
            moves,
            steps,
        })
    }
}
