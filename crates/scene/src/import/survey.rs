//! A folder of maps at once: find every importable file, import each, and report the outcome.
//!
//! `vantage scene import-all` and the benchmark's directory suites use this to see which real
//! maps a folder holds and how each fares; [`survey_markdown`] writes the report kept as
//! `docs/maps.md`.

use super::options::ImportOptions;
use super::{MapFormat, import_path, ros};
use crate::error::SceneError;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One map in a survey of a folder.
#[derive(Debug, Clone)]
pub struct SurveyRow {
    /// The sub-folder (set) the map is in.
    pub set: String,
    /// The file.
    pub path: PathBuf,
    /// Wall-clock import time, milliseconds (a measurement for reports, never asserted).
    pub millis: f64,
    /// The result.
    pub outcome: Result<SurveyOk, SceneError>,
}

/// A map that imported.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveyOk {
    /// Closed walls (outer boundary + obstacles).
    pub walls: usize,
    /// Wall segments.
    pub segments: usize,
    /// Region area, m².
    pub region_area_m2: f64,
    /// Width and height of the scene's bounds, metres.
    pub extent_m: (f64, f64),
    /// Free / occupied / unknown cells, for raster maps.
    pub counts: Option<(usize, usize, usize)>,
    /// Obstacles dropped as speckle, for raster maps.
    pub specks_dropped: usize,
    /// Pieces of the region put back to the exact staircase to keep it simple (raster maps).
    pub restored_pieces: usize,
}

/// Every importable file under `dir` (recursively, sorted): YAML and JSON files, and images
/// that no YAML in their folder names.
pub fn find_maps(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        let mut files: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        files.sort();
        let mut referenced: Vec<PathBuf> = Vec::new();
        for f in &files {
            if MapFormat::of(f) == Some(MapFormat::RosYaml)
                && let Ok(text) = std::fs::read_to_string(f)
                && let Ok(y) = ros::parse_yaml(&text, "", &d)
            {
                referenced.push(y.image);
            }
        }
        for f in files {
            if f.is_dir() {
                stack.push(f);
            } else if match MapFormat::of(&f) {
                Some(MapFormat::RawImage) => !referenced.contains(&f),
                Some(_) => true,
                None => false,
            } {
                out.push(f);
            }
        }
    }
    out.sort();
    out
}

/// Imports every map under `dir` ([`find_maps`]) and records the outcome and time of each.
pub fn survey(dir: &Path, opts: &ImportOptions) -> Vec<SurveyRow> {
    find_maps(dir)
        .into_iter()
        .map(|path| {
            let set = path
                .parent()
                .and_then(|p| p.strip_prefix(dir).ok())
                .map(|p| p.display().to_string())
                .filter(|s| !s.is_empty())
                .unwrap_or_else(|| ".".into());
            let t0 = Instant::now();
            let outcome = import_path(&path, opts).map(|imp| {
                let (lo, hi) = imp.scene.bounds();
                SurveyOk {
                    walls: imp.scene.walls.len(),
                    segments: imp.scene.segments().len(),
                    region_area_m2: imp.scene.region_area_m2(),
                    extent_m: (hi.x - lo.x, hi.y - lo.y),
                    counts: imp.raster.as_ref().map(|r| r.counts),
                    specks_dropped: imp.raster.as_ref().map_or(0, |r| r.specks_dropped),
                    restored_pieces: imp.raster.as_ref().map_or(0, |r| r.restored_pieces),
                }
            });
            SurveyRow {
                set,
                path,
                millis: t0.elapsed().as_secs_f64() * 1e3,
                outcome,
            }
        })
        .collect()
}

/// How the maps were imported, for the report.
const REPORT_METHOD: &str = "\
Each ROS map is read with nav2's pixel semantics (`p = (255 − v)/255`, occupied above
`occupied_thresh`, free below `free_thresh`, otherwise unknown). The largest 4-connected free
component becomes the explorable region; its whole boundary — against occupied cells, unknown
cells and the image edge — becomes walls, so unknown stays opaque. Holes in it smaller than the
robot's radius (0.25 m) on both sides are dropped as speckle; boundaries are simplified by
Ramer–Douglas–Peucker at 1 cell, and any piece of the region's outline that would then touch or
cross itself is kept exact. The start is the free cell farthest from every wall. HouseExpo plans
are their boundary polygon, as given. Bare images without YAML need `--resolution`. Details:
`vantage_scene::import` (rustdoc).

