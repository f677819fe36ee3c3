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
//!
//! # The view-memory layers
//!
//! Besides the map, each step carries the changes of the explorer's view memory (§4.3), the
//! memory the strategies score candidates against (the explorer's own, read after each view),
//! so that every strategy's run shows it:
//!
//! - the **seen-area histogram** (§4.3.2, Fig 4.6): each 0.25 m cell's count of views, stored
//!   as a level `0` (unseen) or `1 + ⌊log₂ count⌋` (1, 2–3, 4–7, … views, at most
//!   [`AREA_LEVELS`]). A cell's level changes a handful of times in a run, not at every view,
//!   so the deltas stay small: step `k`'s `a` is the flat list `cell, level, cell, level, …`
//!   of the cells whose level changed (level 0: a cell that turned out to be occluded when an
//!   obstacle appeared, §5.2.1).
//! - the **obstacle-view histograms** (§4.3.1, Fig 4.5): for each side of each obstacle and
//!   each 0.25 m bin along it, which of [`VIEW_SECTORS`] equal sectors of the view angle
//!   ξ ∈ (−90°, 90°) it was seen from, as a bit mask. Step `k`'s `h` lists the sides whose
//!   masks changed as `[a, b, side, mask₀, mask₁, …]` (side 0 left, 1 right of a → b);
//!   `hr` lists the sides gone, `[a, b, side]`.
//!
//! The grid of the area cells is in the file's header ([`AreaGrid`]).
//!
//! # The floor boundary
//!
//! With a camera that reports the floor boundary, step `k`'s `wf` lists the wall faces the
//! map gained, `[x1, y1, x2, y2]`, and `fp` the view's floor profile: where each ray's floor
//! ends, `[x, y, kind]` (0 a wall, 1 open floor, 2 a wall nearer than the image shows).
//!
//! # The plan
//!
//! A strategy that plans over the whole map (`whole-map`) gives each move's brief its planned
//! path, `pl`: the corners of the straight legs from the robot's position before the move to
//! the target; and its tour, `tr`: the targets it means to visit after this one, in order.
//! Both are left out for strategies that plan one move at a time.

mod layers;

pub use layers::{
    AREA_LEVELS, AreaGrid, LayerState, SideId, VIEW_SECTORS, area_level, view_sector,
};

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vantage_explorer::exploration::Explorer;
use vantage_explorer::observation::FloorReach;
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
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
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
    /// Area cells whose histogram level changed: flat `cell, level, cell, level, …` (see the
    /// module docs).
    #[serde(rename = "a", default, skip_serializing_if = "Vec::is_empty")]
    pub area: Vec<u32>,
    /// Obstacle sides whose view-sector masks changed: `[a, b, side, mask per bin…]`.
    #[serde(rename = "h", default, skip_serializing_if = "Vec::is_empty")]
    pub sides: Vec<Vec<u32>>,
    /// Obstacle sides gone since the previous step: `[a, b, side]`.
    #[serde(rename = "hr", default, skip_serializing_if = "Vec::is_empty")]
    pub sides_removed: Vec<[u32; 3]>,
    /// Wall faces of the floor boundary new since the previous step: `[x1, y1, x2, y2]`.
    #[serde(rename = "wf", default, skip_serializing_if = "Vec::is_empty")]
    pub faces: Vec<[f64; 4]>,
    /// The view's floor profile, where each ray's floor ends (through the explorer's camera
    /// estimate): `[x, y, kind]`, kind 0 a wall, 1 open floor, 2 a wall nearer than the image
    /// shows.
    #[serde(rename = "fp", default, skip_serializing_if = "Vec::is_empty")]
    pub floor: Vec<[f64; 3]>,
}

/// The world map at one step, as a reader of the replay rebuilds it: feature anchors (metres)
/// and construction lines with their Co.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MapState {
    /// Feature id → anchor `[x_m, y_m]`.
    pub features: BTreeMap<u32, [f64; 2]>,
    /// Construction line `(a, b)` → Co.
    pub lines: BTreeMap<(u32, u32), f64>,
}

impl MapState {
    /// Applies one step's map changes (what the report's JavaScript does).
    pub fn apply(&mut self, step: &ReplayStep) {
        for [id, x, y] in &step.features {
            self.features.insert(*id as u32, [*x, *y]);
        }
        for [a, b, co] in &step.lines {
            self.lines.insert((*a as u32, *b as u32), *co);
        }
        for [a, b] in &step.removed {
            self.lines.remove(&(*a, *b));
        }
    }
}

