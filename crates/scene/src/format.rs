//! The scene file format (TOML, metres, degrees at the user's edge): reading it, with errors
//! that name the offending key, and writing it back.
//!
//! ```toml
//! name = "two-rooms"                 # optional; defaults to the file stem
//! description = "A door between two rooms"
//! region = [[0, 0], [8, 0], [8, 5], [0, 5]]   # explorable region: a simple polygon
//!
//! [start]
//! position = [1.0, 1.0]              # the robot's rotation centre
//! heading_deg = 0.0                  # anticlockwise from +x
//!
//! [[wall]]                           # a polyline; `closed = true` joins last to first
//! points = [[0, 0], [8, 0], [8, 5], [0, 5]]
//! closed = true
//!
//! [[wall]]
//! points = [[4, 0], [4, 2]]
//! ```
//!
//! Reading rejects, with the file, the field and the reason: unknown keys, wrong types and
//! non-finite numbers here, then everything [`crate::validate`] checks (walls with fewer than
//! two points or a zero-length piece, a missing or degenerate region, and a start pose outside
//! the region, inside a closed wall, or closer to a wall than the robot's radius).

use crate::error::SceneError;
use crate::scene::{Scene, Wall};
use crate::validate::validate;
use serde::Deserialize;
use std::path::Path;
use vantage_geometry::{Pose, Vec2};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    name: Option<String>,
    #[serde(default)]
    description: String,
    region: Option<Vec<[f64; 2]>>,
    start: Option<StartFile>,
    #[serde(default, rename = "wall")]
    walls: Vec<WallFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StartFile {
    position: [f64; 2],
    #[serde(default)]
    heading_deg: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WallFile {
    points: Vec<[f64; 2]>,
    #[serde(default)]
    closed: bool,
}

/// Reads and validates a scene file.
pub fn load_file(path: &Path, robot_radius_m: f64) -> Result<Scene, SceneError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::new(&origin, "file", format!("cannot read: {e}")))?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into());
    parse_str(&text, &origin, &stem, robot_radius_m)
}

/// Parses and validates scene TOML; `origin` names the source in errors, `default_name` is used
/// when the file has no `name`.
pub fn parse_str(
    text: &str,
    origin: &str,
    default_name: &str,
    robot_radius_m: f64,
) -> Result<Scene, SceneError> {
    let file: SceneFile = toml::from_str(text).map_err(|e| {
        let field = field_from_toml_error(&e, text);
        SceneError::new(origin, field, e.message().to_string() + &location(text, &e))
    })?;
    let region_raw = file.region.ok_or_else(|| {
        SceneError::new(
            origin,
            "region",
            "missing: a scene needs an explorable region polygon",
        )
    })?;
    let region = points(origin, "region", &region_raw)?;
    let start_raw = file
        .start
        .ok_or_else(|| SceneError::new(origin, "start", "missing: a scene needs a start pose"))?;
    let position = point(origin, "start.position", start_raw.position)?;
    if !start_raw.heading_deg.is_finite() {
        return Err(SceneError::new(
            origin,
            "start.heading_deg",
            "must be a finite number",
        ));
    }
    let mut walls = Vec::with_capacity(file.walls.len());
    for (i, w) in file.walls.iter().enumerate() {
        walls.push(Wall {
            points: points(origin, &format!("wall[{i}].points"), &w.points)?,
            closed: w.closed,
        });
    }
    let scene = Scene::new(
        file.name.unwrap_or_else(|| default_name.to_string()),
        file.description,
        walls,
        region,
        Pose {
            position,
            heading_rad: start_raw.heading_deg.to_radians(),
        },
    );
    validate(&scene, origin, robot_radius_m)?;
    Ok(scene)
}

