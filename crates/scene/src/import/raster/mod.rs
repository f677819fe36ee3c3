//! Occupancy grid → scene: walls, explorable region and start pose from a raster map.
//!
//! # The idea
//!
//! A raster map says, cell by cell, *free*, *occupied* or *unknown*. A Vantage scene needs
//! walls the simulated camera cannot see through, a simple polygon the robot may explore, and a
//! start pose. The robot lives in one connected piece of free space, so everything it can ever
//! see is bounded by the boundary of that piece:
//!
//! 1. **Choose the free component.** Free cells are grouped into 4-connected components (two
//!    cells that touch only at a corner do not let a robot through). The chosen component is the
//!    one holding the given start, or else the largest (ties: the first in row-major order).
//! 2. **Trace its boundary.** The component's mask (1 inside, 0 elsewhere, and 0 outside the
//!    image) is contoured at 0.5 by marching squares (the `contour` crate, a port of
//!    d3-contour), which cuts each corner by half a cell; the corners are put back (see
//!    `crack_ring`), so the boundary runs exactly along the cell edges between the component
//!    and everything else. Because *everything* that is not in the
//!    component is outside it — occupied cells, unknown cells, other free components, the image
//!    border — the boundary between free and unknown becomes wall too: raw SLAM maps often bound
//!    free space with unknown rather than with occupied cells, and unknown must stay opaque.
//!    Occupied cells that do not touch the component cannot be seen from it and produce no wall.
//! 3. **Drop specks.** Holes in the component whose bounding box is smaller than
//!    [`RasterOptions::min_obstacle_m`] on both sides (default: the robot's radius, 0.25 m =
//!    5 cells at 0.05 m/px) are SLAM speckle; they are filled in.
//! 4. **Simplify.** Each ring is simplified by Ramer–Douglas–Peucker (`geo::Simplify`) with a
//!    tolerance of [`RasterOptions::simplify_tolerance_cells`] (default 1 cell: the map cannot
//!    place a wall more precisely than that), starting from a corner of the ring's convex hull
//!    so that the ring's fixed first point is a real corner. RDP treats a ring as a polyline
//!    and may make it cross itself where two of its walls are within two cells of each other.
//!    The outer ring becomes the region, which must be a simple polygon, so every simplified
//!    edge that touches or crosses another is replaced by the exact cell-edge staircase it
//!    stands for (which never touches itself, see below), repeatedly until none does
//!    ([`simplify_simple_ring`]).
//!    Holes keep the full tolerance: they are walls only, and a crossing there changes nothing
//!    a ray can see.
//! 5. **Assemble.** The outer ring is the region and a closed wall; every hole kept is a closed
//!    wall (an obstacle inside the region).
//! 6. **Start pose.** Unless given, the start is the centre of the component cell farthest from
//!    any cell outside the component (exact Euclidean distance transform, Felzenszwalb and
//!    Huttenlocher 2012), first in row-major order on ties, heading 0 (+x). It must be at least
//!    the robot's radius plus the simplification tolerance from the boundary.
//!
//! Grid conventions follow nav2's `map_io` (see [`OccupancyGrid`]; every map here has yaw 0).
//!
//! | file | step |
//! |---|---|
//! | `grid` | the grid, its frame and the resolution check |
//! | `components` | 1: 4-connected components, diagonal-only contacts cleared |
//! | `trace` | 2–3: marching squares with the corners put back; ring area, containment, extent |
//! | `simplify` | 4: RDP that keeps the region simple |
//! | `distance` | 6: the distance transform and the widest cell |
//! | this file | the options, the report, and [`grid_to_scene`], which runs the steps in order |

mod components;
mod distance;
mod grid;
mod simplify;
mod trace;

pub use components::{label_components, label_free_components, make_well_composed};
pub use distance::{best_start_cell, squared_distance_transform};
pub use grid::{Cell, OccupancyGrid, check_resolution};
pub use simplify::{ring_touching_edges, simplify_simple_ring};

