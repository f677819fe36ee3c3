//! Wall faces the floor has been seen through.
//!
//! A face is fitted to one view's wall points ([`super::wall_faces`]); far from the camera a
//! few points of σ 6–7 cm cannot tell one wall from a wall and the jamb of a door in front of
//! it, and the fit can run on past the wall's end into the doorway. An earlier free ray
//! ([`super::floor`]) that saw the floor through that part proves no wall stands there: a wall
//! taller than the camera across the ray would have hidden the floor beyond it. So a new face
//! keeps only the pieces no free ray passes through.
//!
//! A ray passes through a face when it crosses the face's whole band of ±2σ: it starts before
//! the band and ends after it, `2σ / sin θ` along the ray either side of the face's line, θ
//! being the angle between them. It then removes from the face the stretch within
//! `(m + 2σ·|cos θ|) / sin θ` of the crossing, `m` being the ray's own sideways margin (the
//! pose doubt, [`super::sight_margin_m`]): where within its band the wall would meet the ray
//! moves along the face by `2σ·cot θ`. Rays with sin θ below [`MIN_SIN`] are not used:
//! along a wall, a ray's end decides, not its crossing.

use super::wall_faces::WallFace;
use vantage_geometry::Segment;

/// Rays at less than asin(0.2) ≈ 11.5° to a face do not cut it.
pub const MIN_SIN: f64 = 0.2;

/// Pieces of a face shorter than this are dropped, metres.
pub const MIN_PIECE_M: f64 = 0.01;

/// The pieces of `face` that none of the free `rays` (each with its sideways margin) passes
/// through, in order along the face; the whole face when none does.
pub fn pieces_not_seen_through(
    face: &WallFace,
    rays: impl IntoIterator<Item = (Segment, f64)>,
) -> Vec<WallFace> {
    let length = face.segment.length();
    if length.is_nan() || length <= MIN_PIECE_M {
        return vec![*face];
    }
    let dir = face.segment.delta() / length;
    let band = 2.0 * face.sigma_m.max(0.0);
    let mut cuts: Vec<(f64, f64)> = rays
        .into_iter()
        .filter_map(|(ray, margin_m)| {
            let ray_len = ray.length();
            if ray_len.is_nan() || ray_len <= 0.0 {
                return None;
            }
            let rd = ray.delta() / ray_len;
            let sin = rd.perp_dot(dir);
            if sin.is_nan() || sin.abs() < MIN_SIN {
                return None;
            }
            // ray.a + t·rd = face.a + s·dir
            let w = face.segment.a - ray.a;
            let t = w.perp_dot(dir) / sin;
            let s = w.perp_dot(rd) / sin;
            let (sin, cos) = (sin.abs(), rd.dot(dir).abs());
            let through = band / sin;
            let half = (margin_m.max(0.0) + band * cos) / sin;
            (t >= through && t + through <= ray_len && s + half > 0.0 && s - half < length)
                .then_some((s - half, s + half))
        })
        .collect();
    if cuts.is_empty() {
        return vec![*face];
    }
    cuts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut pieces = Vec::new();
    let mut from = 0.0_f64;
    for (lo, hi) in cuts.into_iter().chain(std::iter::once((length, length))) {
        if lo - from >= MIN_PIECE_M {
            let at = |s: f64| face.segment.a + dir * s;
            pieces.push(WallFace {
                segment: Segment::new(at(from), at(lo.min(length))),
                sigma_m: face.sigma_m,
            });
        }
        from = from.max(hi);
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_geometry::Vec2;

    fn face() -> WallFace {
        WallFace {
            segment: Segment::new(Vec2::new(0.0, 2.0), Vec2::new(2.0, 2.0)),
            sigma_m: 0.05,
        }
    }

    #[test]
    fn a_ray_through_the_end_of_a_face_cuts_it_back() {
        // Looking up 5 mm inside the face's end: the floor is seen to y = 3, past its band.
        let ray = Segment::new(Vec2::new(1.995, 0.0), Vec2::new(1.995, 3.0));
        let pieces = pieces_not_seen_through(&face(), [(ray, 0.02)]);
        assert_eq!(pieces.len(), 1, "{pieces:?}");
        let p = pieces[0].segment;
        assert!((p.a.x - 0.0).abs() < 1e-9);
        assert!((p.b.x - 1.975).abs() < 1e-9, "{p:?}");
        assert!((p.b.y - 2.0).abs() < 1e-9);
    }

    #[test]
    fn a_ray_through_the_middle_leaves_two_pieces_and_oblique_rays_cut_wider() {
        let d = Vec2::new(1.0, 2.0).normalize();
        let ray = Segment::new(Vec2::new(1.0, 2.0) - d * 2.0, Vec2::new(1.0, 2.0) + d * 1.0);
        let pieces = pieces_not_seen_through(&face(), [(ray, 0.0)]);
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        let (sin, cos) = (d.y, d.x);
        let half = 0.1 * cos / sin;
        assert!((pieces[0].segment.b.x - (1.0 - half)).abs() < 1e-9);
        assert!((pieces[1].segment.a.x - (1.0 + half)).abs() < 1e-9);
    }

    #[test]
    fn rays_that_stop_in_the_band_start_in_it_or_run_along_the_face_leave_it_whole() {
        let stops = Segment::new(Vec2::new(1.0, 0.0), Vec2::new(1.0, 2.05));
        let starts = Segment::new(Vec2::new(1.0, 1.95), Vec2::new(1.0, 4.0));
        let along = Segment::new(Vec2::new(-1.0, 1.9), Vec2::new(3.0, 2.3));
        let misses = Segment::new(Vec2::new(3.0, 0.0), Vec2::new(3.0, 4.0));
        for ray in [stops, starts, along, misses] {
            assert_eq!(pieces_not_seen_through(&face(), [(ray, 0.0)]), vec![face()]);
        }
    }
}
