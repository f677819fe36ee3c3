//! End-to-end tests of the importers on small maps written here, a table of malformed inputs,
//! and a sweep over the real maps in `../shared/data` (skipped when absent).

use std::path::{Path, PathBuf};
use vantage_geometry::Vec2;
use vantage_scene::import::{self, ImportOptions, houseexpo, raster, survey};
use vantage_scene::{format, load};

const RADIUS_M: f64 = 0.25;

/// A fresh temporary folder, removed on drop.
fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

/// An 8-bit binary PGM.
fn write_pgm(path: &Path, width: usize, height: usize, pixels: &[u8]) {
    let mut bytes = format!("P5\n{width} {height}\n255\n").into_bytes();
    bytes.extend_from_slice(pixels);
    std::fs::write(path, bytes).unwrap();
}

/// A room: `w × h` pixels of free (254) inside a 2-pixel occupied (0) border, and the left
/// `unknown_cols` columns unknown (205) instead of the border.
fn room_pixels(w: usize, h: usize, unknown_cols: usize) -> Vec<u8> {
    let mut px = vec![254u8; w * h];
    for r in 0..h {
        for c in 0..w {
            if c < unknown_cols {
                px[r * w + c] = 205;
            } else if r < 2 || r >= h - 2 || c >= w - 2 || (unknown_cols == 0 && c < 2) {
                px[r * w + c] = 0;
            }
        }
    }
    px
}

const YAML: &str = "image: room.pgm\nresolution: 0.05\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

#[test]
fn ros_pgm_map_imports_with_origin_and_walls_on_cell_edges() {
    let dir = tmp();
    write_pgm(
        &dir.path().join("room.pgm"),
        40,
        30,
        &room_pixels(40, 30, 2),
    );
    let yaml = dir.path().join("room.yaml");
    std::fs::write(&yaml, YAML).unwrap();
    let imported = import::import_path(&yaml, &ImportOptions::new(RADIUS_M)).unwrap();
    let s = &imported.scene;
    // Free cells are columns 2..38 and rows 2..28: 1.8 m × 1.3 m, the lower-left free corner at
    // origin + (2 cells, 2 cells). The unknown columns on the left bound it as a wall too.
    let (lo, hi) = s.bounds();
    assert!((lo - Vec2::new(1.1, -1.9)).length() < 1e-9, "{lo}");
    assert!((hi - Vec2::new(2.9, -0.6)).length() < 1e-9, "{hi}");
    assert!((s.region_area_m2() - 1.8 * 1.3).abs() < 1e-9);
    assert_eq!(s.walls.len(), 1);
    assert_eq!(s.segments().len(), 4);
    assert!(s.clearance(s.start.position) >= RADIUS_M);
    // Written and read back through our format.
    let again = format::parse_str(&format::to_toml(s), "again", "again", RADIUS_M).unwrap();
    assert_eq!(again.walls.len(), s.walls.len());
}

#[test]
fn negate_swaps_free_and_occupied() {
    let dir = tmp();
    let px: Vec<u8> = room_pixels(40, 30, 0).iter().map(|v| 255 - v).collect();
    write_pgm(&dir.path().join("room.pgm"), 40, 30, &px);
    let yaml = dir.path().join("room.yaml");
    std::fs::write(&yaml, YAML.replace("negate: 0", "negate: 1")).unwrap();
    let s = load(yaml.to_str().unwrap(), RADIUS_M).unwrap();
    assert!((s.region_area_m2() - 1.8 * 1.3).abs() < 1e-9);
}

