//! The floor boundary in the world map: free rays as lines of sight, and wall faces.
//!
//! A view's floor profile ([`crate::observation::floor`]) says, column by column, how far the
//! floor runs before it meets a wall. That gives the map two kinds of evidence the corner
//! sensor cannot:
//!
//! - **Free rays.** The floor seen along a column proves that no wall crosses the column's
//!   ray up to where the floor ends (walls are taller than the camera, so a wall in between
//!   would hide it). A free ray is therefore a line of sight, and a construction line it
//!   crosses is violated as eq 4.1 says for one: each crossing multiplies Co by `1 − w`,
//!   where `w` ([`FLOOR_RAY_WEIGHT`]) plays the part of the seen feature's Cf. An opening
//!   with nothing behind it, which no corner's line of sight can ever test, is disproved as
//!   soon as the camera looks through it. A ray ends [`FREE_RAY_SIGMAS`] σ of its range short
//!   of the wall it met, and keeps the sight-line crossing margin of the pose doubt
//!   ([`super::sight_margin_m`]), so it does not cross the wall it stands on.
//! - **Wall faces.** Runs of adjacent columns whose floor ends on one straight piece of wall
//!   are fitted with a line: a *face*, kept with its σ ([`super::wall_faces`]). Faces are
//!   obstacles for path safety ([`WorldMap::path_is_safe`]) and for the seen-area
//!   histogram's occlusion, so a long wall whose ends are out of view still enters the map
//!   from its face (§5.5.1 meets the lack of it). A face that existing faces at least as
//!   precise already cover is not added again; a more precise one is, and the coarser faces
//!   it covers take its σ (`FloorLayer::add_face`). A new face keeps only the pieces no free
//!   ray so far has seen the floor through ([`super::seen_through`]): a few far points can
//!   fit a face that runs on past a jamb into the doorway the robot has already seen (and
//!   driven) through.
//!
//! The eq 4.1 product over a line's crossings becomes `Co = Π (1 − Cf_i) · (1 − w)^n` over its
//! N feature sight lines and n free rays.

use super::WorldMap;
use super::confidence::sight_margin_m;
use super::feature::FeatureId;
use super::index::BoxIndex;
use super::pairs::moves_away;
use super::seen_through::pieces_not_seen_through;
use super::wall_faces::{SPLIT_SIGMAS, WallFace, wall_faces};
use crate::observation::FloorProfile;
use crate::robot::PoseUncertainty;
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;
use vantage_geometry::{Pose, Segment, Vec2, distance_point_segment, segment_capsule_clearance};

/// The part of a seen feature's Cf a free ray plays in eq 4.1. One ray alone (one column of
/// one frame, which a misdetection or a range error past its σ could make) leaves a line at
/// Co = 0.75, still an obstacle; two independent rays bring it to 0.56 and open it.
pub const FLOOR_RAY_WEIGHT: f64 = 0.25;

/// A free ray stops this many σ of its range short of the wall it met: at 3σ one ray in 740
/// reaches past the wall with Gaussian errors.
pub const FREE_RAY_SIGMAS: f64 = 3.0;

/// Two faces are fits of one wall when both ends of one lie within this of the other, or
/// within [`SPLIT_SIGMAS`] σ of their difference when that is larger ([`same_wall_m`]),
/// metres: the raggedness of real walls, which a fit to a few points does not smooth away.
pub const FACE_MERGE_M: f64 = 0.05;

/// How far apart two faces of σ `a` and `b` may lie and still be fits of one wall, metres:
/// [`SPLIT_SIGMAS`] σ of the difference of two independent fits (`σ = √(a² + b²)`), the
/// distance within which a wall point counts as lying on a fitted line when a run is split
/// ([`super::wall_faces`]), and at least [`FACE_MERGE_M`]. Measured on one face's band
/// (2σ of the new face alone), a far fit of a wall already seen near, 2.2σ off it, was taken
/// for a second wall in front of the first, and its band shut a 0.75 m doorway the robot had
/// driven through (`lab_a_raw`, docs/floor.md).
pub fn same_wall_m(a: f64, b: f64) -> f64 {
    FACE_MERGE_M.max(SPLIT_SIGMAS * a.max(0.0).hypot(b.max(0.0)))
}

/// A face covered by an existing one is new all the same when its σ is below the existing
/// face's by more than this factor: a nearer view of the same wall.
pub const FACE_PRECISION_RATIO: f64 = 1.5;

/// A face lies along a line when both its ends are within this (plus the face's 2σ) of it,
/// metres: the line's ends are corners mapped to a few centimetres.
pub const FACE_ALONG_M: f64 = 0.1;

