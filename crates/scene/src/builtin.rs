//! The built-in scenes, designed after the thesis' descriptions.
//!
//! | name | thesis | what |
//! |---|---|---|
//! | `basic` | §4.4, Fig 4.8 | 9 m × 10 m, sixteen equal external walls (four a side), five internal obstacles of seeded random length and position, one of them long |
//! | `hidden-room` | §5.4, Fig 5.10 | a large open space seen almost whole from the start, and a room whose door faces away from it |
//! | `complex` | §5.5, Fig 5.14 | the start almost enclosed (Area 1), a long dead-end corridor, narrow gaps, obstacles shorter than the robot |
//! | `maze` | §3.5.4, Fig 3.16 | a serpentine of openings for the operator-free version of the corner strategy |
//!
//! The thesis prints the scenes only as figures, so coordinates here are ours; each keeps the
//! property the thesis uses it to show.

use crate::scene::{Scene, Wall};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vantage_geometry::{Pose, Segment, Vec2, distance_point_segment, segment_capsule_clearance};

/// Names of the built-in scenes, in the order `vantage scenes` lists them.
pub const NAMES: [&str; 4] = ["basic", "hidden-room", "complex", "maze"];

/// The seed of the built-in `basic` scene's internal obstacles.
pub const BASIC_SEED: u64 = 2005;

/// A built-in scene by name (`basic:SEED` draws the basic scene with another seed).
pub fn by_name(name: &str) -> Option<Scene> {
    if let Some(seed) = name.strip_prefix("basic:") {
        return seed.parse().ok().map(basic);
    }
    match name {
        "basic" => Some(basic(BASIC_SEED)),
        "hidden-room" => Some(hidden_room()),
        "complex" => Some(complex()),
        "maze" => Some(maze()),
        _ => None,
    }
}

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Vec2> {
    vec![v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1)]
}

/// The outer boundary of a `w × h` rectangle as `per_side` equal walls on each side.
fn external_walls(w: f64, h: f64, per_side: usize) -> Vec<Wall> {
    let corners = [v(0.0, 0.0), v(w, 0.0), v(w, h), v(0.0, h)];
    let mut walls = Vec::new();
    for k in 0..4 {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        for i in 0..per_side {
            let t0 = i as f64 / per_side as f64;
            let t1 = (i + 1) as f64 / per_side as f64;
            walls.push(Wall::polyline(vec![a.lerp(b, t0), a.lerp(b, t1)]));
        }
    }
    walls
}

