//! The view-memory layers of a replay (§4.3): the seen-area levels and the obstacle-view
//! sector masks at one step, how a step stores their change, and the area grid of the file's
//! header (see the parent module's docs for the format).

use super::{ReplayStep, round_to};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vantage_explorer::view_memory::{Side, ViewMemory};

/// Number of levels of the seen-area raster above "unseen": 1, 2–3, 4–7, …, ≥ 128 views.
pub const AREA_LEVELS: u32 = 8;
/// Number of equal sectors of the view angle ξ ∈ (−π/2, π/2) in an obstacle bin's mask.
pub const VIEW_SECTORS: u32 = 6;

/// The level of an area cell seen `count` times (see the module docs).
pub fn area_level(count: usize) -> u32 {
    if count == 0 {
        0
    } else {
        (count.ilog2() + 1).min(AREA_LEVELS)
    }
}

/// The sector of view angle `xi_rad` (ξ of §4.3.1), `0..VIEW_SECTORS`, from −π/2 upwards.
pub fn view_sector(xi_rad: f64) -> u32 {
    let t = (xi_rad + std::f64::consts::FRAC_PI_2) / std::f64::consts::PI;
    if !t.is_finite() {
        return 0;
    }
    ((t * f64::from(VIEW_SECTORS)).floor() as i64).clamp(0, i64::from(VIEW_SECTORS) - 1) as u32
}

/// An obstacle side in the replay: feature ids and `0` for left, `1` for right.
pub type SideId = (u32, u32, u32);

/// The view-memory layers at one step, in the replay's resolution.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct LayerState {
    /// Area cell index → level (only cells with a level above 0).
    pub area: BTreeMap<u32, u32>,
    /// Obstacle side → sector mask per bin.
    #[serde(with = "vantage_explorer::serde_pairs")]
    pub sides: BTreeMap<SideId, Vec<u32>>,
}

impl LayerState {
    /// The layers of a view memory.
    pub fn of(memory: &ViewMemory) -> Self {
        let hist = memory.area();
        let (nx, ny) = hist.dims();
        let area = (0..nx * ny)
            .filter_map(|i| {
                let level = area_level(hist.times_seen(i));
                (level > 0).then_some((i as u32, level))
            })
            .collect();
        let sides = memory
            .obstacles()
            .iter()
            .map(|(&(a, b, side), h)| {
                let masks = h
                    .bins
                    .iter()
                    .map(|xis| xis.iter().fold(0u32, |m, &xi| m | (1 << view_sector(xi))))
                    .collect();
                ((a, b, u32::from(side == Side::Right)), masks)
            })
            .collect();
        Self { area, sides }
    }

    /// What changed from `self` to `now`, written into `step`.
    pub(super) fn diff_into(&self, now: &Self, step: &mut ReplayStep) {
        for (&cell, &level) in &now.area {
            if self.area.get(&cell) != Some(&level) {
                step.area.extend([cell, level]);
            }
        }
        for &cell in self.area.keys() {
            if !now.area.contains_key(&cell) {
                step.area.extend([cell, 0]);
            }
        }
        for (&(a, b, side), masks) in &now.sides {
            if self.sides.get(&(a, b, side)) != Some(masks) {
                let mut entry = vec![a, b, side];
                entry.extend(masks);
                step.sides.push(entry);
            }
        }
        step.sides_removed = self
            .sides
            .keys()
            .filter(|k| !now.sides.contains_key(k))
            .map(|&(a, b, side)| [a, b, side])
            .collect();
    }

    /// Applies one step's layer changes (what the report's JavaScript does).
    pub fn apply(&mut self, step: &ReplayStep) {
        for pair in step.area.chunks_exact(2) {
            if pair[1] == 0 {
                self.area.remove(&pair[0]);
            } else {
                self.area.insert(pair[0], pair[1]);
            }
        }
        for entry in &step.sides {
            if let [a, b, side, masks @ ..] = entry.as_slice() {
                self.sides.insert((*a, *b, *side), masks.to_vec());
            }
        }
        for [a, b, side] in &step.sides_removed {
            self.sides.remove(&(*a, *b, *side));
        }
    }
}

/// The grid of the seen-area raster: cell `i` has its lower-left corner at
/// `origin + cell_m · (i mod nx, ⌊i / nx⌋)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AreaGrid {
    /// Lower-left corner of cell 0, metres.
    pub origin: [f64; 2],
    /// Cell side, metres.
    pub cell_m: f64,
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
}

impl AreaGrid {
    /// The grid of a view memory's area histogram.
    pub fn of(memory: &ViewMemory) -> Self {
        let grid = memory.area().grid();
        Self {
            origin: [round_to(grid.origin.x, 4), round_to(grid.origin.y, 4)],
            cell_m: grid.cell_m,
            nx: grid.nx,
            ny: grid.ny,
        }
    }
}
