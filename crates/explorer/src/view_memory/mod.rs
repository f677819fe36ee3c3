//! View memory (thesis §4.3): what has been seen, and from where.
//!
//! - [`obstacle_histogram`]: each side of each obstacle keeps a 1D histogram along its length
//!   of the angles it was seen from (§4.3.1, Fig 4.5).
//! - [`area_histogram`]: the explorable region keeps a 2D histogram of the directions each
//!   cell was seen from (§4.3.2, Fig 4.6).
//!
//! Both depend on the world map through occlusion: a cell counted as seen may turn out to lie
//! behind an obstacle found later, and then it was not seen after all (§5.2.1). The memory is
//! therefore re-assessed whenever the set of obstacles changes — only where the change can
//! matter, with the result of a rebuild from every past view ([`ViewMemory::update`]) — and
//! extended with the newest view otherwise.

pub mod area_histogram;
pub mod obstacle_histogram;
pub mod occlusion;
pub(crate) mod reassess;
pub(crate) mod reassess_obstacles;
pub mod shadow;
pub mod view_index;
pub mod view_product;

pub use area_histogram::AreaHistogram;
pub use obstacle_histogram::{ObstacleHistogram, Side};
pub use occlusion::OcclusionGrid;
pub use view_index::ViewIndex;

use reassess::{Change, Redo, Redraw};

use crate::region::Region;
use crate::robot::RobotConfig;
use crate::world_map::{ConstructionLine, FeatureId, WorldMap};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vantage_geometry::{Pose, Segment, distance_point_segment};

/// An obstacle side: the line's feature ids (lower first) and the side.
pub type SideKey = (FeatureId, FeatureId, Side);

/// How far past the range a new view's lines lose their purity, metres (see
/// [`ViewMemory::update`]): far more than a segment moves without changing its signature.
const PURITY_MARGIN_M: f64 = 0.01;

/// An obstacle as the memory knows it: its ids and its end points to the millimetre.
type LineSignature = (FeatureId, FeatureId, [i64; 4]);

/// One line of two line lists walked together by [`merge_lines`].
enum LineStep {
    /// The old list's line `i` is not in the new one.
    Left(usize),
    /// The new list's line `j` is not in the old one.
    New(usize),
    /// The old list's line `i` is the new one's line `j` (same key; it may have moved).
    Stayed(usize, usize),
}

/// Walks the old and the new line lists together, calling `step` for every line of either.
/// Both lists are sorted by line key, as the map lists its lines, so one merge pairs them.
fn merge_lines(old: &[LineSignature], new: &[LineSignature], mut step: impl FnMut(LineStep)) {
    let key = |s: &LineSignature| (s.0, s.1);
    let sorted = |s: &[LineSignature]| s.windows(2).all(|w| key(&w[0]) < key(&w[1]));
    debug_assert!(sorted(old) && sorted(new), "line lists are sorted by key");
    let (mut i, mut j) = (0, 0);
    loop {
        match (old.get(i), new.get(j)) {
            (Some(o), Some(n)) if key(o) == key(n) => {
                step(LineStep::Stayed(i, j));
                i += 1;
                j += 1;
            }
            (Some(o), Some(n)) if key(o) < key(n) => {
                step(LineStep::Left(i));
                i += 1;
            }
            (Some(_), None) => {
                step(LineStep::Left(i));
                i += 1;
            }
            (_, Some(_)) => {
                step(LineStep::New(j));
                j += 1;
            }
            (None, None) => break,
        }
    }
}

fn signature_of(l: &ConstructionLine) -> LineSignature {
    let q = |v: f64| (v * 1000.0).round() as i64;
    (
        l.a,
        l.b,
        [
            q(l.segment.a.x),
            q(l.segment.a.y),
            q(l.segment.b.x),
            q(l.segment.b.y),
        ],
    )
}

/// Resolution of the view memory. Not fixed by the thesis ("depend upon the resolution of
/// their respective bin sizes", §5.2); defaults chosen here.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ViewMemoryConfig {
    /// Length of an obstacle-histogram bin, metres. Default 0.25.
    pub obstacle_bin_m: f64,
    /// Side of an area-histogram cell, metres. Default 0.25.
    pub area_cell_m: f64,
    /// Cell of the occlusion raster, metres. Default 0.1.
    pub occlusion_cell_m: f64,
}

impl Default for ViewMemoryConfig {
    fn default() -> Self {
        Self {
            obstacle_bin_m: 0.25,
            area_cell_m: 0.25,
            occlusion_cell_m: 0.1,
        }
    }
}