/// The floor evidence of every view so far.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub(super) struct FloorLayer {
    /// Free rays, from the camera to where the floor is proven free, with their crossing
    /// margin (metres).
    pub(super) rays: Vec<(Segment, f64)>,
    /// Wall faces.
    pub(super) faces: Vec<WallFace>,
    /// The largest σ of a face, metres.
    #[serde(default)]
    max_sigma_m: f64,
    #[serde(skip)]
    index: OnceLock<FloorIndex>,
}

#[derive(Debug, Clone, Default)]
struct FloorIndex {
    rays: BoxIndex<u32>,
    faces: BoxIndex<u32>,
}

impl FloorLayer {
    fn index(&self) -> &FloorIndex {
        self.index.get_or_init(|| FloorIndex {
            rays: BoxIndex::bulk(
                self.rays
                    .iter()
                    .enumerate()
                    .map(|(i, r)| (i as u32, r.0, 0.0)),
            ),
            faces: BoxIndex::bulk(
                self.faces
                    .iter()
                    .enumerate()
                    .map(|(i, f)| (i as u32, f.segment, 0.0)),
            ),
        })
    }

    fn index_mut(&mut self) -> &mut FloorIndex {
        self.index();
        self.index
            .get_mut()
            .unwrap_or_else(|| unreachable!("the index was just built"))
    }

    /// How many free rays cross `line` at least their margin (and `margin_m`) inside the ends
    /// of both.
    pub(super) fn rays_crossing(&self, line: &Segment, margin_m: f64) -> u32 {
        self.index()
            .rays
            .near(line, 0.0)
            .into_iter()
            .filter(|&i| {
                let (ray, m) = &self.rays[i as usize];
                vantage_geometry::segments_intersect_properly(ray, line, m.max(margin_m))
            })
            .count() as u32
    }

    /// True when a free ray crosses `line` at least its margin (and `margin_m`) inside the
    /// ends of both.
    pub(super) fn any_ray_crosses(&self, line: &Segment, margin_m: f64) -> bool {
        self.index().rays.any_near(line, 0.0, |i| {
            let (ray, m) = &self.rays[i as usize];
            vantage_geometry::segments_intersect_properly(ray, line, m.max(margin_m))
        })
    }

    /// The pieces of `face` no free ray so far has seen the floor through
    /// ([`pieces_not_seen_through`]).
    pub(super) fn unseen_pieces(&self, face: &WallFace) -> Vec<WallFace> {
        let rays = self.index().rays.near(&face.segment, 2.0 * face.sigma_m);
        pieces_not_seen_through(face, rays.into_iter().map(|i| self.rays[i as usize]))
    }

    /// Adds a free ray; returns its index.
    pub(super) fn add_ray(&mut self, ray: Segment, margin_m: f64) -> u32 {
        let i = self.rays.len() as u32;
        self.rays.push((ray, margin_m));
        self.index_mut().rays.set(i, &ray, 0.0);
        i
    }

    /// Adds a face unless existing faces at least as precise already cover it (fits of the
    /// same wall, [`same_wall_m`]); true when added. A face seen nearer than before is added
    /// over the coarser faces it covers (within their own 2σ), and they take its σ: the coarse
    /// fit lies within its own 2σ of the wall, and the precise face now marks where the wall
    /// is. Without that, a jamb first seen from across a room keeps its wide band for good,
    /// and a door that the robot fits through with a few centimetres to spare stays shut
    /// however near it looks. The coarse faces keep their place: under odometry drift two
    /// fits of one wall from far-apart poses disagree by more than their σ, and with the older
    /// moved onto the newer's line the robot hit the inner box of `hidden-room` at 5 %
    /// odometry noise (seed 3), where kept in place it does not.
    pub(super) fn add_face(&mut self, face: WallFace) -> bool {
        let reach = same_wall_m(face.sigma_m, self.max_sigma_m);
        let near = self.index().faces.near(&face.segment, reach);
        let covered = near.iter().any(|&i| {
            let old = &self.faces[i as usize];
            let tol = same_wall_m(face.sigma_m, old.sigma_m);
            old.sigma_m <= face.sigma_m * FACE_PRECISION_RATIO
                && distance_point_segment(face.segment.a, &old.segment) <= tol
                && distance_point_segment(face.segment.b, &old.segment) <= tol
        });
        if covered {
            return false;
        }
        for &i in &near {
            let old = &mut self.faces[i as usize];
            let old_tol = FACE_MERGE_M.max(2.0 * old.sigma_m);
            if old.sigma_m > face.sigma_m
                && distance_point_segment(old.segment.a, &face.segment) <= old_tol
                && distance_point_segment(old.segment.b, &face.segment) <= old_tol
            {
                old.sigma_m = face.sigma_m;
            }
        }
        let i = self.faces.len() as u32;
        self.faces.push(face);
        self.max_sigma_m = self.max_sigma_m.max(face.sigma_m);
        self.index_mut().faces.set(i, &face.segment, 0.0);
        true
    }

