//! The planner's questions to the world map (thesis §4.2.1): the construction lines and which
//! of them are obstacles (Co ≥ 0.7), whether a straight path of the robot is feasible, and
//! whether a point is visible from a position.

use super::{ConstructionLine, FeatureId, WorldMap, edge_key};
use vantage_geometry::{
    Segment, Vec2, distance_point_segment, segment_capsule_clearance, segments_intersect_properly,
};

impl WorldMap {
    /// Every construction line (mesh edge) with its Co, in a deterministic order.
    pub fn lines(&self) -> impl Iterator<Item = ConstructionLine> + '_ {
        self.lines.iter().map(|(&(a, b), &co)| ConstructionLine {
            a,
            b,
            segment: self.pair_segment((a, b)),
            co,
        })
    }

    /// The construction lines that are obstacles (Co ≥ the obstacle threshold).
    pub fn obstacles(&self) -> impl Iterator<Item = ConstructionLine> + '_ {
        let t = self.config.obstacle_co;
        self.lines().filter(move |l| l.co >= t)
    }

    /// Co of the mesh edge `a–b`, if it is one.
    pub fn line_co(&self, a: FeatureId, b: FeatureId) -> Option<f64> {
        self.lines.get(&edge_key(a, b)).copied()
    }

    /// §4.2.1 plus the pair check: a straight move of a disc is safe when it passes no obstacle
    /// line, keeps clear of every never-crossed feature pair (see [`super::pairs`]) and of
    /// every wall face by 2σ more (see [`super::floor`]).
    pub fn path_is_safe(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        self.path_is_feasible(from, to, radius_m)
            && self.pairs.path_is_clear(from, to, radius_m)
            && self.floor.path_is_clear(from, to, radius_m)
    }

    /// Everything [`Self::disc_is_safe`] and [`Self::path_is_safe`] keep a disc clear of, each
    /// with the clearance it adds to the disc's radius: the obstacle lines and never-crossed
    /// pairs (0), the wall faces (2σ). A disc farther than its radius plus that from all of
    /// them is safe; one whose neighbourhood holds the same items as before is as safe as it
    /// was.
    pub fn safety_geometry(&self) -> impl Iterator<Item = (Segment, f64)> + '_ {
        self.obstacles()
            .map(|l| (l.segment, 0.0))
            .chain(self.pairs.segments().map(|s| (s, 0.0)))
            .chain(
                self.floor
                    .faces
                    .iter()
                    .map(|f| (f.segment, 2.0 * f.sigma_m)),
            )
    }

    /// [`Self::path_is_safe`] for a disc standing at `p`: every obstacle line, never-crossed
    /// pair and wall face keeps its clearance, including those a move from `p` would leave
    /// behind.
    pub fn disc_is_safe(&self, p: Vec2, radius_m: f64) -> bool {
        self.path_is_feasible(p, p, radius_m)
            && self.pairs.disc_is_clear(p, radius_m)
            && self.floor.disc_is_clear(p, radius_m)
    }

    /// The share of `line`'s length along which the floor boundary has seen wall faces (see
    /// [`super::floor`]): 0 where it has seen none, near 1 along a wall it has seen whole.
    pub fn wall_face_cover(&self, line: &Segment) -> f64 {
        self.floor.face_cover(line)
    }

    /// The wall faces seen on the floor boundary (see [`super::floor`]).
    pub fn wall_faces(&self) -> &[super::WallFace] {
        &self.floor.faces
    }

    /// True when the segment from `from` to `point` crosses no obstacle line (Co ≥ threshold),
    /// ignoring lines that end at feature `target` (the feature being looked at).
    pub fn is_visible(&self, from: Vec2, point: Vec2, target: Option<FeatureId>) -> bool {
        let sight = Segment::new(from, point);
        self.obstacles_around(sight, 0.0).all(|l| {
            Some(l.a) == target
                || Some(l.b) == target
                || !segments_intersect_properly(&sight, &l.segment, self.config.crossing_margin_m)
        })
    }

    /// §4.2.1: a straight move of a disc of `radius_m` from `from` to `to` is feasible when it
    /// passes no obstacle line (Co ≥ threshold) closer than the radius.
    pub fn path_is_feasible(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        let path = Segment::new(from, to);
        self.obstacles_around(path, radius_m)
            .all(|l| segment_capsule_clearance(&path, &l.segment) >= radius_m)
    }

    /// The obstacle lines within `radius_m` of `point`, in the order of [`Self::obstacles`].
    pub fn obstacles_near(
        &self,
        point: Vec2,
        radius_m: f64,
    ) -> impl Iterator<Item = ConstructionLine> + '_ {
        self.obstacles_around(Segment::new(point, point), radius_m)
            .filter(move |l| distance_point_segment(point, &l.segment) <= radius_m)
    }

    /// The obstacle lines closer than `radius_m` to the straight path from `from` to `to`, in
    /// the order of [`Self::obstacles`].
    pub fn obstacles_near_path(
        &self,
        from: Vec2,
        to: Vec2,
        radius_m: f64,
    ) -> impl Iterator<Item = ConstructionLine> + '_ {
        let path = Segment::new(from, to);
        self.obstacles_around(path, radius_m)
            .filter(move |l| segment_capsule_clearance(&path, &l.segment) < radius_m)
    }

    /// The construction lines (any Co) that `segment` crosses at least `margin_m` inside the
    /// ends of both, in the order of [`Self::lines`].
    pub fn lines_crossing(
        &self,
        segment: Segment,
        margin_m: f64,
    ) -> impl Iterator<Item = ConstructionLine> + '_ {
        self.index()
            .lines
            .near(&segment, 0.0)
            .into_iter()
            .map(|k| self.line(k))
            .filter(move |l| segments_intersect_properly(&segment, &l.segment, margin_m))
    }

    /// The features whose anchors lie closer than `radius_m` to the straight path from `from`
    /// to `to`, by id.
    pub fn features_near_path(
        &self,
        from: Vec2,
        to: Vec2,
        radius_m: f64,
    ) -> impl Iterator<Item = FeatureId> + '_ {
        let path = Segment::new(from, to);
        self.index()
            .anchors
            .near(&path, radius_m)
            .into_iter()
            .filter(move |&id| distance_point_segment(self.anchors[id as usize], &path) < radius_m)
    }

    /// The construction line of the mesh edge `key`.
    fn line(&self, (a, b): (FeatureId, FeatureId)) -> ConstructionLine {
        ConstructionLine {
            a,
            b,
            segment: self.pair_segment((a, b)),
            co: self.lines.get(&(a, b)).copied().unwrap_or(0.0),
        }
    }

    /// The obstacle lines whose boxes meet the box of `segment` widened by `by` (a superset of
    /// those any exact test within `by` can find), in the order of [`Self::obstacles`].
    fn obstacles_around(
        &self,
        segment: Segment,
        by: f64,
    ) -> impl Iterator<Item = ConstructionLine> + '_ {
        self.index()
            .obstacles
            .near(&segment, by)
            .into_iter()
            .map(|k| self.line(k))
    }
}