/// The obstacle and area histograms for the current world map.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ViewMemory {
    config: ViewMemoryConfig,
    occlusion: OcclusionGrid,
    #[serde(with = "crate::serde_pairs")]
    obstacles: BTreeMap<SideKey, ObstacleHistogram>,
    area: AreaHistogram,
    signature: Vec<LineSignature>,
    /// The segments of the lines of `signature` as the occlusion raster holds them (to the
    /// bit: the raster is redrawn where they differ from the map's). Empty in memories saved
    /// without it, whose raster is then drawn again in full once.
    #[serde(default)]
    drawn: Vec<Segment>,
    /// For each obstacle whose histograms were recorded, from every view, with one segment:
    /// that segment (see [`reassess`]). Empty in memories saved without it, whose histograms
    /// are then recorded again in full where a change can matter.
    #[serde(default, with = "crate::serde_pairs")]
    pure: BTreeMap<(FeatureId, FeatureId), Segment>,
    /// How many of the map's wall faces the occlusion raster holds (faces are only added).
    #[serde(default)]
    faces_drawn: usize,
    views_recorded: usize,
    rebuilds: usize,
    /// Indexes derived from the fields above, rebuilt when missing.
    #[serde(skip)]
    derived: Derived,
}

/// What the memory derives from its own fields to answer "where" questions fast.
#[derive(Debug, Clone, Default)]
struct Derived {
    /// One flag per occlusion cell: true where a drawn wall face passes.
    face: Vec<bool>,
    /// The positions of the recorded views.
    views: ViewIndex,
    /// For the obstacle sides recorded since the memory was made or loaded: per bin, the
    /// index of the view of each stored angle.
    bin_views: BTreeMap<SideKey, Vec<Vec<u32>>>,
}

impl ViewMemory {
    /// An empty memory for a region.
    pub fn new(config: ViewMemoryConfig, region: &Region) -> Self {
        let (lo, hi) = region.bounds();
        Self {
            config,
            occlusion: OcclusionGrid::new(lo, hi, config.occlusion_cell_m, std::iter::empty(), &[]),
            obstacles: BTreeMap::new(),
            area: AreaHistogram::new(region, config.area_cell_m),
            signature: Vec::new(),
            drawn: Vec::new(),
            pure: BTreeMap::new(),
            faces_drawn: 0,
            views_recorded: 0,
            rebuilds: 0,
            derived: Derived::default(),
        }
    }

    /// Brings the memory up to date with the map and the views taken so far.
    ///
    /// New views are added. When the obstacles changed since the last update, the memory is
    /// re-assessed where the change can matter, with the same result as rebuilding it from
    /// every view (every cell and bin keeps its views in view order):
    /// - the occlusion raster is redrawn where lines were removed, added or moved and where
    ///   faces were added (see [`occlusion`]);
    /// - a past view is *affected* when a changed raster cell lies within its range (plus a
    ///   cell): no other view's rays meet a change, so nothing it saw changes;
    /// - area cells an affected view saw before or sees now along a ray that meets a cell
    ///   turned free or occupied are cleared, and recorded again from every view in order
    ///   (along the rays that can meet them, see [`shadow`]);
    /// - the histograms of new or moved obstacles, and of obstacles within range of an
    ///   affected view unless pure (see the module `reassess_obstacles`), are recorded again
    ///   from every view; in pure ones, the angles of affected views whose sight line to a bin
    ///   may cross a changed cell are recorded again; the others are kept.
    pub fn update(&mut self, region: &Region, map: &WorldMap, views: &[Pose], robot: &RobotConfig) {
        let obstacles: Vec<ConstructionLine> = map.obstacles().collect();
        let signature: Vec<_> = obstacles.iter().map(signature_of).collect();
        let recorded = self.views_recorded.min(views.len());
        if self.derived.views.len() != recorded {
            self.derived.views = ViewIndex::new(views[..recorded].iter().map(|v| v.position));
        }
        let faces = map.wall_faces();
        if signature != self.signature || faces.len() != self.faces_drawn {
            let redraw = self.redraw(region, map, &obstacles, &signature);
            let reach_m = robot.range_m + self.config.occlusion_cell_m;
            let (affected, change) = match &redraw {
                Redraw::Cells(changes) => (
                    self.affected_views(changes, &views[..recorded], reach_m),
                    self.change_blocks(changes),
                ),
                Redraw::Whole(_) => ((0..recorded).collect(), Change::everywhere()),
            };
            let affected_at = affected;
            let affected: Vec<&Pose> = affected_at.iter().map(|&i| &views[i]).collect();
            let mut redo = Redo::new(self.area.len());
            self.mark_seen(&mut redo, &affected, &change.opening, robot);
            match redraw {
                Redraw::Cells(changes) => self.occlusion.set_cells(&changes),
                Redraw::Whole(grid) => self.occlusion = grid,
            }
            self.mark_seen(&mut redo, &affected, &change.opening, robot);
            self.reassess_area(&mut redo, &views[..recorded], robot);
            self.reassess_obstacles(
                map,
                &obstacles,
                &signature,
                &affected_at,
                &change.any,
                views,
                robot,
            );
            self.signature = signature;
            self.drawn = obstacles.iter().map(|l| l.segment).collect();
            self.faces_drawn = faces.len();
            self.rebuilds += 1;
        }
        for (index, view) in views.iter().enumerate().skip(recorded) {
            let cells =
                self.area
                    .visible_cells(view, robot.fov_rad, robot.range_m, &self.occlusion);
            self.area.record(view.position, &cells);
            // A line is recorded from this view with its current segment: its histogram is pure
            // only if that is the segment its other views were recorded with. Lines just out
            // of range count too: at another segment they might have been in range.
            for l in map.obstacles_near(view.position, robot.range_m + PURITY_MARGIN_M) {
                if self.pure.get(&(l.a, l.b)) != Some(&l.segment) {
                    self.pure.remove(&(l.a, l.b));
                }
                if let Some((side, seen)) = self.line_view(&l, view, robot) {
                    self.record_bins(&l, side, &seen, index);
                }
            }
            self.derived.views.push(view.position);
        }
        self.views_recorded = views.len();
    }

