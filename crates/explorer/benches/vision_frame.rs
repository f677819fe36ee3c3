//! One new frame of the vision map builder: edge detection on the five central scan lines,
//! the accumulator update for every pair of ~20 edges with the previous view's ~20, and peak
//! extraction (thesis §2.3–§2.6). The scene is synthetic: 41 coloured vertical stripes 0.15 m wide on a wall
//! 3 m away, seen from a camera sliding sideways 0.1 m per frame (so the stripes move across the
//! image as real corners would).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vantage_explorer::geometry::{Pose, Vec2};
use vantage_explorer::vision::camera::project;
use vantage_explorer::vision::{CameraIntrinsics, Mapper, MapperConfig, ScanLines};

/// Stripe boundaries on the wall y = 3 m, x from −3 to 3 m; colour of stripe i.
fn colour(i: usize) -> [u8; 3] {
    [
        (37 * i % 200 + 40) as u8,
        (91 * i % 200 + 30) as u8,
        (53 * i % 200 + 50) as u8,
    ]
}

fn render(k: &CameraIntrinsics, camera: &Pose, frame: u64) -> ScanLines {
    let boundaries: Vec<f64> = (0..41).map(|i| -3.0 + 0.15 * f64::from(i)).collect();
    let pixels_of: Vec<f64> = boundaries
        .iter()
        .map(|x| project(k, camera, Vec2::new(*x, 3.0), 0.01).unwrap_or(f64::NAN))
        .collect();
    let mut pixels = Vec::with_capacity(k.width_px * 5);
    for row in 0..5u64 {
        for c in 0..k.width_px {
            let stripe = pixels_of.iter().filter(|p| **p < c as f64).count();
            let mut px = colour(stripe);
            // A little deterministic noise.
            let n = ((c as u64 * 7919 + row * 104_729 + frame * 1_299_709) % 5) as u8;
            px[0] = px[0].saturating_add(n);
            pixels.push(px);
        }
    }
    ScanLines::new(k.width_px, 5, pixels).expect("sizes")
}

fn bench(c: &mut Criterion) {
    let k = CameraIntrinsics::default();
    let config = MapperConfig {
        correct_pose: false,
        ..MapperConfig::default()
    };
    let camera = |i: u64| Pose::new(-0.5 + 0.1 * i as f64, 0.0, std::f64::consts::FRAC_PI_2);
    // Warm the map with ten frames so the accumulator holds evidence.
    let mut mapper = Mapper::new(config);
    for i in 0..10 {
        mapper.process_frame(&render(&k, &camera(i), i), camera(i));
    }
    let next = render(&k, &camera(10), 10);
    let edges = vantage_explorer::vision::edges::detect_vertical_edges(&next, &config.edges);
    println!("edges in the benchmark frame: {}", edges.len());
    c.bench_function("vision_new_frame_20_edges", |b| {
        b.iter_batched(
            || mapper.clone(),
            |mut m| black_box(m.process_frame(black_box(&next), camera(10)).peaks),
            BatchSize::LargeInput,
        )
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
