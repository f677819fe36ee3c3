//! HouseExpo floor plans (Li et al. 2019): one JSON file per house.
//!
//! ```json
//! {"id": "0a1b…", "room_num": 6, "bbox": {"min": [0, 0], "max": [5.2, 3.5]},
//!  "verts": [[0, 0], [5.2, 0], [5.2, 3.5], [0, 3.5]], "room_category": {…}}
//! ```
//!
//! `verts` is the boundary of the free space in metres, not closed (first ≠ last; a repeated
//! closing vertex is tolerated and dropped). Interior walls are thin notches in the boundary and
//! doorways are gaps between them, so the boundary alone is the whole scene: its edges become
//! one closed wall, and the polygon is the explorable region. `room_category` holds per-room
//! bounding boxes that overlap and are labels, not walls; it is ignored. `bbox`, when present,
//! must be two points `min ≤ max` that contain every vertex (within 1 cm), a cheap check that
//! the file is what it says. Key order does not matter.
//!
//! The start, unless given, is the point of the polygon farthest from its boundary, found on a
//! 5 cm raster (capped at 4 million cells) in which every cell a boundary edge passes through is
//! blocked, so the thin notches count.

use super::options::{ImportOptions, file_stem};
use super::raster::best_start_cell;
use crate::error::SceneError;
use crate::scene::{Scene, Wall};
use serde_json::Value;
use std::path::Path;
use vantage_geometry::{Pose, Vec2, polygon_contains};

/// How far outside `bbox` a vertex may lie, metres.
pub const BBOX_TOLERANCE_M: f64 = 0.01;

/// Raster cell for choosing the start, metres (coarser for very large plans).
pub const START_RASTER_M: f64 = 0.05;

/// Most cells of the start raster (the cell grows until the raster fits).
pub const START_RASTER_MAX_CELLS: f64 = 4.0e6;

/// Reads and imports a HouseExpo JSON file.
pub fn load_json(path: &Path, opts: &ImportOptions) -> Result<Scene, SceneError> {
    let source = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::new(&source, "file", format!("cannot read: {e}")))?;
    parse_str(&text, &source, &file_stem(path), opts)
}

/// Imports HouseExpo JSON text; `source` names it in errors.
pub fn parse_str(
    text: &str,
    source: &str,
    default_name: &str,
    opts: &ImportOptions,
) -> Result<Scene, SceneError> {
    let err = |field: &str, reason: String| SceneError::new(source, field, reason);
    let doc: Value = serde_json::from_str(text).map_err(|e| {
        err(
            "file",
            format!(
                "not valid JSON: {e} (line {}, column {})",
                e.line(),
                e.column()
            ),
        )
    })?;
    let obj = doc
        .as_object()
        .ok_or_else(|| err("file", "expected a JSON object with `verts`".into()))?;
    let verts_raw = obj
        .get("verts")
        .ok_or_else(|| err("verts", "missing".into()))?
        .as_array()
        .ok_or_else(|| err("verts", "must be a list of [x, y] points".into()))?;
    let mut verts = Vec::with_capacity(verts_raw.len());
    for (i, v) in verts_raw.iter().enumerate() {
        verts.push(json_point(source, &format!("verts[{i}]"), v)?);
    }
    if verts.len() > 1 && (verts[0] - verts[verts.len() - 1]).length() < 1e-9 {
        verts.pop();
    }
    if verts.len() < 3 {
        return Err(err(
            "verts",
            format!("a boundary needs at least 3 points, got {}", verts.len()),
        ));
    }
    if let Some(bbox) = obj.get("bbox") {
        let min = json_point(source, "bbox.min", bbox.get("min").unwrap_or(&Value::Null))?;
        let max = json_point(source, "bbox.max", bbox.get("max").unwrap_or(&Value::Null))?;
        if min.x > max.x || min.y > max.y {
            return Err(err("bbox", format!("min {min} is not below max {max}")));
        }
        if let Some((i, p)) = verts.iter().enumerate().find(|(_, p)| {
            p.x < min.x - BBOX_TOLERANCE_M
                || p.y < min.y - BBOX_TOLERANCE_M
                || p.x > max.x + BBOX_TOLERANCE_M
                || p.y > max.y + BBOX_TOLERANCE_M
        }) {
            return Err(err(
                &format!("verts[{i}]"),
                format!("{p} lies outside bbox {min}..{max}"),
            ));
        }
    }
    let id = obj.get("id").and_then(Value::as_str).unwrap_or("");
    let name = if default_name.is_empty() {
        id
    } else {
        default_name
    };
    let rooms = obj
        .get("room_num")
        .and_then(Value::as_u64)
        .map(|n| format!(", {n} rooms"))
        .unwrap_or_default();
    let description = format!("imported HouseExpo plan {id}{rooms}");
    let start = match opts.start {
        Some(s) => s,
        None => widest_point(&verts)
            .ok_or_else(|| err("verts", "the polygon encloses no free space".into()))?,
    };
    Scene::new(
        name,
        description,
        vec![Wall::polygon(verts.clone())],
        verts,
        start,
    )
    .validated(source, opts.robot_radius_m)
}

