//! The floor lemma: the floor a view's floor boundary proves free.
//!
//! **Floor lemma.** Let a view's floor profile have rays of bearings β_1 < … < β_n, each
//! proving the floor free up to `l_i` (its range less [`FLOOR_SIGMAS`] σ;
//! [`crate::observation::FloorRay::free_range_m`]). Then no wall crosses the star polygon
//! whose wedge between β_i and β_{i+1} reaches `m_i = min(l_i, l_{i+1})` — less the range of
//! any corner the view reported inside that wedge. A wall entering a wedge's triangle must
//! cross one of its sides: not a ray (each ray is a line of sight as far as the floor is
//! seen), so through the chord, and then it ends inside the triangle at a wall end — a corner
//! in the wedge, which cuts `m_i` short of it. Only a wall end narrower than a wedge (0.94°
//! with 64 rays over 60°, 6.5 cm at 4 m) that the corner detector also missed escapes this;
//! the fan lemma of the corner sensor has the same blind spot.
//!
//! The fan lemma and the panorama lemma ([`super`]) prove the floor between corners; this one
//! proves it in front of every wall the camera sees, up to the wall's face, so the robot can
//! trust the floor of a corridor whose walls show no corner.
//!
//! Margins. A lattice point at distance ρ and bearing φ from the camera is certified when
//! the star polygon reaches `ρ + chord margin` over the bearings `φ ± w(ρ)`, and the point
//! keeps the chord margin from each of those wedges' far sides (the segment joining where its
//! two rays' floor is proven free: a wall seen at a grazing angle lies along it, and a margin
//! along the ray alone would keep a point only `margin·sin(incidence)` from it), with
//! `w = asin(lateral / ρ)`: the lateral margin (the shrink, 2σ of the pose position and
//! `2σ_θ·ρ` of the heading) keeps it off the polygon's radial sides where the wedge lengths
//! step, and the chord margin (at least a cell's diagonal, as for corner-to-corner sides,
//! plus the position doubt) keeps the cells a wall's face crosses uncertified from both of
//! its sides.
//!
//! Seen floor. The same wedges with neither margin, out to [`SEEN_SIGMAS`] σ short of the
//! walls and cut at the same corners, are the floor the rays have *seen*: what
//! `certified-or-seen` trusts with this camera ([`FreeSpace::path_is_seen`]).

use super::{Doubt, FreeSpace, non_negative};
use crate::observation::{FloorProfile, FloorRay};
use vantage_geometry::{Pose, Vec2, wrap_angle};

/// The σ of a ray's range the certificate keeps short of the wall (one ray in 740 reaches
/// past it with Gaussian errors, and a wedge needs both its rays to reach).
pub const FLOOR_SIGMAS: f64 = 3.0;

/// The σ of a ray's range the seen floor keeps short of the wall (see
/// [`FreeSpace::path_is_seen`]): one, against the certificate's [`FLOOR_SIGMAS`].
pub const SEEN_SIGMAS: f64 = 1.0;

