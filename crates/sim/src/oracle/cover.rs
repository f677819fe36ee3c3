//! Greedy set cover of the available area by candidate views.
//!
//! The universe is the coverage grid's available cells ([`CoverageGrid::view_cells`]); each
//! candidate pose covers the cells its camera view would mark. Greedy set cover — repeatedly
//! take the view that covers the most still-uncovered cells — is within a factor `ln n + 1` of
//! the smallest cover (Chvátal 1979), and is evaluated lazily: a view's gain only shrinks as
//! cells get covered, so a stale gain at the top of a max-heap is re-evaluated and pushed back
//! until the top is fresh (Minoux 1978).

use crate::metrics::CoverageGrid;
use std::collections::BinaryHeap;
use vantage_geometry::Pose;

/// The chosen views, in the order greedy took them.
#[derive(Debug, Clone, PartialEq)]
pub struct Cover {
    /// Indices into the candidate list.
    pub chosen: Vec<usize>,
    /// Percent of the available area covered by the already-covered cells and the chosen views.
    pub covered_pct: f64,
}

/// Greedy cover of the `grid`'s available cells by `views` (each a sorted list of cells, as
/// [`CoverageGrid::view_cells`] returns), starting from the cells in `already`, until
/// `target_pct` of the available area is covered or no view adds a cell.
pub fn greedy_cover(
    grid: &CoverageGrid,
    views: &[Vec<u32>],
    already: &[Vec<u32>],
    target_pct: f64,
) -> Cover {
    let available = grid.available_count().max(1) as f64;
    let mut covered = vec![false; grid.cell_count()];
    let mut total = 0usize;
    let mark = |cells: &[u32], covered: &mut [bool], total: &mut usize| {
        for &c in cells {
            let c = c as usize;
            if !covered[c] {
                covered[c] = true;
                *total += 1;
            }
        }
    };
    for cells in already {
        mark(cells, &mut covered, &mut total);
    }
    let gain =
        |cells: &[u32], covered: &[bool]| cells.iter().filter(|&&c| !covered[c as usize]).count();
    // Max-heap on (gain, lower index first): deterministic ties.
    let mut heap: BinaryHeap<(usize, std::cmp::Reverse<usize>)> = views
        .iter()
        .enumerate()
        .map(|(i, v)| (gain(v, &covered), std::cmp::Reverse(i)))
        .filter(|(g, _)| *g > 0)
        .collect();
    let mut chosen = Vec::new();
    while 100.0 * total as f64 / available < target_pct {
        let Some((stale, std::cmp::Reverse(i))) = heap.pop() else {
            break;
        };
        let fresh = gain(&views[i], &covered);
        if fresh == 0 {
            continue;
        }
        if fresh < stale && heap.peek().is_some_and(|(g, _)| *g > fresh) {
            heap.push((fresh, std::cmp::Reverse(i)));
            continue;
        }
        mark(&views[i], &mut covered, &mut total);
        chosen.push(i);
    }
    Cover {
        chosen,
        covered_pct: 100.0 * total as f64 / available,
    }
}

/// Candidate robot poses: every position × `headings` evenly spaced headings (the first at 0).
pub fn candidate_poses(positions: &[vantage_geometry::Vec2], headings: usize) -> Vec<Pose> {
    let headings = headings.max(1);
    positions
        .iter()
        .flat_map(|&p| {
            (0..headings).map(move |k| Pose {
                position: p,
                heading_rad: std::f64::consts::TAU * k as f64 / headings as f64,
            })
        })
        .collect()
}
