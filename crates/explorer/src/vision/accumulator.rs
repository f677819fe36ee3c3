//! The evidence accumulator (thesis §2.5–§2.6): a sparse 2D grid of 25 mm cells.
//!
//! Every pair of back-projected lines from two consecutive views — right matches and wrong
//! ones alike, no matching is attempted — adds evidence around its intersection: within 2.5σ of
//! both lines the product of their Gaussians (eq 2.15) weighted by the match confidence `Cm`
//! (eq 2.12). Over many views the evidence of a real feature piles up in one place while wrong
//! pairings scatter, so peaks mark features.
//!
//! Per cell we also count
//! - `V`, votes: the updates (pairs of views) in which the cell received evidence;
//! - `S`, seen: the updates in which the cell lay inside both views' fields of view and range.
//!
//! giving the feature confidence `Cf = 1 − S / V²` (eq 2.13).
//!
//! Cost. The thesis' grid covers the whole scene; here only cells that ever received evidence
//! exist (a hash map from cell index to cell), and an update touches only the cells inside the
//! 2.5σ parallelogram of each intersection. `S` would need every cell in view at every update;
//! instead the accumulator keeps the list of view pairs and counts `S` for a cell only when
//! asked (peaks and map features), remembering how far it has counted. Peak extraction looks
//! only at the cells the current update touched: elsewhere nothing changed. Outputs are sorted by
//! cell index, never in hash order.
//!
//! Where exactly is "around the intersection"? The thesis adds the evidence "at the intersection
//! of each pair of back-projected lines ... and to an area of 2.5σ around the intersection". Two
//! near-parallel lines (a 100 mm baseline, a feature metres away) overlap within 2.5σ along a
//! ridge tens of centimetres long, nearly constant along its length; a star of such ridges from
//! successive views has a flat top several centimetres deep, and its peak lands wherever small
//! biases push it (we measured 5–10 cm depth errors at 4.5 m that way). We read the thesis
//! closer to the letter instead: a disc of a few σ around the intersection point
//! ([`AccumulatorConfig::full_ridge`] = false, radius [`AccumulatorConfig::disc_radius_sigmas`]). Each pair then votes for its own intersection,
//! and the noisy but unbiased intersections of many pairs average into a sharp peak. The ridge
//! is kept as an option, clipped to `max_half_extent_m` so one pair cannot paint a metre of grid.

use super::backprojection::{BackProjectedLine, LineErrorModel, gaussian_density, intersect};
use crate::geometry::{Pose, Vec2};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// Settings of the accumulator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AccumulatorConfig {
    /// Cell side, metres (thesis §2.6: 25 mm).
    pub cell_m: f64,
    /// Evidence is added within this many σ of each line (thesis §2.5.1: 2.5).
    pub spread_sigmas: f64,
    /// The region painted by one pair is clipped to this half-size around the intersection, m.
    pub max_half_extent_m: f64,
    /// Paint the whole 2.5σ ridge where both lines' bands overlap (true), or only the disc of
    /// radius `disc_radius_sigmas`·max(σ1, σ2) around the intersection (false, default). See
    /// the module doc.
    pub full_ridge: bool,
    /// Radius of the disc around each intersection, in σ. Default 5 (twice the thesis' 2.5σ
    /// band): the intersection itself scatters in depth by σ/sin θ, and a disc of 2.5σ let
    /// too few pairs vote for the same cell, so `V` (and `Cf`) grew too slowly on walls 3 m
    /// away. Within the disc the evidence is still only added where both lines are within
    /// 2.5σ (eq 2.15).
    pub disc_radius_sigmas: f64,
    /// Pairs of lines closer to parallel than this (sine of their angle) are skipped.
    pub min_sin_angle: f64,
    /// Intersections farther than this from either camera are skipped (sensor range), metres.
    pub range_m: f64,
    /// Cells nearer than this to either camera get no evidence, metres. Default 0.5. Our
    /// addition: so close to the robot (radius 0.25 m) a pixel's angle spans centimetres and
    /// wide-angle crossings of wrong matches pile up in front of the lens.
    pub min_range_m: f64,
    /// Smallest evidence of a peak. Default 10 (with `normalise_pair_mass`).
    pub peak_threshold: f64,
    /// Multiply each pair's evidence by `sin θ`, θ the angle between the two lines. Default true.
    ///
    /// Our addition: the product of the two Gaussians of eq 2.15 integrates to `1 / sin θ` over
    /// the plane, so without this a near-parallel pair (short baseline, distant feature) pours
    /// the most evidence into the grid, as a long ridge, exactly where it says the least about
    /// the feature's depth. With it every pair adds the same total mass `Cm`, concentrated where
    /// the geometry pins the feature down.
    pub normalise_pair_mass: bool,
    /// Half-size of the window (cells) over which a peak's covariance is taken.
    pub peak_window_cells: i32,
    /// Half-size of the window (cells) over which a peak's mean is taken. Default 1 (3×3):
    /// the ridges of near-parallel line pairs make the wide window's centroid lean along them.
    pub peak_mean_cells: i32,
    /// A peak must be the largest value within this many cells (non-maxima suppression radius).
    /// Default 6 (15 cm): a thin ridge sampled on the grid otherwise shows a staircase of
    /// 3×3 maxima along its length.
    pub nms_radius_cells: i32,
    /// Cells below this fraction of the peak's evidence are left out of its covariance.
    pub peak_floor_fraction: f64,
}

