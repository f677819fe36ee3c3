//! Property tests of the office-plan generator: every plan validates for a 0.25 m robot and
//! its whole region is reachable from the start.

use proptest::prelude::*;
use vantage_scene::import::generate::{self, connectivity};

const RADIUS_M: f64 = 0.25;

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn generated_plans_validate_and_are_connected(seed in any::<u64>(), rooms in 1usize..=14) {
        let scene = generate::generate(seed, rooms).unwrap();
        let scene = scene.validated("generated", RADIUS_M).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let c = connectivity(&scene, RADIUS_M, 0.1);
        prop_assert!(c.free_cells > 0);
        prop_assert_eq!(c.reached, c.free_cells, "unreachable cells in seed {} rooms {}", seed, rooms);
    }
}

#[test]
fn large_plans_validate() {
    for rooms in [100, 500] {
        let s = generate::generate(42, rooms)
            .unwrap()
            .validated("big", RADIUS_M)
            .unwrap();
        assert!(s.description.contains(&format!("{rooms} rooms")));
        assert!(s.segments().len() > rooms * 3, "walls for every room");
    }
}
