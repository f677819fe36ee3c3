//! Connected pieces of a mask: 4-connected labelling, and removing diagonal-only contacts.
//!
//! A robot passes between two free cells only through a shared edge, so components are
//! 4-connected. A mask whose cells touch only at a corner (a "saddle") would give a boundary
//! that touches itself; [`make_well_composed`] clears one cell of each such pair, so the traced
//! region is a simple polygon.

use super::grid::{Cell, OccupancyGrid};

/// Labels 4-connected free components: label 0 is "not free", components are numbered from 1
/// in row-major order of their first cell. Returns the labels and the size of each label
/// (`sizes[0] = 0`).
pub fn label_free_components(grid: &OccupancyGrid) -> (Vec<u32>, Vec<usize>) {
    label_components(|i| grid.cells[i] == Cell::Free, grid.width, grid.height)
}

/// Labels the 4-connected components of the cells where `inside(index)` holds (see
/// [`label_free_components`]).
pub fn label_components(
    inside: impl Fn(usize) -> bool,
    w: usize,
    h: usize,
) -> (Vec<u32>, Vec<usize>) {
    let mut labels = vec![0u32; w * h];
    let mut sizes = vec![0usize];
    let mut stack: Vec<usize> = Vec::new();
    for seed in 0..w * h {
        if !inside(seed) || labels[seed] != 0 {
            continue;
        }
        let label = sizes.len() as u32;
        let mut size = 0;
        labels[seed] = label;
        stack.push(seed);
        while let Some(i) = stack.pop() {
            size += 1;
            let (c, r) = (i % w, i / w);
            let mut visit = |j: usize| {
                if inside(j) && labels[j] == 0 {
                    labels[j] = label;
                    stack.push(j);
                }
            };
            if c > 0 {
                visit(i - 1);
            }
            if c + 1 < w {
                visit(i + 1);
            }
            if r > 0 {
                visit(i - w);
            }
            if r + 1 < h {
                visit(i + w);
            }
        }
        sizes.push(size);
    }
    (labels, sizes)
}

/// Removes diagonal-only contacts from a mask, making it *well-composed*: in no 2 × 2 block
/// are exactly the two cells of one diagonal set. At such a "saddle" the cell-edge boundary
/// would touch itself at the block's middle corner, and a region that touches itself is one
/// rounding error from crossing itself. Of the two set cells, the one with fewer set
/// 4-neighbours is cleared (ties: the first in row-major order; `protect`, the start, is never
/// cleared), which only ever removes free space. Returns how many cells were cleared.
pub fn make_well_composed(mask: &mut [bool], w: usize, h: usize, protect: Option<usize>) -> usize {
    if w < 2 || h < 2 {
        return 0;
    }
    let neighbours = |mask: &[bool], i: usize| {
        let (c, r) = (i % w, i / w);
        [
            c > 0 && mask[i - 1],
            c + 1 < w && mask[i + 1],
            r > 0 && mask[i - w],
            r + 1 < h && mask[i + w],
        ]
        .iter()
        .filter(|&&b| b)
        .count()
    };
    // Blocks are named by their top-left cell; every block is checked once, and the blocks
    // around a cleared cell again.
    let mut todo: Vec<usize> = (0..h - 1)
        .rev()
        .flat_map(|r| (0..w - 1).rev().map(move |c| r * w + c))
        .collect();
    let mut cleared = 0;
    while let Some(b) = todo.pop() {
        let (tl, tr, bl, br) = (b, b + 1, b + w, b + w + 1);
        let pair = match (mask[tl], mask[tr], mask[bl], mask[br]) {
            (true, false, false, true) => (tl, br),
            (false, true, true, false) => (tr, bl),
            _ => continue,
        };
        let (na, nb) = (neighbours(mask, pair.0), neighbours(mask, pair.1));
        let mut victim = if nb < na { pair.1 } else { pair.0 };
        if Some(victim) == protect {
            victim = if victim == pair.0 { pair.1 } else { pair.0 };
        }
        mask[victim] = false;
        cleared += 1;
        let (c, r) = (victim % w, victim / w);
        for (dc, dr) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            if c >= dc && r >= dr && c - dc < w - 1 && r - dr < h - 1 {
                todo.push((r - dr) * w + (c - dc));
            }
        }
    }
    cleared
}

/// The label of the largest component (ties: the lowest label); 0 when there is none.
pub(super) fn largest_component(sizes: &[usize]) -> u32 {
    let mut best = 0;
    for (label, &size) in sizes.iter().enumerate().skip(1) {
        if size > sizes[best] {
            best = label;
        }
    }
    best as u32
}

#[cfg(test)]
mod tests {
    use super::super::grid::grid_from;
    use super::*;

    #[test]
    fn components_are_four_connected() {
        let g = grid_from(&["..#", "##.", "..."], 1.0);
        let (labels, sizes) = label_free_components(&g);
        // (0,0),(1,0) form one; (2,1) joins the bottom row; the diagonal contact does not join.
        assert_eq!(sizes, vec![0, 2, 4]);
        assert_eq!(labels[0], 1);
        assert_eq!(labels[5], 2);
    }
}
