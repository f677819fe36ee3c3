//! Tests of the world map as a whole: mesh validity, Co, the diagonal test.

use super::*;
use crate::robot::PoseUncertainty;
use proptest::prelude::*;

fn obs(x: f64, y: f64) -> FeatureObservation {
    FeatureObservation {
        position: Vec2::new(x, y),
        covariance: [[1e-4, 0.0], [0.0, 1e-4]],
        confidence: None,
    }
}

const FOV: f64 = 6.0; // wide: these tests are about the map, not the field of view
const RANGE: f64 = 100.0;

#[test]
fn repeated_sightings_raise_confidence() {
    let mut map = WorldMap::new(WorldMapConfig::default());
    let cam = Pose::new(0.0, 0.0, 0.0);
    map.integrate(cam, FOV, RANGE, &[obs(3.0, 0.0)]).unwrap();
    assert_eq!(map.features()[0].confidence(), 0.0);
    map.integrate(cam, FOV, RANGE, &[obs(3.0, 0.0)]).unwrap();
    assert!((map.features()[0].confidence() - 0.5).abs() < 1e-12);
    // In view but not detected: S grows, V does not.
    map.integrate(cam, FOV, RANGE, &[]).unwrap();
    assert!((map.features()[0].confidence() - 0.25).abs() < 1e-12);
}

#[test]
fn a_sight_line_through_a_line_clears_it() {
    // Two features A, B form a line; the camera then sees C behind it through the line.
    let mut map = WorldMap::new(WorldMapConfig::default());
    let cam = Pose::new(0.0, -3.0, std::f64::consts::FRAC_PI_2);
    for _ in 0..2 {
        map.integrate(cam, FOV, RANGE, &[obs(-1.0, 0.0), obs(1.0, 0.0)])
            .unwrap();
    }
    assert_eq!(map.line_co(0, 1), Some(1.0));
    for _ in 0..2 {
        map.integrate(
            cam,
            FOV,
            RANGE,
            &[obs(-1.0, 0.0), obs(1.0, 0.0), obs(0.0, 3.0)],
        )
        .unwrap();
    }
    let co = map.line_co(0, 1).unwrap();
    assert!(
        co < OBSTACLE_CO,
        "line A–B crossed by two sight lines to C still has Co {co}"
    );
    assert!(map.path_is_feasible(Vec2::new(0.0, -2.0), Vec2::new(0.0, 2.0), 0.25));
}

/// A sight line that crosses a wall 6 cm inside its end clears the wall when the pose it was
/// drawn from is certain, and does not when the robot doubted that pose by 1° (margin
/// 2 · 1° · 6 m ≈ 0.2 m): it may really have passed beside the wall.
#[test]
fn a_sight_line_from_a_doubted_pose_must_cross_well_inside_the_ends() {
    let run = |doubt: PoseUncertainty| {
        let mut map = WorldMap::new(WorldMapConfig::default());
        let cam = Pose::new(0.0, -3.0, std::f64::consts::FRAC_PI_2);
        for _ in 0..2 {
            map.integrate(cam, FOV, RANGE, &[obs(-1.0, 0.0), obs(1.0, 0.0)])
                .unwrap();
        }
        // C seen through the line 6 cm from B's end (the crossing is at x = 0.94).
        let c = obs(1.88, 3.0);
        for _ in 0..2 {
            map.integrate_uncertain(cam, doubt, FOV, RANGE, &[obs(-1.0, 0.0), obs(1.0, 0.0), c])
                .unwrap();
        }
        map.line_co(0, 1).unwrap()
    };
    assert!(run(PoseUncertainty::default()) < OBSTACLE_CO);
    let doubted = PoseUncertainty {
        position_sigma_m: 0.0,
        heading_sigma_rad: 1f64.to_radians(),
    };
    assert!((sight_margin_m(&doubted, 6.0) - 2.0 * 6.0 * 1f64.to_radians()).abs() < 1e-12);
    assert_eq!(run(doubted), 1.0);
}