/// Records the world map's changes view by view.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ReplayRecorder {
    features: BTreeMap<u32, (i64, i64)>,
    #[serde(with = "vantage_explorer::serde_pairs")]
    lines: BTreeMap<(u32, u32), i64>,
    steps: Vec<ReplayStep>,
    /// Wall faces recorded so far (the map only adds faces).
    #[serde(default)]
    faces: usize,
    layers: LayerState,
    grid: Option<AreaGrid>,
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
            ..ReplayStep::default()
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
        step.faces = map.wall_faces()[self.faces.min(map.wall_faces().len())..]
            .iter()
            .map(|f| {
                let s = f.segment;
                [s.a.x, s.a.y, s.b.x, s.b.y].map(round)
            })
            .collect();
        self.faces = map.wall_faces().len();
        self.steps.push(step);
    }

    /// Records the latest view's floor profile into the step [`Self::record`] wrote last.
    pub fn record_floor(&mut self, explorer: &Explorer) {
        let (Some(profile), Some(camera), Some(step)) = (
            explorer.last_floor(),
            explorer.views().last(),
            self.steps.last_mut(),
        ) else {
            return;
        };
        let round = |v: f64| mm(v) as f64 * POSITION_STEP_M;
        step.floor = profile
            .rays()
            .iter()
            .map(|r| {
                let (range_m, kind) = match r.reach {
                    FloorReach::Wall { range_m, .. } => (range_m, 0.0),
                    FloorReach::Open { range_m, .. } => (range_m, 1.0),
                    FloorReach::Near { range_m } => (range_m, 2.0),
                };
                let b = camera.heading_rad + r.bearing_in_camera_rad;
                let p = camera.position + vantage_geometry::Vec2::from_angle(b) * range_m;
                [round(p.x), round(p.y), kind]
            })
            .collect();
    }

    /// Records the view-memory layers after the latest view into the step [`Self::record`]
    /// wrote last (call it right after). The memory is the explorer's own, the one its
    /// strategy reads.
    pub fn record_layers(&mut self, explorer: &Explorer) {
        let memory = explorer.memory();
        let now = LayerState::of(memory);
        if let Some(step) = self.steps.last_mut() {
            self.layers.diff_into(&now, step);
        }
        self.grid.get_or_insert_with(|| AreaGrid::of(memory));
        self.layers = now;
    }

    /// The layers as of the last [`Self::record_layers`].
    pub fn layers(&self) -> &LayerState {
        &self.layers
    }

    /// The grid of the seen-area layer, once layers were recorded.
    pub fn area_grid(&self) -> Option<AreaGrid> {
        self.grid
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
    /// The parts of IJ (eq 5.1), where the strategy has them: `[Io, Ia, Ip]` as computed
    /// (eqs 4.2–4.4) and `[Ĩo, Ĩa, Ĩp]` normalised to [0, 1] (E5), 10⁻⁴.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parts: Option<[f64; 6]>,
    /// The best candidates considered, best first (at most [`REPLAY_CANDIDATES`]):
    /// `[x_m, y_m, heading_rad, score, a, b]` with the obstacle's feature ids (−1 for none);
    /// positions to the centimetre, headings to 10⁻² rad, scores to four significant digits.
    #[serde(rename = "c", default, skip_serializing_if = "Vec::is_empty")]
    pub considered: Vec<ReplayCandidate>,
    /// The planned path from the robot's position before the move to the target, as the
    /// corners after the robot's (straight legs), `[x_m, y_m]` to the millimetre; empty for
    /// strategies that plan one move at a time.
    #[serde(rename = "pl", default, skip_serializing_if = "Vec::is_empty")]
    pub plan: Vec<[f64; 2]>,
    /// The targets after this one in the planner's visiting order, `[x_m, y_m]` to the
    /// millimetre; empty for strategies without a tour.
    #[serde(rename = "tr", default, skip_serializing_if = "Vec::is_empty")]
    pub tour: Vec<[f64; 2]>,
}

/// Candidates kept per move in the replay (of the strategy's up to
/// [`vantage_explorer::exploration::strategy::MAX_CONSIDERED`]): enough to see the choice,
/// few enough that a 10,000-move replay stays a few megabytes.
pub const REPLAY_CANDIDATES: usize = 12;