    /// The share of `line`'s length along which wall faces lie: faces with both ends within
    /// [`FACE_ALONG_M`] plus their 2σ of the line's carrier, projected onto the line, their
    /// union measured.
    pub(super) fn face_cover(&self, line: &Segment) -> f64 {
        let length = line.length();
        if length.is_nan() || length <= 1e-9 {
            return 0.0;
        }
        let reach = FACE_ALONG_M + 2.0 * self.max_sigma_m;
        let dir = line.delta() / length;
        let mut spans: Vec<(f64, f64)> = self
            .index()
            .faces
            .near(line, reach)
            .into_iter()
            .filter_map(|i| {
                let f = &self.faces[i as usize];
                let tol = FACE_ALONG_M + 2.0 * f.sigma_m;
                let along = |p: Vec2| ((p - line.a).dot(dir) / length).clamp(0.0, 1.0);
                let off = |p: Vec2| dir.perp_dot(p - line.a).abs();
                (off(f.segment.a) <= tol && off(f.segment.b) <= tol).then(|| {
                    let (a, b) = (along(f.segment.a), along(f.segment.b));
                    (a.min(b), a.max(b))
                })
            })
            .collect();
        spans.sort_by(|x, y| x.0.total_cmp(&y.0));
        let (mut covered, mut end) = (0.0, 0.0_f64);
        for (a, b) in spans {
            let a = a.max(end);
            if b > a {
                covered += b - a;
                end = b;
            }
        }
        covered
    }

    /// True when a disc of `radius_m` standing at `p` keeps `radius_m` plus 2σ from every
    /// face; no face is exempt (see [`super::pairs::PairWalls::disc_is_clear`]).
    pub(super) fn disc_is_clear(&self, p: Vec2, radius_m: f64) -> bool {
        let at = Segment::new(p, p);
        let reach = radius_m + 2.0 * self.max_sigma_m;
        self.index().faces.near(&at, reach).into_iter().all(|i| {
            let f = &self.faces[i as usize];
            distance_point_segment(p, &f.segment) >= radius_m + 2.0 * f.sigma_m
        })
    }

    /// True when a disc of `radius_m` moving from `from` to `to` keeps `radius_m` plus 2σ from
    /// every face, or moves away from a face it is already that close to (the rule of
    /// [`super::pairs::PairWalls::path_is_clear`], so a face seen within the band around the
    /// robot does not trap it).
    pub(super) fn path_is_clear(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        let path = Segment::new(from, to);
        let reach = radius_m + 2.0 * self.max_sigma_m;
        self.index().faces.near(&path, reach).into_iter().all(|i| {
            let f = &self.faces[i as usize];
            let r = radius_m + 2.0 * f.sigma_m;
            segment_capsule_clearance(&path, &f.segment) >= r || moves_away(&f.segment, from, to, r)
        })
    }
}

impl WorldMap {
    /// Adds a view's floor profile seen from `camera` (as estimated) with pose doubt `doubt`:
    /// its free rays violate the construction lines and feature pairs they cross, and the
    /// pieces of its wall faces no free ray has seen through join the map's. Returns how many
    /// faces were new.
    pub fn integrate_floor(
        &mut self,
        camera: &Pose,
        profile: &FloorProfile,
        doubt: &PoseUncertainty,
    ) -> usize {
        if !(camera.position.is_finite() && camera.heading_rad.is_finite()) {
            return 0;
        }
        let crossing_margin_m = self.config.crossing_margin_m;
        for (ray, margin_m) in free_rays(profile, camera, doubt) {
            let margin_m = margin_m.max(crossing_margin_m);
            self.floor.add_ray(ray, margin_m);
            for key in self.index().crossings.near(&ray, 0.0) {
                let line = self.pair_segment(key);
                if vantage_geometry::segments_intersect_properly(&ray, &line, margin_m)
                    && let Some(e) = self.crossings.get_mut(&key)
                {
                    e.floor += 1;
                    self.mark_pair(key);
                }
            }
            self.pairs.add_sight(ray.a, ray.b, FeatureId::MAX, margin_m);
        }
        let mut added = 0;
        for face in wall_faces(profile, camera, doubt) {
            for piece in self.floor.unseen_pieces(&face) {
                added += usize::from(self.floor.add_face(piece));
            }
        }
        self.redecide();
        added
    }
}

