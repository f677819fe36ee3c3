//! Re-assessing the view memory after the obstacles changed (see [`ViewMemory::update`]): the
//! occlusion raster redrawn where lines and faces changed, the past views whose range reaches
//! a changed cell, and the area cells and obstacle histograms those views bear on.
//!
//! Every step touches only what lies near the change: the raster's changed drawings, the views
//! an R*-tree of view positions finds near them, the obstacles the world map's index finds
//! near those views.

use super::occlusion::{CellTag, FREE, OcclusionGrid, SHARED_CELL_REACH};
use super::shadow::Blocks;
use super::{LineSignature, LineStep, ViewMemory, merge_lines};
use crate::region::Region;
use crate::robot::RobotConfig;
use crate::world_map::{ConstructionLine, FeatureId, WorldMap};
use rayon::prelude::*;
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

/// Side of the squares changed cells are grouped in to find the rays that meet them, metres.
const SHADOW_BLOCK_M: f64 = 0.5;

/// Where the raster changed.
pub(super) struct Change {
    /// Cells that turned free or stopped being free: where rays marching to the first
    /// obstacle may now go farther or less far.
    pub opening: Blocks,
    /// Every changed cell: where a sight line ignoring one obstacle may now be blocked or not.
    pub any: Blocks,
}

impl Change {
    /// A change of every cell.
    pub fn everywhere() -> Self {
        Self {
            opening: Blocks::everywhere(),
            any: Blocks::everywhere(),
        }
    }
}

/// The area cells to clear and record again: a flag per cell, and the flagged cells in the
/// order they were flagged (so that the work is proportional to them, not to the region).
pub(super) struct Redo {
    flags: Vec<bool>,
    cells: Vec<usize>,
}

impl Redo {
    /// Nothing flagged among `len` cells.
    pub(super) fn new(len: usize) -> Self {
        Self {
            flags: vec![false; len],
            cells: Vec::new(),
        }
    }

    fn flag(&mut self, i: usize) {
        if !self.flags[i] {
            self.flags[i] = true;
            self.cells.push(i);
        }
    }
}

