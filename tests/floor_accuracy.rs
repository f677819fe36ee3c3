//! `examples/floor_accuracy.rs` on a few frames: the outlier frames are rejected and the walls
//! within 4 m are found within the acceptance bound (median relative error ≤ 2 %).

#[allow(dead_code)] // the example's `main` and report are not called here
#[path = "../examples/floor_accuracy.rs"]
mod floor_accuracy;

use vantage::explorer::vision::FloorBoundaryConfig;

#[test]
fn outliers_are_rejected_and_walls_found_within_two_percent() {
    let with_outliers =
        |i: usize, rng: &mut rand_chacha::ChaCha8Rng| floor_accuracy::frame_render(i, 1, rng);
    let t = &floor_accuracy::measure(60, 1, &with_outliers, &[FloorBoundaryConfig::default()])[0];
    assert_eq!(t.outliers, 9);
    assert_eq!(t.outliers_rejected, t.outliers);
    let median = vantage::stats::quantile(&t.score.relative_errors, 0.5).unwrap();
    assert!(median <= 0.02, "median relative error {median}");
    let rejected: usize = t.good_rejected.values().sum();
    assert!(
        rejected * 5 <= t.good,
        "{rejected} of {} good frames rejected",
        t.good
    );
}
