//! Degenerate geometry across the whole pipeline (sensor → world map → view memory →
//! strategy → simulated robot): collinear and duplicate features, zero-length and overlapping
//! walls, features closer than the accumulator cell, a gap narrower than the robot, a start
//! facing a wall, disconnected regions and an empty region.
//!
//! Every run is checked the same way ([`check_run`]): no NaN or infinity reaches a decision
//! (score, parts, target, move), Co and Cf stay in [0, 1], the view histograms hold finite
//! angles in (−π/2, π/2] and directions, obstacle importance stays in [0, 10³⁰], and the
//! robot never collides. The scene parameters are drawn by proptest (few cases: each is a whole
//! exploration run).

use proptest::prelude::*;
use vantage::explorer::exploration::strategies::{self, StrategyOptions};
use vantage::geometry::{Pose, Segment, Vec2, segments_intersect_properly};
use vantage::run::{RunResult, RunSpec, run};
use vantage::scene::{Scene, Wall};

const RADIUS_M: f64 = 0.25;

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Vec2> {
    vec![v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1)]
}

/// A validated scene: a `w × h` box (region and closed outer wall) plus `walls`.
fn boxed(name: &str, w: f64, h: f64, walls: Vec<Wall>, start: Pose) -> Scene {
    let mut all = vec![Wall::polygon(rect(0.0, 0.0, w, h))];
    all.extend(walls);
    Scene::new(name, "", all, rect(0.0, 0.0, w, h), start)
        .validated(name, RADIUS_M)
        .unwrap_or_else(|e| panic!("test scene {name} is invalid: {e}"))
}

/// Runs `strategy` for at most `max_moves` moves and checks the invariants of the module docs.
fn check_run(scene: &Scene, strategy: &str, max_moves: usize, seed: u64) -> RunResult {
    let mut spec = RunSpec::new(scene.clone());
    spec.settings.seed = seed;
    spec.settings.max_moves = Some(max_moves);
    let mut s =
        strategies::build(strategy, &StrategyOptions::seeded(seed)).expect("strategy exists");
    let result = run(&spec, s.as_mut(), |_| {})
        .unwrap_or_else(|e| panic!("{} / {strategy}: run failed: {e:#}", scene.name));
    let what = format!("{} / {strategy} / seed {seed}", scene.name);
    for m in &result.moves {
        let d = &m.decision;
        assert!(
            d.score.is_finite(),
            "{what}: move {} score {}",
            m.index,
            d.score
        );
        for (name, value) in &d.parts {
            assert!(
                value.is_finite(),
                "{what}: move {} part {name} = {value}",
                m.index
            );
            if name == "Oi" {
                assert!(
                    (0.0..=1e30).contains(value),
                    "{what}: move {} importance {value}",
                    m.index
                );
            }
        }
        if let Some(t) = d.target {
            assert!(t.is_finite(), "{what}: move {} target {t}", m.index);
        }
        assert!(
            d.mv.is_valid(),
            "{what}: move {} invalid {:?}",
            m.index,
            d.mv
        );
        assert!(m.true_pose.is_finite() && m.estimated_pose.is_finite());
        assert!(
            (0.0..=100.0).contains(&m.area_seen_pct),
            "{what}: area {}",
            m.area_seen_pct
        );
    }
    assert_eq!(result.summary.collisions, 0, "{what}: collisions");
    let map = result.explorer.map();
    for f in map.features() {
        let cf = f.confidence();
        assert!(
            (0.0..=1.0).contains(&cf) && f.position.is_finite(),
            "{what}: feature {f:?}"
        );
    }
    for l in map.lines() {
        assert!(
            (0.0..=1.0).contains(&l.co),
            "{what}: line {}–{} Co {}",
            l.a,
            l.b,
            l.co
        );
    }
    vantage::explorer::fuzzing::check_map(map);
    // The view memory the strategies read: the explorer's own.
    let memory = result.explorer.memory();
    for (key, hist) in memory.obstacles() {
        for angle in hist.bins.iter().flatten() {
            assert!(
                angle.is_finite() && angle.abs() <= std::f64::consts::FRAC_PI_2 + 1e-9,
                "{what}: obstacle histogram {key:?} angle {angle}"
            );
        }
    }
    let area = memory.area();
    let (w, h) = area.dims();
    for i in 0..w * h {
        assert!(
            area.directions(i).iter().all(|d| d.is_finite()),
            "{what}: area cell {i}"
        );
    }
    let seen = area.seen_fraction();
    assert!((0.0..=1.0).contains(&seen), "{what}: seen fraction {seen}");
    result
}

#[test]
fn collinear_and_duplicate_features() {
    // A wall of collinear vertices, a second wall sharing its end, and a vertex repeated
    // 0.5 mm away (one vertical edge to the sensor, SAME_VERTEX_M).
    let walls = vec![
        Wall::polyline(vec![
            v(1.0, 3.0),
            v(2.0, 3.0),
            v(3.0, 3.0),
            v(4.0, 3.0),
            v(5.0, 3.0),
        ]),
        Wall::polyline(vec![v(5.0, 3.0), v(5.0, 4.5)]),
        Wall::polyline(vec![v(5.0005, 3.0), v(6.5, 3.0)]),
    ];
    let scene = boxed("collinear", 8.0, 6.0, walls, Pose::new(2.0, 1.5, 0.0));
    check_run(&scene, "joint", 20, 1);
    check_run(&scene, "frontier", 20, 1);
}

