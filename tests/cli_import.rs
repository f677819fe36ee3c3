//! `vantage scene import`, `import-all` and `generate` end to end, on a map written here.

use std::process::Command;

fn vantage(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_vantage"))
        .args(args)
        .output()
        .expect("run vantage")
}

fn write_map(dir: &std::path::Path) {
    let (w, h) = (40usize, 30usize);
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    pgm.extend((0..w * h).map(|i| {
        let (c, r) = (i % w, i / w);
        if r < 2 || r >= h - 2 || c < 2 || c >= w - 2 {
            0u8
        } else {
            254
        }
    }));
    std::fs::write(dir.join("room.pgm"), pgm).unwrap();
    std::fs::write(
        dir.join("room.yaml"),
        "image: room.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
}

#[test]
fn import_writes_a_loadable_scene() {
    let dir = tempfile::tempdir().unwrap();
    write_map(dir.path());
    let out = dir.path().join("room.toml");
    let run = vantage(&[
        "scene",
        "import",
        dir.path().join("room.yaml").to_str().unwrap(),
        "--start",
        "1.0,0.75,90",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let scene = vantage::scene::load(out.to_str().unwrap(), 0.25).unwrap();
    assert!((scene.start.heading_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    assert!((scene.region_area_m2() - 1.8 * 1.3).abs() < 1e-9);
}

#[test]
fn bare_image_without_resolution_fails_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    write_map(dir.path());
    let run = vantage(&[
        "scene",
        "import",
        dir.path().join("room.pgm").to_str().unwrap(),
        "--out",
        dir.path().join("x.toml").to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.starts_with("error:") && stderr.contains("--resolution"),
        "{stderr}"
    );
    let ok = vantage(&[
        "scene",
        "import",
        dir.path().join("room.pgm").to_str().unwrap(),
        "--resolution",
        "0.05",
        "--out",
        dir.path().join("x.toml").to_str().unwrap(),
    ]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
}

#[test]
fn import_all_reports_and_generate_writes() {
    let dir = tempfile::tempdir().unwrap();
    write_map(dir.path());
    let report = dir.path().join("maps.md");
    let run = vantage(&[
        "scene",
        "import-all",
        dir.path().to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&report).unwrap();
    assert!(text.contains("1 of 1 maps import"), "{text}");
    let plan = dir.path().join("plan.toml");
    let run = vantage(&[
        "scene",
        "generate",
        "--seed",
        "3",
        "--rooms",
        "5",
        "--out",
        plan.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let scene = vantage::scene::load(plan.to_str().unwrap(), 0.25).unwrap();
    assert!(scene.description.contains("5 rooms"));
}
