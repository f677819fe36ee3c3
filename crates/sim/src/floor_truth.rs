//! The floor boundary's ground truth: what each ray of a floor profile should have said, from
//! the scene's walls, and the score of a detected profile against it.
//!
//! The true range of a ray is the plan-view distance from the camera to the nearest wall
//! along the ray through its column's centre, as the renderer casts it
//! ([`crate::render::wall_distance_m`]). The ground plane (eq F.1) turns it into the row the
//! boundary should lie at, `v = f·h / (r·cos β)`, and that row into the class the ray should
//! have: a wall nearer than the bottom row shows ([`TrueReach::Near`]), a wall within the
//! plane's maximum range ([`TrueReach::Wall`]), or open floor ([`TrueReach::Open`]). A ray
//! whose true row lies within one row of a class border may honestly fall either way (the
//! boundary is quantised to a row); it is [`TrueReach::Border`] and not scored for its class.
//! A ray whose pixel straddles a wall end (the rows the walls seen through the pixel's left
//! and right edges would give differ from its centre's by more than a row) sees both walls,
//! blended across the pixel; either range is right and it is [`TrueReach::WallEnd`], counted
//! but not scored.
//!
//! Nothing here feeds the explorer; the detector sees pixels only.

use crate::render::wall_distance_m;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vantage_explorer::observation::{FloorReach, GroundPlane};
use vantage_explorer::vision::CameraIntrinsics;
use vantage_explorer::vision::camera::ray_direction_in_world;
use vantage_explorer::vision::floor_boundary::ColumnBoundary;
use vantage_geometry::{Pose, Vec2};
use vantage_scene::Scene;

/// The class a ray should have (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrueReach {
    /// A wall nearer than the nearest floor the image shows.
    Near,
    /// A wall within the ground plane's maximum range.
    Wall,
    /// No wall within the maximum range.
    Open,
    /// Within one row of a class border: either class is right.
    Border,
    /// The pixel straddles a wall end: either wall's range is right.
    WallEnd,
}

/// The truth of one ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayTruth {
    /// Distance to the nearest wall along the ray, metres (`∞`: none).
    pub range_m: f64,
    /// The class the ray should have.
    pub class: TrueReach,
}

/// The truth of the ray through `column` of a camera at `camera_in_world`.
pub fn ray_truth(
    scene: &Scene,
    intrinsics: &CameraIntrinsics,
    plane: &GroundPlane,
    camera_in_world: &Pose,
    column: usize,
) -> RayTruth {
    let range_at = |x: f64| {
        let dir = ray_direction_in_world(intrinsics, camera_in_world, x);
        wall_distance_m(scene, camera_in_world.position, dir).unwrap_or(f64::INFINITY)
    };
    let row_at = |x: f64| plane.row_of_range(range_at(x), intrinsics.bearing_of_pixel(x));
    let centre = column as f64;
    let range_m = range_at(centre);
    let bearing = intrinsics.bearing_of_pixel(centre);
    let v = plane.row_of_range(range_m, bearing);
    let spread = [centre - 0.5, centre + 0.5]
        .map(|x| (row_at(x) - v).abs())
        .into_iter()
        .fold(0.0, f64::max);
    let (bottom, far) = (
        plane.rows_below_horizon,
        plane.row_of_range(plane.max_range_m, bearing),
    );
    let class = if spread > 1.0 {
        TrueReach::WallEnd
    } else if v >= bottom + 1.0 {
        TrueReach::Near
    } else if v <= far - 1.0 {
        TrueReach::Open
    } else if v > far + 1.0 && v < bottom - 1.0 {
        TrueReach::Wall
    } else {
        TrueReach::Border
    };
    RayTruth { range_m, class }
}

/// How a detected profile compares with the truth.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BoundaryScore {
    /// `|r̂ − r| / r` of every ray detected as a wall whose true wall is a
    /// [`TrueReach::Wall`] within the range asked for.
    pub relative_errors: Vec<f64>,
    /// Rays with a definite true class ([`TrueReach::Near`], `Wall` or `Open`).
    pub classified: usize,
    /// Of those, the rays whose detected class differs, by true class: near, wall, open.
    pub misclassified: [usize; 3],
    /// Rays with a definite true class, by true class: near, wall, open.
    pub by_class: [usize; 3],
    /// Rays whose pixel straddles a wall end ([`TrueReach::WallEnd`]), not scored.
    pub wall_ends: usize,
}