fn json_point(source: &str, field: &str, v: &Value) -> Result<Vec2, SceneError> {
    let bad = || {
        SceneError::new(
            source,
            field,
            format!("must be a point [x, y] of two finite numbers, got {v}"),
        )
    };
    match v.as_array().map(|a| a.as_slice()) {
        Some([x, y]) => {
            let (x, y) = (x.as_f64().ok_or_else(bad)?, y.as_f64().ok_or_else(bad)?);
            if x.is_finite() && y.is_finite() {
                Ok(Vec2::new(x, y))
            } else {
                Err(bad())
            }
        }
        _ => Err(bad()),
    }
}

/// The point inside `poly` farthest from its boundary, on a raster (see the module docs),
/// heading 0. `None` when no raster cell lies inside.
pub fn widest_point(poly: &[Vec2]) -> Option<Pose> {
    let (mut lo, mut hi) = (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY));
    for p in poly {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let size = hi - lo;
    if !(size.x > 0.0 && size.y > 0.0) {
        return None;
    }
    // The cap holds for the padded raster, not just the area: for a long thin plan the "+ 1"
    // columns dominate, and a 6 m × 95 000 km plan used to get a 16-million-cell raster and
    // take seconds (found by the `houseexpo` fuzz target).
    let dims = |res: f64| {
        (
            (size.x / res).ceil() as usize + 1,
            (size.y / res).ceil() as usize + 1,
        )
    };
    let mut res = START_RASTER_M.max((size.x * size.y / START_RASTER_MAX_CELLS).sqrt());
    while {
        let (w, h) = dims(res);
        w.saturating_mul(h) as f64 > START_RASTER_MAX_CELLS
    } {
        res *= 1.25;
    }
    let (w, h) = dims(res);
    let centre =
        |c: usize, r: usize| lo + Vec2::new((c as f64 + 0.5) * res, (r as f64 + 0.5) * res);
    let mut mask = vec![false; w * h];
    // Scanline fill by cell centres (even–odd rule).
    let n = poly.len();
    let mut xs: Vec<f64> = Vec::new();
    for r in 0..h {
        let y = centre(0, r).y;
        xs.clear();
        for i in 0..n {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            if (a.y > y) != (b.y > y) {
                xs.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
            }
        }
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            let c0 = ((pair[0] - lo.x) / res - 0.5).ceil().max(0.0) as usize;
            let c1 = ((pair[1] - lo.x) / res - 0.5).floor();
            if c1 < 0.0 {
                continue;
            }
            for c in c0..=(c1 as usize).min(w - 1) {
                mask[r * w + c] = true;
            }
        }
    }
    // Block every cell a boundary edge passes through (sampled at a quarter cell).
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let steps = ((b - a).length() / (res * 0.25)).ceil().max(1.0) as usize;
        for k in 0..=steps {
            let p = a.lerp(b, k as f64 / steps as f64);
            let c = ((p.x - lo.x) / res).floor();
            let r = ((p.y - lo.y) / res).floor();
            if c >= 0.0 && r >= 0.0 && (c as usize) < w && (r as usize) < h {
                mask[r as usize * w + c as usize] = false;
            }
        }
    }
    let (c, r, _) = best_start_cell(&mask, w, h)?;
    let p = centre(c, r);
    polygon_contains(poly, p).then_some(Pose {
        position: p,
        heading_rad: 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widest_point_of_an_l_shape_is_in_the_big_arm() {
        let poly = [
            Vec2::new(0.0, 0.0),
            Vec2::new(6.0, 0.0),
            Vec2::new(6.0, 4.0),
            Vec2::new(1.0, 4.0),
            Vec2::new(1.0, 8.0),
            Vec2::new(0.0, 8.0),
        ];
        let p = widest_point(&poly).unwrap().position;
        assert!((p.y - 2.0).abs() < 0.1 && p.x > 1.9 && p.x < 4.1, "{p}");
    }
}