#[test]
fn diagonal_test_keeps_the_wall() {
    // A wall from A(0,0) to B(4,0.2) with features C, D above and below it, arranged so Delaunay
    // connects C–D across the wall. Views from below and above see C and D, but never through
    // A–B (a real wall blocks them), while lines of sight to A and B cross C–D.
    let mut map = WorldMap::new(WorldMapConfig::default());
    let (a, b, c, d) = (obs(0.0, 0.0), obs(4.0, 0.2), obs(2.0, 1.0), obs(2.1, -1.0));
    let below = Pose::new(2.0, -3.0, std::f64::consts::FRAC_PI_2);
    let above = Pose::new(2.0, 3.0, -std::f64::consts::FRAC_PI_2);
    let left = Pose::new(-3.0, 0.1, 0.0);
    for _ in 0..2 {
        map.integrate(below, FOV, RANGE, &[a, b, d]).unwrap();
        map.integrate(above, FOV, RANGE, &[a, b, c]).unwrap();
    }
    // From the far left, looking along the wall, the camera sees B past C–D.
    for _ in 0..3 {
        map.integrate(left, FOV, RANGE, &[a, b, c, d]).unwrap();
    }
    assert!(
        map.mesh().has_edge(0, 1),
        "the wall A–B must be a construction line"
    );
    assert!(map.line_co(0, 1).unwrap() >= OBSTACLE_CO);
    assert!(!map.path_is_feasible(Vec2::new(2.0, -2.0), Vec2::new(2.0, 2.0), 0.25));
}

#[test]
fn non_finite_input_is_rejected() {
    let mut map = WorldMap::new(WorldMapConfig::default());
    assert!(
        map.integrate(Pose::new(f64::NAN, 0.0, 0.0), FOV, RANGE, &[])
            .is_err()
    );
    assert!(
        map.integrate(
            Pose::new(0.0, 0.0, 0.0),
            FOV,
            RANGE,
            &[obs(f64::INFINITY, 0.0)]
        )
        .is_err()
    );
    assert!(map.features().is_empty());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn mesh_stays_valid_and_co_in_range(
        views in proptest::collection::vec(
            ((-5.0f64..5.0, -5.0f64..5.0, -3.2f64..3.2),
             proptest::collection::vec((-8.0f64..8.0, -8.0f64..8.0), 0..8)),
            1..8)
    ) {
        let mut map = WorldMap::new(WorldMapConfig::default());
        for ((cx, cy, h), pts) in views {
            let o: Vec<_> = pts.iter().map(|(x, y)| obs(*x, *y)).collect();
            map.integrate(Pose::new(cx, cy, h), 1.2, 6.0, &o).unwrap();
            prop_assert!(map.mesh().is_valid_with(0..map.features().len() as FeatureId));
            let mut count = 0;
            for l in map.lines() {
                prop_assert!((0.0..=1.0).contains(&l.co));
                count += 1;
            }
            prop_assert_eq!(count, map.mesh().edges().len());
            for f in map.features() {
                let c = f.confidence();
                prop_assert!((0.0..=1.0).contains(&c));
                prop_assert!(f.seen >= f.votes);
            }
        }
    }
}

/// Regression (fuzz target `world_map`): a feature detected twice in one view, once at its
/// known place, used to become a second feature exactly on top of the first, which the mesh
/// could not hold. A distinct corner 5 cm away (inside the merge radius) is still a feature of
/// its own: dropping such corners lost walls on real maps.
#[test]
fn a_repeated_detection_in_one_view_is_one_feature() {
    let mut map = WorldMap::new(WorldMapConfig::default());
    let cam = Pose::new(0.0, 0.0, 0.0);
    map.integrate(cam, FOV, RANGE, &[obs(3.0, 0.0), obs(0.0, 3.0)])
        .unwrap();
    map.integrate(
        cam,
        FOV,
        RANGE,
        &[obs(3.0, 0.0), obs(3.0, 0.0), obs(3.05, 0.0)],
    )
    .unwrap();
    assert_eq!(map.features().len(), 3);
    assert!(
        map.features()
            .iter()
            .any(|f| (f.position - Vec2::new(3.05, 0.0)).length() < 1e-9)
    );
    crate::fuzzing::check_map(&map);
}

