//! The peer strategies (frontier, nearest-frontier, random-walk) run every built-in scene to
//! their stopping rule, with a move cap, and never collide. Heavy: run with `--release`.

use vantage::run::{RunSpec, run};
use vantage_explorer::exploration::strategies::{self, StrategyOptions};
use vantage_explorer::exploration::{ExplorerConfig, Termination};
use vantage_scene::{builtin, load};

const MAX_MOVES: usize = 600;

fn check(strategy: &str) {
    for scene_name in builtin::NAMES {
        let explorer = ExplorerConfig::default();
        let scene = load(scene_name, explorer.robot.radius_m).expect("built-in scene");
        let mut spec = RunSpec::new(scene);
        spec.settings.max_moves = Some(MAX_MOVES);
        let mut s = strategies::build(strategy, &StrategyOptions::seeded(7)).expect("registered");
        let result = run(&spec, s.as_mut(), |_| {}).expect("run");
        let sum = &result.summary;
        println!(
            "{scene_name} / {strategy}: {} moves, {:.1} m, area {:.1} %, {:?}",
            sum.moves, sum.distance_m, sum.area_seen_pct, sum.terminated
        );
        assert_eq!(sum.collisions, 0, "{scene_name} / {strategy} collided");
        assert!(sum.moves <= MAX_MOVES);
        assert!(
            sum.distance_m.is_finite() && sum.area_seen_pct.is_finite(),
            "{scene_name} / {strategy}: non-finite numbers"
        );
        assert!(sum.moves > 0, "{scene_name} / {strategy} never moved");
        if strategy != "random-walk" {
            // Their decisions list the frontiers weighed (the replay's candidates), best first.
            let listed = result
                .moves
                .iter()
                .filter(|m| !m.scan && !m.decision.considered.is_empty())
                .count();
            assert!(listed > 0, "{scene_name} / {strategy}: no frontier listed");
            for m in &result.moves {
                let scores: Vec<f64> = m.decision.considered.iter().map(|c| c.score).collect();
                assert!(scores.windows(2).all(|w| w[0] >= w[1]), "{scores:?}");
            }
            // The frontier strategies must stop by their own rule (no frontier left), not by
            // the cap, and must see more than the initial scan did.
            assert_eq!(
                sum.terminated,
                Termination::Converged,
                "{scene_name} / {strategy}"
            );
            let scan = result
                .moves
                .iter()
                .take_while(|m| m.scan)
                .last()
                .map_or(0.0, |m| m.area_seen_pct);
            assert!(
                sum.area_seen_pct > scan + 5.0,
                "{scene_name} / {strategy}: {scan} → {}",
                sum.area_seen_pct
            );
        }
    }
}

#[test]
fn frontier_explores_every_builtin_scene_without_collisions() {
    check("frontier");
}

#[test]
fn nearest_frontier_explores_every_builtin_scene_without_collisions() {
    check("nearest-frontier");
}

#[test]
fn random_walk_stays_safe_on_every_builtin_scene() {
    check("random-walk");
}

#[test]
fn random_walk_is_deterministic_per_seed() {
    let scene = load("basic", ExplorerConfig::default().robot.radius_m).expect("scene");
    let mut spec = RunSpec::new(scene);
    spec.settings.max_moves = Some(30);
    let go = |seed| {
        let mut s =
            strategies::build("random-walk", &StrategyOptions::seeded(seed)).expect("registered");
        run(&spec, s.as_mut(), |_| {})
            .expect("run")
            .summary
            .distance_m
    };
    assert_eq!(go(3).to_bits(), go(3).to_bits());
    assert_ne!(go(3).to_bits(), go(4).to_bits());
}
