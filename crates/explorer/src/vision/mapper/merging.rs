//! Steps 5 and 6 of the map builder: the accumulator's peaks with `Cf > 0` (eq 2.13) merge
//! into the feature list by the Bhattacharyya distance (eq 2.16), fusing the Gaussians, or
//! become new features; every feature's `S`, `V` and `Cf` is refreshed from its cell; and the
//! features this image shows are found and their gradients follow the image.

use super::Mapper;
use crate::geometry::{Pose, Vec2};
use crate::linalg::{floor_covariance, fuse_gaussians};
use crate::vision::accumulator::{Accumulator, Peak, feature_confidence};
use crate::vision::backprojection::BackProjectedLine;
use crate::vision::edges::ImageEdge;
use crate::vision::features::{MappedFeature, bhattacharyya_distance};
use crate::vision::pose_estimation::{PoseEstimationConfig, match_features};
use std::collections::BTreeSet;

/// The feature nearest to `peak` by the Bhattacharyya distance (eq 2.16), with that distance;
/// `None` when no feature has a finite one.
fn nearest_feature(features: &[MappedFeature], peak: &Peak) -> Option<(usize, f64)> {
    features
        .iter()
        .enumerate()
        .map(|(i, f)| {
            (
                i,
                bhattacharyya_distance(f.position, &f.covariance, peak.mean, &peak.covariance),
            )
        })
        .filter(|(_, d)| d.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The gradient of the line of `lines` that passes closest to `point` (zero without one): the
/// colour a new feature is matched by (eq 2.12).
fn nearest_line_gradient(lines: &[BackProjectedLine], point: Vec2) -> [f64; 3] {
    lines
        .iter()
        .map(|l| (l.offsets(point), l.gradient))
        .filter(|((_, d2), _)| *d2 > 0.0)
        .min_by(|a, b| a.0.0.total_cmp(&b.0.0))
        .map_or([0.0; 3], |(_, g)| g)
}

/// Refreshes `S`, `V` and `Cf` (eq 2.13) of every feature from its accumulator cell.
pub(super) fn refresh_confidence(features: &mut [MappedFeature], accumulator: &mut Accumulator) {
    for f in features {
        f.votes = accumulator.votes(f.cell);
        f.seen = accumulator.seen(f.cell);
        f.cf = feature_confidence(f.seen, f.votes);
    }
}

impl Mapper {
    /// Merges the peaks `found` with `Cf > 0` into the features (eq 2.16) or adds them as new
    /// features, anchored at `camera` with the world covariance of its pose; `lines_now` (this
    /// view's lines) give a new feature its gradient. Every feature merged or made goes into
    /// `seen`; the new ids are returned in order.
    pub(super) fn merge_peaks(
        &mut self,
        found: &[Peak],
        lines_now: &[BackProjectedLine],
        camera: &Pose,
        seen: &mut BTreeSet<u32>,
    ) -> Vec<u32> {
        let cfg = self.config;
        // The covariance floor of a feature: a cell's own spread.
        let floor = cfg.accumulator.cell_m.powi(2) / 12.0;
        let mut new_ids = Vec::new();
        for peak in found.iter().filter(|p| p.cf() > 0.0) {
            match nearest_feature(&self.features, peak) {
                Some((i, d)) if d < cfg.merge_threshold => {
                    let f = &mut self.features[i];
                    if let Some((m, c)) =
                        fuse_gaussians(f.position, &f.covariance, peak.mean, &peak.covariance)
                    {
                        f.position = m;
                        f.covariance = floor_covariance(&c, floor);
                    }
                    f.cell = peak.cell;
                    seen.insert(f.id);
                }
                _ => {
                    let id = self.next_id;
                    self.next_id += 1;
                    self.features.push(MappedFeature {
                        id,
                        position: peak.mean,
                        covariance: floor_covariance(&peak.covariance, floor),
                        cf: peak.cf(),
                        votes: peak.votes,
                        seen: peak.seen,
                        gradient: nearest_line_gradient(lines_now, peak.mean),
                        cell: peak.cell,
                    });
                    new_ids.push(id);
                    seen.insert(id);
                    self.anchors
                        .insert(id, (camera.position, self.pose_covariance));
                }
            }
        }
        new_ids
    }

    /// Adds to `seen` the features this image's `edges` show, matched tightly from the pose
    /// used, `camera`; each matched feature's gradient follows its edge's (a running mean
    /// weighing the new image by 0.2).
    pub(super) fn mark_seen(
        &mut self,
        edges: &[ImageEdge],
        camera: &Pose,
        seen: &mut BTreeSet<u32>,
    ) {
        let cfg = self.config;
        let seen_cfg = PoseEstimationConfig {
            min_cf: 0.0,
            gate_px: cfg.seen_gate_px,
            ..cfg.pose
        };
        let matched = match_features(
            &cfg.intrinsics,
            camera,
            &self.features,
            edges,
            &seen_cfg,
            cfg.accumulator.range_m,
        );
        for m in &matched {
            seen.insert(m.feature_id);
            if let (Some(f), Some(e)) = (
                self.features.iter_mut().find(|f| f.id == m.feature_id),
                edges.get(m.edge_index),
            ) {
                for ch in 0..3 {
                    f.gradient[ch] = 0.8 * f.gradient[ch] + 0.2 * e.gradient[ch];
                }
            }
        }
    }
}
