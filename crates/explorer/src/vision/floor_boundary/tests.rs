//! Hand-made floor images: a checkerboard floor seen through the ground plane, a coloured wall
//! above a known row in every column, the light scaled and seeded noise added.

use super::*;
use crate::observation::FloorReach;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// A 320 × 120 floor image: in column `c` the floor ends at the wall `range_of(c)` metres away
/// (`None`: no wall), the light scaled by `gain`, Gaussian noise of σ `noise`.
fn synthetic(
    range_of: impl Fn(usize) -> Option<f64>,
    gain: f64,
    noise: f64,
    seed: u64,
) -> FloorImage {
    synthetic_tiled(range_of, gain, noise, seed, 0.5, 0.0)
}

/// [`synthetic`] with square tiles `tile_m` wide, the pattern shifted `offset_m` to the left.
fn synthetic_tiled(
    range_of: impl Fn(usize) -> Option<f64>,
    gain: f64,
    noise: f64,
    seed: u64,
    tile_m: f64,
    offset_m: f64,
) -> FloorImage {
    let k = CameraIntrinsics::default();
    let g = GroundPlane::default();
    let rows = 120;
    let top = g.rows_below_horizon - (rows as f64 - 1.0);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let normal = Normal::new(0.0, noise).unwrap();
    let mut pixels = vec![[0u8; 3]; 320 * rows];
    for c in 0..320 {
        let bearing = k.bearing_of_pixel(c as f64);
        let wall_row = range_of(c).map_or(0.0, |r| g.row_of_range(r, bearing));
        // Wall colours change every 40 columns (hues of saturation 0.45–0.65).
        let wall = [
            [180.0, 99.0, 99.0],
            [90.0, 150.0, 100.0],
            [96.0, 110.0, 190.0],
            [170.0, 160.0, 80.0],
        ][(c / 40) % 4];
        for i in 0..rows {
            let v = top + i as f64;
            let colour = if v > wall_row {
                // The floor point imaged here: depth along the axis, offset to the right.
                let depth = g.focal_px * g.camera_height_m / v;
                let right = depth * k.normalised(c as f64) + offset_m;
                let tile = ((depth / tile_m).floor() as i64 + (right / tile_m).floor() as i64)
                    .rem_euclid(2);
                [if tile == 0 { 120.0 } else { 95.0 }; 3]
            } else {
                wall
            };
            pixels[i * 320 + c] = colour.map(|x: f64| {
                (x * gain + normal.sample(&mut rng))
                    .round()
                    .clamp(0.0, 255.0) as u8
            });
        }
    }
    FloorImage::new(320, rows, pixels).unwrap()
}

fn detect(image: &FloorImage, rays: usize) -> Result<Vec<ColumnBoundary>, FloorRejection> {
    let config = FloorBoundaryConfig {
        rays,
        ..FloorBoundaryConfig::default()
    };
    detect_column_boundaries(
        image,
        &CameraIntrinsics::default(),
        &GroundPlane::default(),
        &config,
    )
}

/// A wall from 1.2 m on the right to 5 m on the left.
fn slanted(c: usize) -> Option<f64> {
    Some(5.0 - 3.8 * c as f64 / 319.0)
}

#[test]
fn ranges_are_recovered_under_changing_light_and_noise() {
    let g = GroundPlane::default();
    for (seed, gain) in [(1, 1.0), (2, 0.6), (3, 1.5)] {
        let image = synthetic(slanted, gain, 2.0, seed);
        let found = detect(&image, 64).unwrap();
        assert_eq!(found.len(), 64);
        for b in &found {
            let truth = slanted(b.column).unwrap();
            let FloorReach::Wall { range_m, sigma_m } = b.ray.reach else {
                panic!("gain {gain}: column {} is {:?}", b.column, b.ray.reach);
            };
            // The boundary is quantised to half a row either way: one σ of eq F.3.
            let bound = 1.2 * g.range_sigma_m(truth, b.ray.bearing_in_camera_rad);
            assert!(
                (range_m - truth).abs() <= bound,
                "gain {gain}: column {} range {range_m} truth {truth} (σ {sigma_m})",
                b.column
            );
        }
    }
}

#[test]
fn rays_ascend_in_bearing_from_the_right_of_the_image() {
    let image = synthetic(slanted, 1.0, 2.0, 4);
    let profile = detect_floor_boundary(
        &image,
        &CameraIntrinsics::default(),
        &GroundPlane::default(),
        &FloorBoundaryConfig::default(),
    )
    .unwrap();
    assert_eq!(profile.rays().len(), 64);
    let found = detect(&image, 64).unwrap();
    assert_eq!(found[0].column, 317);
    assert_eq!(found[63].column, 2);
    assert!(found[0].ray.bearing_in_camera_rad < 0.0);
    assert_eq!(detect(&image, 1000).unwrap().len(), 320);
}

