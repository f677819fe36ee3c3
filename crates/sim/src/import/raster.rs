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
//! Grid conventions follow nav2's `map_io`: row 0 is the top of the image, `origin` is the pose
//! of the lower-left corner of the lower-left pixel, `resolution` is metres per cell. The
//! origin's yaw rotates the map about that corner (nav2 stores it in the grid's origin pose;
//! every map here has yaw 0).

use crate::scene::{Scene, SceneError, Wall};
use contour::ContourBuilder;
use geo::{Coord, LineString, Polygon, Simplify};
use vantage_geometry::{Pose, Vec2};

/// What a raster map says about one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cell {
    /// Known empty: the robot may drive and see through it.
    Free,
    /// Known obstacle.
    Occupied,
    /// Never observed: opaque and not traversable.
    Unknown,
}

/// A raster map in nav2's conventions.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Row-major cells, row 0 at the top of the image.
    pub cells: Vec<Cell>,
    /// Cell side, metres.
    pub resolution_m: f64,
    /// Pose of the lower-left corner of the lower-left cell in the world.
    pub origin: Pose,
}

impl OccupancyGrid {
    /// A grid, checked: non-empty, `cells.len() == width * height`, resolution positive and
    /// finite, origin finite. `source` names the map in errors.
    pub fn new(
        source: &str,
        width: usize,
        height: usize,
        cells: Vec<Cell>,
        resolution_m: f64,
        origin: Pose,
    ) -> Result<Self, SceneError> {
        if width == 0 || height == 0 {
            return Err(SceneError::new(
                source,
                "image",
                format!("empty map ({width} × {height} cells)"),
            ));
        }
        if cells.len() != width * height {
            return Err(SceneError::new(
                source,
                "image",
                format!("{} cells for a {width} × {height} grid", cells.len()),
            ));
        }
        check_resolution(source, "resolution", resolution_m)?;
        if !origin.is_finite() {
            return Err(SceneError::new(source, "origin", "must be finite numbers"));
        }
        Ok(Self {
            width,
            height,
            cells,
            resolution_m,
            origin,
        })
    }

    /// The world point at grid coordinates `(gx, gy)`: cell units, x to the right from the
    /// image's left edge, y *down* from its top edge (cell `(c, r)` spans `[c, c+1] × [r, r+1]`).
    pub fn grid_to_world(&self, gx: f64, gy: f64) -> Vec2 {
        let local = Vec2::new(gx, self.height as f64 - gy) * self.resolution_m;
        self.origin.transform_point(local)
    }

    /// Inverse of [`OccupancyGrid::grid_to_world`].
    pub fn world_to_grid(&self, p: Vec2) -> Vec2 {
        let local = self.origin.inverse_transform_point(p) / self.resolution_m;
        Vec2::new(local.x, self.height as f64 - local.y)
    }

    /// Counts of (free, occupied, unknown) cells.
    pub fn counts(&self) -> (usize, usize, usize) {
        let mut c = (0, 0, 0);
        for cell in &self.cells {
            match cell {
                Cell::Free => c.0 += 1,
                Cell::Occupied => c.1 += 1,
                Cell::Unknown => c.2 += 1,
            }
        }
        c
    }
}

/// Checks a resolution: positive and finite.
pub fn check_resolution(source: &str, field: &str, resolution_m: f64) -> Result<(), SceneError> {
    if resolution_m.is_finite() && resolution_m > 0.0 {
        Ok(())
    } else {
        Err(SceneError::new(
            source,
            field,
            format!("must be a positive number of metres per cell, got {resolution_m}"),
        ))
    }
}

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
fn largest_component(sizes: &[usize]) -> u32 {
    let mut best = 0;
    for (label, &size) in sizes.iter().enumerate().skip(1) {
        if size > sizes[best] {
            best = label;
        }
    }
    best as u32
}

/// The mask cell farthest from every cell outside the mask (the image border counts as
/// outside): `(col, row, clearance_cells)`, where the clearance is from the cell's centre to
/// the nearest outside cell's edge. Ties go to the first cell in row-major order. `None` for an
/// empty mask.
pub fn best_start_cell(mask: &[bool], width: usize, height: usize) -> Option<(usize, usize, f64)> {
    // Pad by one outside cell on every side so the image border is a boundary.
    let (pw, ph) = (width + 2, height + 2);
    let mut outside = vec![true; pw * ph];
    for r in 0..height {
        for c in 0..width {
            outside[(r + 1) * pw + c + 1] = !mask[r * width + c];
        }
    }
    let d2 = squared_distance_transform(&outside, pw, ph);
    let mut best: Option<(usize, usize, f64)> = None;
    for r in 0..height {
        for c in 0..width {
            if !mask[r * width + c] {
                continue;
            }
            let d = d2[(r + 1) * pw + c + 1];
            if best.is_none_or(|(_, _, b)| d > b) {
                best = Some((c, r, d));
            }
        }
    }
    best.map(|(c, r, d)| (c, r, (d.sqrt() - 0.5).max(0.0)))
}