Columns: *size* is the scene's bounding box; *walls* are closed polylines (the outline plus one
per obstacle kept); *segments* are the straight wall pieces a simulated camera tests against;
*specks dropped* are obstacles smaller than the robot filled in; *time* is the wall-clock time of
the import (read, trace, simplify, validate) on the machine that wrote this file.
";

/// A Markdown report of a survey: a table per set, then totals. `command` is printed as the way
/// to reproduce it.
pub fn survey_markdown(rows: &[SurveyRow], command: &str) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let ok = rows.iter().filter(|r| r.outcome.is_ok()).count();
    let _ = writeln!(out, "# Real maps as Vantage scenes\n");
    let _ = writeln!(
        out,
        "Generated by `{command}` (release build); do not edit by hand.\n"
    );
    out.push_str(REPORT_METHOD);
    let _ = writeln!(
        out,
        "\n## Summary\n\n{ok} of {} maps import; {} are rejected with the reason shown.\n",
        rows.len(),
        rows.len() - ok
    );
    let kinds = [
        ("ROS-style maps (YAML + image, or a bare image)", false),
        ("HouseExpo plans", true),
    ];
    for (label, json) in kinds {
        let of_kind: Vec<&SurveyRow> = rows
            .iter()
            .filter(|r| (MapFormat::of(&r.path) == Some(MapFormat::HouseExpo)) == json)
            .collect();
        let kind_ok = of_kind.iter().filter(|r| r.outcome.is_ok()).count();
        let _ = writeln!(out, "- {label}: {kind_ok} of {} import", of_kind.len());
    }
    if rows.iter().any(|r| {
        r.outcome
            .as_ref()
            .is_err_and(|e| e.field == "resolution" && e.reason.contains("bare image"))
    }) {
        let _ = writeln!(
            out,
            "- bare images are refused without a resolution (it cannot be guessed); \
             `--resolution M` imports them at an assumed scale"
        );
    }
    out.push('\n');
    let mut largest: Vec<(&SurveyRow, &SurveyOk)> = rows
        .iter()
        .filter_map(|r| r.outcome.as_ref().ok().map(|s| (r, s)))
        .collect();
    largest.sort_by(|a, b| {
        b.1.extent_m
            .0
            .max(b.1.extent_m.1)
            .total_cmp(&a.1.extent_m.0.max(a.1.extent_m.1))
    });
    let _ = writeln!(out, "### The largest maps (by longest side)\n");
    let _ = writeln!(
        out,
        "| map | size (m) | segments | time (ms) |\n|---|---|---|---|"
    );
    for (r, s) in largest.iter().take(8) {
        let _ = writeln!(
            out,
            "| {}/{} | {:.1} × {:.1} | {} | {:.0} |",
            r.set,
            r.path
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default(),
            s.extent_m.0,
            s.extent_m.1,
            s.segments,
            r.millis
        );
    }
    let _ = writeln!(out, "\n## Per set\n");
    let mut sets: Vec<&str> = rows.iter().map(|r| r.set.as_str()).collect();
    sets.dedup();
    for set in sets {
        let in_set: Vec<&SurveyRow> = rows.iter().filter(|r| r.set == set).collect();
        let set_ok = in_set.iter().filter(|r| r.outcome.is_ok()).count();
        let _ = writeln!(out, "### `{set}` ({set_ok} of {} import)\n", in_set.len());
        let _ = writeln!(
            out,
            "| map | result | size (m) | region (m²) | walls | segments | specks dropped | time (ms) |"
        );
        let _ = writeln!(out, "|---|---|---|---|---|---|---|---|");
        for r in in_set {
            let file = r
                .path
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            match &r.outcome {
                Ok(s) => {
                    let note = if s.restored_pieces > 0 {
                        format!(" ({} region pieces kept exact)", s.restored_pieces)
                    } else {
                        String::new()
                    };
                    let _ = writeln!(
                        out,
                        "| {file} | ok{note} | {:.1} × {:.1} | {:.0} | {} | {} | {} | {:.0} |",
                        s.extent_m.0,
                        s.extent_m.1,
                        s.region_area_m2,
                        s.walls,
                        s.segments,
                        s.specks_dropped,
                        r.millis
                    );
                }
                Err(e) => {
                    let reason = format!("{}: {}", e.field, e.reason).replace('|', "\\|");
                    let _ = writeln!(
                        out,
                        "| {file} | **rejected**: {reason} | | | | | | {:.0} |",
                        r.millis
                    );
                }
            }
        }
        out.push('\n');
    }
    out
}