impl Default for AccumulatorConfig {
    fn default() -> Self {
        Self {
            cell_m: 0.025,
            spread_sigmas: 2.5,
            max_half_extent_m: 0.3,
            full_ridge: false,
            disc_radius_sigmas: 5.0,
            min_sin_angle: 0.004,
            range_m: 5.0,
            min_range_m: 0.5,
            peak_threshold: 10.0,
            normalise_pair_mass: true,
            peak_window_cells: 4,
            peak_mean_cells: 1,
            nms_radius_cells: 6,
            peak_floor_fraction: 0.1,
        }
    }
}

/// One accumulator cell.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Cell {
    /// Accumulated evidence (sum of `Cm · P1 · P2`).
    pub evidence: f64,
    /// `V`: updates that added evidence here.
    pub votes: u32,
    last_update: u32,
    seen: u32,
    seen_counted_to: u32,
}

/// A camera's field of view on the floor, for counting `S`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ViewCone {
    /// The camera pose.
    pub camera_in_world: Pose,
    /// Half the usable field of view, radians.
    pub half_fov_rad: f64,
    /// Range, metres.
    pub range_m: f64,
}

impl ViewCone {
    /// True when `p` is within range and inside the field of view.
    pub fn contains(&self, p: Vec2) -> bool {
        let d = p - self.camera_in_world.position;
        d.length() <= self.range_m && self.camera_in_world.bearing_to(p).abs() <= self.half_fov_rad
    }
}

/// A peak of the accumulator: a candidate world feature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// The peak cell.
    pub cell: (i32, i32),
    /// Evidence-weighted mean over the peak's window, metres.
    pub mean: Vec2,
    /// Evidence-weighted covariance over the window (plus the cell's own variance), m².
    pub covariance: [[f64; 2]; 2],
    /// Evidence at the peak cell.
    pub evidence: f64,
    /// `V` at the peak cell.
    pub votes: u32,
    /// `S` at the peak cell.
    pub seen: u32,
}

impl Peak {
    /// Eq 2.13: `Cf = 1 − S / V²` (−∞ is never returned: no votes gives −S, at most 0 when unseen).
    pub fn cf(&self) -> f64 {
        feature_confidence(self.seen, self.votes)
    }
}

/// Eq 2.13: `Cf = 1 − S / V²`; with no votes the value is `1 − S` (a finite stand-in for −∞).
pub fn feature_confidence(seen: u32, votes: u32) -> f64 {
    if votes == 0 {
        return 1.0 - f64::from(seen.max(1));
    }
    1.0 - f64::from(seen) / f64::from(votes).powi(2)
}

/// The sparse accumulator grid.
#[derive(Debug, Clone, Default)]
pub struct Accumulator {
    config: AccumulatorConfig,
    cells: HashMap<(i32, i32), Cell>,
    updates: Vec<[ViewCone; 2]>,
    touched: Vec<(i32, i32)>,
}

impl Accumulator {
    /// An empty accumulator.
    pub fn new(config: AccumulatorConfig) -> Self {
        Self {
            config,
            ..Default::default()
        }
    }

    /// The settings.
    pub fn config(&self) -> &AccumulatorConfig {
        &self.config
    }

    /// The cell containing a point.
    pub fn cell_of(&self, p: Vec2) -> (i32, i32) {
        let c = self.config.cell_m;
        ((p.x / c).floor() as i32, (p.y / c).floor() as i32)
    }

