//! The available area of a scene and the part of it the camera has seen, on a grid.
//!
//! Both use the same visibility model, so that "seen" is always a subset of what could be
//! seen: walls are rasterised into blocked cells, and rays are marched through the grid from
//! the camera until they reach a blocked cell or the sensor's range.
//!
//! Available area = free cells inside the region visible (in any direction: the robot can turn)
//! from some reachable position. Reachable positions are cell centres with at least the robot's
//! radius of clearance, connected to the start. Simplifications, documented: visibility is
//! computed from the rotation centre, not the offset camera; reachable positions are sampled on
//! a stride of about 0.25 m (coarser on very large maps, at most about 4000 samples).

use crate::index::SegmentIndex;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use vantage_geometry::{Grid, Pose, Vec2};
use vantage_scene::Scene;

/// Settings of the coverage grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CoverageConfig {
    /// Cell size, metres. Default 0.1.
    pub cell_m: f64,
    /// Spacing of the reachable positions sampled for the available area, metres. Default 0.25.
    pub sample_stride_m: f64,
    /// Most reachable positions sampled (the stride grows on large maps). Default 4000.
    pub max_samples: usize,
}

impl Default for CoverageConfig {
    fn default() -> Self {
        Self {
            cell_m: 0.1,
            sample_stride_m: 0.25,
            max_samples: 4000,
        }
    }
}

/// Available and seen cells of one scene.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CoverageGrid {
    grid: Grid,
    blocked: Vec<bool>,
    available: Vec<bool>,
    seen: Vec<bool>,
    reachable: Vec<bool>,
    available_count: usize,
    seen_count: usize,
    samples: Vec<Vec2>,
}

impl CoverageGrid {
    /// Computes the available area of `scene` for a robot of `radius_m` whose camera sees
    /// `range_m` far.
    pub fn new(scene: &Scene, radius_m: f64, range_m: f64, config: CoverageConfig) -> Self {
        let cell = config.cell_m.max(0.01);
        let (lo, hi) = scene.bounds();
        let layout = Grid::covering(lo, hi, cell, 1, usize::MAX);
        let n = layout.len();
        let mut grid = Self {
            grid: layout,
            blocked: vec![false; n],
            available: vec![false; n],
            seen: vec![false; n],
            reachable: vec![false; n],
            available_count: 0,
            seen_count: 0,
            samples: Vec::new(),
        };
        grid.rasterise_walls(scene);
        let index = SegmentIndex::new(scene.segments(), 1.0);
        grid.flood_reachable(scene, &index, radius_m);
        grid.compute_available(scene, range_m, config);
        grid
    }

    fn cell_of(&self, p: Vec2) -> Option<usize> {
        self.grid.index(p)
    }

    fn centre(&self, i: usize) -> Vec2 {
        self.grid.centre(i)
    }

    fn rasterise_walls(&mut self, scene: &Scene) {
        for s in scene.segments() {
            for i in self.grid.segment_cells(&s.segment) {
                self.blocked[i] = true;
            }
        }
    }

    fn flood_reachable(&mut self, scene: &Scene, index: &SegmentIndex, radius_m: f64) {
        let Some(start) = self.cell_of(scene.start.position) else {
            return;
        };
        let ok = |g: &Self, i: usize| {
            let c = g.centre(i);
            !g.blocked[i]
                && scene.in_region(c)
                && index.clearance_within(c, radius_m + 0.01) >= radius_m
        };
        let mut queue = VecDeque::new();
        self.reachable[start] = true;
        queue.push_back(start);
        while let Some(i) = queue.pop_front() {
            let next: Vec<usize> = self.grid.neighbours4(i).collect();
            for j in next {
                if !self.reachable[j] && ok(self, j) {
                    self.reachable[j] = true;
                    queue.push_back(j);
                }
            }
        }
    }

    fn compute_available(&mut self, scene: &Scene, range_m: f64, config: CoverageConfig) {
        let reachable: Vec<usize> = (0..self.reachable.len())
            .filter(|&i| self.reachable[i])
            .collect();
        let reachable_area = reachable.len() as f64 * self.grid.cell_m * self.grid.cell_m;
        let mut stride = config.sample_stride_m.max(self.grid.cell_m);
        if reachable_area / (stride * stride) > config.max_samples as f64 {
            stride = (reachable_area / config.max_samples as f64).sqrt();
        }
        let k = ((stride / self.grid.cell_m).round() as usize).max(1);
        self.samples = reachable
            .iter()
            .copied()
            .filter(|&i| {
                (i % self.grid.nx).is_multiple_of(k) && (i / self.grid.nx).is_multiple_of(k)
            })
            .map(|i| self.centre(i))
            .collect();
        if self.samples.is_empty() {
            self.samples = reachable
                .first()
                .map(|&i| vec![self.centre(i)])
                .unwrap_or_default();
        }
        let rays = ((std::f64::consts::TAU * range_m / (self.grid.cell_m * 0.5)).ceil() as usize)
            .clamp(64, 4096);
        let mut avail = std::mem::take(&mut self.available);
        for p in self.samples.clone() {
            for r in 0..rays {
                let angle = r as f64 / rays as f64 * std::f64::consts::TAU;
                self.march(p, Vec2::from_angle(angle), range_m, |i| avail[i] = true);
            }
        }
        for (i, a) in avail.iter_mut().enumerate() {
            *a = *a && !self.blocked[i] && scene.in_region(self.centre(i));
        }
        self.available_count = avail.iter().filter(|a| **a).count();
        self.available = avail;
    }