/// A candidate in the replay: `(x_m, y_m, heading_rad, score, a, b)`, serialised as a JSON
/// array (ids as integers, −1 for no obstacle).
pub type ReplayCandidate = (f64, f64, f64, f64, i64, i64);

/// `v` to `digits` significant digits (0 stays 0; non-finite becomes 0).
fn significant(v: f64, digits: i32) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return 0.0;
    }
    let e = v.abs().log10().floor() as i32;
    round_to(v, digits - 1 - e)
}

/// Points to the millimetre, as `[x_m, y_m]`.
fn points_mm(points: &[vantage_geometry::Vec2]) -> Vec<[f64; 2]> {
    points
        .iter()
        .map(|p| [round_to(p.x, 3), round_to(p.y, 3)])
        .collect()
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
    /// The grid of the seen-area layer (absent in replays of format 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area_grid: Option<AreaGrid>,
    /// Sectors of an obstacle bin's view mask ([`VIEW_SECTORS`]; 0 in replays of format 1).
    #[serde(default)]
    pub view_sectors: u32,
}

pub(crate) fn round_to(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}

impl ReplayFile {
    /// Assembles the file from a run that recorded its replay; `None` if it did not.
    pub fn from_run(spec: &super::RunSpec, result: &super::RunResult) -> Option<Self> {
        let steps = result.replay.clone()?;
        let scene = &spec.scene;
        let robot = spec.settings.explorer.robot;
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
                    parts: {
                        let p = ["Io", "Ia", "Ip", "Io_n", "Ia_n", "Ip_n"]
                            .map(|name| part(name).filter(|v| v.is_finite()));
                        p.iter()
                            .all(Option::is_some)
                            .then(|| p.map(|v| round_to(v.unwrap_or(0.0), 4)))
                    },
                    considered: m
                        .decision
                        .considered
                        .iter()
                        .take(REPLAY_CANDIDATES)
                        .map(|c| {
                            let (a, b) = c
                                .obstacle
                                .map_or((-1, -1), |(a, b)| (i64::from(a), i64::from(b)));
                            (
                                round_to(c.target.x, 2),
                                round_to(c.target.y, 2),
                                round_to(c.heading_rad, 2),
                                significant(c.score, 4),
                                a,
                                b,
                            )
                        })
                        .collect(),
                    plan: points_mm(&m.decision.plan),
                    tour: points_mm(&m.decision.tour),
                }
            })
            .collect();
        Some(Self {
            format: 2,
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
            area_grid: Some(AreaGrid::of(result.explorer.memory())),
            view_sectors: VIEW_SECTORS,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use vantage_explorer::exploration::ExplorerConfig;
    use vantage_explorer::exploration::strategies::{Measure, ViewImprovement};
    use vantage_explorer::localisation::OdometryModel;
    use vantage_explorer::region::Region;
    use vantage_explorer::view_memory::ViewMemory;
    use vantage_scene::builtin;
    use vantage_sim::robot::SimRobot;
    use vantage_sim::sensor::{CornerNoise, CornerSensor};

    /// The map part of a replay state: features (mm) and lines (Co in 10⁻³).
    type QuantisedMap = (BTreeMap<u32, (i64, i64)>, BTreeMap<(u32, u32), i64>);

    fn apply_map(state: &mut QuantisedMap, step: &ReplayStep) {
        for [id, x, y] in &step.features {
            state.0.insert(*id as u32, (mm(*x), mm(*y)));
        }
        for [a, b, co] in &step.lines {
            state.1.insert((*a as u32, *b as u32), milli_co(*co));
        }
        for [a, b] in &step.removed {
            state.1.remove(&(*a, *b));
        }
    }

    fn map_state(map: &WorldMap) -> QuantisedMap {
        let features = map
            .features()
            .iter()
            .map(|f| {
                let p = map.anchor(f.id);
                (f.id, (mm(p.x), mm(p.y)))
            })
            .collect();
        let lines = map.lines().map(|l| ((l.a, l.b), milli_co(l.co))).collect();
        (features, lines)
    }

    fn empty_step() -> ReplayStep {
        ReplayStep::default()
    }

    #[test]
    fn levels_and_sectors() {
        assert_eq!(
            [0, 1, 2, 3, 4, 7, 8, 1000].map(area_level),
            [0, 1, 2, 2, 3, 3, 4, AREA_LEVELS]
        );
        let half = std::f64::consts::FRAC_PI_2;
        assert_eq!(view_sector(-half), 0);
        assert_eq!(view_sector(-half + 1e-9), 0);
        assert_eq!(view_sector(0.01), VIEW_SECTORS / 2);
        assert_eq!(view_sector(half), VIEW_SECTORS - 1);
        assert_eq!(view_sector(f64::NAN), 0);
    }

    /// Random layer states in sequence: applying each diff to the previous state gives the next.
    #[test]
    fn layer_deltas_rebuild_random_states() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let random_state = |rng: &mut ChaCha8Rng| {
            let mut s = LayerState::default();
            for _ in 0..rng.random_range(0..60) {
                s.area
                    .insert(rng.random_range(0..80), rng.random_range(1..=AREA_LEVELS));
            }
            for _ in 0..rng.random_range(0..8) {
                let bins = rng.random_range(1..5);
                let side = (
                    rng.random_range(0..5),
                    rng.random_range(5..9),
                    rng.random_range(0..2),
                );
                s.sides
                    .insert(side, (0..bins).map(|_| rng.random_range(0..64)).collect());
            }
            s
        };
        let (mut prev, mut rebuilt) = (LayerState::default(), LayerState::default());
        for _ in 0..200 {
            let now = random_state(&mut rng);
            let mut step = empty_step();
            prev.diff_into(&now, &mut step);
            rebuilt.apply(&step);
            assert_eq!(rebuilt, now);
            prev = now;
        }
    }

    /// A real exploration with sensor and odometry noise (so lines move, appear and vanish):
    /// after every view, the state rebuilt from the deltas equals the full state computed from
    /// scratch — the map from the explorer's map, the layers from a fresh view memory.
    #[test]
    fn deltas_rebuild_every_step_of_a_noisy_run() {
        let scene = builtin::by_name("basic").expect("built-in scene");
        let config = ExplorerConfig::default();
        let mut robot = SimRobot::new(
            scene.start,
            config.robot.radius_m,
            OdometryModel {
                distance_sigma_fraction: 0.03,
                rotation_sigma_rad_per_rad: 0.02,
                ..OdometryModel::default()
            },
            3,
        );
        let mut sensor = CornerSensor::new(
            config.robot.fov_rad,
            config.robot.range_m,
            CornerNoise {
                bearing_sigma_rad: 0.01,
                range_sigma_m: 0.04,
            },
            3,
        );
        let mut explorer = Explorer::new(config, Region::new(scene.region.clone()), scene.start);
        let mut strategy = ViewImprovement::new(Measure::Joint);
        let mut recorder = ReplayRecorder::new();
        let (mut map, mut layers) = (QuantisedMap::default(), LayerState::default());
        let (mut removed_lines, mut cleared_cells, mut side_changes) = (0, 0, 0);
        for k in 0..(config.sensing.scan_views + 25) {
            if k > 0 {
                let Ok(d) = explorer.next_move(&mut strategy) else {
                    break;
                };
                let out = robot.execute(&scene, &d.mv);
                explorer.apply_odometry(&out.odometry);
            }
            let camera = config.robot.camera_pose(&robot.true_pose());
            explorer
                .observe(&sensor.observe(&scene, &camera))
                .expect("finite observations");
            recorder.record(explorer.map(), &camera);
            recorder.record_layers(&explorer);
            let step = recorder.steps.last().expect("a step per view").clone();
            removed_lines += step.removed.len();
            cleared_cells += step.area.chunks(2).filter(|p| p[1] == 0).count();
            side_changes += step.sides.len();
            apply_map(&mut map, &step);
            layers.apply(&step);
            assert_eq!(map, map_state(explorer.map()), "map after view {k}");
            let mut fresh = ViewMemory::new(config.memory, explorer.region());
            fresh.update(
                explorer.region(),
                explorer.map(),
                explorer.views(),
                &config.robot,
            );
            assert_eq!(layers, LayerState::of(&fresh), "layers after view {k}");
            assert_eq!(&layers, recorder.layers());
        }
        assert!(!layers.area.is_empty() && !layers.sides.is_empty());
        // The noise must have exercised the removals too (63 lines and 519 cells here).
        assert!(side_changes > 0 && removed_lines > 0 && cleared_cells > 0);
        println!("removed lines {removed_lines}, cleared cells {cleared_cells}");
    }
}