impl FreeSpace {
    /// Certifies the floor `profile` proves free, seen from `camera` (as estimated), cut at
    /// the `corners` the same view reported (map frame), with the pose doubt of the view: 2σ
    /// of position `doubt_m`, 2σ of heading `doubt_rad`.
    pub fn add_floor_view(
        &mut self,
        camera: &Pose,
        profile: &FloorProfile,
        corners: &[Vec2],
        doubt_m: f64,
        doubt_rad: f64,
    ) {
        let rays = profile.rays();
        if rays.len() < 2 || !(camera.position.is_finite() && camera.heading_rad.is_finite()) {
            return;
        }
        let bearings: Vec<f64> = rays.iter().map(|r| r.bearing_in_camera_rad).collect();
        let lengths: Vec<f64> = rays
            .iter()
            .map(|r| r.free_range_m(FLOOR_SIGMAS, 0.0))
            .collect();
        // Each wedge ends at the nearest corner the view reported in it.
        let mut cuts = vec![f64::INFINITY; rays.len() - 1];
        for &q in corners {
            let d = q - camera.position;
            let b = wrap_angle(d.y.atan2(d.x) - camera.heading_rad);
            if let Some(k) = wedge_of(&bearings, b) {
                cuts[k] = cuts[k].min(d.length());
            }
        }
        let wedges: Vec<f64> = lengths
            .windows(2)
            .zip(&cuts)
            .map(|(w, &cut)| w[0].min(w[1]).min(cut))
            .collect();
        self.mark_floor_seen(camera, &bearings, rays, &cuts, doubt_m);
        let doubt = Doubt {
            margin_m: non_negative(doubt_m),
            per_m: non_negative(doubt_rad),
        };
        let per_m = self.per_m(doubt);
        let lateral_m = self.shrink_m + doubt.margin_m;
        let diagonal_m = self.grid.cell_m * std::f64::consts::SQRT_2;
        let chord_m = self.shrink_m + doubt.margin_m + self.corner_side_margin_m.max(diagonal_m);
        let reach = wedges.iter().copied().fold(0.0, f64::max);
        if reach <= chord_m {
            return;
        }
        let (o, heading) = (camera.position, camera.heading_rad);
        // Each wedge's far side: the segment between where its two rays' floor is proven
        // free. A wall seen at a grazing angle lies along it, much nearer to a point beside it
        // than the point's range difference says.
        let ends: Vec<Vec2> = bearings
            .iter()
            .zip(&lengths)
            .map(|(&b, &l)| o + Vec2::from_angle(heading + b) * l)
            .collect();
        let chords: Vec<vantage_geometry::Segment> = ends
            .windows(2)
            .map(|e| vantage_geometry::Segment::new(e[0], e[1]))
            .collect();
        let (first, last) = (bearings[0], bearings[bearings.len() - 1]);
        self.for_cells_in_box(o - Vec2::splat(reach), o + Vec2::splat(reach), |c| {
            let d = c - o;
            let rho = d.length();
            if rho < 1e-9 || rho + chord_m > reach {
                return false;
            }
            let lateral = lateral_m + per_m * rho;
            if lateral >= rho {
                return false;
            }
            let w = (lateral / rho).asin();
            let phi = wrap_angle(d.y.atan2(d.x) - heading);
            let (lo, hi) = (phi - w, phi + w);
            if lo < first || hi > last {
                return false;
            }
            let (Some(k0), Some(k1)) = (wedge_of(&bearings, lo), wedge_of(&bearings, hi)) else {
                return false;
            };
            (k0..=k1).all(|k| {
                rho + chord_m <= wedges[k]
                    && vantage_geometry::distance_point_segment(c, &chords[k]) >= chord_m
            })
        });
    }

    /// Marks the floor the rays saw (see [`FreeSpace::path_is_seen`]): each wedge's triangle
    /// out to the shorter of its two rays' ranges less [`SEEN_SIGMAS`] σ and the pose doubt
    /// `doubt_m`, and no farther than the nearest corner reported in it (`corner_cut`, per
    /// wedge; the lemma's argument, so a wall ending inside the wedge is not seen through).
    /// No margin is kept from the far side or the radial sides: what is seen is floor the
    /// camera saw, not floor it proved.
    fn mark_floor_seen(
        &mut self,
        camera: &Pose,
        bearings: &[f64],
        rays: &[FloorRay],
        corner_cut: &[f64],
        doubt_m: f64,
    ) {
        let seen: Vec<f64> = rays
            .iter()
            .map(|r| r.free_range_m(SEEN_SIGMAS, non_negative(doubt_m)))
            .collect();
        let wedges: Vec<f64> = seen
            .windows(2)
            .zip(corner_cut)
            .map(|(w, &cut)| w[0].min(w[1]).min(cut))
            .collect();
        let reach = wedges.iter().copied().fold(0.0, f64::max);
        if reach <= 0.0 {
            return;
        }
        let (o, heading) = (camera.position, camera.heading_rad);
        self.mark_seen_in_box(o - Vec2::splat(reach), o + Vec2::splat(reach), |c| {
            let d = c - o;
            let rho = d.length();
            if rho > reach {
                return false;
            }
            let phi = wrap_angle(d.y.atan2(d.x) - heading);
            let Some(k) = wedge_of(bearings, phi) else {
                return false;
            };
            // Inside the triangle (camera, both rays at the wedge's length): the projection
            // on the wedge's bisector is at most the length times the half angle's cosine.
            let half = 0.5 * (bearings[k + 1] - bearings[k]);
            let mid = bearings[k] + half;
            rho * (phi - mid).cos() <= wedges[k] * half.cos()
        });
    }
}

