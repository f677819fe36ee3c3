//! The directions in which a camera's rays meet a set of raster cells: what a change of those
//! cells can alter of what the camera sees.
//!
//! A ray from the camera meets a cell only when its direction lies within the angle the cell
//! subtends; cells are grouped in square blocks, and each block's angle is bounded by the
//! circle around it (`asin(radius / distance)` each side of the direction of its centre). The
//! test is therefore generous, never strict: a ray it rejects meets no cell of the set, so the
//! view memory can skip such rays and sight lines and keep what they saw.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use vantage_geometry::{Pose, Segment, Vec2, wrap_angle};

/// Slack on every angle compared, radians: far above rounding, far below a cell's angle.
const EPS_RAD: f64 = 1e-6;

/// Square blocks of cells: the centre of each block and the radius of a circle holding every
/// cell whose centre lies in it.
#[derive(Debug, Clone, Default)]
pub struct Blocks {
    blocks: Vec<(Vec2, f64)>,
    /// True when the blocks stand for every cell.
    everywhere: bool,
}

impl Blocks {
    /// Groups cells of side `cell_m`, given by their centres, in blocks of side `block_m`.
    pub fn new(centres: impl IntoIterator<Item = Vec2>, cell_m: f64, block_m: f64) -> Self {
        let mut keys: BTreeMap<(i64, i64), ()> = BTreeMap::new();
        for c in centres {
            let key = (
                (c.x / block_m).floor() as i64,
                (c.y / block_m).floor() as i64,
            );
            keys.insert(key, ());
        }
        let radius = (block_m + cell_m) * 0.5 * std::f64::consts::SQRT_2;
        let blocks = keys
            .into_keys()
            .map(|(x, y)| {
                let centre = (Vec2::new(x as f64, y as f64) + Vec2::splat(0.5)) * block_m;
                (centre, radius)
            })
            .collect();
        Self {
            blocks,
            everywhere: false,
        }
    }

    /// Blocks covering every cell: every direction from everywhere is in their shadow.
    pub fn everywhere() -> Self {
        Self {
            blocks: Vec::new(),
            everywhere: true,
        }
    }

    /// The directions from `from` in which rays no longer than `range_m` meet a block.
    pub fn seen_from(&self, from: Vec2, range_m: f64) -> Shadow {
        self.seen_by(
            &Pose {
                position: from,
                heading_rad: 0.0,
            },
            2.0 * PI,
            range_m,
        )
    }

    /// The directions within the field of view `fov_rad` of `camera` in which rays no longer
    /// than `range_m` meet a block (directions out of the field of view may be included).
    pub fn seen_by(&self, camera: &Pose, fov_rad: f64, range_m: f64) -> Shadow {
        if self.everywhere {
            return Shadow::all();
        }
        let from = camera.position;
        let mut arcs = Vec::new();
        for &(c, r) in &self.blocks {
            let d = (c - from).length();
            if d - r > range_m {
                continue;
            }
            if d <= r * (1.0 + 1e-9) + 1e-9 {
                return Shadow::all();
            }
            let w = c - from;
            let half = (r / d).asin() + EPS_RAD;
            if fov_rad < 2.0 * PI && camera.bearing_to(c).abs() > fov_rad / 2.0 + half + EPS_RAD {
                continue;
            }
            push_arc(&mut arcs, w.y.atan2(w.x), half, d - r, d + r);
        }
        Shadow::of_arcs(arcs)
    }
}

/// Pushes the arc of directions `centre ± half` (centre in [−π, π], half below π), whose
/// blocks lie between `near` and `far` metres away, as one or two intervals within [−π, π].
fn push_arc(arcs: &mut Vec<Interval>, centre: f64, half: f64, near: f64, far: f64) {
    let (lo, hi) = (centre - half, centre + half);
    if lo < -PI {
        arcs.extend([(-PI, hi, near, far), (lo + 2.0 * PI, PI, near, far)]);
    } else if hi > PI {
        arcs.extend([(lo, PI, near, far), (-PI, hi - 2.0 * PI, near, far)]);
    } else {
        arcs.push((lo, hi, near, far));
    }
}

/// Directions `lo..=hi` (radians, within [−π, π]) and the distances from the camera nearer
/// and farther than which no block lies in them.
type Interval = (f64, f64, f64, f64);

/// Directions from one camera position: disjoint intervals of [−π, π] in increasing order.
#[derive(Debug, Clone)]
pub struct Shadow {
    intervals: Vec<Interval>,
}

impl Shadow {
    fn all() -> Self {
        Self {
            intervals: vec![(-PI, PI, 0.0, f64::INFINITY)],
        }
    }

    fn of_arcs(mut arcs: Vec<Interval>) -> Self {
        arcs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut intervals: Vec<Interval> = Vec::with_capacity(arcs.len());
        for (lo, hi, near, far) in arcs {
            match intervals.last_mut() {
                Some(last) if lo <= last.1 => {
                    last.1 = last.1.max(hi);
                    last.2 = last.2.min(near);
                    last.3 = last.3.max(far);
                }
                _ => intervals.push((lo, hi, near, far)),
            }
        }
        Self { intervals }
    }

    /// True when no direction is in the shadow.
    pub fn is_empty(&self) -> bool {
        self.intervals.is_empty()
    }

