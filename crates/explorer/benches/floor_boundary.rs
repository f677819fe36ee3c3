//! One frame's floor-boundary extraction (the detector of `vision::floor_boundary`): the floor
//! model learned from the bottom rows, then every sampled column scanned up from the bottom, for
//! the default 64 rays and for all 320 columns. The frame is synthetic, 320 × 120 rows below
//! the horizon: a grey checkerboard floor (image-space tiles, 95 and 120 grey levels), a wall
//! whose base rises from 1 m on the right to 6 m on the left (so the scans run from a few rows
//! to most of the image), one coloured wall piece every 40 columns, deterministic noise.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vantage_explorer::observation::GroundPlane;
use vantage_explorer::vision::floor_boundary::detect_floor_boundary;
use vantage_explorer::vision::{CameraIntrinsics, FloorBoundaryConfig, FloorImage};

fn frame(k: &CameraIntrinsics, g: &GroundPlane) -> FloorImage {
    let rows = 120;
    let top = g.rows_below_horizon - (rows as f64 - 1.0);
    let mut pixels = Vec::with_capacity(k.width_px * rows);
    for i in 0..rows {
        for c in 0..k.width_px {
            let range_m = 6.0 - 5.0 * c as f64 / k.width_px as f64;
            let base = g.row_of_range(range_m, k.bearing_of_pixel(c as f64));
            let n = ((c * 7919 + i * 104_729) % 5) as u8;
            let px = if top + i as f64 > base {
                let tile = (i / 12 + c / 24) % 2;
                [if tile == 0 { 120 } else { 95 }; 3]
            } else {
                [[180, 99, 99], [90, 150, 100], [96, 110, 190]][(c / 40) % 3]
            };
            pixels.push(px.map(|v: u8| v.saturating_add(n)));
        }
    }
    FloorImage::new(k.width_px, rows, pixels).expect("sizes")
}

fn bench(c: &mut Criterion) {
    let k = CameraIntrinsics::default();
    let g = GroundPlane::default();
    let image = frame(&k, &g);
    for rays in [64, 320] {
        let config = FloorBoundaryConfig {
            rays,
            ..FloorBoundaryConfig::default()
        };
        let profile = detect_floor_boundary(&image, &k, &g, &config).expect("a trusted frame");
        assert_eq!(profile.rays().len(), rays);
        c.bench_function(&format!("floor_boundary_{rays}_rays"), |b| {
            b.iter(|| black_box(detect_floor_boundary(black_box(&image), &k, &g, &config)))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