#[test]
fn png_map_and_bare_image_load_through_format_load() {
    let dir = tmp();
    let png = dir.path().join("room.png");
    image::GrayImage::from_raw(40, 30, room_pixels(40, 30, 0))
        .unwrap()
        .save(&png)
        .unwrap();
    std::fs::write(
        dir.path().join("room.yaml"),
        YAML.replace("room.pgm", "room.png"),
    )
    .unwrap();
    let from_yaml = load(dir.path().join("room.yaml").to_str().unwrap(), RADIUS_M).unwrap();
    // The bare image at the same resolution: origin (0, 0) instead of (1, −2).
    let spec = format!("{}@0.05", png.display());
    let bare = load(&spec, RADIUS_M).unwrap();
    let shift = from_yaml.bounds().0 - bare.bounds().0;
    assert!((shift - Vec2::new(1.0, -2.0)).length() < 1e-9, "{shift}");
    // Without a resolution the error asks for one, and points at the YAML beside it.
    let e = load(png.to_str().unwrap(), RADIUS_M).unwrap_err();
    assert_eq!(e.field, "resolution");
    assert!(
        e.reason.contains("--resolution") && e.reason.contains("room.yaml"),
        "{e}"
    );
}

#[test]
fn houseexpo_plan_imports_whatever_the_key_order() {
    let dir = tmp();
    let json = dir.path().join("plan.json");
    // An L-shaped flat, closing vertex repeated, keys in an unusual order.
    std::fs::write(
        &json,
        r#"{"bbox": {"max": [6, 5], "min": [0, 0]}, "room_num": 2, "id": "abc",
            "verts": [[0, 0], [6, 0], [6, 3], [2, 3], [2, 5], [0, 5], [0, 0]]}"#,
    )
    .unwrap();
    let s = load(json.to_str().unwrap(), RADIUS_M).unwrap();
    assert_eq!(s.name, "plan");
    assert_eq!(s.region.len(), 6);
    assert!((s.region_area_m2() - 22.0).abs() < 1e-9);
    assert!(s.clearance(s.start.position) > 1.0, "start in the wide arm");
    assert!(s.description.contains("abc"));
}

#[test]
fn generated_scenes_load_by_name() {
    let a = load("generated:5", RADIUS_M).unwrap();
    let b = load("generated:5:8", RADIUS_M).unwrap();
    assert_eq!(a, b);
    let big = load("generated:5:40", RADIUS_M).unwrap();
    assert!(big.description.contains("40 rooms"));
}