use crate::error::SceneError;
use crate::scene::{Scene, Wall};
use components::largest_component;
use geo::{Coord, LineString, Polygon, Simplify};
use trace::{ring_area, ring_contains, ring_extent, trace_mask};
use vantage_geometry::{Pose, Vec2};

/// How a grid becomes a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct RasterOptions {
    /// The robot's radius, metres: the start must be this far from every wall.
    pub robot_radius_m: f64,
    /// The start pose; chosen automatically (largest clearance) when `None`.
    pub start: Option<Pose>,
    /// Ramer–Douglas–Peucker tolerance, cells.
    pub simplify_tolerance_cells: f64,
    /// Holes smaller than this on both sides are speckle and are filled, metres; `None` uses
    /// the robot's radius.
    pub min_obstacle_m: Option<f64>,
}

impl RasterOptions {
    /// Defaults for a robot of this radius: automatic start, 1-cell tolerance, specks below the
    /// radius dropped.
    pub fn new(robot_radius_m: f64) -> Self {
        Self {
            robot_radius_m,
            start: None,
            simplify_tolerance_cells: 1.0,
            min_obstacle_m: None,
        }
    }
}

/// What the conversion did, for reports.
#[derive(Debug, Clone, PartialEq)]
pub struct RasterReport {
    /// Free, occupied, unknown cell counts.
    pub counts: (usize, usize, usize),
    /// Number of 4-connected free components.
    pub components: usize,
    /// Cells in the chosen component.
    pub chosen_cells: usize,
    /// Holes kept as obstacle walls.
    pub holes_kept: usize,
    /// Holes dropped as speckle.
    pub specks_dropped: usize,
    /// Free cells cleared to remove diagonal-only contacts ([`make_well_composed`]).
    pub saddles_cleared: usize,
    /// Pieces of the outer ring put back to the exact staircase because simplifying them made
    /// the ring touch or cross itself ([`simplify_simple_ring`]).
    pub restored_pieces: usize,
}

