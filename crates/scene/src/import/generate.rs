//! Seeded procedural office floor plans, for scale tests.
//!
//! # Layout
//!
//! ```text
//!   y ↑  ┌──┬──────┬─────┬───────┐
//!        │  │ room │room │ room  │   top row of band 1
//!        │  ├─ ──┬─┴── ──┴─── ──┤   doors onto the corridor
//!        │ s      corridor        │
//!        │ p├─ ──┴─────── ──┬─ ─┤
//!        │ i│ room     │room│ rm │   bottom row of band 1
//!        │ n├──────┬───┴────┴────┤   (solid wall between bands)
//!        │ e│ …    band 0 …      │
//!        └──┴────────────────────┘ → x
//! ```
//!
//! A vertical *spine* corridor runs up the left side. To its right, *bands* are stacked: each is
//! a row of rooms, a corridor open to the spine, and another row of rooms. Every room has one
//! door (1.0–1.2 m, so ≥ 0.9 m) onto its band's corridor, at least 0.3 m from the room's
//! corners. Furniture (desks and cabinets, 0.6–1.6 m × 0.5–0.9 m, closed walls) stands at least
//! [`FURNITURE_GAP_M`] from every room wall and from other furniture.
//!
//! # Why every plan is connected for a 0.25 m robot
//!
//! The robot's centre may go wherever it is ≥ r from every wall. Inside a room that is the
//! room shrunk by r, minus each piece of furniture grown by r. Furniture is 0.8 m from the walls
//! and from each other, so the grown pieces (0.8 − 2·0.25 = 0.3 m apart) are disjoint islands
//! strictly inside the shrunk room, which stays connected. A door of ≥ 1.0 m leaves ≥ 0.5 m for
//! the centre to pass; corridors and the spine are ≥ 1.6 m wide and all open into the spine.
//! [`connectivity`] checks this on a raster, and the property tests run it over many seeds.
//!
//! The number of rooms is exact: `rooms` are laid out in `⌈√(rooms/2)⌉` columns per row; the
//! last band holds the remainder (its rows stretched to the building's width).

use crate::error::SceneError;
use crate::scene::{Scene, Wall};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vantage_geometry::{Pose, Vec2};

/// Rooms in `generated:SEED` when the count is not given.
pub const DEFAULT_ROOMS: usize = 8;

/// The most rooms a plan may have.
pub const MAX_ROOMS: usize = 5000;

/// Clear gap between furniture and room walls, and between pieces of furniture, metres.
pub const FURNITURE_GAP_M: f64 = 0.8;

/// Door width range, metres.
pub const DOOR_WIDTH_M: (f64, f64) = (1.0, 1.2);

/// Parses `SEED` or `SEED:ROOMS` (the part after `generated:`) and generates the plan;
/// `origin` names the spec in errors.
pub fn by_spec(spec: &str, origin: &str) -> Result<Scene, SceneError> {
    let (seed_text, rooms_text) = match spec.split_once(':') {
        Some((s, r)) => (s, Some(r)),
        None => (spec, None),
    };
    let seed: u64 = seed_text.parse().map_err(|_| {
        SceneError::new(
            origin,
            "seed",
            format!(
                "`{seed_text}` is not a whole number (use generated:SEED or generated:SEED:ROOMS)"
            ),
        )
    })?;
    let rooms = match rooms_text {
        Some(r) => r.parse().map_err(|_| {
            SceneError::new(origin, "rooms", format!("`{r}` is not a whole number"))
        })?,
        None => DEFAULT_ROOMS,
    };
    generate(seed, rooms).map_err(|e| SceneError {
        origin: origin.into(),
        ..e
    })
}

