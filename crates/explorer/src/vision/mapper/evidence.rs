//! Step 4 of the map builder: back-project this image's edges from the pose used
//! (eq 2.8–2.11), add the evidence of every pair of lines of this view and the views of the
//! pair window to the accumulator (eq 2.12–2.15), and place the previous view of a pair by
//! odometry when odometry knows their relative heading better (the parent module's doc,
//! step 4).

use super::Mapper;
use super::MapperConfig;
use super::covariance::{inverse, step_heading_variance};
use crate::geometry::Pose;
use crate::localisation::OdometryModel;
use crate::vision::accumulator::Accumulator;
use crate::vision::backprojection::{BackProjectedLine, LineErrorModel, match_confidence};
use crate::vision::camera::CameraIntrinsics;
use crate::vision::edges::ImageEdge;
use crate::vision::pose_estimation::PoseEstimate;

/// One view as the accumulator pairs it: the camera pose it was mapped from, its
/// back-projected lines and their error model.
#[derive(Debug, Clone)]
pub(super) struct MappedView {
    pub(super) camera: Pose,
    pub(super) lines: Vec<BackProjectedLine>,
    pub(super) model: LineErrorModel,
}

/// The error model of a view's lines (eq 2.14): σβ one pixel's angle plus the configured
/// heading σ, σP the configured position σ.
pub(super) fn line_error_model(cfg: &MapperConfig) -> LineErrorModel {
    LineErrorModel {
        sigma_beta_rad: cfg.intrinsics.pixel_angle_rad() + cfg.sigma_heading_rad,
        sigma_position_m: cfg.sigma_position_m,
    }
}

/// Each edge as the line through the camera centre at `camera` it lies on (eq 2.8–2.11).
pub(super) fn back_project(
    intrinsics: &CameraIntrinsics,
    camera: &Pose,
    edges: &[ImageEdge],
) -> Vec<BackProjectedLine> {
    edges
        .iter()
        .map(|e| BackProjectedLine::new(intrinsics, camera, e))
        .collect()
}

/// Where the previous view is placed for its pair with this one, taken from `camera`: by the
/// odometry `step` back from `camera` when this frame's pose was corrected (`estimate`) and
/// the step's heading variance is below that of the two corrected poses (the estimate's plus
/// the previous pose's `previous_heading_var`); `None` keeps the pose it was mapped from.
pub(super) fn odometry_placed_previous(
    noise: &OdometryModel,
    step: Option<Pose>,
    estimate: Option<&PoseEstimate>,
    previous_heading_var: f64,
    camera: &Pose,
) -> Option<Pose> {
    let (step, estimate) = (step?, estimate?);
    let corrected_var = estimate.covariance[2][2] + previous_heading_var;
    (step_heading_variance(noise, &step) < corrected_var).then(|| camera.compose(&inverse(&step)))
}

/// Adds the evidence of every pair of a line of `a` and a line of `b` (eq 2.12–2.15), each
/// weighted by its match confidence `Cm` (eq 2.12) on the gradients in `gradient_unit`s.
fn add_pair_evidence(
    accumulator: &mut Accumulator,
    a: (&[BackProjectedLine], &LineErrorModel),
    b: (&[BackProjectedLine], &LineErrorModel),
    gradient_unit: f64,
) {
    let unit = gradient_unit.max(1e-9);
    for la in a.0 {
        for lb in b.0 {
            let cm = match_confidence(
                &la.gradient.map(|v| v / unit),
                &lb.gradient.map(|v| v / unit),
            );
            accumulator.add_pair(la, a.1, lb, b.1, cm);
        }
    }
}

impl Mapper {
    /// Adds to the accumulator the evidence of this view (`now`) paired with the `previous`
    /// one — placed at `previous_at` when odometry places it ([`odometry_placed_previous`]),
    /// its edges back-projected again from there — and with each earlier view of the pair
    /// window, from the poses they were mapped from; then keeps `previous` in the window.
    pub(super) fn accumulate_pairs(
        &mut self,
        previous: MappedView,
        previous_at: Option<Pose>,
        now: &MappedView,
    ) {
        let cfg = self.config;
        let replaced;
        let (previous_camera, previous_lines) = match previous_at {
            Some(at) => {
                replaced = back_project(&cfg.intrinsics, &at, &self.previous_edges);
                (at, replaced.as_slice())
            }
            None => (previous.camera, previous.lines.as_slice()),
        };
        let (cone_a, cone_b) = (self.cone(previous_camera), self.cone(now.camera));
        self.accumulator.begin_update(cone_a, cone_b);
        add_pair_evidence(
            &mut self.accumulator,
            (previous_lines, &previous.model),
            (&now.lines, &now.model),
            cfg.gradient_unit,
        );
        // The wider pairs of the window (see `MapperConfig::pair_window`), from the poses the
        // earlier views were mapped from.
        let cone_now = self.cone(now.camera);
        for earlier in &self.earlier {
            let cone_earlier = self.cone(earlier.camera);
            self.accumulator.continue_update(cone_earlier, cone_now);
            add_pair_evidence(
                &mut self.accumulator,
                (&earlier.lines, &earlier.model),
                (&now.lines, &now.model),
                cfg.gradient_unit,
            );
        }
        if cfg.pair_window > 1 {
            self.earlier.push_front(previous);
            self.earlier.truncate(cfg.pair_window - 1);
        }
    }
}