/// Converts a grid to a validated scene (see the module docs for the steps).
pub fn grid_to_scene(
    grid: &OccupancyGrid,
    name: &str,
    description: &str,
    source: &str,
    opts: &RasterOptions,
) -> Result<(Scene, RasterReport), SceneError> {
    let err = |field: &str, reason: String| SceneError::new(source, field, reason);
    let (w, h) = (grid.width, grid.height);
    let counts = grid.counts();
    if counts.0 == 0 {
        return Err(err(
            "image",
            format!(
                "no free space: {} occupied and {} unknown cells, none free",
                counts.1, counts.2
            ),
        ));
    }
    let (labels, sizes) = label_free_components(grid);
    let (chosen, start_cell) = match opts.start {
        Some(start) => {
            let g = grid.world_to_grid(start.position);
            let (c, r) = (g.x.floor(), g.y.floor());
            if !(c >= 0.0 && r >= 0.0 && (c as usize) < w && (r as usize) < h) {
                return Err(err(
                    "start",
                    format!(
                        "({}, {}) lies outside the map",
                        start.position.x, start.position.y
                    ),
                ));
            }
            let idx = r as usize * w + c as usize;
            if labels[idx] == 0 {
                return Err(err(
                    "start",
                    format!(
                        "({}, {}) lies on a cell that is not free ({:?})",
                        start.position.x, start.position.y, grid.cells[idx]
                    ),
                ));
            }
            (labels[idx], Some(idx))
        }
        None => (largest_component(&sizes), None),
    };
    let mut mask: Vec<bool> = labels.iter().map(|&l| l == chosen).collect();
    let saddles_cleared = make_well_composed(&mut mask, w, h, start_cell);
    if saddles_cleared > 0 {
        // Clearing cells may have cut the component: keep the start's piece, or the largest.
        let (labels, sizes) = label_components(|i| mask[i], w, h);
        let keep = match start_cell {
            Some(i) => labels[i],
            None => largest_component(&sizes),
        };
        mask = labels.iter().map(|&l| l == keep && keep != 0).collect();
    }
    let tol_cells = opts.simplify_tolerance_cells.max(0.0);
    let start = match opts.start {
        Some(s) => s,
        None => {
            let (col, row, clearance_cells) = best_start_cell(&mask, w, h)
                .ok_or_else(|| err("image", "the chosen free component is empty".to_string()))?;
            let clearance_m = clearance_cells * grid.resolution_m;
            let needed_m = opts.robot_radius_m + tol_cells * grid.resolution_m;
            if clearance_m < needed_m {
                return Err(err(
                    "image",
                    format!(
                        "no free space wide enough for the robot: the widest spot is {clearance_m:.3} m \
                         from the boundary, the robot needs {needed_m:.3} m (radius + 1 cell)"
                    ),
                ));
            }
            let p = grid.grid_to_world(col as f64 + 0.5, row as f64 + 0.5);
            Pose {
                position: p,
                heading_rad: grid.origin.heading_rad,
            }
        }
    };

    let polygons = trace_mask(&mask, w, h).map_err(|e| err("image", e))?;
    // The polygon holding the start; marching squares may pinch a component into several.
    let start_grid = grid.world_to_grid(start.position);
    let start_coord = Coord {
        x: start_grid.x,
        y: start_grid.y,
    };
    let main_idx = polygons
        .iter()
        .position(|p| ring_contains(p.exterior(), start_coord))
        .or_else(|| {
            (0..polygons.len()).max_by(|&a, &b| {
                ring_area(polygons[a].exterior()).total_cmp(&ring_area(polygons[b].exterior()))
            })
        })
        .ok_or_else(|| err("image", "the free component has no boundary".to_string()))?;

    let min_obstacle_cells = opts.min_obstacle_m.unwrap_or(opts.robot_radius_m) / grid.resolution_m;
    let mut specks_dropped = 0;
    let main = &polygons[main_idx];
    let holes: Vec<LineString<f64>> = main
        .interiors()
        .iter()
        .filter(|ring| {
            let keep = ring_extent(ring) >= min_obstacle_cells;
            if !keep {
                specks_dropped += 1;
            }
            keep
        })
        .cloned()
        .collect();
    // The region must stay a simple polygon: where RDP made the outer ring touch or cross
    // itself, those pieces go back to the exact staircase (holes may cross; they are walls).
    let (exterior, restored_pieces) = simplify_simple_ring(main.exterior(), tol_cells);
    let simplified = Polygon::new(
        exterior,
        holes.iter().map(|h| h.simplify(tol_cells)).collect(),
    );

    let to_world = |ring: &LineString<f64>| -> Vec<Vec2> {
        let mut pts: Vec<Vec2> = Vec::with_capacity(ring.0.len());
        for c in &ring.0 {
            let p = grid.grid_to_world(c.x, c.y);
            if pts.last().is_none_or(|q| (*q - p).length() > 1e-9) {
                pts.push(p);
            }
        }
        while pts.len() > 1 && (pts[0] - pts[pts.len() - 1]).length() <= 1e-9 {
            pts.pop();
        }
        pts
    };
    let region = to_world(simplified.exterior());
    if region.len() < 3 {
        return Err(err(
            "image",
            "the free space simplifies to fewer than 3 points (too small to explore)".into(),
        ));
    }
    let mut walls = vec![Wall::polygon(region.clone())];
    let mut holes_kept = 0;
    for ring in simplified.interiors() {
        let pts = to_world(ring);
        if pts.len() >= 3 {
            walls.push(Wall::polygon(pts));
            holes_kept += 1;
        } else {
            specks_dropped += 1;
        }
    }
    let scene = Scene::new(name, description, walls, region, start)
        .validated(source, opts.robot_radius_m)?;
    let report = RasterReport {
        counts,
        components: sizes.len() - 1,
        chosen_cells: mask.iter().filter(|&&m| m).count(),
        holes_kept,
        specks_dropped,
        saddles_cleared,
        restored_pieces,
    };
    Ok((scene, report))
}