    /// The centre of a cell.
    pub fn cell_centre(&self, key: (i32, i32)) -> Vec2 {
        let c = self.config.cell_m;
        Vec2::new((f64::from(key.0) + 0.5) * c, (f64::from(key.1) + 0.5) * c)
    }

    /// Number of cells holding evidence.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// True when no cell holds evidence.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Number of updates (view pairs) so far.
    pub fn update_count(&self) -> usize {
        self.updates.len()
    }

    /// A cell, if it holds evidence.
    pub fn cell(&self, key: (i32, i32)) -> Option<&Cell> {
        self.cells.get(&key)
    }

    /// Every cell, sorted by index (for pictures and outputs).
    pub fn cells_sorted(&self) -> Vec<((i32, i32), Cell)> {
        let mut v: Vec<_> = self.cells.iter().map(|(k, c)| (*k, *c)).collect();
        v.sort_unstable_by_key(|(k, _)| *k);
        v
    }

    /// Starts an update for the view pair `(previous, current)`; evidence added until the next
    /// call belongs to it.
    pub fn begin_update(&mut self, previous: ViewCone, current: ViewCone) {
        self.updates.push([previous, current]);
        self.touched.clear();
    }

    /// Starts a further update for the view pair `(earlier, current)` of the same frame
    /// (see `MapperConfig::pair_window`): like [`Self::begin_update`] it counts as one update
    /// for `V` and `S`, but the cells touched so far this frame stay listed, so
    /// [`Self::extract_peaks`] looks at every pair of the frame.
    pub fn continue_update(&mut self, earlier: ViewCone, current: ViewCone) {
        self.updates.push([earlier, current]);
    }

    /// Cells touched by the current update, in the order first touched.
    pub fn touched(&self) -> &[(i32, i32)] {
        &self.touched
    }

    /// Adds the evidence of one pair of lines (eq 2.14–2.15 × `Cm`) around their intersection.
    /// Returns the intersection when evidence was added.
    pub fn add_pair(
        &mut self,
        a: &BackProjectedLine,
        model_a: &LineErrorModel,
        b: &BackProjectedLine,
        model_b: &LineErrorModel,
        match_confidence: f64,
    ) -> Option<Vec2> {
        let cfg = self.config;
        let (x, ta, tb) = intersect(a, b, cfg.min_sin_angle)?;
        if ta > cfg.range_m
            || tb > cfg.range_m
            || match_confidence.is_nan()
            || match_confidence <= 0.0
        {
            return None;
        }
        let stamp = self.updates.len() as u32;
        let sin = a.direction_in_world.perp_dot(b.direction_in_world).abs();
        let wa = cfg.spread_sigmas * model_a.sigma_m(ta);
        let wb = cfg.spread_sigmas * model_b.sigma_m(tb);
        // The parallelogram {|d1a| ≤ wa, |d1b| ≤ wb}: x + u·da + v·db, |u| ≤ wb/sin, |v| ≤ wa/sin.
        let (u, v) = (wb / sin, wa / sin);
        let (da, db) = (a.direction_in_world, b.direction_in_world);
        let disc_m = cfg.disc_radius_sigmas * model_a.sigma_m(ta).max(model_b.sigma_m(tb));
        let half = if cfg.full_ridge {
            Vec2::new(
                da.x.abs() * u + db.x.abs() * v,
                da.y.abs() * u + db.y.abs() * v,
            )
        } else {
            Vec2::splat(disc_m)
        }
        .min(Vec2::splat(cfg.max_half_extent_m));
        let (lo, hi) = (self.cell_of(x - half), self.cell_of(x + half));
        let weight = if cfg.normalise_pair_mass {
            match_confidence * sin
        } else {
            match_confidence
        };
        let mut added = false;
        for i in lo.0..=hi.0 {
            for j in lo.1..=hi.1 {
                let p = self.cell_centre((i, j));
                if !cfg.full_ridge && (p - x).length() > disc_m {
                    continue;
                }
                let (d1a, d2a) = a.offsets(p);
                let (d1b, d2b) = b.offsets(p);
                if d2a <= cfg.min_range_m || d2b <= cfg.min_range_m {
                    continue;
                }
                let (sa, sb) = (model_a.sigma_m(d2a), model_b.sigma_m(d2b));
                if d1a > cfg.spread_sigmas * sa || d1b > cfg.spread_sigmas * sb {
                    continue;
                }
                let e = weight * gaussian_density(d1a, sa) * gaussian_density(d1b, sb);
                let cell = self.cells.entry((i, j)).or_default();
                cell.evidence += e;
                if cell.last_update != stamp {
                    cell.last_update = stamp;
                    cell.votes += 1;
                    self.touched.push((i, j));
                }
                added = true;
            }
        }
        added.then_some(x)
    }

