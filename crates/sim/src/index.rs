//! A uniform-grid index of wall segments, so clearance and line-of-sight queries cost the walls
//! nearby, not every wall of a 100-metre building.

use vantage_geometry::{Segment, Vec2, distance_point_segment};
use vantage_scene::WallSegment;

/// Wall segments bucketed by the grid tiles their bounding boxes touch.
#[derive(Debug, Clone)]
pub struct SegmentIndex {
    origin: Vec2,
    tile_m: f64,
    nx: usize,
    ny: usize,
    buckets: Vec<Vec<u32>>,
    segments: Vec<Segment>,
}

impl SegmentIndex {
    /// Indexes `segments` with square tiles of `tile_m` metres.
    pub fn new(segments: &[WallSegment], tile_m: f64) -> Self {
        let segs: Vec<Segment> = segments.iter().map(|s| s.segment).collect();
        let mut lo = Vec2::splat(f64::INFINITY);
        let mut hi = Vec2::splat(f64::NEG_INFINITY);
        for s in &segs {
            lo = lo.min(s.a.min(s.b));
            hi = hi.max(s.a.max(s.b));
        }
        if segs.is_empty() {
            lo = Vec2::ZERO;
            hi = Vec2::ONE;
        }
        let nx = (((hi.x - lo.x) / tile_m).floor() as usize + 1).min(4096);
        let ny = (((hi.y - lo.y) / tile_m).floor() as usize + 1).min(4096);
        let tile_m = tile_m
            .max((hi.x - lo.x) / nx as f64)
            .max((hi.y - lo.y) / ny as f64);
        let mut index = Self {
            origin: lo,
            tile_m,
            nx,
            ny,
            buckets: vec![Vec::new(); nx * ny],
            segments: segs,
        };
        for i in 0..index.segments.len() {
            let s = index.segments[i];
            let (x0, y0) = index.tile(s.a.min(s.b));
            let (x1, y1) = index.tile(s.a.max(s.b));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    index.buckets[y * nx + x].push(i as u32);
                }
            }
        }
        index
    }

    fn tile(&self, p: Vec2) -> (usize, usize) {
        let q = (p - self.origin) / self.tile_m;
        let x = (q.x.floor().max(0.0) as usize).min(self.nx - 1);
        let y = (q.y.floor().max(0.0) as usize).min(self.ny - 1);
        (x, y)
    }

    /// The segments whose tiles touch the box `lo..hi`, each once, in index order.
    pub fn near_box(&self, lo: Vec2, hi: Vec2) -> Vec<&Segment> {
        let (x0, y0) = self.tile(lo);
        let (x1, y1) = self.tile(hi);
        let mut ids: Vec<u32> = Vec::new();
        for y in y0..=y1 {
            for x in x0..=x1 {
                ids.extend_from_slice(&self.buckets[y * self.nx + x]);
            }
        }
        ids.sort_unstable();
        ids.dedup();
        ids.into_iter()
            .map(|i| &self.segments[i as usize])
            .collect()
    }

    /// Distance from `p` to the nearest wall if it is within `limit_m`, else `limit_m`.
    pub fn clearance_within(&self, p: Vec2, limit_m: f64) -> f64 {
        let r = Vec2::splat(limit_m);
        self.near_box(p - r, p + r)
            .into_iter()
            .map(|s| distance_point_segment(p, s))
            .fold(limit_m, f64::min)
    }
}
