//! The boundary of a mask: marching squares, with the cut corners put back.
//!
//! Marching squares (the `contour` crate, a port of d3-contour) at 0.5 on a 0/1 mask yields
//! rings through cell-edge midpoints with every corner cut; [`crack_ring`] restores the exact
//! cell-edge staircase, so axis-aligned walls stay axis-aligned. The small ring measures here
//! (area, containment, extent) pick the ring that holds the start and the holes that are specks.

use contour::ContourBuilder;
use geo::{Coord, LineString, Polygon};
use vantage_geometry::{Vec2, polygon_contains};

/// Marching squares over the mask (contour at 0.5, outside the image counts as 0): polygons in
/// grid coordinates (cell `(c, r)` spans `[c, c+1] × [r, r+1]`, y down).
pub(super) fn trace_mask(
    mask: &[bool],
    width: usize,
    height: usize,
) -> Result<Vec<Polygon<f64>>, String> {
    let (pw, ph) = (width + 2, height + 2);
    let mut values = vec![0.0f64; pw * ph];
    for r in 0..height {
        for c in 0..width {
            if mask[r * width + c] {
                values[(r + 1) * pw + c + 1] = 1.0;
            }
        }
    }
    let contours = ContourBuilder::new(pw, ph, false)
        .x_origin(-1.0)
        .y_origin(-1.0)
        .contours(&values, &[0.5])
        .map_err(|e| format!("contour tracing failed: {e:?}"))?;
    Ok(contours
        .into_iter()
        .flat_map(|c| c.into_inner().0.0)
        .map(|p| {
            let (exterior, interiors) = p.into_inner();
            Polygon::new(
                crack_ring(&exterior),
                interiors.iter().map(crack_ring).collect(),
            )
        })
        .collect())
}

/// Turns a marching-squares ring into the crack boundary along cell edges.
///
/// Marching squares at 0.5 on a 0/1 mask puts its vertices at cell-edge midpoints and cuts
/// every corner diagonally. Each diagonal piece runs across one 2 × 2 block in which a single
/// cell differs from the other three, and the cell-edge boundary of that block passes through
/// the block's middle grid corner; inserting that corner restores the exact staircase, so
/// axis-aligned walls stay axis-aligned and rectangles keep their corners. Coordinates are
/// multiples of 0.5, so the integrality tests are exact.
#[allow(
    clippy::float_cmp,
    reason = "ring coordinates are exact multiples of 0.5 (marching squares on a 0/1 mask)"
)]
fn crack_ring(ring: &LineString<f64>) -> LineString<f64> {
    let pts = &ring.0;
    let mut out: Vec<Coord<f64>> = Vec::with_capacity(pts.len() * 2);
    for pair in pts.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        out.push(a);
        if a.x != b.x && a.y != b.y {
            let corner = if a.x.fract() == 0.0 {
                Coord { x: a.x, y: b.y }
            } else {
                Coord { x: b.x, y: a.y }
            };
            out.push(corner);
        }
    }
    // Start the ring at its lowest-leftmost vertex, a corner of its convex hull: simplifiers
    // always keep a ring's first point, which must therefore be a real corner, not a point in
    // the middle of a wall.
    if let Some(first) = (0..out.len()).min_by(|&i, &j| {
        (out[i].x, out[i].y)
            .partial_cmp(&(out[j].x, out[j].y))
            .unwrap_or(std::cmp::Ordering::Equal)
    }) {
        out.rotate_left(first);
    }
    if let Some(&first) = out.first() {
        out.push(first);
    }
    LineString::new(out)
}

/// The area enclosed by a ring, in its own units squared.
pub(super) fn ring_area(ring: &LineString<f64>) -> f64 {
    let pts = &ring.0;
    let n = pts.len();
    (0..n)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        .abs()
        * 0.5
}

/// True when `p` lies inside the ring (even–odd rule).
pub(super) fn ring_contains(ring: &LineString<f64>, p: Coord<f64>) -> bool {
    let pts: Vec<Vec2> = ring.0.iter().map(|c| Vec2::new(c.x, c.y)).collect();
    polygon_contains(&pts, Vec2::new(p.x, p.y))
}

/// The larger side of a ring's bounding box, in its own units.
pub(super) fn ring_extent(ring: &LineString<f64>) -> f64 {
    let (mut lo, mut hi) = (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY));
    for c in &ring.0 {
        lo = lo.min(Vec2::new(c.x, c.y));
        hi = hi.max(Vec2::new(c.x, c.y));
    }
    let size = hi - lo;
    size.x.max(size.y)
}