#[test]
fn overlapping_walls_and_features_closer_than_the_accumulator_cell() {
    // Two collinear walls overlapping by 2 m, and a zigzag whose corners are 10 mm apart
    // (closer than the 25 mm accumulator cell and the world map's merge radius).
    let zigzag: Vec<Vec2> = (0..8)
        .map(|i| v(5.0 + 0.01 * f64::from(i), 4.0 + 0.01 * f64::from(i % 2)))
        .collect();
    let walls = vec![
        Wall::polyline(vec![v(1.0, 2.5), v(4.0, 2.5)]),
        Wall::polyline(vec![v(2.0, 2.5), v(5.0, 2.5)]),
        Wall::polyline(zigzag),
    ];
    let scene = boxed("overlap", 8.0, 6.0, walls, Pose::new(2.0, 1.2, 0.5));
    check_run(&scene, "joint", 20, 2);
}

#[test]
fn zero_length_walls_are_rejected_and_survived() {
    let walls = vec![
        Wall::polygon(rect(0.0, 0.0, 6.0, 4.0)),
        Wall::polyline(vec![v(3.0, 2.0), v(3.0, 2.0)]),
    ];
    let scene = Scene::new(
        "zero",
        "",
        walls,
        rect(0.0, 0.0, 6.0, 4.0),
        Pose::new(1.0, 1.0, 0.0),
    );
    let e = scene.clone().validated("zero", RADIUS_M).unwrap_err();
    assert!(
        e.field.contains("wall[1]") && e.reason.contains("zero-length"),
        "{e}"
    );
    // A caller that skips validation still gets a clean run: the sensor and the map see a
    // zero-length wall as one vertical edge.
    check_run(&scene, "joint", 10, 1);
}

#[test]
fn a_start_facing_a_wall_and_an_empty_region() {
    // Heading straight at a wall 0.35 m away.
    let scene = boxed("facing", 6.0, 4.0, vec![], Pose::new(5.6, 2.0, 0.0));
    check_run(&scene, "joint", 15, 1);
    // A region with nothing in it: no walls at all, so no features and no obstacles.
    let empty = Scene::new(
        "empty",
        "",
        vec![],
        rect(0.0, 0.0, 5.0, 5.0),
        Pose::new(2.5, 2.5, 0.0),
    )
    .validated("empty", RADIUS_M)
    .expect("a region without walls is a valid scene");
    for strategy in ["joint", "frontier", "random-walk"] {
        let r = check_run(&empty, strategy, 10, 3);
        assert_eq!(r.explorer.map().features().len(), 0);
    }
}

#[test]
fn disconnected_regions() {
    // A wall across the whole region: the far half can be seen over nothing and never
    // reached. The run must end cleanly without entering it.
    let walls = vec![Wall::polyline(vec![v(4.0, 0.0), v(4.0, 5.0)])];
    let scene = boxed("split", 8.0, 5.0, walls, Pose::new(2.0, 2.5, 0.0));
    let r = check_run(&scene, "joint", 25, 1);
    assert!(
        r.true_path.iter().all(|p| p.position.x < 4.0),
        "the robot crossed into the unreachable half"
    );
}

/// Two rooms joined by a doorway `gap_m` wide (centred at y = 2.5) in a wall at x = 4.
fn doorway(gap_m: f64) -> (Scene, Segment) {
    let (y0, y1) = (2.5 - gap_m / 2.0, 2.5 + gap_m / 2.0);
    let walls = vec![
        Wall::polyline(vec![v(4.0, 0.0), v(4.0, y0)]),
        Wall::polyline(vec![v(4.0, y1), v(4.0, 5.0)]),
    ];
    let scene = boxed("door", 8.0, 5.0, walls, Pose::new(2.0, 2.5, 0.0));
    (scene, Segment::new(v(4.0, y0), v(4.0, y1)))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4, failure_persistence: None, ..ProptestConfig::default() })]

    /// A gap narrower than the robot is never entered: the robot's centre never crosses the
    /// doorway.
    #[test]
    fn a_gap_narrower_than_the_robot_is_never_entered(
        gap_m in 0.05f64..0.45,
        seed in 1u64..1000,
        strategy in prop::sample::select(vec!["joint", "frontier", "nearest-frontier", "random-walk"]),
    ) {
        let (scene, opening) = doorway(gap_m);
        let r = check_run(&scene, strategy, 25, seed);
        for pair in r.true_path.windows(2) {
            let step = Segment::new(pair[0].position, pair[1].position);
            prop_assert!(
                !segments_intersect_properly(&step, &opening, 0.0),
                "{strategy}: the robot passed through a {gap_m:.2} m gap"
            );
        }
    }

    /// Collinear rows of posts at random spacing (down to a few millimetres) and offsets.
    #[test]
    fn rows_of_close_collinear_posts(
        spacing_m in 0.005f64..0.6,
        count in 2usize..8,
        heading_deg in -180.0f64..180.0,
    ) {
        let walls: Vec<Wall> = (0..count)
            .map(|i| {
                let x = 3.0 + spacing_m * i as f64;
                Wall::polyline(vec![v(x, 3.5), v(x + 0.001, 3.5)])
            })
            .collect();
        let scene = boxed("posts", 8.0, 5.0, walls, Pose::new(2.0, 1.5, heading_deg.to_radians()));
        check_run(&scene, "joint", 12, 1);
    }
}
