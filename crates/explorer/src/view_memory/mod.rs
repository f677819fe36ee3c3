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
pub mod view_product;

pub use area_histogram::AreaHistogram;
pub use obstacle_histogram::{ObstacleHistogram, Side};
pub use occlusion::OcclusionGrid;

use crate::region::Region;
use crate::robot::RobotConfig;
use crate::world_map::{ConstructionLine, FeatureId, WorldMap};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vantage_geometry::{Pose, Segment, Vec2, distance_point_segment};

/// An obstacle side: the line's feature ids (lower first) and the side.
pub type SideKey = (FeatureId, FeatureId, Side);

/// An obstacle as the memory knows it: its ids and its end points to the millimetre.
type LineSignature = (FeatureId, FeatureId, [i64; 4]);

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
    /// How many of the map's wall faces the occlusion raster holds (faces are only added).
    #[serde(default)]
    faces_drawn: usize,
    views_recorded: usize,
    rebuilds: usize,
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
            faces_drawn: 0,
            views_recorded: 0,
            rebuilds: 0,
        }
    }

    /// Brings the memory up to date with the map and the views taken so far.
    ///
    /// New views are added. When the obstacles changed since the last update, the memory is
    /// re-assessed where the change can matter, with the same result as rebuilding it from
    /// every view (every cell and bin keeps its views in view order):
    /// - the occlusion raster is redrawn, and compared with the old one cell by cell;
    /// - a past view is *affected* when a changed raster cell lies within its range (plus a
    ///   cell): no other view's rays meet a change, so nothing it saw changes;
    /// - area cells an affected view saw before or sees now are cleared and recorded again
    ///   from every view in order;
    /// - the histograms of new or moved obstacles, and of obstacles within range of an
    ///   affected view, are recorded again from every view; the others are kept.
    pub fn update(&mut self, region: &Region, map: &WorldMap, views: &[Pose], robot: &RobotConfig) {
        let obstacles: Vec<ConstructionLine> = map.obstacles().collect();
        let signature: Vec<_> = obstacles.iter().map(signature_of).collect();
        let recorded = self.views_recorded.min(views.len());
        let faces: Vec<Segment> = map.wall_faces().iter().map(|f| f.segment).collect();
        if signature != self.signature || faces.len() != self.faces_drawn {
            let (lo, hi) = region.bounds();
            let occlusion = OcclusionGrid::new(
                lo,
                hi,
                self.config.occlusion_cell_m,
                obstacles.iter().copied(),
                &faces,
            );
            let changed = self.occlusion.changed_cells(&occlusion);
            let old = std::mem::replace(&mut self.occlusion, occlusion);
            let reach_m = robot.range_m + self.config.occlusion_cell_m;
            let affected: Vec<&Pose> = views[..recorded]
                .iter()
                .filter(|v| {
                    changed
                        .iter()
                        .any(|c| (*c - v.position).length() <= reach_m)
                })
                .collect();
            self.reassess_area(&old, &affected, &views[..recorded], robot);
            self.reassess_obstacles(&obstacles, &signature, &affected, &views[..recorded], robot);
            self.signature = signature;
            self.faces_drawn = faces.len();
            self.rebuilds += 1;
        }
        for view in &views[recorded..] {
            let cells =
                self.area
                    .visible_cells(view, robot.fov_rad, robot.range_m, &self.occlusion);
            self.area.record(view.position, &cells);
            for l in &obstacles {
                self.record_line_view(l, view, robot);
            }
        }
        self.views_recorded = views.len();
    }

    /// Clears and records again every area cell one of `affected` saw under `old` or sees
    /// now, from every view of `recorded` in order.
    fn reassess_area(
        &mut self,
        old: &OcclusionGrid,
        affected: &[&Pose],
        recorded: &[Pose],
        robot: &RobotConfig,
    ) {
        let mut redo = vec![false; self.area.len()];
        let mut any = false;
        for v in affected {
            for occlusion in [old, &self.occlusion] {
                for i in self
                    .area
                    .visible_cells(v, robot.fov_rad, robot.range_m, occlusion)
                {
                    redo[i] = true;
                    any = true;
                }
            }
        }
        if !any {
            return;
        }
        self.area.clear(&redo);
        let (lo, hi) = self.area.bounds_of(&redo);
        let reach_m = robot.range_m + self.area.cell_m();
        for view in recorded {
            let p = view.position;
            let outside = Vec2::new(
                (lo.x - p.x).max(p.x - hi.x).max(0.0),
                (lo.y - p.y).max(p.y - hi.y).max(0.0),
            );
            if outside.length() > reach_m {
                continue;
            }
            let cells: Vec<usize> = self
                .area
                .visible_cells(view, robot.fov_rad, robot.range_m, &self.occlusion)
                .into_iter()
                .filter(|&i| redo[i])
                .collect();
            self.area.record(view.position, &cells);
        }
    }

    /// Keeps the histograms of obstacles that are unchanged and out of every affected view's
    /// range; records the others again from every view of `recorded` in order.
    fn reassess_obstacles(
        &mut self,
        obstacles: &[ConstructionLine],
        signature: &[LineSignature],
        affected: &[&Pose],
        recorded: &[Pose],
        robot: &RobotConfig,
    ) {
        let kept: std::collections::BTreeSet<LineSignature> =
            self.signature.iter().copied().collect();
        let mut previous = std::mem::take(&mut self.obstacles);
        for (l, sig) in obstacles.iter().zip(signature) {
            let near_change = affected
                .iter()
                .any(|v| distance_point_segment(v.position, &l.segment) <= robot.range_m);
            let sides = [Side::Left, Side::Right].map(|s| (l.a, l.b, s));
            if kept.contains(sig) && !near_change {
                for key in sides {
                    if let Some(h) = previous.remove(&key) {
                        self.obstacles.insert(key, h);
                    }
                }
                continue;
            }
            let n = obstacle_histogram::bin_count(l, self.config.obstacle_bin_m);
            for key in sides {
                self.obstacles.insert(
                    key,
                    ObstacleHistogram {
                        bins: vec![Vec::new(); n],
                    },
                );
            }
            for view in recorded {
                self.record_line_view(l, view, robot);
            }
        }
    }

    /// Records what `view` saw of the obstacle `l`: the bins of the side it stands on.
    fn record_line_view(&mut self, l: &ConstructionLine, view: &Pose, robot: &RobotConfig) {
        if distance_point_segment(view.position, &l.segment) > robot.range_m {
            return;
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
        if let Some(h) = self.obstacles.get_mut(&(l.a, l.b, side)) {
            for (i, xi) in seen {
                h.bins[i].push(xi);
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