/// The free rays of `profile` seen from `camera` (map frame), with their crossing margins:
/// each from the camera to [`FREE_RAY_SIGMAS`] σ short of where the floor ends; rays of no
/// length are left out.
pub fn free_rays(
    profile: &FloorProfile,
    camera: &Pose,
    doubt: &PoseUncertainty,
) -> Vec<(Segment, f64)> {
    profile
        .rays()
        .iter()
        .filter_map(|r| {
            let len = r.free_range_m(FREE_RAY_SIGMAS, 0.0);
            (len > 1e-3).then(|| {
                let dir = Vec2::from_angle(camera.heading_rad + r.bearing_in_camera_rad);
                (
                    Segment::new(camera.position, camera.position + dir * len),
                    sight_margin_m(doubt, len),
                )
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observation::{FloorRay, FloorReach};

    fn profile(ranges: &[f64]) -> FloorProfile {
        let n = ranges.len();
        FloorProfile::new(
            ranges
                .iter()
                .enumerate()
                .map(|(i, &r)| FloorRay {
                    bearing_in_camera_rad: -0.5 + i as f64 / n as f64,
                    reach: FloorReach::Wall {
                        range_m: r,
                        sigma_m: 0.01,
                    },
                })
                .collect(),
        )
        .unwrap()
    }

    #[test]
    fn free_rays_stop_short_of_the_wall() {
        let p = profile(&[2.0]);
        let rays = free_rays(&p, &Pose::new(1.0, 0.0, 0.0), &PoseUncertainty::default());
        assert_eq!(rays.len(), 1);
        assert!((rays[0].0.length() - (2.0 - 3.0 * 0.01)).abs() < 1e-12);
    }

    #[test]
    fn a_face_keeps_only_the_pieces_no_earlier_ray_saw_through() {
        let mut layer = FloorLayer::default();
        // The floor seen through a door at x = 1.5.
        layer.add_ray(Segment::new(Vec2::new(1.5, 0.0), Vec2::new(1.5, 3.0)), 0.02);
        let face = WallFace {
            segment: Segment::new(Vec2::new(0.0, 1.0), Vec2::new(2.0, 1.0)),
            sigma_m: 0.05,
        };
        let pieces = layer.unseen_pieces(&face);
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        assert!(pieces.iter().all(|p| (p.segment.a.x - 1.5).abs() >= 0.02
            && (p.segment.b.x - 1.5).abs() >= 0.02));
    }

    #[test]
    fn a_covered_face_is_not_added_twice_and_faces_block_paths() {
        let mut layer = FloorLayer::default();
        let face = WallFace {
            segment: Segment::new(Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0)),
            sigma_m: 0.01,
        };
        assert!(layer.add_face(face));
        assert!(!layer.add_face(WallFace {
            segment: Segment::new(Vec2::new(0.2, 1.01), Vec2::new(0.8, 0.99)),
            sigma_m: 0.01,
        }));
        assert_eq!(layer.faces.len(), 1);
        let (a, b) = (Vec2::new(0.5, 0.0), Vec2::new(0.5, 2.0));
        assert!(!layer.path_is_clear(a, b, 0.2));
        assert!(layer.path_is_clear(a, Vec2::new(0.5, 0.5), 0.2));
        // Already within the band, moving away is allowed; moving closer is not.
        let near = Vec2::new(0.5, 0.85);
        assert!(layer.path_is_clear(near, Vec2::new(0.5, 0.2), 0.2));
        assert!(!layer.path_is_clear(near, Vec2::new(0.5, 0.9), 0.2));
        // Standing there, the disc is too near whichever way it would move next.
        assert!(layer.path_is_clear(near, near - Vec2::Y * 1e-6, 0.2));
        assert!(!layer.disc_is_clear(near, 0.2));
        assert!(
            layer.disc_is_clear(Vec2::new(0.5, 0.75), 0.2),
            "0.25 m ≥ 0.2 + 2σ"
        );
    }

    #[test]
    fn a_nearer_view_of_a_face_narrows_its_band() {
        let mut layer = FloorLayer::default();
        let coarse = WallFace {
            segment: Segment::new(Vec2::new(0.0, 1.03), Vec2::new(1.0, 1.03)),
            sigma_m: 0.05,
        };
        assert!(layer.add_face(coarse));
        // 0.3 + 2σ = 0.4 from the coarse face: a path 0.36 m from it is shut.
        let (a, b) = (Vec2::new(-1.0, 0.67), Vec2::new(2.0, 0.67));
        assert!(!layer.path_is_clear(a, b, 0.3));
        // As coarse again: covered, not added.
        assert!(!layer.add_face(WallFace {
            sigma_m: 0.04,
            ..coarse
        }));
        // Seen near: the wall is at 1.0 to 1 cm; it is added and the coarse face takes its σ.
        let fine = WallFace {
            segment: Segment::new(Vec2::new(-0.1, 1.0), Vec2::new(1.1, 1.0)),
            sigma_m: 0.01,
        };
        assert!(layer.add_face(fine));
        assert_eq!(layer.faces.len(), 2);
        assert!(layer.faces.iter().all(|f| (f.sigma_m - 0.01).abs() < 1e-12));
        assert!(
            layer.path_is_clear(a, b, 0.3),
            "0.33 ≥ 0.3 + 2σ of both faces"
        );
        // A fine face covering only part of the coarse one leaves the rest as it was.
        let mut partial = FloorLayer::default();
        assert!(partial.add_face(coarse));
        assert!(partial.add_face(WallFace {
            segment: Segment::new(Vec2::new(0.0, 1.0), Vec2::new(0.5, 1.0)),
            sigma_m: 0.01,
        }));
        assert!((partial.faces[0].sigma_m - 0.05).abs() < 1e-12);
    }

    #[test]
    fn a_far_fit_of_a_wall_seen_near_is_the_same_wall_and_leaves_the_doorway_open() {
        let mut layer = FloorLayer::default();
        let near = WallFace {
            segment: Segment::new(Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0)),
            sigma_m: 0.005,
        };
        assert!(layer.add_face(near));
        // Fitted from across the room: one end 2.2σ in front of the wall, the other 0.8σ.
        let far = WallFace {
            segment: Segment::new(Vec2::new(0.3, 0.89), Vec2::new(0.5, 0.96)),
            sigma_m: 0.05,
        };
        assert!(!layer.add_face(far), "within 3σ of the difference");
        assert_eq!(layer.faces.len(), 1);
        // The robot keeps its radius and 2σ of the near fit from the wall, not of the far one.
        assert!(layer.disc_is_clear(Vec2::new(0.4, 0.68), 0.3));
        // A surface 0.2 m in front of the wall, seen as precisely, is another wall.
        let jamb = WallFace {
            segment: Segment::new(Vec2::new(0.3, 0.8), Vec2::new(0.5, 0.8)),
            sigma_m: 0.02,
        };
        assert!(layer.add_face(jamb));
        assert!(!layer.disc_is_clear(Vec2::new(0.4, 0.68), 0.3));
    }

    #[test]
    fn face_cover_measures_the_union_of_faces_along_a_line() {
        let mut layer = FloorLayer::default();
        let face = |ax: f64, ay: f64, bx: f64, by: f64| WallFace {
            segment: Segment::new(Vec2::new(ax, ay), Vec2::new(bx, by)),
            sigma_m: 0.01,
        };
        let line = Segment::new(Vec2::new(0.0, 0.0), Vec2::new(4.0, 0.0));
        assert!(layer.face_cover(&line).abs() < 1e-12);
        // Two overlapping pieces along the first half, 3 cm off the line.
        layer.add_face(face(0.0, 0.03, 1.5, 0.03));
        layer.add_face(face(1.0, -0.02, 2.0, -0.02));
        assert!((layer.face_cover(&line) - 0.5).abs() < 1e-9);
        // A face across the line, or parallel but 0.5 m off it, is not along it.
        layer.add_face(face(3.0, -1.0, 3.0, 1.0));
        layer.add_face(face(2.0, 0.5, 4.0, 0.5));
        assert!((layer.face_cover(&line) - 0.5).abs() < 1e-9);
        // One running past the line's end counts up to the end only.
        layer.add_face(face(3.5, 0.0, 5.0, 0.0));
        assert!((layer.face_cover(&line) - 0.625).abs() < 1e-9);
        assert!(
            layer
                .face_cover(&Segment::new(Vec2::ZERO, Vec2::ZERO))
                .abs()
                < 1e-12
        );
    }

    #[test]
    fn rays_crossing_counts_proper_crossings_only() {
        let mut layer = FloorLayer::default();
        layer.add_ray(Segment::new(Vec2::new(0.0, 0.0), Vec2::new(0.0, 2.0)), 0.0);
        layer.add_ray(Segment::new(Vec2::new(1.0, 0.0), Vec2::new(1.0, 0.9)), 0.0);
        let line = Segment::new(Vec2::new(-1.0, 1.0), Vec2::new(2.0, 1.0));
        assert_eq!(layer.rays_crossing(&line, 0.01), 1);
    }
}
