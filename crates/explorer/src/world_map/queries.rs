//! The planner's questions to the world map (thesis §4.2.1): the construction lines and which
//! of them are obstacles (Co ≥ 0.7), whether a straight path of the robot is feasible, and
//! whether a point is visible from a position.

use super::{ConstructionLine, FeatureId, WorldMap, edge_key};
use vantage_geometry::{Segment, Vec2, segment_capsule_clearance, segments_intersect_properly};

impl WorldMap {
    /// Every construction line (mesh edge) with its Co, in a deterministic order.
    pub fn lines(&self) -> impl Iterator<Item = ConstructionLine> + '_ {
        self.lines.iter().map(|(&(a, b), &co)| ConstructionLine {
            a,
            b,
            segment: Segment::new(self.anchors[a as usize], self.anchors[b as usize]),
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
    /// line and keeps clear of every never-crossed feature pair (see [`pairs`]).
    pub fn path_is_safe(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        self.path_is_feasible(from, to, radius_m) && self.pairs.path_is_clear(from, to, radius_m)
    }

    /// True when the segment from `from` to `point` crosses no obstacle line (Co ≥ threshold),
    /// ignoring lines that end at feature `target` (the feature being looked at).
    pub fn is_visible(&self, from: Vec2, point: Vec2, target: Option<FeatureId>) -> bool {
        let sight = Segment::new(from, point);
        self.obstacles().all(|l| {
            Some(l.a) == target
                || Some(l.b) == target
                || !segments_intersect_properly(&sight, &l.segment, self.config.crossing_margin_m)
        })
    }

    /// §4.2.1: a straight move of a disc of `radius_m` from `from` to `to` is feasible when it
    /// passes no obstacle line (Co ≥ threshold) closer than the radius.
    pub fn path_is_feasible(&self, from: Vec2, to: Vec2, radius_m: f64) -> bool {
        let path = Segment::new(from, to);
        self.obstacles()
            .all(|l| segment_capsule_clearance(&path, &l.segment) >= radius_m)
    }
}