#[test]
fn near_walls_and_open_floor_are_told_apart() {
    // Left third: a wall 0.6 m away (it fills the column); middle: open floor (a wall 20 m
    // away, beyond the 6 m the plane reports); right: a wall at 2.5 m.
    let layout = |c: usize| match c {
        0..=105 => Some(0.6),
        106..=212 => Some(20.0),
        _ => Some(2.5),
    };
    let found = detect(&synthetic(layout, 1.1, 2.0, 5), 64).unwrap();
    for b in &found {
        let ok = match (b.column, b.ray.reach) {
            (0..=105, FloorReach::Near { .. }) => true,
            (106..=212, FloorReach::Open { range_m, .. }) => {
                (range_m - GroundPlane::default().max_range_m).abs() < 1e-12
            }
            (213.., FloorReach::Wall { range_m, .. }) => (range_m - 2.5).abs() < 0.05,
            _ => false,
        };
        assert!(ok, "column {}: {:?}", b.column, b.ray.reach);
    }
    // Floor everywhere, up to the horizon: the tile edges do not stop the scan.
    let open = detect(&synthetic(|_| None, 1.0, 2.0, 6), 320).unwrap();
    assert!(
        open.iter()
            .all(|b| matches!(b.ray.reach, FloorReach::Open { .. }))
    );
}

#[test]
fn a_tile_shade_the_bottom_rows_do_not_show_is_still_floor() {
    // 2 m tiles: the bottom rows (0.93–1 m ahead, 0.5 m either side) show one dark tile; the
    // bright one begins 2 m ahead, short of the wall at 4 m.
    let image = synthetic_tiled(|_| Some(4.0), 1.0, 2.0, 12, 2.0, -1.0);
    assert!((0..320).all(|c| image.pixel(119, c)[0] < 108));
    let g = GroundPlane::default();
    for b in detect(&image, 64).unwrap() {
        let FloorReach::Wall { range_m, .. } = b.ray.reach else {
            panic!("column {}: {:?}", b.column, b.ray.reach);
        };
        let bound = 1.2 * g.range_sigma_m(4.0, b.ray.bearing_in_camera_rad);
        assert!(
            (range_m - 4.0).abs() <= bound,
            "column {}: {range_m}",
            b.column
        );
    }
}

#[test]
fn frames_that_cannot_be_trusted_are_rejected() {
    let noisy = detect(&synthetic(slanted, 1.0, 30.0, 7), 64).unwrap_err();
    assert!(matches!(noisy, FloorRejection::Noisy { .. }), "{noisy:?}");
    let dark = detect(&synthetic(slanted, 0.25, 2.0, 8), 64).unwrap_err();
    assert!(matches!(dark, FloorRejection::TooDark { .. }), "{dark:?}");
    let bright = detect(&synthetic(slanted, 3.0, 2.0, 9), 64).unwrap_err();
    assert!(
        matches!(bright, FloorRejection::Overexposed { .. }),
        "{bright:?}"
    );
    let wall = detect(&synthetic(|_| Some(0.5), 1.0, 2.0, 10), 64).unwrap_err();
    assert!(
        matches!(wall, FloorRejection::TooLittleFloor { .. }),
        "{wall:?}"
    );
    assert!(
        [noisy, dark, bright, wall]
            .iter()
            .all(FloorRejection::is_untrusted_frame)
    );
}

#[test]
fn inputs_that_do_not_fit_are_errors() {
    let image = synthetic(slanted, 1.0, 2.0, 11);
    let narrow = CameraIntrinsics::from_fov(300, 1.0);
    assert_eq!(
        detect_column_boundaries(
            &image,
            &narrow,
            &GroundPlane::default(),
            &FloorBoundaryConfig::default()
        ),
        Err(FloorRejection::WidthMismatch {
            expected: 300,
            got: 320
        })
    );
    let taller = GroundPlane {
        rows_below_horizon: 139.5,
        ..GroundPlane::default()
    };
    let err = detect_column_boundaries(
        &image,
        &CameraIntrinsics::default(),
        &taller,
        &FloorBoundaryConfig::default(),
    )
    .unwrap_err();
    assert!(matches!(
        err,
        FloorRejection::RowsMismatch { rows: 120, .. }
    ));
    assert!(!err.is_untrusted_frame());
    assert_eq!(
        detect(&image, 0),
        Err(FloorRejection::InvalidConfig("rays"))
    );
    assert!(FloorImage::new(320, 120, vec![[0; 3]; 320 * 120 - 1]).is_err());
}

proptest::proptest! {
    #[test]
    fn any_image_gives_a_profile_or_a_reason_never_a_panic(
        width in 1usize..40,
        rows in 1usize..30,
        rays in 1usize..50,
        seed in 0u64..1000,
        palette in proptest::collection::vec(proptest::array::uniform3(0u8..=255), 1..4),
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let pixels = (0..width * rows)
            .map(|_| palette[rand::Rng::random_range(&mut rng, 0..palette.len())])
            .collect();
        let image = FloorImage::new(width, rows, pixels).unwrap();
        let k = CameraIntrinsics::from_fov(width, 1.0);
        let plane = GroundPlane {
            focal_px: k.ku_f_px,
            rows_below_horizon: rows as f64 - 0.5,
            ..GroundPlane::default()
        };
        let config = FloorBoundaryConfig { rays, ..FloorBoundaryConfig::default() };
        if let Ok(profile) = detect_floor_boundary(&image, &k, &plane, &config) {
            proptest::prop_assert_eq!(profile.rays().len(), rays.min(width));
        }
    }
}