/// The wedge (between rays k and k+1) holding bearing `b`, if inside the profile's span.
fn wedge_of(bearings: &[f64], b: f64) -> Option<usize> {
    let n = bearings.len();
    if n < 2 || !(bearings[0] <= b && b <= bearings[n - 1]) {
        return None;
    }
    let k = bearings.partition_point(|&x| x <= b);
    Some(k.saturating_sub(1).min(n - 2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observation::{FloorRay, FloorReach};
    use crate::region::Region;

    fn space() -> FreeSpace {
        let region = Region::new(vec![
            Vec2::new(-1.0, -5.0),
            Vec2::new(9.0, -5.0),
            Vec2::new(9.0, 5.0),
            Vec2::new(-1.0, 5.0),
        ]);
        FreeSpace::new(&region, 0.05, 0.0)
    }

    /// A wall across the view at x = 4 seen from the origin looking along +x.
    fn wall_at_4() -> FloorProfile {
        let n = 64;
        let half = 30f64.to_radians();
        FloorProfile::new(
            (0..n)
                .map(|k| {
                    let b = -half + 2.0 * half * (k as f64 + 0.5) / n as f64;
                    FloorRay {
                        bearing_in_camera_rad: b,
                        reach: FloorReach::Wall {
                            range_m: 4.0 / b.cos(),
                            sigma_m: 0.02,
                        },
                    }
                })
                .collect(),
        )
        .unwrap()
    }

    #[test]
    fn the_floor_in_front_of_a_wall_is_free_and_the_wall_is_not() {
        let mut free = space();
        free.add_floor_view(&Pose::new(0.0, 0.0, 0.0), &wall_at_4(), &[], 0.0, 0.0);
        assert!(free.is_free(Vec2::new(2.0, 0.0)));
        assert!(free.is_free(Vec2::new(3.7, 0.5)));
        assert!(!free.is_free(Vec2::new(3.99, 0.0)));
        assert!(!free.is_free(Vec2::new(4.2, 0.0)));
        // Outside the field of view.
        assert!(!free.is_free(Vec2::new(1.0, 1.5)));
        assert!(free.path_is_free(Vec2::new(1.0, 0.0), Vec2::new(3.2, 0.0), 0.25));
    }

    #[test]
    fn a_corner_in_a_wedge_and_the_pose_doubt_cut_the_certificate() {
        let mut free = space();
        let corner = Vec2::new(2.0, 0.0);
        free.add_floor_view(&Pose::new(0.0, 0.0, 0.0), &wall_at_4(), &[corner], 0.0, 0.0);
        assert!(!free.is_free(Vec2::new(2.5, 0.0)));
        assert!(free.is_free(Vec2::new(2.5, 1.0)));
        let mut doubted = space();
        doubted.add_floor_view(&Pose::new(0.0, 0.0, 0.0), &wall_at_4(), &[], 0.3, 0.0);
        assert!(!doubted.is_free(Vec2::new(3.6, 0.0)));
        assert!(doubted.is_free(Vec2::new(3.3, 0.0)));
    }

    #[test]
    fn a_wall_nearer_than_the_image_shows_certifies_nothing() {
        let rays = (0..8)
            .map(|k| FloorRay {
                bearing_in_camera_rad: -0.4 + 0.1 * k as f64,
                reach: FloorReach::Near { range_m: 0.9 },
            })
            .collect();
        let mut free = space();
        free.add_floor_view(
            &Pose::new(0.0, 0.0, 0.0),
            &FloorProfile::new(rays).unwrap(),
            &[],
            0.0,
            0.0,
        );
        assert_eq!(free.cells().count(), 0);
        assert!(!free.is_seen(Vec2::new(0.5, 0.0)));
        assert!(!free.path_is_seen(Vec2::ZERO, Vec2::new(0.6, 0.0), 0.25));
    }

    #[test]
    fn floor_is_seen_up_to_the_wall_and_not_behind_it() {
        let mut free = space();
        assert!(!free.is_seen(Vec2::new(2.0, 0.0)));
        free.add_floor_view(&Pose::new(0.0, 0.0, 0.0), &wall_at_4(), &[], 0.0, 0.0);
        // Past the certificate's 3σ and chord margins but short of the wall less 1σ.
        assert!(!free.is_free(Vec2::new(3.93, 0.0)));
        assert!(free.is_seen(Vec2::new(3.93, 0.0)));
        assert!(!free.is_seen(Vec2::new(4.01, 0.0)));
        assert!(!free.is_seen(Vec2::new(5.0, 0.0)));
        assert!(
            !free.is_seen(Vec2::new(1.0, 1.5)),
            "outside the field of view"
        );
        assert!(free.path_is_seen(Vec2::new(1.0, 0.0), Vec2::new(3.6, 0.0), 0.25));
        assert!(!free.path_is_seen(Vec2::new(1.0, 0.0), Vec2::new(3.8, 0.0), 0.25));
        // A corner reported in a wedge ends what that wedge saw.
        let mut cut = space();
        let corner = Vec2::new(2.0, 0.0);
        cut.add_floor_view(&Pose::new(0.0, 0.0, 0.0), &wall_at_4(), &[corner], 0.0, 0.0);
        assert!(!cut.is_seen(Vec2::new(2.5, 0.0)));
        assert!(cut.is_seen(Vec2::new(2.5, 1.0)));
    }
}
