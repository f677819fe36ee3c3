//! Property tests of the raster importer on random grids: it never panics, and whatever it
//! accepts is a valid scene whose region is a simple polygon holding the start.

use proptest::prelude::*;
use vantage_geometry::Pose;
use vantage_scene::import::raster::{Cell, OccupancyGrid, RasterOptions, grid_to_scene};

fn cell_strategy() -> impl Strategy<Value = Cell> {
    prop_oneof![40 => Just(Cell::Free), 3 => Just(Cell::Occupied), 1 => Just(Cell::Unknown)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_grids_import_or_fail_cleanly(
        w in 3usize..28,
        h in 3usize..28,
        cells in prop::collection::vec(cell_strategy(), 28 * 28),
        yaw in -3.0f64..3.0,
    ) {
        let cells = cells[..w * h].to_vec();
        let grid = OccupancyGrid::new("random", w, h, cells, 0.1, Pose::new(-1.0, 2.0, yaw)).unwrap();
        let radius = 0.05;
        match grid_to_scene(&grid, "random", "", "random", &RasterOptions::new(radius)) {
            Ok((scene, report)) => {
                prop_assert!(scene.in_region(scene.start.position));
                prop_assert!(scene.clearance(scene.start.position) >= radius);
                prop_assert!(report.chosen_cells > 0);
                // The region never exceeds the map.
                prop_assert!(scene.region_area_m2() <= (w * h) as f64 * 0.01 + 1e-9);
            }
            Err(e) => {
                prop_assert_eq!(e.origin.as_str(), "random");
                prop_assert!(!e.reason.is_empty());
            }
        }
    }
}

/// The property above is not vacuous: with the same mix of cells, most random grids import.
#[test]
fn most_random_grids_import() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let mut accepted = 0;
    for _ in 0..200 {
        let (w, h) = (rng.random_range(3..28), rng.random_range(3..28));
        let cells = (0..w * h)
            .map(|_| match rng.random_range(0..44) {
                0..40 => Cell::Free,
                40..43 => Cell::Occupied,
                _ => Cell::Unknown,
            })
            .collect();
        let grid = OccupancyGrid::new("r", w, h, cells, 0.1, Pose::new(0.0, 0.0, 0.0)).unwrap();
        if grid_to_scene(&grid, "r", "", "r", &RasterOptions::new(0.05)).is_ok() {
            accepted += 1;
        }
    }
    assert!(accepted > 100, "only {accepted} of 200 imported");
}
