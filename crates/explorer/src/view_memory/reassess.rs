//! Re-assessing the view memory after the obstacles changed (see [`ViewMemory::update`]): the
//! occlusion raster redrawn where lines and faces changed, the past views whose range reaches
//! a changed cell, and the area cells and obstacle histograms those views bear on.
//!
//! Every step touches only what lies near the change: the raster's changed drawings, the views
//! an R*-tree of view positions finds near them, the obstacles the world map's index finds
//! near those views.

use super::occlusion::{CellTag, OcclusionGrid, SHARED_CELL_REACH};
use super::{LineSignature, ObstacleHistogram, Side, ViewMemory, obstacle_histogram};
use crate::region::Region;
use crate::robot::RobotConfig;
use crate::world_map::{ConstructionLine, FeatureId, WorldMap};
use std::collections::{BTreeMap, BTreeSet};
use vantage_geometry::{Grid, Pose, Segment, Vec2};

/// How the occlusion raster changes.
pub(super) enum Redraw {
    /// These cells take these tags (the raster keeps its layout).
    Cells(Vec<(usize, CellTag)>),
    /// The raster is replaced (its layout changed, or the drawn segments are unknown).
    Whole(OcclusionGrid),
}

/// Side of the squares changed raster cells are grouped in to find the views near them,
/// metres.
const BLOCK_M: f64 = 1.0;

impl ViewMemory {
    /// The raster's change for the map's current obstacles and wall faces: the cells of the
    /// drawings of removed, added and moved lines and of new faces, redrawn.
    pub(super) fn redraw(
        &mut self,
        region: &Region,
        map: &WorldMap,
        obstacles: &[ConstructionLine],
    ) -> Redraw {
        let faces: Vec<Segment> = map.wall_faces().iter().map(|f| f.segment).collect();
        let (lo, hi) = region.bounds();
        let cell_m = self.config.occlusion_cell_m;
        let same_layout = Grid::covering(lo, hi, cell_m, 1, 20_000) == *self.occlusion.grid();
        if !same_layout
            || self.drawn.len() != self.signature.len()
            || faces.len() < self.faces_drawn
        {
            let full = OcclusionGrid::new(lo, hi, cell_m, obstacles.iter().copied(), &faces);
            self.derived.face = full.face_cells(&faces);
            return match self.occlusion.differences(&full) {
                Some(changes) => Redraw::Cells(changes),
                None => Redraw::Whole(full),
            };
        }
        if self.derived.face.len() != self.occlusion.grid().len() {
            self.derived.face = self.occlusion.face_cells(&faces[..self.faces_drawn]);
        }
        let added_faces = &faces[self.faces_drawn..];
        self.occlusion
            .mark_faces(&mut self.derived.face, added_faces);
        let mut dirty: Vec<Segment> = added_faces.to_vec();
        let old: BTreeMap<(FeatureId, FeatureId), Segment> = self
            .signature
            .iter()
            .zip(&self.drawn)
            .map(|(sig, s)| ((sig.0, sig.1), *s))
            .collect();
        let mut kept = 0;
        for l in obstacles {
            match old.get(&(l.a, l.b)) {
                Some(s) if *s == l.segment => kept += 1,
                Some(s) => {
                    kept += 1;
                    dirty.extend([*s, l.segment]);
                }
                None => dirty.push(l.segment),
            }
        }
        if kept < old.len() {
            let current: BTreeSet<(FeatureId, FeatureId)> =
                obstacles.iter().map(|l| (l.a, l.b)).collect();
            dirty.extend(
                old.iter()
                    .filter(|(k, _)| !current.contains(k))
                    .map(|(_, s)| *s),
            );
        }
        let mut near: BTreeMap<(FeatureId, FeatureId), ConstructionLine> = BTreeMap::new();
        for s in &dirty {
            for l in map.obstacles_near_path(s.a, s.b, SHARED_CELL_REACH * cell_m) {
                near.insert((l.a, l.b), l);
            }
        }
        let near: Vec<ConstructionLine> = near.into_values().collect();
        Redraw::Cells(
            self.occlusion
                .redrawn_cells(&dirty, &near, &self.derived.face),
        )
    }

