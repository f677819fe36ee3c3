//! Noise: with the explorer told its noise models, the cases of issue #8 that used to collide
//! do not, and perfect odometry never triggers a pose correction. The full sweep is
//! `scripts/noise-sweep.sh` (docs/reliability.md).

use vantage::explorer::localisation::OdometryModel;
use vantage::run::{RunSpec, run};
use vantage_explorer::exploration::strategies::{self, StrategyOptions};
use vantage_scene::builtin;
use vantage_sim::sensor::CornerNoise;

fn noisy_basic(bearing_deg: f64, range_m: f64, odometry: f64, seed: u64) -> vantage::run::Summary {
    noisy("basic", bearing_deg, range_m, odometry, seed)
}

fn noisy(
    scene: &str,
    bearing_deg: f64,
    range_m: f64,
    odometry: f64,
    seed: u64,
) -> vantage::run::Summary {
    let mut spec = RunSpec::new(builtin::by_name(scene).expect("built-in"));
    spec.settings.seed = seed;
    spec.settings.max_moves = Some(400);
    spec.settings.corner_noise = CornerNoise {
        bearing_sigma_rad: bearing_deg.to_radians(),
        range_sigma_m: range_m,
    };
    spec.settings.odometry_noise = OdometryModel {
        distance_sigma_fraction: odometry,
        rotation_sigma_rad_per_rad: odometry,
        ..OdometryModel::default()
    };
    spec.settings.tell_explorer_the_robot();
    let mut strategy = strategies::build("joint", &StrategyOptions::default()).expect("joint");
    run(&spec, strategy.as_mut(), |_| {}).expect("run").summary
}

/// The runs `jobs` make, each on its own thread, in order.
fn in_parallel<const N: usize>(
    jobs: [impl FnOnce() -> vantage::run::Summary + Send; N],
) -> Vec<vantage::run::Summary> {
    std::thread::scope(|scope| {
        let handles: Vec<_> = jobs.into_iter().map(|job| scope.spawn(job)).collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("run"))
            .collect()
    })
}

#[test]
fn the_issue_8_case_no_longer_collides() {
    // Before: 1 collision and 57 features (26 real corners).
    let s = noisy_basic(0.5, 0.03, 0.01, 1);
    assert_eq!(s.collisions, 0, "{s:?}");
    assert!(s.pose_corrections > 0, "{s:?}");
    assert!(s.final_pose_error_m < 0.1, "{s:?}");
    // It explores well beyond the initial scan (~75 %). The certificate's margins for a
    // 0.5° bearing σ (session 5) cost this run coverage: 100 % → 90.2 %, converged.
    assert!(s.area_seen_pct > 85.0, "{s:?}");
}

#[test]
fn corner_noise_alone_keeps_the_map_and_never_corrects() {
    let s = noisy_basic(0.2, 0.01, 0.0, 1);
    assert_eq!(s.collisions, 0, "{s:?}");
    assert_eq!(s.pose_corrections, 0, "perfect odometry is believed: {s:?}");
    assert_eq!(s.features, 26, "{s:?}");
}

/// 2 % odometry noise in `basic`, on seeds the sweep (seeds 1 and 2) never ran: no collision,
/// the pose kept to within a fraction of the robot's radius, the map near the 26 real corners
/// instead of the hundreds of duplicates a runaway drift makes (before the pose update from
/// one corner up, seed 1 ended 4.3 m off with 159 features and 2 collisions). What still
/// fails (3 collisions in the 64-run sweep, all at `basic`'s long wall with corner noise) is
/// reported in docs/reliability.md, not tested here.
#[test]
fn two_percent_odometry_noise_does_not_collide_or_run_away() {
    let summaries = in_parallel([3, 4].map(|seed| move || noisy("basic", 0.0, 0.0, 0.02, seed)));
    for s in &summaries {
        println!(
            "seed {}: area {:.1} %, {} collisions, {} features, final pose error {:.3} m, {} corrections",
            s.seed,
            s.area_seen_pct,
            s.collisions,
            s.features,
            s.final_pose_error_m,
            s.pose_corrections
        );
        assert_eq!(s.collisions, 0, "{s:?}");
        assert!(s.final_pose_error_m < 0.25, "{s:?}");
        assert!(s.features < 60, "{s:?}");
        // Under noise every path is certified, and a certified path keeps the half disc
        // ahead of where it stops on proven floor: seed 3 converges at 89 %, short of
        // corners it would have to pass close to. A runaway drift ends far lower.
        assert!(s.area_seen_pct > 85.0, "{s:?}");
    }
}