/// Generates an office plan with exactly `rooms` rooms from `seed` (1 ≤ rooms ≤ [`MAX_ROOMS`]).
/// The scene is not validated here; [`Scene::validated`] it for a robot radius (plans are built
/// for 0.25 m).
pub fn generate(seed: u64, rooms: usize) -> Result<Scene, SceneError> {
    let origin = format!("generated:{seed}:{rooms}");
    if rooms == 0 || rooms > MAX_ROOMS {
        return Err(SceneError::new(
            &origin,
            "rooms",
            format!("must be from 1 to {MAX_ROOMS}, got {rooms}"),
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let corridor_m = rng.random_range(1.6..2.4);
    let cols = ((rooms as f64 / 2.0).sqrt().ceil() as usize).max(1);
    let bands = rooms.div_ceil(2 * cols);
    let length_m = cols as f64 * 4.0;
    let x0 = corridor_m; // right edge of the spine
    let width_m = x0 + length_m;

    let mut walls: Vec<Wall> = Vec::new();
    let mut y = 0.0;
    let mut left = rooms;
    for band in 0..bands {
        let in_band = left.min(2 * cols);
        left -= in_band;
        let bottom_n = in_band.div_ceil(2).min(cols);
        let top_n = in_band - bottom_n;
        let bottom_depth = rng.random_range(3.5..5.0);
        let top_depth = rng.random_range(3.5..5.0);
        let corridor_y0 = y + bottom_depth;
        let corridor_y1 = corridor_y0 + corridor_m;
        // Bottom row: doors in its top wall.
        room_row(
            &mut rng,
            &mut walls,
            x0,
            width_m,
            (y, corridor_y0),
            bottom_n,
            corridor_y0,
            band > 0,
        );
        let band_top = if top_n > 0 {
            let top = corridor_y1 + top_depth;
            room_row(
                &mut rng,
                &mut walls,
                x0,
                width_m,
                (corridor_y1, top),
                top_n,
                corridor_y1,
                false,
            );
            top
        } else {
            corridor_y1
        };
        y = band_top;
    }
    let height_m = y;
    let outer = vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(width_m, 0.0),
        Vec2::new(width_m, height_m),
        Vec2::new(0.0, height_m),
    ];
    walls.insert(0, Wall::polygon(outer.clone()));
    Ok(Scene::new(
        format!("generated-{seed}-{rooms}"),
        format!(
            "generated office plan: {rooms} rooms in {bands} band(s), {width_m:.1} × {height_m:.1} m (seed {seed})"
        ),
        walls,
        outer,
        Pose::new(corridor_m / 2.0, 1.0, std::f64::consts::FRAC_PI_2),
    ))
}

/// One row of `n` rooms between `x0` and `x1`, spanning `y_range`, with doors in the wall at
/// `door_y` (the row's corridor side). `wall_below` adds the solid wall along the row's bottom
/// (shared with the band beneath).
#[allow(clippy::too_many_arguments)]
fn room_row(
    rng: &mut ChaCha8Rng,
    walls: &mut Vec<Wall>,
    x0: f64,
    x1: f64,
    y_range: (f64, f64),
    n: usize,
    door_y: f64,
    wall_below: bool,
) {
    let (ya, yb) = y_range;
    let raw: Vec<f64> = (0..n).map(|_| rng.random_range(3.0..5.0)).collect();
    let total: f64 = raw.iter().sum();
    let mut edges = vec![x0];
    for w in &raw {
        let last = edges[edges.len() - 1];
        edges.push(last + w / total * (x1 - x0));
    }
    edges[n] = x1;
    if wall_below {
        walls.push(Wall::polyline(vec![Vec2::new(x0, ya), Vec2::new(x1, ya)]));
    }
    // The wall between the row and the spine, and between rooms.
    walls.push(Wall::polyline(vec![Vec2::new(x0, ya), Vec2::new(x0, yb)]));
    for &x in &edges[1..n] {
        walls.push(Wall::polyline(vec![Vec2::new(x, ya), Vec2::new(x, yb)]));
    }
    // The corridor-side wall, broken by one door per room.
    let mut from = x0;
    for i in 0..n {
        let (a, b) = (edges[i], edges[i + 1]);
        let door = rng.random_range(DOOR_WIDTH_M.0..DOOR_WIDTH_M.1);
        let d0 = rng.random_range(a + 0.3..b - 0.3 - door);
        walls.push(Wall::polyline(vec![
            Vec2::new(from, door_y),
            Vec2::new(d0, door_y),
        ]));
        from = d0 + door;
    }
    walls.push(Wall::polyline(vec![
        Vec2::new(from, door_y),
        Vec2::new(x1, door_y),
    ]));
    // Furniture.
    for i in 0..n {
        let (a, b) = (edges[i], edges[i + 1]);
        let mut placed: Vec<(Vec2, Vec2)> = Vec::new();
        for _ in 0..3 {
            let size = Vec2::new(rng.random_range(0.6..1.6), rng.random_range(0.5..0.9));
            let lo = Vec2::new(a, ya) + Vec2::splat(FURNITURE_GAP_M);
            let hi = Vec2::new(b, yb) - Vec2::splat(FURNITURE_GAP_M) - size;
            if hi.x <= lo.x || hi.y <= lo.y {
                continue;
            }
            let p = Vec2::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
            let q = p + size;
            let clear = placed.iter().all(|(pa, pb)| {
                p.x >= pb.x + FURNITURE_GAP_M
                    || pa.x >= q.x + FURNITURE_GAP_M
                    || p.y >= pb.y + FURNITURE_GAP_M
                    || pa.y >= q.y + FURNITURE_GAP_M
            });
            if clear {
                placed.push((p, q));
                walls.push(Wall::polygon(vec![
                    p,
                    Vec2::new(q.x, p.y),
                    q,
                    Vec2::new(p.x, q.y),
                ]));
            }
        }
    }
}

/// How much of a scene a disc robot can reach from its start, on a raster.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Connectivity {
    /// Raster cells inside the region where the robot's centre fits (≥ radius from walls, not
    /// inside a closed wall that does not enclose the region).
    pub free_cells: usize,
    /// Of those, the cells 4-connected to the start's cell.
    pub reached: usize,
}

/// Rasterises the configuration space of a disc robot at `cell_m` and floods it from the start.
/// A cell is free when its centre is in the region and at least `robot_radius_m` from every
/// wall. Cost: cells × segments, for small scenes and tests.
pub fn connectivity(scene: &Scene, robot_radius_m: f64, cell_m: f64) -> Connectivity {
    let (lo, hi) = scene.bounds();
    let w = ((hi.x - lo.x) / cell_m).ceil().max(1.0) as usize;
    let h = ((hi.y - lo.y) / cell_m).ceil().max(1.0) as usize;
    let centre = |i: usize| lo + Vec2::new((i % w) as f64 + 0.5, (i / w) as f64 + 0.5) * cell_m;
    let solids: Vec<&Wall> = scene
        .walls
        .iter()
        .filter(|wall| wall.closed && !scene.region.iter().all(|p| wall.points.contains(p)))
        .collect();
    let free: Vec<bool> = (0..w * h)
        .map(|i| {
            let p = centre(i);
            scene.in_region(p)
                && scene.clearance(p) >= robot_radius_m
                && !solids
                    .iter()
                    .any(|s| vantage_geometry::polygon_contains(&s.points, p))
        })
        .collect();
    let free_cells = free.iter().filter(|&&f| f).count();
    let s = (scene.start.position - lo) / cell_m;
    let start =
        (s.y.floor().max(0.0) as usize).min(h - 1) * w + (s.x.floor().max(0.0) as usize).min(w - 1);
    let mut seen = vec![false; w * h];
    let mut stack = Vec::new();
    if free[start] {
        seen[start] = true;
        stack.push(start);
    }
    let mut reached = 0;
    while let Some(i) = stack.pop() {
        reached += 1;
        let (c, r) = (i % w, i / w);
        let mut next = |j: usize| {
            if free[j] && !seen[j] {
                seen[j] = true;
                stack.push(j);
            }
        };
        if c > 0 {
            next(i - 1);
        }
        if c + 1 < w {
            next(i + 1);
        }
        if r > 0 {
            next(i - w);
        }
        if r + 1 < h {
            next(i + w);
        }
    }
    Connectivity {
        free_cells,
        reached,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn room_count_and_determinism() {
        let a = generate(7, 9).unwrap();
        let b = generate(7, 9).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, generate(8, 9).unwrap());
        assert!(a.description.contains("9 rooms"));
    }

    #[test]
    fn bad_specs_are_rejected() {
        assert_eq!(by_spec("x", "generated:x").unwrap_err().field, "seed");
        assert_eq!(by_spec("1:y", "generated:1:y").unwrap_err().field, "rooms");
        assert_eq!(by_spec("1:0", "generated:1:0").unwrap_err().field, "rooms");
        assert!(by_spec("3", "generated:3").is_ok());
    }

    #[test]
    fn a_wall_across_the_plan_is_found_unreachable() {
        // The connectivity check can fail: a wall across the whole plan cuts off its right side.
        let s = generate(1, 2).unwrap();
        let door_walls: Vec<Wall> = s.walls.clone();
        let c = connectivity(&s, 0.25, 0.1);
        assert_eq!(c.free_cells, c.reached);
        let mut closed = door_walls;
        let (lo, hi) = s.bounds();
        // Wall off the whole right half along a vertical line through the rooms and corridor.
        let x = (lo.x + hi.x) / 2.0 + 1.0;
        closed.push(Wall::polyline(vec![Vec2::new(x, lo.y), Vec2::new(x, hi.y)]));
        let blocked = Scene::new("b", "", closed, s.region.clone(), s.start);
        let c = connectivity(&blocked, 0.25, 0.1);
        assert!(c.reached < c.free_cells);
    }
}