    fn march(&self, from: Vec2, dir: Vec2, range_m: f64, mut visit: impl FnMut(usize)) {
        let step = self.grid.cell_m * 0.25;
        let n = (range_m / step) as usize;
        let mut last = usize::MAX;
        for s in 0..=n {
            let Some(i) = self.cell_of(from + dir * (s as f64 * step)) else {
                return;
            };
            if self.blocked[i] {
                return;
            }
            if i != last {
                visit(i);
                last = i;
            }
        }
    }

    /// Marks what the camera at `camera` (true pose) sees with a field of view `fov_rad` and
    /// range `range_m`. Returns the number of available cells seen for the first time.
    pub fn mark_view(&mut self, camera: &Pose, fov_rad: f64, range_m: f64) -> usize {
        let mut newly = Vec::new();
        self.view_rays(camera, fov_rad, range_m, |i| newly.push(i));
        let mut count = 0;
        for i in newly {
            if !self.seen[i] {
                self.seen[i] = true;
                if self.available[i] {
                    self.seen_count += 1;
                    count += 1;
                }
            }
        }
        count
    }

    /// The rays of one view, as [`Self::mark_view`] casts them: every cell each ray enters
    /// before a wall or the range (cells may repeat across rays).
    fn view_rays(&self, camera: &Pose, fov_rad: f64, range_m: f64, mut visit: impl FnMut(usize)) {
        let rays = ((fov_rad * range_m / (self.grid.cell_m * 0.5)).ceil() as usize).clamp(8, 4096);
        for r in 0..=rays {
            let angle = camera.heading_rad - fov_rad / 2.0 + fov_rad * r as f64 / rays as f64;
            self.march(
                camera.position,
                Vec2::from_angle(angle),
                range_m,
                &mut visit,
            );
        }
    }

    /// The available cells (sorted indices) a camera at `camera` would see — exactly those
    /// [`Self::mark_view`] would count — without marking them. For planners that know the
    /// ground truth (the oracle bound, [`crate::oracle`]).
    pub fn view_cells(&self, camera: &Pose, fov_rad: f64, range_m: f64) -> Vec<u32> {
        let mut cells = Vec::new();
        self.view_rays(camera, fov_rad, range_m, |i| {
            if self.available[i] {
                cells.push(i as u32);
            }
        });
        cells.sort_unstable();
        cells.dedup();
        cells
    }

    /// Number of grid cells (the range of the indices [`Self::view_cells`] returns).
    pub fn cell_count(&self) -> usize {
        self.available.len()
    }

    /// Number of available cells.
    pub fn available_count(&self) -> usize {
        self.available_count
    }

    /// Area seen, percent of the available area.
    pub fn area_seen_pct(&self) -> f64 {
        if self.available_count == 0 {
            0.0
        } else {
            100.0 * self.seen_count as f64 / self.available_count as f64
        }
    }

    /// Available area, m².
    pub fn available_m2(&self) -> f64 {
        self.available_count as f64 * self.grid.cell_m * self.grid.cell_m
    }

    /// Seen available area, m².
    pub fn seen_m2(&self) -> f64 {
        self.seen_count as f64 * self.grid.cell_m * self.grid.cell_m
    }

    /// The reachable positions sampled for the available area.
    pub fn samples(&self) -> &[Vec2] {
        &self.samples
    }

    /// Cell size, metres.
    pub fn cell_m(&self) -> f64 {
        self.grid.cell_m
    }

    /// Every cell as (lower-left corner, available, seen), for pictures.
    pub fn cells(&self) -> impl Iterator<Item = (Vec2, bool, bool)> + '_ {
        (0..self.available.len()).map(|i| {
            (
                {
                    let (x, y) = self.grid.xy(i);
                    self.grid.corner(x, y)
                },
                self.available[i],
                self.seen[i],
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_scene::builtin;

    #[test]
    fn open_room_is_all_available_and_a_full_turn_sees_most() {
        let scene = builtin::hidden_room();
        let grid = CoverageGrid::new(&scene, 0.25, 5.0, CoverageConfig::default());
        // The hall and the room are all reachable and visible: almost all the region is available.
        let ratio = grid.available_m2() / scene.region_area_m2();
        assert!(ratio > 0.85 && ratio <= 1.0, "available/region = {ratio}");
        let mut g = grid.clone();
        let start = scene.start;
        for k in 0..16 {
            let cam = Pose {
                position: start.position,
                heading_rad: k as f64 * 24f64.to_radians(),
            };
            g.mark_view(&cam, 60f64.to_radians(), 5.0);
        }
        let pct = g.area_seen_pct();
        assert!(
            pct > 30.0 && pct < 95.0,
            "a scan from the start sees {pct}%"
        );
    }

    #[test]
    fn inaccessible_box_is_not_available() {
        let scene = builtin::maze();
        let grid = CoverageGrid::new(&scene, 0.25, 5.0, CoverageConfig::default());
        let inside_box = grid
            .cells()
            .filter(|(p, a, _)| *a && p.x > 8.45 && p.x < 9.05 && p.y > 3.15 && p.y < 3.85)
            .count();
        assert_eq!(inside_box, 0);
    }
}