impl ViewMemory {
    /// The raster's change for the map's current obstacles (`signature`: theirs, in the same
    /// order) and wall faces: the cells of the drawings of removed, added and moved lines and
    /// of new faces, redrawn.
    pub(super) fn redraw(
        &mut self,
        region: &Region,
        map: &WorldMap,
        obstacles: &[ConstructionLine],
        signature: &[LineSignature],
    ) -> Redraw {
        let wall_faces = map.wall_faces();
        let segments = |faces: &[crate::world_map::WallFace]| -> Vec<Segment> {
            faces.iter().map(|f| f.segment).collect()
        };
        let (lo, hi) = region.bounds();
        let cell_m = self.config.occlusion_cell_m;
        let same_layout = Grid::covering(lo, hi, cell_m, 1, 20_000) == *self.occlusion.grid();
        if !same_layout
            || self.drawn.len() != self.signature.len()
            || wall_faces.len() < self.faces_drawn
        {
            let faces = segments(wall_faces);
            let full = OcclusionGrid::new(lo, hi, cell_m, obstacles.iter().copied(), &faces);
            self.derived.face = full.face_cells(&faces);
            return match self.occlusion.differences(&full) {
                Some(changes) => Redraw::Cells(changes),
                None => Redraw::Whole(full),
            };
        }
        if self.derived.face.len() != self.occlusion.grid().len() {
            self.derived.face = self
                .occlusion
                .face_cells(&segments(&wall_faces[..self.faces_drawn]));
        }
        let added_faces = segments(&wall_faces[self.faces_drawn..]);
        self.occlusion
            .mark_faces(&mut self.derived.face, &added_faces);
        // The drawings of removed, added and moved lines (the cells they cover are what counts,
        // not the order of the drawings).
        let mut dirty = added_faces;
        let drawn = &self.drawn;
        merge_lines(&self.signature, signature, |step| match step {
            LineStep::Left(i) => dirty.push(drawn[i]),
            LineStep::New(j) => dirty.push(obstacles[j].segment),
            LineStep::Stayed(i, j) => {
                if drawn[i] != obstacles[j].segment {
                    dirty.extend([drawn[i], obstacles[j].segment]);
                }
            }
        });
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

    /// The blocks of the raster cells `changes` will change (before they are set).
    pub(super) fn change_blocks(&self, changes: &[(usize, CellTag)]) -> Change {
        let grid = self.occlusion.grid();
        let cell_m = grid.cell_m;
        let opening = changes
            .iter()
            .filter(|&&(i, t)| (self.occlusion.tag(i) == FREE) != (t == FREE))
            .map(|&(i, _)| grid.centre(i));
        Change {
            opening: Blocks::new(opening, cell_m, SHADOW_BLOCK_M),
            any: Blocks::new(
                changes.iter().map(|&(i, _)| grid.centre(i)),
                cell_m,
                SHADOW_BLOCK_M,
            ),
        }
    }

    /// Marks in `redo` (one flag per area cell) the cells `views` see, under the current
    /// raster, along the rays that meet a block of `opening`: the cells whose visibility from
    /// those views a change of the cells in `opening` can alter.
    pub(super) fn mark_seen(
        &self,
        redo: &mut Redo,
        views: &[&Pose],
        opening: &Blocks,
        robot: &RobotConfig,
    ) {
        // Each view's rays are marched on its own (in parallel), the cells flagged in view order.
        let seen: Vec<Vec<usize>> = views
            .par_iter()
            .map(|v| {
                let shadow = opening.seen_by(v, robot.fov_rad, robot.range_m);
                if shadow.is_empty() {
                    return Vec::new();
                }
                self.area.visible_cells_along(
                    v,
                    robot.fov_rad,
                    robot.range_m,
                    &self.occlusion,
                    // Nearer than a change, a ray marches as it did: what it sees there stays.
                    |a| shadow.span(a).map(|(near, _)| (near, f64::INFINITY)),
                )
            })
            .collect();
        for i in seen.into_iter().flatten() {
            redo.flag(i);
        }
    }

    /// Clears the area cells marked in `redo` and records them again from every view of
    /// `recorded` in order (marching only the rays that can meet a marked cell).
    pub(super) fn reassess_area(
        &mut self,
        redo: &mut Redo,
        recorded: &[Pose],
        robot: &RobotConfig,
    ) {
        if redo.cells.is_empty() {
            return;
        }
        redo.cells.sort_unstable();
        self.area.clear_cells(&redo.cells);
        let (lo, hi) = self.area.bounds_of_cells(&redo.cells);
        let blocks = Blocks::new(
            redo.cells.iter().map(|&i| self.area.centre(i)),
            self.area.cell_m(),
            SHADOW_BLOCK_M,
        );
        let redo = &redo.flags;
        let reach_m = robot.range_m + self.area.cell_m();
        let near = self.derived.views.near_box(lo, hi, reach_m);
        // What each view sees of the marked cells is found on its own (in parallel) and
        // recorded in view order, as a rebuild records it.
        let seen: Vec<(usize, Vec<usize>)> = near
            .par_iter()
            .filter_map(|&i| {
                let view = &recorded[i];
                let shadow = blocks.seen_by(view, robot.fov_rad, robot.range_m);
                if shadow.is_empty() {
                    return None;
                }
                let mut cells = self.area.visible_cells_along(
                    view,
                    robot.fov_rad,
                    robot.range_m,
                    &self.occlusion,
                    |a| shadow.span(a),
                );
                cells.retain(|&i| redo[i]);
                Some((i, cells))
            })
            .collect();
        for (i, cells) in seen {
            self.area.record(recorded[i].position, &cells);
        }
    }
}