/// Two real corners 5 cm apart (one cell of a ROS map) seen in different views (each hides the other) stay two
/// features with the default covariance gate; the fixed merge radius of a robot that knows
/// it is noisy fuses them (the fused point, off both walls, once let sight lines "cross" real
/// walls on raster maps).
#[test]
fn corners_five_centimetres_apart_in_different_views_stay_apart() {
    let cam = Pose::new(0.0, 0.0, 0.0);
    let views = |config: WorldMapConfig| {
        let mut map = WorldMap::new(config);
        map.integrate(cam, FOV, RANGE, &[obs(3.0, 0.0), obs(0.0, 3.0)])
            .unwrap();
        map.integrate(cam, FOV, RANGE, &[obs(3.05, 0.0), obs(0.0, 3.0)])
            .unwrap();
        map.features().len()
    };
    assert_eq!(views(WorldMapConfig::default()), 3);
    let by_radius = WorldMapConfig {
        covariance_gate: false,
        ..WorldMapConfig::default()
    };
    assert_eq!(views(by_radius), 2);
}

/// Regression (fuzz target `world_map`): a view the map rejects leaves it as it was; a
/// subnormal coordinate is accepted (stored as 0 in the mesh).
#[test]
fn a_rejected_view_leaves_the_map_unchanged() {
    let mut map = WorldMap::new(WorldMapConfig::default());
    let cam = Pose::new(0.0, 0.0, 0.0);
    map.integrate(cam, FOV, RANGE, &[obs(3.0, 0.0)]).unwrap();
    let huge = [obs(1.0, 0.0), obs(2e9, 1.0)];
    assert_eq!(
        map.integrate(cam, FOV, RANGE, &huge),
        Err(MapError::OutOfRange)
    );
    let mut negative = obs(1.0, 1.0);
    negative.covariance = [[-1e-4, 0.0], [0.0, 1e-4]];
    assert!(matches!(
        map.integrate(cam, FOV, RANGE, &[negative]),
        Err(MapError::NotCovariance(_))
    ));
    assert_eq!((map.features().len(), map.views().len()), (1, 1));
    map.integrate(cam, FOV, RANGE, &[obs(1e-310, 2.0), obs(-2.0, 1e-300)])
        .unwrap();
    assert_eq!(map.features().len(), 3);
    crate::fuzzing::check_map(&map);
}

#[test]
fn covariances_must_be_symmetric_positive_semi_definite() {
    assert!(is_covariance(&[[1e-4, 0.0], [0.0, 1e-4]]));
    assert!(is_covariance(&[[0.0, 0.0], [0.0, 0.0]]));
    assert!(is_covariance(&[[1.0, -1.0], [-1.0, 1.0]])); // singular, still PSD
    assert!(!is_covariance(&[[1.0, 2.0], [2.0, 1.0]])); // negative eigenvalue
    assert!(!is_covariance(&[[-1.0, 0.0], [0.0, 1.0]]));
    assert!(!is_covariance(&[[1.0, 0.5], [0.0, 1.0]])); // not symmetric
}

