//! `vantage render --mark-floor`: the floor boundary drawn on the picture.

mod common;

use common::vantage;

#[test]
fn the_floor_boundary_is_marked_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    // From the start of `basic` looking east: walls in view on every ray, none at arm's length.
    let args = [
        "render",
        "--scene",
        "basic",
        "--pose",
        "4.5,4,0",
        "--out",
        "v.png",
        "--mark-floor",
    ];
    let out = vantage(&args, dir.path());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("floor boundary: 64 rays"), "{text}");
    assert!(!text.contains(" 0 wall"), "{text}");
    assert!(dir.path().join("v.png").exists());
    // Facing a wall 0.3 m away: no floor in the bottom rows, the frame is rejected.
    let args = [
        "render",
        "--scene",
        "basic",
        "--pose",
        "0.3,5,180",
        "--out",
        "w.png",
        "--mark-floor",
    ];
    let out = vantage(&args, dir.path());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("floor boundary rejected"), "{text}");
}
