//! View memory (thesis §4.3): what has been seen, and from where.
//!
//! - [`obstacle_histogram`]: each side of each obstacle keeps a 1D histogram along its length
//!   of the angles it was seen from (§4.3.1, Fig 4.5).
//! - [`area_histogram`]: the explorable region keeps a 2D histogram of the directions each
//!   cell was seen from (§4.3.2, Fig 4.6).
//!
//! Both depend on the world map through occlusion: a cell counted as seen may turn out to lie
//! behind an obstacle found later, and then it was not seen after all (§5.2.1). The memory is
//! therefore re-assessed from every past view whenever the set of obstacles changes, and
//! extended with the newest view otherwise (which gives the same result, cheaper).

pub mod area_histogram;
pub mod obstacle_histogram;
pub mod occlusion;

pub use area_histogram::AreaHistogram;
pub use obstacle_histogram::{ObstacleHistogram, Side};
pub use occlusion::OcclusionGrid;

use crate::region::Region;
use crate::robot::RobotConfig;
use crate::world_map::{ConstructionLine, FeatureId, WorldMap};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vantage_geometry::{Pose, distance_point_segment};

/// An obstacle side: the line's feature ids (lower first) and the side.
pub type SideKey = (FeatureId, FeatureId, Side);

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
    signature: Vec<(FeatureId, FeatureId, [i64; 4])>,
    views_recorded: usize,
    rebuilds: usize,
}

impl ViewMemory {
    /// An empty memory for a region.
    pub fn new(config: ViewMemoryConfig, region: &Region) -> Self {
        let (lo, hi) = region.bounds();
        Self {
            config,
            occlusion: OcclusionGrid::new(lo, hi, config.occlusion_cell_m, std::iter::empty()),
            obstacles: BTreeMap::new(),
            area: AreaHistogram::new(region, config.area_cell_m),
            signature: Vec::new(),
            views_recorded: 0,
            rebuilds: 0,
        }
    }

    /// Brings the memory up to date with the map and the views taken so far.
    pub fn update(&mut self, region: &Region, map: &WorldMap, views: &[Pose], robot: &RobotConfig) {
        let signature: Vec<_> = map
            .obstacles()
            .map(|l| {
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
            })
            .collect();
        let obstacles: Vec<ConstructionLine> = map.obstacles().collect();
        if signature != self.signature {
            let (lo, hi) = region.bounds();
            self.occlusion = OcclusionGrid::new(
                lo,
                hi,
                self.config.occlusion_cell_m,
                obstacles.iter().copied(),
            );
            self.area = AreaHistogram::new(region, self.config.area_cell_m);
            self.obstacles = obstacles
                .iter()
                .flat_map(|l| {
                    let n = obstacle_histogram::bin_count(l, self.config.obstacle_bin_m);
                    [Side::Left, Side::Right].map(|s| {
                        (
                            (l.a, l.b, s),
                            ObstacleHistogram {
                                bins: vec![Vec::new(); n],
                            },
                        )
                    })
                })
                .collect();
            self.signature = signature;
            self.views_recorded = 0;
            self.rebuilds += 1;
        }
        for view in &views[self.views_recorded.min(views.len())..] {
            let cells =
                self.area
                    .visible_cells(view, robot.fov_rad, robot.range_m, &self.occlusion);
            self.area.record(view.position, &cells);
            for l in &obstacles {
                if distance_point_segment(view.position, &l.segment) > robot.range_m {
                    continue;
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
        }
        self.views_recorded = views.len();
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

    /// How many times the memory was re-assessed from all views.
    pub fn rebuilds(&self) -> usize {
        self.rebuilds
    }
}
