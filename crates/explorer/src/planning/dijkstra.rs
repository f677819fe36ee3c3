//! Shortest paths from one cell to every cell it reaches, over a graph of numbered cells, with
//! the parents and costs in arrays indexed by cell.
//!
//! The search is the one of `pathfinding::prelude::dijkstra_all` step for step: the same
//! binary heap ordered by cost alone, the same pushes in the same order (the successors in
//! the order given, a cell pushed again only when its cost strictly falls), the same stale
//! entries skipped. So every cell gets the parent that search gives it, and paths (which
//! follow parents) are the same where costs tie, as on a grid they often do. What differs is
//! the bookkeeping: arrays where that search keeps an index map and builds a hash map of
//! every reached cell, which on the largest maps cost more than the search itself.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// [`ShortestPaths::cost`] of a cell not reached.
pub const UNREACHED: u64 = u64::MAX;

/// [`ShortestPaths::parent`] of the start and of cells not reached.
pub const NO_PARENT: usize = usize::MAX;

/// The result of [`shortest_paths`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShortestPaths {
    /// Per cell, the cost of its shortest path ([`UNREACHED`] when it has none; 0 at the
    /// start).
    pub cost: Vec<u64>,
    /// Per cell, its parent on the shortest path ([`NO_PARENT`] at the start and where not
    /// reached).
    pub parent: Vec<usize>,
}

/// A heap entry, ordered by cost alone, smallest first (as `pathfinding` orders its own).
struct Entry {
    cost: u64,
    cell: usize,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cost == other.cost
    }
}

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.cost.cmp(&self.cost)
    }
}

/// Shortest paths from `start` over cells `0..cells`; `successors(i, push)` calls
/// `push(j, step_cost)` for each successor `j` of cell `i`, in order.
pub fn shortest_paths(
    cells: usize,
    start: usize,
    mut successors: impl FnMut(usize, &mut dyn FnMut(usize, u64)),
) -> ShortestPaths {
    let mut cost = vec![UNREACHED; cells];
    let mut parent = vec![NO_PARENT; cells];
    let mut heap = BinaryHeap::new();
    cost[start] = 0;
    heap.push(Entry {
        cost: 0,
        cell: start,
    });
    while let Some(Entry { cost: c, cell: i }) = heap.pop() {
        if c > cost[i] {
            continue;
        }
        successors(i, &mut |j, step| {
            let new_cost = c + step;
            if new_cost < cost[j] {
                cost[j] = new_cost;
                parent[j] = i;
                heap.push(Entry {
                    cost: new_cost,
                    cell: j,
                });
            }
        });
    }
    ShortestPaths { cost, parent }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid graph with 8 neighbours, costs 2 straight and 3 diagonal (many ties), and
    /// blocked cells from a seeded generator.
    fn graph(nx: usize, ny: usize, seed: u64) -> (Vec<bool>, impl Fn(usize) -> Vec<(usize, u64)>) {
        let mut s = seed;
        let open: Vec<bool> = (0..nx * ny)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 33) % 4 != 0
            })
            .collect();
        let o = open.clone();
        let succ = move |i: usize| {
            let (x, y) = ((i % nx) as i64, (i / nx) as i64);
            let mut out = Vec::new();
            for (dx, dy) in [
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ] {
                let (a, b) = (x + dx, y + dy);
                if a < 0 || b < 0 || a >= nx as i64 || b >= ny as i64 {
                    continue;
                }
                let j = b as usize * nx + a as usize;
                if o[j] {
                    out.push((j, if dx != 0 && dy != 0 { 3 } else { 2 }));
                }
            }
            out
        };
        (open, succ)
    }

    #[test]
    fn parents_and_costs_are_those_of_pathfinding() {
        for seed in 1..6 {
            let (nx, ny) = (23, 17);
            let (open, succ) = graph(nx, ny, seed);
            let start = (0..nx * ny).find(|&i| open[i]).unwrap();
            let theirs = pathfinding::prelude::dijkstra_all(&start, |&i| succ(i));
            let ours = shortest_paths(nx * ny, start, |i, push| {
                for (j, c) in succ(i) {
                    push(j, c);
                }
            });
            assert!(theirs.len() > 50, "seed {seed}: a graph worth testing");
            for i in 0..nx * ny {
                match theirs.get(&i) {
                    Some(&(p, c)) => {
                        assert_eq!(
                            (ours.parent[i], ours.cost[i]),
                            (p, c),
                            "seed {seed} cell {i}"
                        )
                    }
                    None if i == start => {
                        assert_eq!((ours.parent[i], ours.cost[i]), (NO_PARENT, 0))
                    }
                    None => assert_eq!(ours.cost[i], UNREACHED, "seed {seed} cell {i}"),
                }
            }
        }
    }
}
