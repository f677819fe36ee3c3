//! Re-assessing the obstacle histograms after the obstacles changed (see
//! [`ViewMemory::update`]).
//!
//! The histograms of a new or moved obstacle are recorded again from every view. So are those
//! of an obstacle within range of an affected view, unless they are *pure*: recorded, from
//! every view, with the obstacle's current segment. A pure histogram holds what every view saw
//! under the raster before the change (a view whose range a change reached had the obstacle
//! recorded again), so only bins whose sight line from an affected view may cross a changed
//! cell ([`Shadow`](super::shadow::Shadow)) can differ from a new record: those bins are
//! recorded again from every view, the others kept.

use super::obstacle_histogram::{self, bin_centres, bin_view};
use super::shadow::Blocks;
use super::{LineSignature, LineStep, ObstacleHistogram, Side, ViewMemory, merge_lines};
use crate::robot::RobotConfig;
use crate::world_map::{ConstructionLine, FeatureId, WorldMap};
use rayon::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use vantage_geometry::{Pose, distance_point_segment, wrap_angle};

type LineKey = (FeatureId, FeatureId);

/// What an affected view asks of one obstacle's histograms.
enum Patch {
    /// Record them again from every view.
    Full,
    /// Record these bins again from this view.
    Bins(Vec<usize>),
}

/// The obstacles that left between two signatures, and those that are new or moved.
fn signature_changes(
    old: &[LineSignature],
    new: &[LineSignature],
) -> (Vec<LineKey>, BTreeSet<LineKey>) {
    let key = |s: &LineSignature| (s.0, s.1);
    let (mut removed, mut changed) = (Vec::new(), BTreeSet::new());
    merge_lines(old, new, |step| match step {
        LineStep::Left(i) => removed.push(key(&old[i])),
        LineStep::New(j) => {
            changed.insert(key(&new[j]));
        }
        LineStep::Stayed(i, j) => {
            if old[i] != new[j] {
                changed.insert(key(&new[j]));
            }
        }
    });
    (removed, changed)
}