/// The basic scene of §4.4: 9 m × 10 m, sixteen equal external walls, five internal obstacles
/// of random position, length and orientation drawn from `seed`, one of them long (it forms the
/// corridor to the left that §5.3.2 describes).
///
/// Obstacles are drawn by rejection so that every gap between them, and between them and the
/// outer walls, is wide enough for the robot (0.9 m), keeping the whole region reachable.
pub fn basic(seed: u64) -> Scene {
    let (w, h) = (9.0, 10.0);
    let start = Pose::new(4.5, 4.0, 0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut walls = external_walls(w, h, 4);
    let mut internal: Vec<Segment> = Vec::new();
    // The long obstacle: near-vertical, left of centre.
    let x = rng.random_range(1.6..2.4);
    let y0 = rng.random_range(2.5..3.5);
    let len = rng.random_range(5.0..6.0);
    let tilt = rng.random_range(-0.08..0.08f64);
    let a = v(x, y0);
    internal.push(Segment::new(
        a,
        a + Vec2::from_angle(std::f64::consts::FRAC_PI_2 + tilt) * len,
    ));
    let mut attempts = 0;
    while internal.len() < 5 && attempts < 10_000 {
        attempts += 1;
        let len = rng.random_range(0.8..2.2);
        let angle = rng.random_range(0.0..std::f64::consts::PI);
        let c = v(
            rng.random_range(1.0..w - 1.0),
            rng.random_range(1.0..h - 1.0),
        );
        let d = Vec2::from_angle(angle) * (len / 2.0);
        let s = Segment::new(c - d, c + d);
        let clear_of_walls = s.a.x.min(s.b.x) > 0.9
            && s.a.x.max(s.b.x) < w - 0.9
            && s.a.y.min(s.b.y) > 0.9
            && s.a.y.max(s.b.y) < h - 0.9;
        let clear_of_others = internal
            .iter()
            .all(|o| segment_capsule_clearance(&s, o) > 0.9);
        let clear_of_start = distance_point_segment(start.position, &s) > 1.0;
        if clear_of_walls && clear_of_others && clear_of_start {
            internal.push(s);
        }
    }
    walls.extend(internal.into_iter().map(|s| Wall::polyline(vec![s.a, s.b])));
    let name = if seed == BASIC_SEED {
        "basic".to_string()
    } else {
        format!("basic:{seed}")
    };
    Scene::new(
        name,
        format!(
            "Thesis §4.4: 9 m × 10 m, sixteen equal external walls, five internal obstacles (seed {seed})"
        ),
        walls,
        rect(0.0, 0.0, w, h),
        start,
    )
}

/// The hidden room of §5.4: most of a 10 m × 8 m hall is visible from the start; a room in its
/// upper middle has its door in the top wall, facing a 1.5 m passage the start cannot see into.
pub fn hidden_room() -> Scene {
    let (w, h) = (10.0, 8.0);
    let mut walls = external_walls(w, h, 4);
    // The room: x 3.5..6.5, y 4.0..6.5; door 1.0 m wide in the top wall.
    walls.push(Wall::polyline(vec![
        v(4.5, 6.5),
        v(3.5, 6.5),
        v(3.5, 4.0),
        v(6.5, 4.0),
        v(6.5, 6.5),
        v(5.5, 6.5),
    ]));
    // A cabinet in the hall, to give the start something to look at.
    walls.push(Wall::polyline(vec![v(8.0, 1.5), v(8.8, 1.5)]));
    Scene::new(
        "hidden-room",
        "Thesis §5.4: a hall seen almost whole from the start, and a room whose door faces away from it",
        walls,
        rect(0.0, 0.0, w, h),
        Pose::new(5.0, 1.8, std::f64::consts::FRAC_PI_2),
    )
}

/// The complex scene of §5.5: the start is almost enclosed by obstacles (Area 1) with one exit
/// and gaps narrower than the robot; a long obstacle at the bottom hides part of two external
/// walls; an obstacle too close to the right wall to pass (Area 2); obstacles shorter than the
/// robot; and a 1.5 m corridor along the top that ends in a dead end (Area 4).
pub fn complex() -> Scene {
    let (w, h) = (12.0, 10.0);
    let mut walls = external_walls(w, h, 4);
    // Area 1 around the start (3.5, 5.0): x 1.5..5.5, y 3.0..7.0, exit 1.0 m on the right,
    // 0.3 m gaps at the left corners (seen through, never driven through).
    walls.push(Wall::polyline(vec![v(1.75, 3.0), v(5.5, 3.0), v(5.5, 4.5)]));
    walls.push(Wall::polyline(vec![v(5.5, 5.5), v(5.5, 7.0), v(1.75, 7.0)]));
    walls.push(Wall::polyline(vec![v(1.5, 3.2), v(1.5, 6.8)]));
    // The long obstacle at the bottom, hiding most of two external walls.
    walls.push(Wall::polyline(vec![v(2.0, 1.2), v(8.0, 1.2)]));
    // Area 2: one obstacle 0.4 m from the right wall (cannot be passed), one that can.
    walls.push(Wall::polyline(vec![v(11.6, 1.0), v(11.6, 4.0)]));
    walls.push(Wall::polyline(vec![v(8.2, 2.6), v(9.6, 2.6)]));
    // Obstacles shorter than the robot's diameter.
    walls.push(Wall::polyline(vec![v(8.0, 6.0), v(8.3, 6.0)]));
    walls.push(Wall::polyline(vec![v(9.8, 5.0), v(9.8, 5.3)]));
    walls.push(Wall::polyline(vec![v(7.0, 4.2), v(7.25, 4.4)]));
    // The corridor: entered from the left (x 0..1.5), dead end at the right wall.
    walls.push(Wall::polyline(vec![v(1.5, 8.5), v(12.0, 8.5)]));
    Scene::new(
        "complex",
        "Thesis §5.5: start almost enclosed, a long dead-end corridor, narrow gaps, obstacles shorter than the robot",
        walls,
        rect(0.0, 0.0, w, h),
        Pose::new(3.5, 5.0, 0.0),
    )
}

/// The maze of §3.5.4 (Fig 3.16): a serpentine of 2.5 m corridors from the bottom-left start,
/// with stubs that make openings and an inaccessible box.
pub fn maze() -> Scene {
    let (w, h) = (10.0, 10.0);
    let walls = vec![
        Wall::polygon(rect(0.0, 0.0, w, h)),
        Wall::polyline(vec![v(2.5, 0.0), v(2.5, 7.5)]),
        Wall::polyline(vec![v(5.0, 10.0), v(5.0, 2.5), v(6.2, 2.5)]),
        Wall::polyline(vec![v(7.5, 0.0), v(7.5, 7.5), v(8.7, 7.5)]),
        Wall::polyline(vec![v(0.0, 5.0), v(1.2, 5.0)]),
        Wall::polygon(rect(8.3, 3.0, 9.2, 4.0)),
    ];
    Scene::new(
        "maze",
        "Thesis §3.5.4, Fig 3.16: openings and corners for the corner strategy, start bottom left",
        walls,
        rect(0.0, 0.0, w, h),
        Pose::new(1.25, 1.0, std::f64::consts::FRAC_PI_2),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_validates() {
        for name in NAMES {
            let s = by_name(name).unwrap();
            s.clone().validated(name, 0.25).unwrap();
            assert!(s.region_area_m2() > 10.0);
        }
    }

    #[test]
    fn basic_has_sixteen_external_and_five_internal_walls() {
        let s = basic(BASIC_SEED);
        assert_eq!(s.walls.len(), 21);
        let lens: Vec<f64> = s.walls[..16]
            .iter()
            .map(|w| (w.points[1] - w.points[0]).length())
            .collect();
        assert!(
            lens.iter()
                .all(|l| (l - 2.25).abs() < 1e-9 || (l - 2.5).abs() < 1e-9)
        );
        let long = (s.walls[16].points[1] - s.walls[16].points[0]).length();
        assert!(long >= 5.0);
        assert_eq!(basic(7), basic(7));
        assert_ne!(basic(7).walls, basic(8).walls);
    }
}
