//! End-to-end tests of the vision map builder (thesis Chapter 2) on rendered images.

use std::f64::consts::FRAC_PI_2;
use vantage::explorer::robot::Move;
use vantage::explorer::vision::pose_estimation::OdometryNoise;
use vantage::geometry::Pose;
use vantage::sim::camera_run::{
    CameraRunConfig, mapper_for, pose_error, run, score_features, straight_traverse,
};
use vantage::sim::scene::builtin;

#[test]
fn straight_traverse_maps_corners_within_five_centimetres() {
    let scene = builtin::by_name("basic").expect("built-in scene");
    let config = CameraRunConfig {
        pan_rad: -FRAC_PI_2,
        ..Default::default()
    };
    let mut mapper = mapper_for(&config);
    let start = Pose::new(4.5, 3.5, FRAC_PI_2);
    let log = run(&scene, start, &straight_traverse(20, 0.1), &config, &mut mapper, |_, _| {});
    let features = &log.last().expect("frames").output.features;
    for f in features {
        println!(
            "feature {} at ({:.3}, {:.3}) cf {:.2} V {} S {} err {:.3}",
            f.id,
            f.position.x,
            f.position.y,
            f.cf,
            f.votes,
            f.seen,
            vantage::sim::camera_run::nearest_corner_distance(&scene, f.position)
        );
    }
    let mut acc = mapper.accumulator().clone();
    for f in features {
        let p = acc.peak_at(f.cell);
        println!("  latest peak of {}: ({:.3}, {:.3}) err {:.3}", f.id, p.mean.x, p.mean.y, vantage::sim::camera_run::nearest_corner_distance(&scene, p.mean));
    }
    let mapped = score_features(&scene, features, 0.0);
    let confident = score_features(&scene, features, 0.5);
    println!("mapped: {mapped:?}\nconfident: {confident:?}");
    assert!(mapped.features >= 3, "{mapped:?}");
    assert!(mapped.rms_error_m < 0.05, "{mapped:?}");
    assert!(confident.max_error_m < 0.15, "{confident:?}");
}

/// The 40-move zig-zag north with the camera looking east: each move turns ±`swing_deg`
/// (alternating) and drives 0.1 m.
fn zigzag(moves: usize, swing_deg: f64) -> Vec<Move> {
    (0..moves)
        .map(|i| {
            let turn = swing_deg.to_radians();
            let rotate_rad = match i {
                0 => turn / 2.0,
                _ if i % 2 == 1 => -turn,
                _ => turn,
            };
            Move {
                rotate_rad,
                drive_m: 0.1,
                turn_rad: 0.0,
            }
        })
        .collect()
}

#[test]
fn pose_correction_halves_the_final_pose_error() {
    let scene = builtin::by_name("basic").expect("built-in scene");
    let noise = OdometryNoise {
        distance_fraction: 0.02,
        rotation_rad_per_rad: 1f64.to_radians(),
        heading_rad_per_m: 0.0,
    };
    let mut total_odometry = 0.0;
    let mut total_corrected = 0.0;
    for seed in 1..=3 {
        let config = CameraRunConfig {
            pan_rad: -FRAC_PI_2,
            noise,
            seed,
            ..Default::default()
        };
        let mut mapper = mapper_for(&config);
        let start = Pose::new(4.5, 3.5, FRAC_PI_2);
        let log = run(&scene, start, &zigzag(40, 20.0), &config, &mut mapper, |_, _| {});
        let last = log.last().expect("frames");
        let (odo_m, odo_rad) = pose_error(&last.odometry_camera_in_world, &last.true_camera_in_world);
        let (cor_m, cor_rad) = pose_error(&last.output.camera_in_world, &last.true_camera_in_world);
        let corrected_frames = log.iter().filter(|f| f.output.pose_estimate.is_some()).count();
        println!(
            "seed {seed}: odometry error {odo_m:.3} m {:.2}°, corrected {cor_m:.3} m {:.2}°, {corrected_frames} frames corrected",
            odo_rad.to_degrees(),
            cor_rad.to_degrees()
        );
        total_odometry += odo_m;
        total_corrected += cor_m;
    }
    println!("mean final position error: odometry {:.3} m, corrected {:.3} m", total_odometry / 3.0, total_corrected / 3.0);
    assert!(total_corrected <= 0.5 * total_odometry, "{total_corrected} vs {total_odometry}");
}

#[test]
#[ignore]
fn debug_edges() {
    use vantage::explorer::vision::camera::project;
    let scene = builtin::by_name("basic").expect("built-in scene");
    let config = CameraRunConfig {
        pan_rad: -FRAC_PI_2,
        ..Default::default()
    };
    let mut mapper = mapper_for(&config);
    let start = Pose::new(4.5, 4.0, FRAC_PI_2);
    let log = run(&scene, start, &straight_traverse(20, 0.1), &config, &mut mapper, |_, _| {});
    for f in log.iter().step_by(5) {
        let cam = f.true_camera_in_world;
        let proj: Vec<String> = scene
            .vertices()
            .iter()
            .filter_map(|v| project(&config.render.intrinsics, &cam, *v, 0.1).filter(|p| (0.0..320.0).contains(p)).map(|p| format!("{:.1}@({:.2},{:.2})", p, v.x, v.y)))
            .collect();
        let e: Vec<String> = f.output.edges.iter().map(|e| format!("{:.1}/{:.0}", e.pixel_x, e.strength)).collect();
        println!("frame {} cam {:?}\n  vertices {:?}\n  edges {:?}\n  peaks {}", f.output.frame, cam, proj, e, f.output.peaks);
    }
    let acc = mapper.accumulator();
    let mut cells = acc.cells_sorted();
    cells.sort_by(|a, b| b.1.evidence.total_cmp(&a.1.evidence));
    for (k, c) in cells.iter().take(15) {
        println!("{:?} {:?} e {:.0} V {}", k, acc.cell_centre(*k), c.evidence, c.votes);
    }
}

#[test]
#[ignore]
fn debug_pose() {
    use vantage::explorer::vision::pose_estimation::{estimate_pose, match_features};
    let scene = builtin::by_name("basic").expect("built-in scene");
    let noise = OdometryNoise {
        distance_fraction: 0.02,
        rotation_rad_per_rad: 1f64.to_radians(),
        heading_rad_per_m: 0.0,
    };
    let config = CameraRunConfig { pan_rad: -FRAC_PI_2, noise, seed: 3, ..Default::default() };
    let mut mapper = mapper_for(&config);
    let start = Pose::new(4.5, 3.5, FRAC_PI_2);
    run(&scene, start, &zigzag(40, 20.0), &config, &mut mapper, |f, m| {
        let cfg = m.config();
        let conf = f.output.features.iter().filter(|x| x.cf >= 0.5).count();
        let matches = match_features(&cfg.intrinsics, &f.true_camera_in_world, &f.output.features, &f.output.edges, &cfg.pose, 5.0);
        let est = estimate_pose(&cfg.intrinsics, &f.true_camera_in_world, &matches, &cfg.pose);
        println!("frame {} feats {} conf {} matches@truth {} est {:?} used {:?} truth {:?}", f.output.frame, f.output.features.len(), conf, matches.len(), est.map(|e| (e.camera_in_world, e.support, e.solutions)), f.output.camera_in_world, f.true_camera_in_world);
    });
}