impl ViewMemory {
    /// Drops the histograms of removed obstacles and brings the others up to date with the
    /// raster after a change of the cells in `changed`, for the past views of `views` the
    /// memory recorded (`affected` are those whose range reaches a changed cell).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn reassess_obstacles(
        &mut self,
        map: &WorldMap,
        obstacles: &[ConstructionLine],
        signature: &[LineSignature],
        affected: &[usize],
        changed: &Blocks,
        views: &[Pose],
        robot: &RobotConfig,
    ) {
        let (removed, mut full) = signature_changes(&self.signature, signature);
        for (a, b) in removed {
            for side in [Side::Left, Side::Right] {
                self.obstacles.remove(&(a, b, side));
                self.derived.bin_views.remove(&(a, b, side));
            }
            self.pure.remove(&(a, b));
        }
        // Per line to patch, per bin, the affected views (in order) whose sight line to the
        // bin may cross a changed cell. Each view is looked at on its own (in parallel), the
        // results gathered in view order. Whether a line is recorded again in full depends on
        // the line only, so every view that meets it finds the same.
        let per_view: Vec<Vec<(LineKey, Patch)>> = affected
            .par_iter()
            .map(|&v| self.patches_from(map, &full, &views[v], changed, robot))
            .collect();
        let mut bins: BTreeMap<LineKey, BTreeMap<usize, Vec<u32>>> = BTreeMap::new();
        for (&v, patches) in affected.iter().zip(per_view) {
            for (key, patch) in patches {
                match patch {
                    Patch::Full => {
                        full.insert(key);
                    }
                    Patch::Bins(seen) => {
                        let flags = bins.entry(key).or_default();
                        for b in seen {
                            flags.entry(b).or_default().push(v as u32);
                        }
                    }
                }
            }
        }
        let line = |key: &LineKey| {
            obstacles
                .binary_search_by_key(key, |l| (l.a, l.b))
                .ok()
                .map(|k| obstacles[k])
        };
        for key in &full {
            if let Some(l) = line(key) {
                self.record_line_again(&l, views, robot);
            }
        }
        let again: Vec<_> = bins
            .par_iter()
            .filter_map(|(key, flags)| {
                line(key).map(|l| (l, self.bins_again(&l, flags, views, robot)))
            })
            .collect();
        for (l, sides) in again {
            for (side, redone) in sides {
                let key = (l.a, l.b, side);
                let (Some(h), Some(ids)) = (
                    self.obstacles.get_mut(&key),
                    self.derived.bin_views.get_mut(&key),
                ) else {
                    continue;
                };
                for (b, (v, xi)) in redone {
                    ids[b] = v;
                    h.bins[b] = xi;
                }
            }
        }
    }

    /// What the affected view `view` asks of the obstacles in its range after a change of the
    /// cells in `changed`: lines to record again in full (not pure), and of the others the
    /// bins whose sight line from the view may cross a changed cell. Lines already in `full`
    /// are left out.
    fn patches_from(
        &self,
        map: &WorldMap,
        full: &BTreeSet<LineKey>,
        view: &Pose,
        changed: &Blocks,
        robot: &RobotConfig,
    ) -> Vec<(LineKey, Patch)> {
        let shadow = changed.seen_by(view, robot.fov_rad, robot.range_m);
        if shadow.is_empty() {
            return Vec::new();
        }
        let mut patches = Vec::new();
        for l in map.obstacles_near(view.position, robot.range_m) {
            let key = (l.a, l.b);
            if full.contains(&key) {
                continue;
            }
            if self.pure.get(&key) != Some(&l.segment)
                || !self.derived.bin_views.contains_key(&(l.a, l.b, Side::Left))
            {
                patches.push((key, Patch::Full));
                continue;
            }
            if !shadow.meets(view.position, &l.segment)
                || l.segment.side_of(view.position).abs() < 1e-9
            {
                continue;
            }
            // A bin out of the field of view or range, or on the other side, is not seen
            // whatever the raster holds (the segment is the one it was recorded with).
            let half_fov = robot.fov_rad / 2.0;
            let mut seen = Vec::new();
            for (b, c) in bin_centres(&l, self.config.obstacle_bin_m)
                .iter()
                .enumerate()
            {
                let w = *c - view.position;
                let d = w.length();
                if d > robot.range_m {
                    continue;
                }
                let a = w.y.atan2(w.x);
                if shadow.contains_before(a, d)
                    && wrap_angle(a - view.heading_rad).abs() <= half_fov + 1e-9
                {
                    seen.push(b);
                }
            }
            patches.push((key, Patch::Bins(seen)));
        }
        patches
    }

    /// Records the histograms of `l` again from every recorded view of `views`, in order.
    fn record_line_again(&mut self, l: &ConstructionLine, views: &[Pose], robot: &RobotConfig) {
        let n = obstacle_histogram::bin_count(l, self.config.obstacle_bin_m);
        for side in [Side::Left, Side::Right] {
            self.obstacles.insert(
                (l.a, l.b, side),
                ObstacleHistogram {
                    bins: vec![Vec::new(); n],
                },
            );
        }
        for side in [Side::Left, Side::Right] {
            self.derived
                .bin_views
                .insert((l.a, l.b, side), vec![Vec::new(); n]);
        }
        let near = self.derived.views.near_segment(&l.segment, robot.range_m);
        let seen: Vec<_> = near
            .par_iter()
            .map(|&i| self.line_view(l, &views[i], robot))
            .collect();
        for (&i, seen) in near.iter().zip(seen) {
            if let Some((side, seen)) = seen {
                self.record_bins(l, side, &seen, i);
            }
        }
        self.pure.insert((l.a, l.b), l.segment);
    }

    /// The bins of both sides of `l` recorded again: for each bin of `flags` (per bin, view
    /// indices in order), what those views see of it now beside the angles every other view
    /// keeps, as (view indices, angles) in view order.
    #[allow(clippy::type_complexity)]
    fn bins_again(
        &self,
        l: &ConstructionLine,
        flags: &BTreeMap<usize, Vec<u32>>,
        views: &[Pose],
        robot: &RobotConfig,
    ) -> Vec<(Side, Vec<(usize, (Vec<u32>, Vec<f64>))>)> {
        let centres = bin_centres(l, self.config.obstacle_bin_m);
        let mut sides = Vec::new();
        for side in [Side::Left, Side::Right] {
            let key = (l.a, l.b, side);
            let (Some(h), Some(ids)) = (self.obstacles.get(&key), self.derived.bin_views.get(&key))
            else {
                continue;
            };
            let mut redone = Vec::new();
            for (&b, again) in flags {
                let mut entries: Vec<(u32, f64)> = ids[b]
                    .iter()
                    .copied()
                    .zip(h.bins[b].iter().copied())
                    .filter(|(v, _)| again.binary_search(v).is_err())
                    .collect();
                for &v in again {
                    let view = &views[v as usize];
                    if Side::of(l, view.position) != side
                        || distance_point_segment(view.position, &l.segment) > robot.range_m
                    {
                        continue;
                    }
                    if let Some(xi) = bin_view(
                        l,
                        side,
                        centres[b],
                        view,
                        robot.fov_rad,
                        robot.range_m,
                        &self.occlusion,
                    ) {
                        entries.push((v, xi));
                    }
                }
                entries.sort_by_key(|e| e.0);
                redone.push((b, entries.into_iter().unzip()));
            }
            sides.push((side, redone));
        }
        sides
    }
}