#[cfg(test)]
mod tests {
    use super::grid::grid_from;
    use super::*;

    #[test]
    fn room_with_pillar_and_speck() {
        // 40 × 30 cells at 0.05 m: a 2 m × 1.5 m room bounded by occupied on three sides and
        // unknown on one, a 10-cell pillar and a 1-cell speck.
        let (w, h) = (44, 34);
        let mut cells = vec![Cell::Occupied; w * h];
        for r in 2..32 {
            for c in 2..42 {
                cells[r * w + c] = Cell::Free;
            }
        }
        for r in 0..h {
            cells[r * w] = Cell::Unknown;
            cells[r * w + 1] = Cell::Unknown;
        }
        for r in 10..20 {
            for c in 25..35 {
                cells[r * w + c] = Cell::Occupied;
            }
        }
        cells[5 * w + 6] = Cell::Occupied;
        let g = OccupancyGrid::new("room", w, h, cells, 0.05, Pose::new(0.0, 0.0, 0.0)).unwrap();
        let (scene, report) =
            grid_to_scene(&g, "room", "", "room", &RasterOptions::new(0.25)).unwrap();
        assert_eq!(report.components, 1);
        assert_eq!(report.holes_kept, 1, "{report:?}");
        assert_eq!(report.specks_dropped, 1);
        assert_eq!(scene.walls.len(), 2);
        // Outer ring: exactly the rectangle, walls on the cell edges.
        let (lo, hi) = scene.bounds();
        assert!((lo - Vec2::new(0.1, 0.1)).length() < 1e-9, "{lo}");
        assert!((hi - Vec2::new(2.1, 1.6)).length() < 1e-9, "{hi}");
        assert_eq!(
            scene.walls[0].points.len(),
            4,
            "{:?}",
            scene.walls[0].points
        );
        assert!(scene.clearance(scene.start.position) >= 0.25);
        assert!(
            (scene.region_area_m2() - 3.0).abs() < 1e-9,
            "{} {:?}",
            scene.region_area_m2(),
            scene.region
        );
    }

    #[test]
    fn no_free_space_and_too_narrow_are_rejected() {
        let g = grid_from(&["###", "#?#"], 0.05);
        let e = grid_to_scene(&g, "x", "", "x", &RasterOptions::new(0.25)).unwrap_err();
        assert!(e.reason.contains("no free space"), "{e}");
        let g = grid_from(&["#####", "#...#", "#####"], 0.05);
        let e = grid_to_scene(&g, "x", "", "x", &RasterOptions::new(0.25)).unwrap_err();
        assert!(e.reason.contains("wide enough"), "{e}");
    }

    #[test]
    fn given_start_picks_its_component() {
        let mut rows = vec!["#".repeat(30)];
        for _ in 0..20 {
            rows.push(format!("#{}#{}#", ".".repeat(12), ".".repeat(15)));
        }
        rows.push("#".repeat(30));
        let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
        let g = grid_from(&refs, 0.05);
        let auto = grid_to_scene(&g, "x", "", "x", &RasterOptions::new(0.2))
            .unwrap()
            .0;
        assert!(auto.start.position.x > 0.7, "largest is the right room");
        let mut opts = RasterOptions::new(0.2);
        opts.start = Some(Pose::new(0.35, 0.55, 0.0));
        let left = grid_to_scene(&g, "x", "", "x", &opts).unwrap().0;
        assert!(left.bounds().1.x < 0.7);
        opts.start = Some(Pose::new(0.025, 0.5, 0.0));
        let e = grid_to_scene(&g, "x", "", "x", &opts).unwrap_err();
        assert_eq!(e.field, "start");
    }
}
