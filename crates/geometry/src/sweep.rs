//! The robot as a moving disc: first contact with a wall, and clearance of a straight path.
//!
//! The robot is modelled as a disc of radius ρ. Driving it in a straight line sweeps a capsule;
//! it touches a wall when the distance from its centre to the wall segment falls to ρ. These are
//! the bumper (ground truth) and the planner's path test (world map, thesis §4.2.1).

use crate::{Segment, Vec2, distance_point_segment, ray_segment_hit, segments_intersection};

/// How far (metres, along `direction`, which must be a unit vector) a disc of `radius_m` starting
/// at `start` can travel before it touches `wall`; `None` if it never does within `max_m`.
///
/// A disc that already overlaps the wall reports 0.
pub fn disc_sweep_time_of_impact(
    start: Vec2,
    direction: Vec2,
    max_m: f64,
    radius_m: f64,
    wall: &Segment,
) -> Option<f64> {
    if distance_point_segment(start, wall) <= radius_m {
        // Already touching: moving away from the wall is still allowed.
        let closest = closest_point(start, wall);
        let away = start - closest;
        return if away.dot(direction) >= 0.0 && away.length_squared() > 0.0 {
            None
        } else {
            Some(0.0)
        };
    }
    let mut best: Option<f64> = None;
    let mut keep = |t: f64| {
        if t >= 0.0 && t <= max_m && best.is_none_or(|b| t < b) {
            best = Some(t);
        }
    };
    // The two long sides of the wall's capsule.
    let n = wall.left_normal();
    if n != Vec2::ZERO {
        for side in [n, -n] {
            let offset = Segment::new(wall.a + side * radius_m, wall.b + side * radius_m);
            if let Some(t) = ray_segment_hit(start, direction, &offset) {
                keep(t);
            }
        }
    }
    // The two round caps.
    for c in [wall.a, wall.b] {
        if let Some(t) = ray_circle_hit(start, direction, c, radius_m) {
            keep(t);
        }
    }
    best
}

/// The smallest distance between the centre line `path` and `wall`, metres: a straight move of
/// a disc of radius ρ along `path` is clear of `wall` exactly when this exceeds ρ.
pub fn segment_capsule_clearance(path: &Segment, wall: &Segment) -> f64 {
    if segments_intersection(path, wall, 0.0).is_some() {
        return 0.0;
    }
    distance_point_segment(path.a, wall)
        .min(distance_point_segment(path.b, wall))
        .min(distance_point_segment(wall.a, path))
        .min(distance_point_segment(wall.b, path))
}

fn closest_point(p: Vec2, seg: &Segment) -> Vec2 {
    let d = seg.delta();
    let len2 = d.length_squared();
    if len2 == 0.0 {
        return seg.a;
    }
    seg.point_at(((p - seg.a).dot(d) / len2).clamp(0.0, 1.0))
}

fn ray_circle_hit(origin: Vec2, unit_dir: Vec2, centre: Vec2, radius: f64) -> Option<f64> {
    let m = origin - centre;
    let b = m.dot(unit_dir);
    let c = m.length_squared() - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    if t >= 0.0 { Some(t) } else { None }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn disc_stops_at_radius_from_wall() {
        let wall = Segment::new(Vec2::new(3.0, -1.0), Vec2::new(3.0, 1.0));
        let t = disc_sweep_time_of_impact(Vec2::ZERO, Vec2::X, 10.0, 0.25, &wall).unwrap();
        assert!((t - 2.75).abs() < 1e-9);
        assert!(disc_sweep_time_of_impact(Vec2::ZERO, Vec2::X, 2.0, 0.25, &wall).is_none());
        assert!(disc_sweep_time_of_impact(Vec2::ZERO, Vec2::Y, 10.0, 0.25, &wall).is_none());
    }

    #[test]
    fn disc_hits_wall_end_cap() {
        let wall = Segment::new(Vec2::new(2.0, 0.1), Vec2::new(2.0, 3.0));
        let t = disc_sweep_time_of_impact(Vec2::ZERO, Vec2::X, 10.0, 0.25, &wall).unwrap();
        let expected = 2.0 - (0.25f64 * 0.25 - 0.01).sqrt();
        assert!((t - expected).abs() < 1e-9);
    }

    proptest! {
        #[test]
        fn sweep_contact_is_at_radius(sx in -3.0f64..3.0, sy in -3.0f64..3.0, ang in -3.2f64..3.2,
                                      wx in -3.0f64..3.0, wy in -3.0f64..3.0, wl in 0.1f64..3.0, wa in -3.2f64..3.2) {
            let wall = Segment::new(Vec2::new(wx, wy), Vec2::new(wx, wy) + Vec2::from_angle(wa) * wl);
            let start = Vec2::new(sx, sy);
            prop_assume!(distance_point_segment(start, &wall) > 0.3);
            let dir = Vec2::from_angle(ang);
            if let Some(t) = disc_sweep_time_of_impact(start, dir, 20.0, 0.25, &wall) {
                let d = distance_point_segment(start + dir * t, &wall);
                prop_assert!((d - 0.25).abs() < 1e-6, "contact distance {d}");
                // Just before contact the disc is clear.
                let before = distance_point_segment(start + dir * (t * 0.999), &wall);
                prop_assert!(before >= 0.25 - 1e-9);
            } else {
                let path = Segment::new(start, start + dir * 20.0);
                prop_assert!(segment_capsule_clearance(&path, &wall) >= 0.25 - 1e-9);
            }
        }
    }
}