/// A robot whose pose doubt grew after it stopped near a wall must still turn on the spot
/// (a turn moves no part of a round body): before, its own position fell inside the widened
/// clearance, every move was refused and the run ended `NoCandidate` at 77.5 % (hidden-room,
/// 1 % odometry noise, seed 2).
#[test]
fn doubt_near_a_wall_does_not_end_the_run() {
    let s = noisy("hidden-room", 0.0, 0.0, 0.01, 2);
    println!("{s:?}");
    assert_ne!(
        s.terminated,
        vantage_explorer::exploration::Termination::NoCandidate
    );
    assert_eq!(s.collisions, 0);
    assert!(s.area_seen_pct > 95.0, "{}", s.area_seen_pct);
}

/// A robot that doubts its odometry executes a move in legs with a view after each
/// (`Explorer::next_move`): it looks before a drive that follows a large rotation, and turns
/// in steps. The case where a rotation's error became a sideways error over the drive and met
/// a wall (basic, 1 cm corner noise, 2 % odometry noise, seed 1: a 126° rotation 2.9 σ off,
/// 0.33 m off at the collision of move 63) no longer collides; no executed move drives after
/// a large rotation or turns more than a step; only the first leg of a decision counts as a
/// move.
#[test]
fn a_large_rotation_is_looked_at_before_the_drive() {
    use vantage_explorer::exploration::Leg;
    let mut spec = RunSpec::new(builtin::by_name("basic").expect("built-in"));
    spec.settings.seed = 1;
    spec.settings.max_moves = Some(400);
    spec.settings.corner_noise = CornerNoise {
        bearing_sigma_rad: 0.2f64.to_radians(),
        range_sigma_m: 0.01,
    };
    spec.settings.odometry_noise = OdometryModel {
        distance_sigma_fraction: 0.02,
        rotation_sigma_rad_per_rad: 0.02,
        ..OdometryModel::default()
    };
    spec.settings.tell_explorer_the_robot();
    let look = spec.settings.explorer.motion.look_before_drive_rad;
    let step = spec.settings.explorer.motion.rotation_step_rad + 1e-9;
    let mut strategy = strategies::build("joint", &StrategyOptions::default()).expect("joint");
    let result = run(&spec, strategy.as_mut(), |_| {}).expect("run");
    let s = &result.summary;
    println!(
        "area {:.1} %, {} collisions, {} moves, {} views, final pose error {:.3} m",
        s.area_seen_pct, s.collisions, s.moves, s.views, s.final_pose_error_m
    );
    assert_eq!(s.collisions, 0, "{} collisions", s.collisions);
    let strategy_moves = result.moves.iter().filter(|m| !m.scan).collect::<Vec<_>>();
    let count = |leg: Leg| {
        strategy_moves
            .iter()
            .filter(|m| m.decision.leg == leg)
            .count()
    };
    let (first, continued) = (count(Leg::First), count(Leg::Continued));
    assert!(
        first > 0 && continued > 0,
        "{first} first, {continued} continued"
    );
    for m in &strategy_moves {
        let mv = m.decision.mv;
        assert!(mv.drive_m == 0.0 || mv.rotate_rad.abs() <= look, "{mv:?}");
        assert!(
            mv.rotate_rad.abs() <= step && mv.turn_rad.abs() <= step,
            "{mv:?}"
        );
    }
    assert_eq!(s.moves, strategy_moves.len() - continued);
    assert!(s.area_seen_pct > 95.0, "{}", s.area_seen_pct);
}

/// 5 % odometry noise, the sweep's worst level, on the two runs that were lost before the
/// robot turned in steps with a view after each (basic, seed 2: 4.0 m off with a collision;
/// hidden-room, seed 2: 0.5 m off with a collision): no collision, the pose kept, the map
/// near the real corners (26 and 24). `basic` explores it all; in `hidden-room` the robot now
/// stays where its scan left it (70.3 %): after sixteen turns at 5 % its heading doubt
/// widens every margin of the free-space certificate until no path is proven, and it stops
/// rather than drive on floor it cannot prove (docs/reliability.md).
#[test]
fn five_percent_odometry_noise_keeps_the_robot_found() {
    let summaries =
        in_parallel(["basic", "hidden-room"].map(|scene| move || noisy(scene, 0.0, 0.0, 0.05, 2)));
    for s in &summaries {
        println!(
            "{}: area {:.1} %, {} collisions, {} features, final pose error {:.3} m",
            s.scene, s.area_seen_pct, s.collisions, s.features, s.final_pose_error_m
        );
        assert_eq!(s.collisions, 0, "{}: {} collisions", s.scene, s.collisions);
        assert!(
            s.final_pose_error_m < 0.3,
            "{}: {}",
            s.scene,
            s.final_pose_error_m
        );
        assert!(s.features < 50, "{}: {} features", s.scene, s.features);
    }
    assert!(
        summaries[0].area_seen_pct > 95.0,
        "basic: {}",
        summaries[0].area_seen_pct
    );
}