    /// `S` for a cell: the updates whose two views both contain its centre (counted lazily),
    /// and never less than `V` (a cell at the very edge of the image can receive evidence while
    /// its centre falls just outside the usable field of view; the thesis has `S ≥ V`).
    pub fn seen(&mut self, key: (i32, i32)) -> u32 {
        let p = self.cell_centre(key);
        let total = self.updates.len() as u32;
        let count_from = |from: u32, updates: &[[ViewCone; 2]]| -> u32 {
            updates[from as usize..]
                .iter()
                .filter(|[a, b]| a.contains(p) && b.contains(p))
                .count() as u32
        };
        match self.cells.get_mut(&key) {
            Some(cell) => {
                let extra = count_from(cell.seen_counted_to, &self.updates);
                cell.seen += extra;
                cell.seen_counted_to = total;
                cell.seen.max(cell.votes)
            }
            None => count_from(0, &self.updates),
        }
    }

    /// `V` for a cell (0 when it holds no evidence).
    pub fn votes(&self, key: (i32, i32)) -> u32 {
        self.cells.get(&key).map_or(0, |c| c.votes)
    }

    fn evidence(&self, key: (i32, i32)) -> f64 {
        self.cells.get(&key).map_or(0.0, |c| c.evidence)
    }

    /// True when `key` is the maximum within `radius` cells (ties go to the smaller index).
    fn is_local_max(&self, key: (i32, i32), radius: i32) -> bool {
        let e = self.evidence(key);
        for di in -radius..=radius {
            for dj in -radius..=radius {
                if di == 0 && dj == 0 {
                    continue;
                }
                let n = (key.0 + di, key.1 + dj);
                let en = self.evidence(n);
                if en > e || (en >= e && n < key) {
                    return false;
                }
            }
        }
        true
    }

    /// The peaks among the cells the current update touched: local maxima (non-maxima
    /// suppression, first over 3×3 cells then over the full radius) at or above the threshold, with their mean and covariance
    /// from the surrounding evidence, sorted by cell index.
    pub fn extract_peaks(&mut self) -> Vec<Peak> {
        let mut keys: Vec<(i32, i32)> = self
            .touched
            .iter()
            .copied()
            .filter(|k| {
                self.evidence(*k) >= self.config.peak_threshold
                    && self.is_local_max(*k, 1)
                    && self.is_local_max(*k, self.config.nms_radius_cells)
            })
            .collect();
        keys.sort_unstable();
        // A cell reached by several updates of one frame (`continue_update`) is listed once
        // per update; it is one peak.
        keys.dedup();
        keys.into_iter().map(|k| self.peak_at(k)).collect()
    }

