//! An order through several targets: an open tour from the robot, built nearest neighbour
//! first and improved by 2-opt (reversing a stretch of the tour while that shortens it).
//!
//! The tour is open (the robot does not return) and its first point, the robot, is fixed. It
//! is a local search, not an exact solver: for the handful of targets a decision orders (at
//! most [`super::settings::TOUR_SIZE`]) it costs microseconds, and it removes the zig-zags
//! nearest neighbour makes (the unit tests show one).

/// The order in which to visit `n` targets starting from the robot, given `cost(i, j)` between
/// points, where point 0 is the robot and points 1..=n the targets. Returns target indices
/// 0..n (target `k` is point `k + 1`), first to visit first. Ties go to the lower index, so
/// the order is deterministic.
pub fn open_tour(n: usize, cost: impl Fn(usize, usize) -> f64) -> Vec<usize> {
    if n == 0 {
        return Vec::new();
    }
    // Nearest neighbour from the robot.
    let mut order: Vec<usize> = Vec::with_capacity(n + 1);
    order.push(0);
    let mut left: Vec<usize> = (1..=n).collect();
    while !left.is_empty() {
        let at = *order.last().unwrap_or(&0);
        let (k, _) = left
            .iter()
            .enumerate()
            .map(|(k, &p)| (k, cost(at, p)))
            .fold(
                (0, f64::INFINITY),
                |best, (k, c)| {
                    if c < best.1 { (k, c) } else { best }
                },
            );
        order.push(left.remove(k));
    }
    // 2-opt on the open path: reversing order[i..=j] replaces the edges (i−1, i) and (j, j+1)
    // by (i−1, j) and (i, j+1); the last edge may be absent (j the tour's end).
    let edge = |a: usize, b: Option<usize>| b.map_or(0.0, |b| cost(a, b));
    let mut improved = true;
    let mut rounds = 0;
    while improved && rounds < 100 {
        improved = false;
        rounds += 1;
        for i in 1..order.len() {
            for j in i + 1..order.len() {
                let next = order.get(j + 1).copied();
                let before = cost(order[i - 1], order[i]) + edge(order[j], next);
                let after = cost(order[i - 1], order[j]) + edge(order[i], next);
                if after < before - 1e-9 {
                    order[i..=j].reverse();
                    improved = true;
                }
            }
        }
    }
    order[1..].iter().map(|&p| p - 1).collect()
}

/// The length of the open tour `order` (as [`open_tour`] returns it) under `cost`.
pub fn tour_length(order: &[usize], cost: impl Fn(usize, usize) -> f64) -> f64 {
    let mut at = 0;
    let mut total = 0.0;
    for &k in order {
        total += cost(at, k + 1);
        at = k + 1;
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    fn euclid(points: &[(f64, f64)]) -> impl Fn(usize, usize) -> f64 + '_ {
        move |a, b| {
            ((points[a].0 - points[b].0).powi(2) + (points[a].1 - points[b].1).powi(2)).sqrt()
        }
    }

    #[test]
    fn two_opt_shortens_the_zig_zag_of_nearest_neighbour() {
        // Nearest neighbour from the robot at the origin goes (1, 0), (1, 1), (0, 1.2), then
        // back across to (2, 0.5): 5.14 m. Reversing the first three ends nearer the last:
        // (0, 1.2), (1, 1), (1, 0), (2, 0.5), 4.34 m (the best order is 4.26 m: 2-opt is a
        // local search, not an exact one).
        let pts = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.2), (2.0, 0.5)];
        let cost = euclid(&pts);
        let order = open_tour(4, &cost);
        assert_eq!(order, vec![2, 1, 0, 3]);
        let len = tour_length(&order, &cost);
        assert!((len - 4.338).abs() < 1e-3, "{len}");
        assert!(tour_length(&[0, 1, 2, 3], &cost) > len + 0.5);
    }

    #[test]
    fn two_opt_never_lengthens_nearest_neighbour() {
        // A fixed pseudo-random cloud (no dependency on a generator).
        let pts: Vec<(f64, f64)> = (0..12)
            .map(|k| {
                let t = k as f64 * 2.399_963;
                (
                    t.cos() * (1.0 + k as f64 * 0.3),
                    t.sin() * (1.0 + k as f64 * 0.2),
                )
            })
            .collect();
        let cost = euclid(&pts);
        let order = open_tour(11, &cost);
        // The nearest-neighbour tour, for comparison.
        let mut nn = Vec::new();
        let mut at = 0;
        let mut left: Vec<usize> = (1..12).collect();
        while !left.is_empty() {
            let k = (0..left.len())
                .min_by(|&a, &b| cost(at, left[a]).total_cmp(&cost(at, left[b])))
                .unwrap();
            at = left.remove(k);
            nn.push(at - 1);
        }
        assert!(tour_length(&order, &cost) <= tour_length(&nn, &cost) + 1e-9);
        assert_eq!(open_tour(0, &cost), Vec::<usize>::new());
        assert_eq!(open_tour(1, &cost), vec![0]);
    }
}
