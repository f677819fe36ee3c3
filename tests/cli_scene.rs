//! `vantage scenes`, `vantage scene show|export`, and the errors for bad scene files.

mod common;

use common::{assert_clean_failure, vantage};

#[test]
fn builtins_list_and_draw() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(&["scenes"], dir.path());
    let text = String::from_utf8_lossy(&out.stdout);
    for name in ["basic", "hidden-room", "complex", "maze"] {
        assert!(text.contains(name), "{text}");
        let png = format!("{name}.png");
        let out = vantage(&["scene", "show", name, "--out", &png], dir.path());
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(std::fs::metadata(dir.path().join(&png)).unwrap().len() > 1000);
    }
}

#[test]
fn exported_scene_loads_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = vantage(
        &["scene", "export", "complex", "--out", "complex.toml"],
        dir.path(),
    );
    assert!(out.status.success());
    let out = vantage(
        &[
            "explore",
            "--scene",
            "complex.toml",
            "--strategy",
            "scan-only",
            "--out",
            "r",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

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

#[test]
fn bad_scene_files_name_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let cases: &[(&str, String, &[&str])] = &[
        (
            "unknown.toml",
            GOOD.replace("heading_deg = 90", "heading_deg = 90\ncolour = 3"),
            &["unknown.toml", "colour", "unknown field"],
        ),
        (
            "nan.toml",
            GOOD.replace("[3, 2.5]", "[3, nan]"),
            &["nan.toml", "wall[1].points[1]", "finite"],
        ),
        (
            "inf.toml",
            GOOD.replace("heading_deg = 90", "heading_deg = -inf"),
            &["inf.toml", "start.heading_deg"],
        ),
        (
            "zero.toml",
            GOOD.replace("[[3, 0], [3, 2.5]]", "[[3, 1], [3, 1]]"),
            &["zero.toml", "wall[1].points[1]", "zero-length"],
        ),
        (
            "close.toml",
            GOOD.replace("position = [1.0, 1.0]", "position = [3.1, 1.0]"),
            &["close.toml", "start.position", "radius"],
        ),
        (
            "outside.toml",
            GOOD.replace("position = [1.0, 1.0]", "position = [7.0, 1.0]"),
            &["outside.toml", "start.position", "outside"],
        ),
        (
            "noregion.toml",
            GOOD.replace("region = [[0, 0], [6, 0], [6, 4], [0, 4]]", ""),
            &["noregion.toml", "region", "missing"],
        ),
        (
            "syntax.toml",
            "region = [[0, 0]\n[start".to_string(),
            &["syntax.toml"],
        ),
        (
            "onepoint.toml",
            GOOD.replace("[[3, 0], [3, 2.5]]", "[[3, 0]]"),
            &["onepoint.toml", "wall[1].points", "at least 2"],
        ),
    ];
    for (name, text, needles) in cases {
        std::fs::write(dir.path().join(name), text).unwrap();
        let out = vantage(&["explore", "--scene", name, "--out", "r"], dir.path());
        assert_clean_failure(&out, needles);
        let out = vantage(&["scene", "show", name, "--out", "x.png"], dir.path());
        assert_clean_failure(&out, needles);
    }
    assert!(
        !dir.path().join("x.png").exists(),
        "no picture for a rejected scene"
    );
}
