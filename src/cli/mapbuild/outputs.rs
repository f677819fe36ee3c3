//! The outputs of `vantage mapbuild`: `snapshot_NNN.png` (Fig 2.9), `covariance_areas.png`
//! (Fig 2.10: the 2.5σ areas of the two most-seen features, frame by frame) and `summary.json`
//! (every frame, the final map, its error against the true corners when the scene is known).

use super::{MapbuildArgs, Mapped};
use anyhow::{Context, Result};
use serde::Serialize;
use std::collections::BTreeMap;
use vantage::explorer::vision::MappedFeature;
use vantage::explorer::vision::features::ellipse_area_m2;
use vantage::geometry::{Pose, Vec2};
use vantage::scene::Scene;
use vantage::sim::camera_run::{FeatureScore, pose_error, score_features};

#[derive(Debug, Serialize)]
struct FrameSummary {
    frame: usize,
    camera_in_world: Pose,
    odometry_camera_in_world: Pose,
    true_camera_in_world: Option<Pose>,
    pose_corrected: bool,
    edges: usize,
    peaks: usize,
    features: usize,
    seen_feature_ids: Vec<u32>,
}

#[derive(Debug, Serialize)]
struct Summary {
    source: String,
    frames: Vec<FrameSummary>,
    features: Vec<MappedFeature>,
    score_cf_above_0: Option<FeatureScore>,
    score_cf_above_0_5: Option<FeatureScore>,
    final_position_error_m: Option<FinalErrors>,
    covariance_area_features: Vec<u32>,
}

#[derive(Debug, Serialize)]
struct FinalErrors {
    odometry_m: f64,
    corrected_m: f64,
    odometry_heading_deg: f64,
    corrected_heading_deg: f64,
}

/// Draws the pictures and writes `summary.json` of `mapped` into `args.out`.
pub(super) fn write_outputs(
    args: &MapbuildArgs,
    scene: Option<&Scene>,
    mapped: &Mapped,
) -> Result<()> {
    let Mapped {
        source,
        outputs,
        truths,
        snapshots,
        mapper,
    } = mapped;
    let last = outputs.last().context("no frames were processed")?;
    let features = last.features.clone();
    // Bounds: the scene, or what was mapped and travelled.
    let bounds = match scene {
        Some(s) => s.bounds(),
        None => {
            let pts: Vec<Vec2> = features
                .iter()
                .map(|f| f.position)
                .chain(outputs.iter().map(|o| o.camera_in_world.position))
                .collect();
            let lo = pts
                .iter()
                .fold(Vec2::splat(f64::INFINITY), |a, p| a.min(*p));
            let hi = pts
                .iter()
                .fold(Vec2::splat(f64::NEG_INFINITY), |a, p| a.max(*p));
            (lo - Vec2::splat(0.5), hi + Vec2::splat(0.5))
        }
    };
    for s in snapshots {
        let out = args.out.join(format!("snapshot_{:03}.png", s.frame));
        vantage::plot::vision::draw_snapshot(
            &out,
            &format!(
                "frame {}: accumulator, features (2.5σ, darker = higher Cf)",
                s.frame
            ),
            bounds,
            scene,
            &s.accumulator,
            &s.features,
            &s.path,
        )?;
    }
    // Fig 2.10: the two most frequently seen features.
    let mut seen_count: BTreeMap<u32, usize> = BTreeMap::new();
    for o in outputs {
        for id in &o.seen_feature_ids {
            *seen_count.entry(*id).or_default() += 1;
        }
    }
    let mut ranked: Vec<(u32, usize)> = seen_count.into_iter().collect();
    ranked.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let chosen: Vec<u32> = ranked.iter().take(2).map(|(id, _)| *id).collect();
    let series: Vec<(u32, Vec<(usize, f64)>)> = chosen
        .iter()
        .map(|id| {
            let s = outputs
                .iter()
                .filter_map(|o| {
                    o.features
                        .iter()
                        .find(|f| f.id == *id)
                        .map(|f| (o.frame, ellipse_area_m2(&f.covariance, 2.5)))
                })
                .collect();
            (*id, s)
        })
        .collect();
    vantage::plot::vision::draw_covariance_areas(
        &args.out.join("covariance_areas.png"),
        "2.5σ covariance area of the two most-seen features",
        &series,
    )?;

    let final_errors = match truths.last().copied().flatten() {
        Some(truth) => {
            let (om, oh) = pose_error(&last.odometry_camera_in_world, &truth);
            let (cm, ch) = pose_error(&last.camera_in_world, &truth);
            Some(FinalErrors {
                odometry_m: om,
                corrected_m: cm,
                odometry_heading_deg: oh.to_degrees(),
                corrected_heading_deg: ch.to_degrees(),
            })
        }
        None => None,
    };
    let summary = Summary {
        source: source.to_string(),
        frames: outputs
            .iter()
            .zip(truths)
            .map(|(o, t)| FrameSummary {
                frame: o.frame,
                camera_in_world: o.camera_in_world,
                odometry_camera_in_world: o.odometry_camera_in_world,
                true_camera_in_world: *t,
                pose_corrected: o.pose_estimate.is_some(),
                edges: o.edges.len(),
                peaks: o.peaks,
                features: o.features.len(),
                seen_feature_ids: o.seen_feature_ids.clone(),
            })
            .collect(),
        score_cf_above_0: scene.map(|s| score_features(s, &features, 0.0)),
        score_cf_above_0_5: scene.map(|s| score_features(s, &features, 0.5)),
        final_position_error_m: final_errors,
        covariance_area_features: chosen,
        features,
    };
    vantage::output::write_json(&args.out.join("summary.json"), &summary)?;
    let mapped = summary.features.iter().filter(|f| f.cf > 0.0).count();
    outln!(
        "{source}: {} frames, {mapped} features with Cf > 0, {} accumulator cells",
        outputs.len(),
        mapper.accumulator().len()
    );
    if let Some(s) = &summary.score_cf_above_0 {
        outln!(
            "error against true corners: RMS {:.3} m, max {:.3} m over {} features",
            s.rms_error_m,
            s.max_error_m,
            s.features
        );
    }
    if let Some(e) = &summary.final_position_error_m {
        outln!(
            "final camera position error: odometry {:.3} m, used for mapping {:.3} m",
            e.odometry_m,
            e.corrected_m
        );
    }
    outln!("{}", args.out.display());
    Ok(())
}