    /// The Gaussian summary of the evidence around `key` ("the error covariance is estimated
    /// from the accumulated distributions", §2.5.1).
    pub fn peak_at(&mut self, key: (i32, i32)) -> Peak {
        let w = self.config.peak_window_cells.max(1);
        let e0 = self.evidence(key);
        let floor = e0 * self.config.peak_floor_fraction;
        let mut sw = 0.0;
        let mut samples = Vec::with_capacity(((2 * w + 1) * (2 * w + 1)) as usize);
        for i in -w..=w {
            for j in -w..=w {
                let k = (key.0 + i, key.1 + j);
                let e = self.evidence(k) - floor;
                if e > 0.0 {
                    let p = self.cell_centre(k);
                    sw += e;
                    samples.push((p, e));
                }
            }
        }
        let m = self.config.peak_mean_cells.clamp(0, w);
        let (mut mw, mut mean_sum) = (0.0, Vec2::ZERO);
        for (p, e) in &samples {
            let c = self.cell_of(*p);
            if (c.0 - key.0).abs() <= m && (c.1 - key.1).abs() <= m {
                mw += e;
                mean_sum += *p * *e;
            }
        }
        let mean = if mw > 0.0 {
            mean_sum / mw
        } else {
            self.cell_centre(key)
        };
        let cell_var = self.config.cell_m.powi(2) / 12.0;
        let mut cov = [[cell_var, 0.0], [0.0, cell_var]];
        if sw > 0.0 {
            // Spread about the peak's mean, over the wide window.
            for (p, e) in &samples {
                let d = *p - mean;
                cov[0][0] += e * d.x * d.x / sw;
                cov[0][1] += e * d.x * d.y / sw;
                cov[1][1] += e * d.y * d.y / sw;
            }
            cov[1][0] = cov[0][1];
        }
        let seen = self.seen(key);
        Peak {
            cell: key,
            mean,
            covariance: cov,
            evidence: e0,
            votes: self.votes(key),
            seen,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vision::camera::{CameraIntrinsics, project};
    use crate::vision::edges::ImageEdge;

    fn line(cam: &Pose, p: Vec2) -> BackProjectedLine {
        let k = CameraIntrinsics::default();
        let px = project(&k, cam, p, 0.01).unwrap();
        let e = ImageEdge {
            pixel_x: px,
            gradient: [0.0; 3],
            strength: 50.0,
        };
        BackProjectedLine::new(&k, cam, &e)
    }

    fn cone(cam: Pose) -> ViewCone {
        ViewCone {
            camera_in_world: cam,
            half_fov_rad: 0.5,
            range_m: 5.0,
        }
    }

    #[test]
    fn repeated_pairs_build_a_peak_at_the_feature() {
        let model = LineErrorModel {
            sigma_beta_rad: 0.0036,
            sigma_position_m: 0.02,
        };
        let mut acc = Accumulator::new(AccumulatorConfig::default());
        let p = Vec2::new(3.03, 1.01);
        let mut peaks = Vec::new();
        for i in 0..6 {
            let a = Pose::new(0.0, 0.1 * f64::from(i), 0.3);
            let b = Pose::new(0.0, 0.1 * f64::from(i + 1), 0.3);
            acc.begin_update(cone(a), cone(b));
            assert!(
                acc.add_pair(&line(&a, p), &model, &line(&b, p), &model, 1.0)
                    .is_some()
            );
            peaks = acc.extract_peaks();
        }
        assert_eq!(peaks.len(), 1, "{peaks:?}");
        let pk = peaks[0];
        assert!((pk.mean - p).length() < 0.02, "{pk:?}");
        assert_eq!(pk.votes, 6);
        assert_eq!(pk.seen, 6);
        assert!((pk.cf() - (1.0 - 6.0 / 36.0)).abs() < 1e-12);
        // Only the cells near the intersection exist: the grid is sparse.
        assert!(acc.len() < 2000, "{}", acc.len());
    }

    #[test]
    fn continued_updates_vote_separately_and_keep_the_frame_touched() {
        // Three views of one point; the third is paired with both earlier ones in one frame.
        let model = LineErrorModel {
            sigma_beta_rad: 0.0036,
            sigma_position_m: 0.02,
        };
        let mut acc = Accumulator::new(AccumulatorConfig::default());
        let p = Vec2::new(3.03, 1.01);
        let cams = [0.0, 0.2, 0.4].map(|y| Pose::new(0.0, y, 0.3));
        acc.begin_update(cone(cams[0]), cone(cams[1]));
        acc.add_pair(&line(&cams[0], p), &model, &line(&cams[1], p), &model, 1.0);
        acc.begin_update(cone(cams[1]), cone(cams[2]));
        acc.add_pair(&line(&cams[1], p), &model, &line(&cams[2], p), &model, 1.0);
        let touched_by_consecutive = acc.touched().len();
        acc.continue_update(cone(cams[0]), cone(cams[2]));
        acc.add_pair(&line(&cams[0], p), &model, &line(&cams[2], p), &model, 1.0);
        assert!(acc.touched().len() >= touched_by_consecutive);
        assert_eq!(acc.update_count(), 3);
        let peaks = acc.extract_peaks();
        assert_eq!(peaks.len(), 1, "{peaks:?}");
        assert_eq!(peaks[0].votes, 3);
        assert_eq!(peaks[0].seen, 3);
        assert!((peaks[0].cf() - (1.0 - 3.0 / 9.0)).abs() < 1e-12);
    }

    #[test]
    fn confidence_follows_eq_2_13() {
        assert!((feature_confidence(1, 1) - 0.0).abs() < 1e-12);
        assert!((feature_confidence(10, 10) - 0.9).abs() < 1e-12);
        assert!(feature_confidence(10, 2) < 0.0);
        assert!(feature_confidence(3, 0).is_finite());
    }
}