    /// The indices of the views of `recorded` within `reach_m` of the centre of a changed
    /// raster cell, in view order.
    pub(super) fn affected_views(
        &self,
        changes: &[(usize, CellTag)],
        recorded: &[Pose],
        reach_m: f64,
    ) -> Vec<usize> {
        let grid = self.occlusion.grid();
        let mut blocks: BTreeMap<(i64, i64), Vec<Vec2>> = BTreeMap::new();
        for &(i, _) in changes {
            let c = grid.centre(i);
            let key = (
                (c.x / BLOCK_M).floor() as i64,
                (c.y / BLOCK_M).floor() as i64,
            );
            blocks.entry(key).or_default().push(c);
        }
        let mut affected = BTreeSet::new();
        for ((bx, by), centres) in &blocks {
            let lo = Vec2::new(*bx as f64, *by as f64) * BLOCK_M;
            for v in self
                .derived
                .views
                .near_box(lo, lo + Vec2::splat(BLOCK_M), reach_m)
            {
                if !affected.contains(&v)
                    && centres
                        .iter()
                        .any(|c| (*c - recorded[v].position).length() <= reach_m)
                {
                    affected.insert(v);
                }
            }
        }
        affected.into_iter().collect()
    }

    /// Marks in `redo` (one flag per area cell) the cells `views` see under the current raster.
    pub(super) fn mark_seen(&self, redo: &mut [bool], views: &[&Pose], robot: &RobotConfig) {
        for v in views {
            for i in self
                .area
                .visible_cells(v, robot.fov_rad, robot.range_m, &self.occlusion)
            {
                redo[i] = true;
            }
        }
    }

    /// Clears the area cells marked in `redo` and records them again from every view of
    /// `recorded` in order.
    pub(super) fn reassess_area(&mut self, redo: &[bool], recorded: &[Pose], robot: &RobotConfig) {
        if !redo.iter().any(|r| *r) {
            return;
        }
        self.area.clear(redo);
        let (lo, hi) = self.area.bounds_of(redo);
        let reach_m = robot.range_m + self.area.cell_m();
        for i in self.derived.views.near_box(lo, hi, reach_m) {
            let view = &recorded[i];
            let cells: Vec<usize> = self
                .area
                .visible_cells(view, robot.fov_rad, robot.range_m, &self.occlusion)
                .into_iter()
                .filter(|&i| redo[i])
                .collect();
            self.area.record(view.position, &cells);
        }
    }

    /// Drops the histograms of removed obstacles, keeps those of obstacles that are unchanged
    /// and out of every affected view's range, and records the others again from every view
    /// of `views` the memory recorded, in order.
    pub(super) fn reassess_obstacles(
        &mut self,
        map: &WorldMap,
        obstacles: &[ConstructionLine],
        signature: &[LineSignature],
        affected: &[&Pose],
        views: &[Pose],
        robot: &RobotConfig,
    ) {
        let old: BTreeSet<LineSignature> = self.signature.iter().copied().collect();
        let current: BTreeSet<(FeatureId, FeatureId)> =
            obstacles.iter().map(|l| (l.a, l.b)).collect();
        self.obstacles
            .retain(|&(a, b, _), _| current.contains(&(a, b)));
        let mut redo: BTreeSet<(FeatureId, FeatureId)> = signature
            .iter()
            .filter(|sig| !old.contains(sig))
            .map(|sig| (sig.0, sig.1))
            .collect();
        for v in affected {
            redo.extend(
                map.obstacles_near(v.position, robot.range_m)
                    .map(|l| (l.a, l.b)),
            );
        }
        let recorded = self.derived.views.len();
        for key in redo {
            let Ok(k) = obstacles.binary_search_by_key(&key, |l| (l.a, l.b)) else {
                continue;
            };
            let l = obstacles[k];
            let n = obstacle_histogram::bin_count(&l, self.config.obstacle_bin_m);
            for side in [Side::Left, Side::Right] {
                self.obstacles.insert(
                    (l.a, l.b, side),
                    ObstacleHistogram {
                        bins: vec![Vec::new(); n],
                    },
                );
            }
            for i in self.derived.views.near_segment(&l.segment, robot.range_m) {
                if i < recorded {
                    self.record_line_view(&l, &views[i], robot);
                }
            }
        }
    }
}
