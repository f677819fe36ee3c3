//! Obstacles seen: which ground-truth walls the world map represents correctly.

use crate::sensor::visibility::line_of_sight;
use serde::Serialize;
use vantage_explorer::world_map::WorldMap;
use vantage_geometry::Vec2;
use vantage_scene::Scene;

/// The result of comparing the world map with ground truth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObstacleScore {
    /// Walls whose both ends some reachable position can see.
    pub observable: usize,
    /// Observable walls represented correctly.
    pub correct: usize,
    /// `correct / observable`, percent.
    pub pct: f64,
}

/// Which wall segments are observable: both end vertices visible (within `range_m`) from one of
/// the reachable `samples`. Computed once per scene.
pub fn observable_walls(scene: &Scene, samples: &[Vec2], range_m: f64) -> Vec<bool> {
    let visible_vertex = |v: Vec2| {
        samples
            .iter()
            .any(|&s| (s - v).length() <= range_m && line_of_sight(scene, s, v))
    };
    let vertex_ok: Vec<bool> = scene
        .vertices()
        .iter()
        .map(|&v| visible_vertex(v))
        .collect();
    let vertex_index = |p: Vec2| {
        scene
            .vertices()
            .iter()
            .position(|v| (*v - p).length() < vantage_scene::SAME_VERTEX_M)
    };
    scene
        .segments()
        .iter()
        .map(|s| {
            let a = vertex_index(s.segment.a)
                .map(|i| vertex_ok[i])
                .unwrap_or(false);
            let b = vertex_index(s.segment.b)
                .map(|i| vertex_ok[i])
                .unwrap_or(false);
            a && b
        })
        .collect()
}

/// Scores the world map: a wall is correct when both its ends have a world feature within
/// `tolerance_m` (the nearest one) and those two features are joined by a construction line
/// with Co at or above the obstacle threshold.
pub fn score_obstacles(
    scene: &Scene,
    observable: &[bool],
    map: &WorldMap,
    tolerance_m: f64,
) -> ObstacleScore {
    let nearest = |p: Vec2| {
        map.features()
            .iter()
            .map(|f| (f.id, (map.anchor(f.id) - p).length()))
            .filter(|(_, d)| *d <= tolerance_m)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(id, _)| id)
    };
    let threshold = map.config().obstacle_co;
    let mut observable_count = 0;
    let mut correct = 0;
    for (s, &obs) in scene.segments().iter().zip(observable) {
        if !obs {
            continue;
        }
        observable_count += 1;
        if let (Some(a), Some(b)) = (nearest(s.segment.a), nearest(s.segment.b))
            && a != b
            && map.line_co(a, b).is_some_and(|co| co >= threshold)
        {
            correct += 1;
        }
    }
    let pct = if observable_count == 0 {
        0.0
    } else {
        100.0 * correct as f64 / observable_count as f64
    };
    ObstacleScore {
        observable: observable_count,
        correct,
        pct,
    }
}