    /// What `view` sees of the obstacle `l`: the side it stands on and the bins of that side
    /// in view, with their angles ξ (`None` when the line is out of range).
    fn line_view(
        &self,
        l: &ConstructionLine,
        view: &Pose,
        robot: &RobotConfig,
    ) -> Option<(Side, Vec<(usize, f64)>)> {
        if distance_point_segment(view.position, &l.segment) > robot.range_m {
            return None;
        }
        let side = Side::of(l, view.position);
        let centres = obstacle_histogram::bin_centres(l, self.config.obstacle_bin_m);
        let seen = obstacle_histogram::visible_bins(
            l,
            side,
            &centres,
            view,
            robot.fov_rad,
            robot.range_m,
            &self.occlusion,
        );
        Some((side, seen))
    }

    /// Records that view number `index` saw the bins `seen` of `side` of the obstacle `l`.
    fn record_bins(
        &mut self,
        l: &ConstructionLine,
        side: Side,
        seen: &[(usize, f64)],
        index: usize,
    ) {
        let mut ids = self.derived.bin_views.get_mut(&(l.a, l.b, side));
        if let Some(h) = self.obstacles.get_mut(&(l.a, l.b, side)) {
            for &(i, xi) in seen {
                h.bins[i].push(xi);
                if let Some(ids) = ids.as_mut() {
                    ids[i].push(index as u32);
                }
            }
        }
    }

    /// The settings.
    pub fn config(&self) -> &ViewMemoryConfig {
        &self.config
    }

    /// The occlusion raster of the current obstacles.
    pub fn occlusion(&self) -> &OcclusionGrid {
        &self.occlusion
    }

    /// The area histogram.
    pub fn area(&self) -> &AreaHistogram {
        &self.area
    }

    /// The histogram of one obstacle side (present for every current obstacle).
    pub fn obstacle(&self, key: &SideKey) -> Option<&ObstacleHistogram> {
        self.obstacles.get(key)
    }

    /// Every obstacle side's histogram.
    pub fn obstacles(&self) -> &BTreeMap<SideKey, ObstacleHistogram> {
        &self.obstacles
    }

    /// How many times the memory was re-assessed after the obstacles changed.
    pub fn rebuilds(&self) -> usize {
        self.rebuilds
    }
}

/// Two memories are equal when they hold the same histograms, occlusion and views, however
/// often each was re-assessed on the way.
impl PartialEq for ViewMemory {
    fn eq(&self, other: &Self) -> bool {
        self.config == other.config
            && self.occlusion == other.occlusion
            && self.obstacles == other.obstacles
            && self.area == other.area
            && self.signature == other.signature
            && self.faces_drawn == other.faces_drawn
            && self.views_recorded == other.views_recorded
    }
}