/// Serialises a scene to the file format (so built-ins and imports can be saved and edited).
pub fn to_toml(scene: &Scene) -> String {
    use std::fmt::Write;
    let pts = |ps: &[Vec2]| {
        ps.iter()
            .map(|p| format!("[{}, {}]", fmt_num(p.x), fmt_num(p.y)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = String::new();
    let _ = writeln!(out, "name = {:?}", scene.name);
    let _ = writeln!(out, "description = {:?}", scene.description);
    let _ = writeln!(out, "region = [{}]\n", pts(&scene.region));
    let _ = writeln!(out, "[start]");
    let _ = writeln!(
        out,
        "position = [{}, {}]",
        fmt_num(scene.start.position.x),
        fmt_num(scene.start.position.y)
    );
    let _ = writeln!(
        out,
        "heading_deg = {}\n",
        fmt_num(scene.start.heading_rad.to_degrees())
    );
    for w in &scene.walls {
        let _ = writeln!(out, "[[wall]]\npoints = [{}]", pts(&w.points));
        if w.closed {
            let _ = writeln!(out, "closed = true");
        }
        out.push('\n');
    }
    out
}

fn fmt_num(v: f64) -> String {
    let r = (v * 1e6).round() / 1e6;
    if r.fract().abs() < 1e-12 {
        format!("{r:.1}")
    } else {
        format!("{r}")
    }
}

fn point(origin: &str, field: &str, p: [f64; 2]) -> Result<Vec2, SceneError> {
    if p[0].is_finite() && p[1].is_finite() {
        Ok(Vec2::new(p[0], p[1]))
    } else {
        Err(SceneError::new(
            origin,
            field,
            format!(
                "coordinates must be finite numbers, got [{}, {}]",
                p[0], p[1]
            ),
        ))
    }
}

fn points(origin: &str, field: &str, ps: &[[f64; 2]]) -> Result<Vec<Vec2>, SceneError> {
    ps.iter()
        .enumerate()
        .map(|(i, p)| point(origin, &format!("{field}[{i}]"), *p))
        .collect()
}

fn location(text: &str, e: &toml::de::Error) -> String {
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!(" (line {line})")
        }
        None => String::new(),
    }
}

fn field_from_toml_error(e: &toml::de::Error, text: &str) -> String {
    let msg = e.message();
    for prefix in ["unknown field `", "missing field `"] {
        if let Some(rest) = msg.strip_prefix(prefix)
            && let Some(end) = rest.find('`')
        {
            return rest[..end].to_string();
        }
    }
    e.span()
        .and_then(|span| key_at(text, span.start))
        .unwrap_or_else(|| "file".into())
}

/// The dotted key whose value starts at byte `offset` of a scene file — `start.position`,
/// `wall[2].points` — read off the line's `key =` and the table header above it (`[start]`,
/// the n-th `[[wall]]`), so that a type error names its field. `None` when the offset is not
/// in a `key = value` line (a syntax error, a header).
fn key_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let line_start = text.get(..offset)?.rfind('\n').map_or(0, |i| i + 1);
    let (key, _) = text.get(line_start..offset)?.split_once('=')?;
    let key = key.trim();
    if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return None;
    }
    let mut table: Option<String> = None;
    let mut walls = 0usize;
    for line in text.get(..line_start)?.lines() {
        let line = line.trim();
        if let Some(name) = line.strip_prefix("[[").and_then(|l| l.strip_suffix("]]")) {
            let name = name.trim();
            if name == "wall" {
                table = Some(format!("wall[{walls}]"));
                walls += 1;
            } else {
                table = Some(name.to_string());
            }
        } else if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            table = Some(name.trim().to_string());
        }
    }
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
region = [[0, 0], [6, 0], [6, 4], [0, 4]]
[start]
position = [1.0, 1.0]
heading_deg = 90
[[wall]]
points = [[0, 0], [6, 0], [6, 4], [0, 4]]
closed = true
[[wall]]
points = [[3, 0], [3, 2.5]]
"#;

    fn parse(text: &str) -> Result<Scene, SceneError> {
        parse_str(text, "test.toml", "test", 0.25)
    }

    #[test]
    fn good_file_loads_and_round_trips() {
        let s = parse(GOOD).unwrap();
        assert_eq!(s.walls.len(), 2);
        assert_eq!(s.segments().len(), 5);
        assert_eq!(s.vertices().len(), 6);
        let again = parse(&to_toml(&s)).unwrap();
        assert_eq!(again.walls, s.walls);
        assert!((again.start.heading_rad - s.start.heading_rad).abs() < 1e-9);
    }

    fn expect_err(text: &str, field: &str, reason_part: &str) {
        let e = parse(text).unwrap_err();
        assert_eq!(e.origin, "test.toml");
        assert!(
            e.field.contains(field),
            "field {:?} should name {field:?} ({e})",
            e.field
        );
        assert!(
            e.reason.contains(reason_part),
            "reason {:?} should contain {reason_part:?}",
            e.reason
        );
    }

    #[test]
    fn unknown_key_is_named() {
        expect_err(
            &GOOD.replace("heading_deg = 90", "heading_deg = 90\nspeed = 3"),
            "speed",
            "unknown field",
        );
    }

    #[test]
    fn non_finite_numbers_are_rejected() {
        expect_err(
            &GOOD.replace("[3, 2.5]", "[3, nan]"),
            "wall[1].points[1]",
            "finite",
        );
        expect_err(
            &GOOD.replace("heading_deg = 90", "heading_deg = inf"),
            "start.heading_deg",
            "finite",
        );
    }

    #[test]
    fn zero_length_wall_is_rejected() {
        expect_err(
            &GOOD.replace("[[3, 0], [3, 2.5]]", "[[3, 0], [3, 0]]"),
            "wall[1].points[1]",
            "zero-length",
        );
    }

    #[test]
    fn start_problems_are_rejected() {
        expect_err(
            &GOOD.replace("position = [1.0, 1.0]", "position = [2.9, 1.0]"),
            "start.position",
            "radius",
        );
        expect_err(
            &GOOD.replace("position = [1.0, 1.0]", "position = [9.0, 1.0]"),
            "start.position",
            "outside",
        );
        let boxed = GOOD.replace(
            "[[wall]]\npoints = [[3, 0], [3, 2.5]]",
            "[[wall]]\npoints = [[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]]\nclosed = true",
        );
        expect_err(&boxed, "start.position", "inside closed wall[1]");
    }

    #[test]
    fn missing_region_is_rejected() {
        expect_err(
            &GOOD.replace("region = [[0, 0], [6, 0], [6, 4], [0, 4]]", ""),
            "region",
            "missing",
        );
        expect_err(
            &GOOD.replace(
                "region = [[0, 0], [6, 0], [6, 4], [0, 4]]",
                "region = [[0, 0], [6, 4], [6, 0], [0, 4]]",
            ),
            "region",
            "self-intersecting",
        );
    }

    #[test]
    fn type_error_names_the_field() {
        expect_err(
            &GOOD.replace("position = [1.0, 1.0]", "position = \"here\""),
            "start.position",
            "invalid type",
        );
        expect_err(
            &GOOD.replace("[[3, 0], [3, 2.5]]", "[[3, 0], [3, \"x\"]]"),
            "wall[1].points",
            "invalid type",
        );
        expect_err(
            &GOOD.replace("region = [[0, 0],", "region = 5 #"),
            "region",
            "",
        );
    }

    #[test]
    fn coordinates_beyond_range_are_rejected() {
        expect_err(
            &GOOD.replace("[3, 2.5]", "[3, 1e300]"),
            "wall[1].points[1]",
            "within",
        );
        let huge = GOOD.replace("[6, 0], [6, 4]", "[6e300, 0], [6e300, 4]");
        expect_err(&huge, "region[1]", "check the units");
    }

    #[test]
    fn syntax_error_names_the_line() {
        let e = parse("region = [[0, 0]\n[start\n").unwrap_err();
        assert!(e.reason.contains("line"), "{e}");
    }
}