    /// True when direction `angle` (radians, world frame) may meet a block.
    pub fn contains(&self, angle: f64) -> bool {
        self.overlaps(wrap_angle(angle), wrap_angle(angle))
    }

    /// When direction `angle` (radians, world frame) may meet a block: the distances between
    /// which the blocks it may meet lie.
    pub fn span(&self, angle: f64) -> Option<(f64, f64)> {
        let a = wrap_angle(angle);
        let k = self.intervals.partition_point(|iv| iv.1 < a);
        self.intervals
            .get(k)
            .filter(|iv| iv.0 <= a)
            .map(|iv| (iv.2, iv.3))
    }

    /// True when direction `angle` (radians, within [−π, π]) may meet a block nearer than
    /// `distance_m`.
    pub fn contains_before(&self, angle: f64, distance_m: f64) -> bool {
        let k = self.intervals.partition_point(|iv| iv.1 < angle);
        self.intervals
            .get(k)
            .is_some_and(|iv| iv.0 <= angle && iv.2 < distance_m)
    }

    /// True when the interval `lo..=hi` of [−π, π] meets one of the shadow's.
    fn overlaps(&self, lo: f64, hi: f64) -> bool {
        let k = self.intervals.partition_point(|iv| iv.1 < lo);
        self.intervals.get(k).is_some_and(|iv| iv.0 <= hi)
    }

    /// True when a sight line from `from` to some point of `segment` may meet a block.
    pub fn meets(&self, from: Vec2, segment: &Segment) -> bool {
        if self.intervals.is_empty() {
            return false;
        }
        let (u, v) = (segment.a - from, segment.b - from);
        let (a, b) = (u.y.atan2(u.x), v.y.atan2(v.x));
        let span = wrap_angle(b - a);
        let mut pieces = Vec::with_capacity(2);
        push_arc(
            &mut pieces,
            wrap_angle(a + span / 2.0),
            span.abs() / 2.0 + EPS_RAD,
            0.0,
            f64::INFINITY,
        );
        pieces.iter().any(|&(lo, hi, _, _)| self.overlaps(lo, hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Any point of a cell of the set lies in the shadow, between the distances it gives for
        /// that direction, seen from anywhere in range.
        #[test]
        fn every_point_of_a_cell_is_in_the_shadow(
            cell in (0i32..40, 0i32..40),
            offset in (0.0f64..1.0, 0.0f64..1.0),
            from in (-2.0f64..6.0, -2.0f64..6.0),
        ) {
            let cell_m = 0.1;
            let centre = Vec2::new(cell.0 as f64 + 0.5, cell.1 as f64 + 0.5) * cell_m;
            let blocks = Blocks::new([centre], cell_m, 1.0);
            let p = Vec2::new(cell.0 as f64 + offset.0, cell.1 as f64 + offset.1) * cell_m;
            let from = Vec2::new(from.0, from.1);
            let shadow = blocks.seen_from(from, 20.0);
            let w = p - from;
            prop_assert!(shadow.contains(w.y.atan2(w.x)));
            prop_assert!(shadow.contains_before(w.y.atan2(w.x), w.length() + 1e-9));
            let (near, far) = shadow.span(w.y.atan2(w.x)).expect("in the shadow");
            prop_assert!(near <= w.length() + 1e-9 && w.length() <= far + 1e-9);
            let segment = Segment::new(p - Vec2::new(1.0, 2.0), p + Vec2::new(2.0, 4.0));
            prop_assert!(shadow.meets(from, &segment) || (p - from).length() < 1e-6);
        }
    }

    #[test]
    fn arcs_across_the_back_direction_wrap() {
        let blocks = Blocks::new([Vec2::new(-5.05, 0.05)], 0.1, 1.0);
        let shadow = blocks.seen_from(Vec2::ZERO, 8.0);
        assert!(shadow.contains(PI) && shadow.contains(-PI) && shadow.contains(3.0 * PI));
        assert!(!shadow.contains(0.0));
        let behind = Segment::new(Vec2::new(-4.0, 1.0), Vec2::new(-4.0, -1.0));
        assert!(shadow.meets(Vec2::ZERO, &behind));
    }

    #[test]
    fn directions_away_from_the_cells_are_not_in_the_shadow() {
        let blocks = Blocks::new([Vec2::new(5.05, 0.05)], 0.1, 1.0);
        let shadow = blocks.seen_from(Vec2::ZERO, 8.0);
        assert!(shadow.contains(0.0));
        assert!(!shadow.contains(std::f64::consts::FRAC_PI_2));
        assert!(!shadow.contains(std::f64::consts::PI));
        let away = Segment::new(Vec2::new(-1.0, 3.0), Vec2::new(1.0, 3.0));
        assert!(!shadow.meets(Vec2::ZERO, &away));
        assert!(blocks.seen_from(Vec2::new(-20.0, 0.0), 8.0).is_empty());
        let looking_away = Pose {
            position: Vec2::ZERO,
            heading_rad: PI,
        };
        assert!(blocks.seen_by(&looking_away, 1.0, 8.0).is_empty());
        let looking_at = Pose {
            heading_rad: 0.4,
            ..looking_away
        };
        assert!(blocks.seen_by(&looking_at, 1.0, 8.0).contains(0.0));
    }
}
