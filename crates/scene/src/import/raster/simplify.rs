//! Simplifying a ring without letting it touch itself.
//!
//! Ramer–Douglas–Peucker (`geo::Simplify`) treats a ring as a polyline and may make it cross
//! itself where two of its walls are within two cells of each other. The region must be a
//! simple polygon, so [`simplify_simple_ring`] puts back the exact staircase of every simplified
//! edge that touches another ([`ring_touching_edges`], an exact sweep over the half-cell
//! coordinates), until none does.

use geo::{LineString, Simplify};
use vantage_geometry::Vec2;

/// Simplifies a closed ring by Ramer–Douglas–Peucker at `tolerance_cells`, keeping it simple:
/// every simplified edge that touches or crosses another ([`ring_touching_edges`]) is replaced
/// by the original vertices between its ends, and the check repeats. The original ring must be
/// simple (a cell-edge staircase of a well-composed mask is), so this ends, at worst with the
/// original ring less its collinear points. Returns the ring and how many edges were restored.
pub fn simplify_simple_ring(
    ring: &LineString<f64>,
    tolerance_cells: f64,
) -> (LineString<f64>, usize) {
    let n = ring.0.len();
    let mut keep = vec![false; n];
    for i in ring.simplify_idx(tolerance_cells) {
        keep[i] = true;
    }
    // Collinear points carry no shape: the exact fallback keeps only real corners.
    let exact: Vec<bool> = (0..n)
        .map(|i| {
            i == 0 || i + 1 == n || {
                let (a, b, c) = (ring.0[i - 1], ring.0[i], ring.0[i + 1]);
                orient(
                    Vec2::new(a.x, a.y),
                    Vec2::new(b.x, b.y),
                    Vec2::new(c.x, c.y),
                ) != 0.0
            }
        })
        .collect();
    let mut restored = 0;
    loop {
        let idx: Vec<usize> = (0..n).filter(|&i| keep[i]).collect();
        let current = LineString::new(idx.iter().map(|&i| ring.0[i]).collect());
        let bad = ring_touching_edges(&current);
        let mut changed = false;
        for e in bad {
            let (a, b) = (idx[e], idx[e + 1]);
            for i in a + 1..b {
                if exact[i] && !keep[i] {
                    keep[i] = true;
                    changed = true;
                }
            }
            restored += 1;
        }
        if !changed {
            return (current, restored);
        }
    }
}

/// The edges of a closed ring that touch or cross a non-adjacent edge (a vertex on another
/// edge, a shared point, a crossing, a collinear overlap), or fold back onto their neighbour;
/// empty for a simple ring. Exact for the half-cell grid coordinates the rings are made of. A
/// sweep over the edges sorted by their left end: O(n log n + pairs whose x ranges overlap).
pub fn ring_touching_edges(ring: &LineString<f64>) -> Vec<usize> {
    let pts: Vec<Vec2> = ring.0.iter().map(|c| Vec2::new(c.x, c.y)).collect();
    let n = pts.len().saturating_sub(1); // closed: last == first
    let mut bad = vec![false; n];
    if n < 3 {
        return Vec::new();
    }
    let edge = |i: usize| (pts[i], pts[i + 1]);
    let mut order: Vec<usize> = (0..n).collect();
    let min_x = |i: usize| pts[i].x.min(pts[i + 1].x);
    let max_x = |i: usize| pts[i].x.max(pts[i + 1].x);
    order.sort_by(|&i, &j| min_x(i).total_cmp(&min_x(j)));
    for (k, &i) in order.iter().enumerate() {
        let right = max_x(i);
        for &j in &order[k + 1..] {
            if min_x(j) > right {
                break;
            }
            let adjacent = i.abs_diff(j) == 1 || i.abs_diff(j) == n - 1;
            if !adjacent && segments_touch(edge(i), edge(j)) {
                bad[i] = true;
                bad[j] = true;
            }
        }
        // Adjacent edges may share only their common vertex: folding back is a touch too.
        let j = (i + 1) % n;
        let (a, b) = edge(i);
        let (_, d) = edge(j);
        if orient(a, b, d) == 0.0 && (d - b).dot(a - b) > 0.0 {
            bad[i] = true;
            bad[j] = true;
        }
    }
    (0..n).filter(|&i| bad[i]).collect()
}

/// Twice the signed area of the triangle (a, b, c).
fn orient(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// True when closed segments `s` and `t` share any point.
fn segments_touch(s: (Vec2, Vec2), t: (Vec2, Vec2)) -> bool {
    let on = |a: Vec2, b: Vec2, p: Vec2| {
        p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
    };
    let (a, b) = s;
    let (c, d) = t;
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && on(a, b, c))
        || (o2 == 0.0 && on(a, b, d))
        || (o3 == 0.0 && on(c, d, a))
        || (o4 == 0.0 && on(c, d, b))
}
