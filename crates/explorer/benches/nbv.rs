//! Speed of the next-best-viewpoint planner (thesis Ch 3): the closed-form opening optimum
//! (eq 3.32, target well under 1 µs), the numerical maximisation (target under 50 µs), and the
//! public entry points the explorer calls.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vantage_explorer::nbv::opening::OpeningGeometry;
use vantage_explorer::nbv::{
    Corner, CornerErrors, Opening, PoseErrors, WallSide, corner_viewpoint, opening_sigma_theta,
    opening_viewpoint, openings_viewpoint,
};
use vantage_geometry::Vec2;

fn benches(c: &mut Criterion) {
    let g = OpeningGeometry::from_bearings(80f64.to_radians(), 50f64.to_radians(), 10.0, 15.0);
    let robot = Vec2::new(1.0, 2.0);
    let opening = Opening {
        a: Vec2::new(-2.0, 13.0),
        b: Vec2::new(6.0, 13.0),
    };
    c.bench_function("opening closed form θ (eq 3.32)", |b| {
        b.iter(|| black_box(&g).closed_form_optimum(black_box(3.0)))
    });
    c.bench_function("opening_viewpoint (geometry + eq 3.32)", |b| {
        b.iter(|| opening_viewpoint(black_box(robot), black_box(&opening), black_box(2.0)))
    });
    c.bench_function("opening numerical maximum", |b| {
        b.iter(|| black_box(&g).numeric_optimum(black_box(3.0)))
    });
    let openings = [
        opening,
        Opening {
            a: Vec2::new(8.0, 4.0),
            b: Vec2::new(9.0, -1.0),
        },
        Opening {
            a: Vec2::new(-6.0, -2.0),
            b: Vec2::new(-7.0, 3.0),
        },
    ];
    c.bench_function("openings_viewpoint, 3 openings (eq 3.33)", |b| {
        b.iter(|| openings_viewpoint(black_box(robot), black_box(&openings), black_box(2.0)))
    });
    let corner = Corner {
        position: Vec2::new(4.0, 7.0),
        wall: Some(WallSide::Left),
    };
    c.bench_function("corner_viewpoint (eq 3.1)", |b| {
        b.iter(|| corner_viewpoint(black_box(robot), black_box(&corner), black_box(2.0)))
    });
    let pose = PoseErrors {
        sigma_x_m: 0.03,
        sigma_y_m: 0.03,
        sigma_heading_rad: 0.0,
    };
    let corners = [CornerErrors::default(); 2];
    c.bench_function("opening_sigma_theta (eq 3.41)", |b| {
        b.iter(|| opening_sigma_theta(black_box(robot), &opening, 2.0, &pose, &corners))
    });
}

criterion_group!(nbv, benches);
criterion_main!(nbv);
