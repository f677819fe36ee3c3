//! The `oracle` bound (vantage_sim::oracle): on small scenes it sees ≥ 99 % of the available
//! area without a collision, and no strategy gets to 95 % on a shorter drive than it does on
//! the thesis' basic scene. Heavy: run with `--release`.

use vantage::bench::{BenchRecord, RunKey, run_one};
use vantage_sim::oracle;

fn record(scene: &str, strategy: &str) -> BenchRecord {
    let r = run_one(
        &RunKey {
            scene: scene.into(),
            strategy: strategy.into(),
            seed: 1,
        },
        2000,
    );
    println!(
        "{scene} / {strategy}: {} moves, {:.1} m, area {:.2} %, d95 {:?}, {} ({:.1} s)",
        r.moves, r.distance_m, r.area_seen_pct, r.distance_to_95, r.terminated, r.wall_s
    );
    assert!(r.error.is_none(), "{:?}", r.error);
    r
}

#[test]
fn oracle_covers_small_scenes_without_collisions() {
    for scene in ["basic", "hidden-room", "maze"] {
        let r = record(scene, oracle::NAME);
        assert_eq!(r.collisions, 0, "{scene}");
        assert!(r.area_seen_pct >= 99.0, "{scene}: {:.2} %", r.area_seen_pct);
        assert_eq!(r.terminated, "Converged", "{scene}: the tour ends the run");
    }
}

#[test]
fn oracle_is_a_bound_for_joint_on_the_basic_scene() {
    let o = record("basic", oracle::NAME);
    let j = record("basic", "joint");
    let (Some(od), Some(jd)) = (o.distance_to_95, j.distance_to_95) else {
        panic!(
            "both reach 95 %: oracle {:?}, joint {:?}",
            o.distance_to_95, j.distance_to_95
        );
    };
    assert!(od <= jd, "oracle {od:.1} m > joint {jd:.1} m to 95 %");
}