/// Exact squared Euclidean distance (in cells, centre to centre) from every cell to the nearest
/// `feature` cell, by the separable lower-envelope-of-parabolas algorithm of Felzenszwalb and
/// Huttenlocher ("Distance Transforms of Sampled Functions", 2012). Cells far from any feature
/// get a large finite value (1e20), never infinity or NaN.
pub fn squared_distance_transform(feature: &[bool], width: usize, height: usize) -> Vec<f64> {
    const FAR: f64 = 1e20;
    let mut grid: Vec<f64> = feature.iter().map(|&f| if f { 0.0 } else { FAR }).collect();
    let n = width.max(height);
    let mut f = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut v = vec![0usize; n];
    let mut z = vec![0.0; n + 1];
    for c in 0..width {
        for r in 0..height {
            f[r] = grid[r * width + c];
        }
        lower_envelope(&f[..height], &mut d[..height], &mut v, &mut z);
        for r in 0..height {
            grid[r * width + c] = d[r];
        }
    }
    for r in 0..height {
        f[..width].copy_from_slice(&grid[r * width..(r + 1) * width]);
        lower_envelope(&f[..width], &mut d[..width], &mut v, &mut z);
        grid[r * width..(r + 1) * width].copy_from_slice(&d[..width]);
    }
    grid.iter().map(|&x| x.min(FAR)).collect()
}

/// One-dimensional squared distance transform: `d[q] = min_p (q − p)² + f[p]`.
fn lower_envelope(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    if n == 0 {
        return;
    }
    let mut k = 0usize;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        let qf = q as f64;
        // z[0] = −∞, so the loop stops at k = 0 at the latest.
        let s = loop {
            let p = v[k];
            let pf = p as f64;
            let s = ((f[q] + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf));
            if s <= z[k] && k > 0 {
                k -= 1;
            } else {
                break s;
            }
        };
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
    let mut k = 0usize;
    for (q, dq) in d.iter_mut().enumerate() {
        let qf = q as f64;
        while z[k + 1] < qf {
            k += 1;
        }
        let p = v[k] as f64;
        *dq = (qf - p) * (qf - p) + f[v[k]];
    }
}

/// Marching squares over the mask (contour at 0.5, outside the image counts as 0): polygons in
/// grid coordinates (cell `(c, r)` spans `[c, c+1] × [r, r+1]`, y down).
fn trace_mask(mask: &[bool], width: usize, height: usize) -> Result<Vec<Polygon<f64>>, String> {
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

fn ring_area(ring: &LineString<f64>) -> f64 {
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

fn ring_contains(ring: &LineString<f64>, p: Coord<f64>) -> bool {
    let pts: Vec<Vec2> = ring.0.iter().map(|c| Vec2::new(c.x, c.y)).collect();
    crate::scene::point_in_polygon(Vec2::new(p.x, p.y), &pts)
}

/// The larger side of a ring's bounding box, in its own units.
fn ring_extent(ring: &LineString<f64>) -> f64 {
    let (mut lo, mut hi) = (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY));
    for c in &ring.0 {
        lo = lo.min(Vec2::new(c.x, c.y));
        hi = hi.max(Vec2::new(c.x, c.y));
    }
    let size = hi - lo;
    size.x.max(size.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid_from(rows: &[&str], res: f64) -> OccupancyGrid {
        let h = rows.len();
        let w = rows[0].len();
        let cells = rows
            .iter()
            .flat_map(|r| {
                r.chars().map(|ch| match ch {
                    '.' => Cell::Free,
                    '#' => Cell::Occupied,
                    _ => Cell::Unknown,
                })
            })
            .collect();
        OccupancyGrid::new("test", w, h, cells, res, Pose::new(0.0, 0.0, 0.0)).unwrap()
    }

    #[test]
    fn distance_transform_matches_brute_force() {
        let (w, h) = (9, 7);
        let feature: Vec<bool> = (0..w * h).map(|i| i % 11 == 3 || i == 40).collect();
        let d2 = squared_distance_transform(&feature, w, h);
        for (i, &d) in d2.iter().enumerate() {
            let (c, r) = ((i % w) as f64, (i / w) as f64);
            let brute = (0..w * h)
                .filter(|&j| feature[j])
                .map(|j| {
                    let (cj, rj) = ((j % w) as f64, (j / w) as f64);
                    (c - cj).powi(2) + (r - rj).powi(2)
                })
                .fold(f64::INFINITY, f64::min);
            assert!((d - brute).abs() < 1e-9, "cell {i}: {d} vs {brute}");
        }
    }

    #[test]
    fn grid_frame_follows_nav2() {
        let g = OccupancyGrid::new(
            "t",
            4,
            2,
            vec![Cell::Free; 8],
            0.5,
            Pose::new(10.0, 20.0, 0.0),
        )
        .unwrap();
        // Lower-left corner of the lower-left pixel is the origin; row 0 is the top.
        let ll = g.grid_to_world(0.0, 2.0);
        assert!((ll - Vec2::new(10.0, 20.0)).length() < 1e-12);
        let top_right = g.grid_to_world(4.0, 0.0);
        assert!((top_right - Vec2::new(12.0, 21.0)).length() < 1e-12);
        let back = g.world_to_grid(Vec2::new(11.0, 20.25));
        assert!((back - Vec2::new(2.0, 1.5)).length() < 1e-12);
    }

    #[test]
    fn components_are_four_connected() {
        let g = grid_from(&["..#", "##.", "..."], 1.0);
        let (labels, sizes) = label_free_components(&g);
        // (0,0),(1,0) form one; (2,1) joins the bottom row; the diagonal contact does not join.
        assert_eq!(sizes, vec![0, 2, 4]);
        assert_eq!(labels[0], 1);
        assert_eq!(labels[5], 2);
    }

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
