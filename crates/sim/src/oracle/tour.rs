//! A short open tour through the chosen poses: nearest neighbour, then 2-opt.
//!
//! The tour starts at node 0 (the robot) and need not return. Nearest neighbour: from the last
//! node go to the closest unvisited one. 2-opt: reverse a stretch `i..=j` of the tour whenever
//! that shortens it (the open-path form: the end has no successor), until no reversal helps or
//! [`MAX_PASSES`] passes. Distances are the path lengths of the free-space grid (rotation costs
//! nothing in the distance metric, so headings do not enter).

/// Most 2-opt improvement passes.
pub const MAX_PASSES: usize = 100;

/// An improvement smaller than this does not count, metres (stops float ping-pong).
pub const MIN_GAIN_M: f64 = 1e-6;

/// Visiting order of nodes `0..n` (starting with 0) by nearest neighbour then 2-opt, for the
/// symmetric distance matrix `d` (row-major, `n × n`; unreachable pairs infinite and avoided
/// while any reachable node is left).
pub fn tour(d: &[f64], n: usize) -> Vec<usize> {
    if n == 0 {
        return Vec::new();
    }
    let at = |i: usize, j: usize| d[i * n + j];
    let mut order = vec![0];
    let mut left: Vec<bool> = vec![true; n];
    left[0] = false;
    for _ in 1..n {
        let last = order[order.len() - 1];
        let next = (0..n)
            .filter(|&j| left[j])
            .min_by(|&a, &b| at(last, a).total_cmp(&at(last, b)).then(a.cmp(&b)));
        let Some(next) = next else { break };
        left[next] = false;
        order.push(next);
    }
    two_opt(&mut order, d, n);
    order
}

/// Length of an open tour.
pub fn length(order: &[usize], d: &[f64], n: usize) -> f64 {
    order.windows(2).map(|w| d[w[0] * n + w[1]]).sum()
}

/// 2-opt on an open path with a fixed first node.
fn two_opt(order: &mut [usize], d: &[f64], n: usize) {
    let at = |i: usize, j: usize| d[i * n + j];
    let m = order.len();
    for _ in 0..MAX_PASSES {
        let mut improved = false;
        for i in 1..m.saturating_sub(1) {
            for j in i + 1..m {
                let (a, b) = (order[i - 1], order[i]);
                let c = order[j];
                let before = at(a, b) + if j + 1 < m { at(c, order[j + 1]) } else { 0.0 };
                let after = at(a, c) + if j + 1 < m { at(b, order[j + 1]) } else { 0.0 };
                if after + MIN_GAIN_M < before {
                    order[i..=j].reverse();
                    improved = true;
                }
            }
        }
        if !improved {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn euclid(points: &[(f64, f64)]) -> Vec<f64> {
        let n = points.len();
        let mut d = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                d[i * n + j] = ((points[i].0 - points[j].0).powi(2)
                    + (points[i].1 - points[j].1).powi(2))
                .sqrt();
            }
        }
        d
    }

    #[test]
    fn points_on_a_line_are_visited_in_order() {
        let pts = [(0.0, 0.0), (3.0, 0.0), (1.0, 0.0), (2.0, 0.0), (4.0, 0.0)];
        let d = euclid(&pts);
        let t = tour(&d, pts.len());
        assert_eq!(t, vec![0, 2, 3, 1, 4]);
        assert!((length(&t, &d, pts.len()) - 4.0).abs() < 1e-9);
    }

    #[test]
    fn two_opt_never_lengthens_nearest_neighbour() {
        // A zig-zag where nearest neighbour crosses itself.
        let pts = [
            (0.0, 0.0),
            (1.0, 1.0),
            (1.0, -1.0),
            (2.0, 1.1),
            (2.0, -1.1),
            (3.0, 0.9),
            (3.0, -0.9),
            (0.5, 0.0),
        ];
        let n = pts.len();
        let d = euclid(&pts);
        let t = tour(&d, n);
        let mut sorted = t.clone();
        sorted.sort();
        assert_eq!(sorted, (0..n).collect::<Vec<_>>());
        assert_eq!(t[0], 0);
        // No single reversal shortens the result.
        let len = length(&t, &d, n);
        for i in 1..n - 1 {
            for j in i + 1..n {
                let mut u = t.clone();
                u[i..=j].reverse();
                assert!(length(&u, &d, n) + 1e-9 >= len, "{t:?} → {u:?}");
            }
        }
    }
}
