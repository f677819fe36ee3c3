//! Import speed: a synthetic 2000 × 1500-cell office raster (100 m × 75 m at 5 cm) through
//! `grid_to_scene`, and the office-plan generator at 500 rooms.

use criterion::{Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use vantage_geometry::Pose;
use vantage_scene::import::generate;
use vantage_scene::import::raster::{Cell, OccupancyGrid, RasterOptions, grid_to_scene};

/// Rooms of 80 × 60 cells with 2-cell walls, a 20-cell door in each wall, unknown outside a
/// 10-cell margin, and SLAM-like speckle.
fn office_grid(width: usize, height: usize) -> OccupancyGrid {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut cells = vec![Cell::Free; width * height];
    for r in 0..height {
        for c in 0..width {
            let margin = r < 10 || c < 10 || r >= height - 10 || c >= width - 10;
            let (rr, cc) = (r % 60, c % 80);
            let wall = (rr < 2 && !(30..50).contains(&cc)) || (cc < 2 && !(20..40).contains(&rr));
            cells[r * width + c] = if margin {
                Cell::Unknown
            } else if wall || rng.random_bool(0.001) {
                Cell::Occupied
            } else {
                Cell::Free
            };
        }
    }
    OccupancyGrid::new(
        "bench",
        width,
        height,
        cells,
        0.05,
        Pose::new(0.0, 0.0, 0.0),
    )
    .expect("valid grid")
}

fn bench(c: &mut Criterion) {
    let grid = office_grid(2000, 1500);
    let opts = RasterOptions::new(0.25);
    let mut group = c.benchmark_group("import");
    group.sample_size(10);
    group.bench_function("grid_to_scene_2000x1500", |b| {
        b.iter(|| grid_to_scene(black_box(&grid), "bench", "", "bench", &opts).expect("imports"))
    });
    group.bench_function("generate_500_rooms", |b| {
        b.iter(|| {
            generate::generate(black_box(7), 500)
                .and_then(|s| s.validated("bench", 0.25))
                .expect("valid")
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