impl BoundaryScore {
    /// Adds `other`'s rays.
    pub fn merge(&mut self, other: BoundaryScore) {
        self.relative_errors.extend(other.relative_errors);
        self.classified += other.classified;
        self.wall_ends += other.wall_ends;
        for k in 0..3 {
            self.misclassified[k] += other.misclassified[k];
            self.by_class[k] += other.by_class[k];
        }
    }
}

/// Scores `boundaries`, detected in a frame taken from `camera_in_world`, against the scene;
/// range errors are kept for true walls within `within_m`.
pub fn score_boundaries(
    scene: &Scene,
    intrinsics: &CameraIntrinsics,
    plane: &GroundPlane,
    camera_in_world: &Pose,
    boundaries: &[ColumnBoundary],
    within_m: f64,
) -> BoundaryScore {
    let mut score = BoundaryScore::default();
    for b in boundaries {
        let truth = ray_truth(scene, intrinsics, plane, camera_in_world, b.column);
        let k = match truth.class {
            TrueReach::Near => 0,
            TrueReach::Wall => 1,
            TrueReach::Open => 2,
            TrueReach::Border => continue,
            TrueReach::WallEnd => {
                score.wall_ends += 1;
                continue;
            }
        };
        score.classified += 1;
        score.by_class[k] += 1;
        let detected = match b.ray.reach {
            FloorReach::Near { .. } => 0,
            FloorReach::Wall { range_m, .. } => {
                if k == 1 && truth.range_m <= within_m {
                    score
                        .relative_errors
                        .push((range_m - truth.range_m).abs() / truth.range_m);
                }
                1
            }
            FloorReach::Open { .. } => 2,
        };
        score.misclassified[k] += usize::from(detected != k);
    }
    score
}

/// `n` camera poses in the scene's region at least `clearance_m` from every wall, headings
/// uniform, drawn with `seed`. Gives up (returning fewer) after `1000·n` draws.
pub fn free_poses(scene: &Scene, n: usize, clearance_m: f64, seed: u64) -> Vec<Pose> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = scene.bounds();
    let mut out = Vec::with_capacity(n);
    for _ in 0..n.saturating_mul(1000) {
        if out.len() == n {
            break;
        }
        let p = Vec2::new(rng.random_range(lo.x..=hi.x), rng.random_range(lo.y..=hi.y));
        let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        if scene.in_region(p) && scene.clearance(p) >= clearance_m {
            out.push(Pose::new(p.x, p.y, heading));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_scene::Wall;

    #[test]
    fn a_wall_ahead_has_the_class_its_distance_gives() {
        let square = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(10.0, 0.0),
            Vec2::new(10.0, 10.0),
            Vec2::new(0.0, 10.0),
        ];
        let scene = Scene::new(
            "square",
            "",
            vec![Wall::polygon(square.clone())],
            square,
            Pose::new(5.0, 5.0, 0.0),
        );
        let (k, g) = (CameraIntrinsics::default(), GroundPlane::default());
        let at = |x: f64, heading: f64| ray_truth(&scene, &k, &g, &Pose::new(x, 5.0, heading), 160);
        let near = at(9.5, 0.0);
        assert_eq!(near.class, TrueReach::Near);
        // Column 160 is half a pixel right of the axis: the range is 0.5 m / cos(0.1°).
        assert!((near.range_m - 0.5).abs() < 1e-4);
        assert_eq!(at(5.0, 0.0).class, TrueReach::Wall);
        assert_eq!(at(9.5, std::f64::consts::PI).class, TrueReach::Open);
        let poses = free_poses(&scene, 5, 0.25, 1);
        assert_eq!(poses.len(), 5);
        assert!(poses.iter().all(|p| scene.clearance(p.position) >= 0.25));
    }
}