/// An opening with nothing behind it in range: two wall ends A, B 2 m apart and no corner
/// beyond. No corner's line of sight can cross A–B; the floor seen through it can.
#[test]
fn floor_seen_through_an_opening_disproves_it_and_a_wall_face_blocks_paths() {
    use crate::observation::{FloorProfile, FloorRay, FloorReach, column_bearings};
    let mut map = WorldMap::new(WorldMapConfig::default());
    let cam = Pose::new(0.0, -2.0, std::f64::consts::FRAC_PI_2);
    for _ in 0..2 {
        map.integrate(cam, FOV, RANGE, &[obs(-1.0, 0.0), obs(1.0, 0.0)])
            .unwrap();
    }
    assert_eq!(map.line_co(0, 1), Some(1.0));
    let open = |range_m: f64| FloorReach::Open {
        range_m,
        sigma_m: 0.05,
    };
    let profile = FloorProfile::new(
        column_bearings(1.0, 16)
            .into_iter()
            .map(|b| FloorRay {
                bearing_in_camera_rad: b,
                reach: open(5.0),
            })
            .collect(),
    )
    .unwrap();
    map.integrate_floor(&cam, &profile, &PoseUncertainty::default());
    let co = map.line_co(0, 1).unwrap();
    assert!(co < OBSTACLE_CO, "the opening A–B keeps Co {co}");
    assert!(map.path_is_safe(Vec2::new(0.0, -1.0), Vec2::new(0.0, 1.0), 0.25));
    // A wall straight ahead at 1.5 m, seen only as a face: no corner of it is known.
    let wall = FloorProfile::new(
        column_bearings(1.0, 16)
            .into_iter()
            .map(|b| FloorRay {
                bearing_in_camera_rad: b,
                reach: FloorReach::Wall {
                    range_m: 1.5 / b.cos(),
                    sigma_m: 0.01,
                },
            })
            .collect(),
    )
    .unwrap();
    let mut walled = WorldMap::new(WorldMapConfig::default());
    assert_eq!(
        walled.integrate_floor(&cam, &wall, &PoseUncertainty::default()),
        1
    );
    assert!(!walled.path_is_safe(Vec2::new(0.0, -1.5), Vec2::new(0.0, 0.0), 0.25));
    assert!(walled.path_is_safe(Vec2::new(0.0, -1.5), Vec2::new(0.0, -1.0), 0.25));
}

/// Re-deciding only where a view changed the map gives the map a full pass over every
/// quadrilateral and line gives, view after view: noisy observations (features move), missed
/// detections (Cf falls), body paths through the mesh.
#[test]
fn redeciding_where_the_map_changed_equals_redeciding_everywhere() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let corners: Vec<Vec2> = (0..80)
        .map(|_| Vec2::new(rng.random_range(0.0..20.0), rng.random_range(0.0..20.0)))
        .collect();
    let sigma = 0.02;
    let mut local = WorldMap::new(WorldMapConfig::default());
    let mut everywhere = local.clone();
    let mut flips = 0;
    for view in 0..400 {
        let at = Vec2::new(rng.random_range(0.0..20.0), rng.random_range(0.0..20.0));
        if view % 5 == 4 {
            let to = at + Vec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            local.add_body_path(at, to, 0.1);
            everywhere.redecide_everywhere();
            everywhere.add_body_path(at, to, 0.1);
        }
        let camera = Pose::new(at.x, at.y, rng.random_range(-3.1..3.1));
        let mut seen = Vec::new();
        for &c in &corners {
            if (c - at).length() < 6.0 && camera.bearing_to(c).abs() < 0.6 && rng.random_bool(0.8) {
                let error = Vec2::new(
                    rng.random_range(-sigma..sigma),
                    rng.random_range(-sigma..sigma),
                );
                seen.push(FeatureObservation {
                    position: c + error,
                    covariance: [[sigma * sigma, 0.0], [0.0, sigma * sigma]],
                    confidence: None,
                });
            }
        }
        let a = local.integrate(camera, 1.2, 6.0, &seen).unwrap();
        everywhere.redecide_everywhere();
        let b = everywhere.integrate(camera, 1.2, 6.0, &seen).unwrap();
        assert_eq!(a, b, "view {view}");
        assert_eq!(
            local.mesh().edges(),
            everywhere.mesh().edges(),
            "view {view}"
        );
        assert_eq!(local.lines, everywhere.lines, "view {view}");
        flips += a.flips;
    }
    assert!(
        flips > 20,
        "the test exercises the diagonal test ({flips} flips)"
    );
}