/// How to build one malformed input: files to write (name, bytes) and the spec to load.
struct Case {
    what: &'static str,
    files: Vec<(&'static str, Vec<u8>)>,
    spec: &'static str,
    field: &'static str,
    reason: &'static str,
}

fn yaml_case(what: &'static str, yaml: String, field: &'static str, reason: &'static str) -> Case {
    let mut pgm = b"P5\n40 30\n255\n".to_vec();
    pgm.extend(room_pixels(40, 30, 0));
    Case {
        what,
        files: vec![("m.yaml", yaml.into_bytes()), ("room.pgm", pgm)],
        spec: "m.yaml",
        field,
        reason,
    }
}

fn json_case(what: &'static str, json: &str, field: &'static str, reason: &'static str) -> Case {
    Case {
        what,
        files: vec![("p.json", json.as_bytes().to_vec())],
        spec: "p.json",
        field,
        reason,
    }
}

#[test]
fn malformed_inputs_give_the_right_error() {
    let y = |from: &str, to: &str| YAML.replace(from, to);
    let drop = |key: &str| {
        YAML.lines()
            .filter(|l| !l.starts_with(key))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let all_occupied = {
        let mut v = b"P5\n8 8\n255\n".to_vec();
        v.extend([0u8; 64]);
        v
    };
    let narrow = {
        let mut v = b"P5\n8 8\n255\n".to_vec();
        v.extend((0..64).map(|i| if i / 8 == 4 { 254u8 } else { 0 }));
        v
    };
    let cases = vec![
        yaml_case("missing image", drop("image"), "image", "missing"),
        yaml_case(
            "missing resolution",
            drop("resolution"),
            "resolution",
            "missing",
        ),
        yaml_case("missing origin", drop("origin"), "origin", "missing"),
        yaml_case("missing negate", drop("negate"), "negate", "missing"),
        yaml_case(
            "missing free_thresh",
            drop("free_thresh"),
            "free_thresh",
            "missing",
        ),
        yaml_case(
            "negative resolution",
            y("0.05", "-0.05"),
            "resolution",
            "positive",
        ),
        yaml_case("zero resolution", y("0.05", "0"), "resolution", "positive"),
        yaml_case(
            "NaN resolution",
            y("0.05", ".nan"),
            "resolution",
            "positive",
        ),
        yaml_case(
            "text resolution",
            y("0.05", "fine"),
            "resolution",
            "must be a number",
        ),
        yaml_case(
            "two-number origin",
            y("[1.0, -2.0, 0.0]", "[1.0, -2.0]"),
            "origin",
            "three numbers",
        ),
        yaml_case(
            "infinite origin",
            y("[1.0, -2.0, 0.0]", "[.inf, -2.0, 0.0]"),
            "origin[0]",
            "finite",
        ),
        yaml_case("bad negate", y("negate: 0", "negate: 2"), "negate", "0, 1"),
        yaml_case(
            "threshold above 1",
            y("0.65", "1.5"),
            "occupied_thresh",
            "0 to 1",
        ),
        yaml_case(
            "thresholds swapped",
            y("0.196", "0.9"),
            "free_thresh",
            "above occupied_thresh",
        ),
        yaml_case(
            "bad mode",
            format!("{YAML}mode: fancy\n"),
            "mode",
            "trinary, scale or raw",
        ),
        yaml_case(
            "image not found",
            y("room.pgm", "nope.pgm"),
            "image",
            "not found",
        ),
        yaml_case("empty YAML", String::new(), "file", "empty"),
        yaml_case("not a mapping", "- 1\n- 2\n".into(), "file", "mapping"),
        yaml_case("YAML syntax", "image: [\n".into(), "file", "not valid YAML"),
        Case {
            what: "image not decodable",
            files: vec![
                ("m.yaml", YAML.into()),
                ("room.pgm", b"P5\nnonsense".to_vec()),
            ],
            spec: "m.yaml",
            field: "image",
            reason: "cannot decode",
        },
        Case {
            what: "no free space",
            files: vec![("m.yaml", YAML.into()), ("room.pgm", all_occupied)],
            spec: "m.yaml",
            field: "image",
            reason: "no free space",
        },
        Case {
            what: "free space narrower than the robot",
            files: vec![("m.yaml", YAML.into()), ("room.pgm", narrow)],
            spec: "m.yaml",
            field: "image",
            reason: "wide enough",
        },
        Case {
            what: "bare image, resolution not a number",
            files: vec![("i.pgm", b"P5\n1 1\n255\n\xfe".to_vec())],
            spec: "i.pgm@abc",
            field: "resolution",
            reason: "not a number",
        },
        Case {
            what: "bare image, resolution zero",
            files: vec![("i.pgm", b"P5\n1 1\n255\n\xfe".to_vec())],
            spec: "i.pgm@0",
            field: "resolution",
            reason: "positive",
        },
        Case {
            what: "bare image without resolution",
            files: vec![("i.pgm", b"P5\n1 1\n255\n\xfe".to_vec())],
            spec: "i.pgm",
            field: "resolution",
            reason: "--resolution",
        },
        json_case("JSON syntax", "{\"verts\": [", "file", "not valid JSON"),
        json_case("JSON not an object", "[1, 2]", "file", "object"),
        json_case("missing verts", r#"{"id": "x"}"#, "verts", "missing"),
        json_case("verts not a list", r#"{"verts": 3}"#, "verts", "list"),
        json_case(
            "two verts",
            r#"{"verts": [[0, 0], [1, 0]]}"#,
            "verts",
            "at least 3",
        ),
        json_case(
            "closed triangle is 2 verts",
            r#"{"verts": [[0, 0], [1, 0], [0, 0]]}"#,
            "verts",
            "at least 3",
        ),
        json_case(
            "vert not numbers",
            r#"{"verts": [[0, 0], [1, "a"], [1, 1]]}"#,
            "verts[1]",
            "two finite numbers",
        ),
        json_case(
            "vert with three numbers",
            r#"{"verts": [[0, 0], [1, 0, 0], [1, 1]]}"#,
            "verts[1]",
            "[x, y]",
        ),
        json_case(
            "bbox without min",
            r#"{"verts": [[0, 0], [4, 0], [4, 4]], "bbox": {"max": [4, 4]}}"#,
            "bbox.min",
            "[x, y]",
        ),
        json_case(
            "vertex outside bbox",
            r#"{"verts": [[0, 0], [4, 0], [4, 4]], "bbox": {"min": [0, 0], "max": [2, 2]}}"#,
            "verts[1]",
            "outside bbox",
        ),
        json_case(
            "self-intersecting",
            r#"{"verts": [[0, 0], [4, 4], [4, 0], [0, 4]]}"#,
            "region",
            "self-intersecting",
        ),
        json_case(
            "too small for the robot",
            r#"{"verts": [[0, 0], [0.3, 0], [0.3, 0.3], [0, 0.3]]}"#,
            "start.position",
            "radius",
        ),
    ];
    let mut failures = Vec::new();
    for case in &cases {
        let dir = tmp();
        for (name, bytes) in &case.files {
            std::fs::write(dir.path().join(name), bytes).unwrap();
        }
        let spec = dir.path().join(case.spec);
        let result = std::panic::catch_unwind(|| load(spec.to_str().unwrap(), RADIUS_M));
        match result {
            Err(_) => failures.push(format!("{}: panicked", case.what)),
            Ok(Ok(_)) => failures.push(format!("{}: loaded, expected an error", case.what)),
            Ok(Err(e)) => {
                let file_named = e.origin.contains(case.spec.split('@').next().unwrap_or(""));
                if e.field != case.field || !e.reason.contains(case.reason) || !file_named {
                    failures.push(format!(
                        "{}: got `{e}` (field {:?}), expected field {:?} with {:?}",
                        case.what, e.field, case.field, case.reason
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases wrong:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

#[test]
fn import_path_rejects_unknown_extension_by_name() {
    let e = import::import_path(Path::new("map.bmp"), &ImportOptions::new(RADIUS_M)).unwrap_err();
    assert_eq!(e.field, "file");
    assert!(e.reason.contains("unknown map format"));
}

#[test]
fn houseexpo_start_avoids_thin_notches() {
    // A 6 m × 4 m room split by a 1 cm thin notch wall from the bottom to y = 3.5 at x = 3:
    // the raster must see the notch, so the start is not on it.
    let verts = [
        [0.0, 0.0],
        [2.995, 0.0],
        [2.995, 3.5],
        [3.005, 3.5],
        [3.005, 0.0],
        [6.0, 0.0],
        [6.0, 4.0],
        [0.0, 4.0],
    ];
    let json = format!("{{\"verts\": {verts:?}}}");
    let s =
        houseexpo::parse_str(&json, "notch.json", "notch", &ImportOptions::new(RADIUS_M)).unwrap();
    assert!(s.clearance(s.start.position) > 1.0, "{:?}", s.start);
}

fn shared_data() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    dir.is_dir().then_some(dir)
}

#[test]
fn every_shared_map_imports_or_is_rejected_with_a_reason() {
    let Some(dir) = shared_data() else {
        println!("skipped: ../shared/data is absent (relative to the repository)");
        return;
    };
    let maps = survey::find_maps(&dir);
    assert!(!maps.is_empty(), "no maps found under {}", dir.display());
    let (mut ok, mut rejected) = (0, 0);
    let mut segments_max = (0, String::new());
    for path in &maps {
        // Bare images need a resolution; use the one the data's README suggests for Intel.
        let mut opts = ImportOptions::new(RADIUS_M);
        if import::MapFormat::of(path) == Some(import::MapFormat::RawImage) {
            opts.resolution_m = Some(0.05);
        }
        let result = std::panic::catch_unwind(|| import::import_path(path, &opts));
        match result {
            Err(_) => panic!("{}: the importer panicked", path.display()),
            Ok(Ok(imp)) => {
                ok += 1;
                let s = &imp.scene;
                assert!(s.clearance(s.start.position) >= RADIUS_M);
                assert!(s.in_region(s.start.position));
                if s.segments().len() > segments_max.0 {
                    segments_max = (s.segments().len(), path.display().to_string());
                }
            }
            Ok(Err(e)) => {
                rejected += 1;
                assert!(!e.reason.is_empty() && !e.field.is_empty(), "{e:?}");
                println!("rejected: {e}");
            }
        }
    }
    println!(
        "{} maps: {ok} imported, {rejected} rejected; most segments: {} ({})",
        maps.len(),
        segments_max.0,
        segments_max.1
    );
    // Without a resolution the Intel map is refused with a clear message.
    if let Some(intel) = maps.iter().find(|p| p.ends_with("radish_raw/intel.pgm")) {
        let e = import::import_path(intel, &ImportOptions::new(RADIUS_M)).unwrap_err();
        assert_eq!(e.field, "resolution");
    }
}

#[test]
fn speck_threshold_is_the_robot_radius_by_default() {
    // A 3 m × 2 m room with a 4-cell (0.2 m) block and a 6-cell (0.3 m) block.
    let (w, h) = (64, 44);
    let mut px = room_pixels(w, h, 0);
    for r in 10..14 {
        for c in 10..14 {
            px[r * w + c] = 0;
        }
    }
    for r in 20..26 {
        for c in 40..46 {
            px[r * w + c] = 0;
        }
    }
    let dir = tmp();
    write_pgm(&dir.path().join("room.pgm"), w, h, &px);
    std::fs::write(dir.path().join("room.yaml"), YAML).unwrap();
    let imp =
        import::import_path(&dir.path().join("room.yaml"), &ImportOptions::new(RADIUS_M)).unwrap();
    let report: raster::RasterReport = imp.raster.unwrap();
    assert_eq!(
        (report.holes_kept, report.specks_dropped),
        (1, 1),
        "{report:?}"
    );
}

#[test]
fn scale_mode_makes_translucent_pixels_unknown() {
    // An RGBA room, free everywhere inside an occupied border, but its right half translucent:
    // in scale mode that half is unknown, so the region is the left half only; in trinary mode
    // alpha joins the mean, and white at alpha 220 (mean 0.966, p = 0.034) is free.
    let (w, h) = (60u32, 30u32);
    let img = image::RgbaImage::from_fn(w, h, |c, r| {
        let border = r < 2 || r >= h - 2 || c < 2 || c >= w - 2;
        let alpha = if c >= 30 { 220 } else { 255 };
        if border {
            image::Rgba([0, 0, 0, 255])
        } else {
            image::Rgba([255, 255, 255, alpha])
        }
    });
    let dir = tmp();
    img.save(dir.path().join("room.png")).unwrap();
    let base = YAML.replace("room.pgm", "room.png");
    std::fs::write(
        dir.path().join("scale.yaml"),
        format!("{base}mode: scale\n"),
    )
    .unwrap();
    std::fs::write(dir.path().join("trinary.yaml"), &base).unwrap();
    let opts = ImportOptions::new(RADIUS_M);
    let scale = import::import_path(&dir.path().join("scale.yaml"), &opts)
        .unwrap()
        .scene;
    let trinary = import::import_path(&dir.path().join("trinary.yaml"), &opts)
        .unwrap()
        .scene;
    assert!(
        (scale.region_area_m2() - 28.0 * 26.0 * 0.0025).abs() < 1e-9,
        "{}",
        scale.region_area_m2()
    );
    assert!(
        (trinary.region_area_m2() - 56.0 * 26.0 * 0.0025).abs() < 1e-9,
        "{}",
        trinary.region_area_m2()
    );
}

#[test]
fn raw_mode_reads_percentages() {
    // Raw: 0 is free, 100 occupied, 255 unknown.
    let (w, h) = (40, 30);
    let px: Vec<u8> = room_pixels(w, h, 0)
        .iter()
        .map(|&v| match v {
            254 => 0,
            0 => 100,
            _ => 255,
        })
        .collect();
    let dir = tmp();
    write_pgm(&dir.path().join("room.pgm"), w, h, &px);
    std::fs::write(dir.path().join("room.yaml"), format!("{YAML}mode: raw\n")).unwrap();
    let s = load(dir.path().join("room.yaml").to_str().unwrap(), RADIUS_M).unwrap();
    assert!((s.region_area_m2() - 1.8 * 1.3).abs() < 1e-9);
}
