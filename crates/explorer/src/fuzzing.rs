//! Entry point shared by the world-map fuzz target (`fuzz/fuzz_targets/world_map.rs`, run with
//! `cargo +nightly fuzz run world_map`) and the corpus replay test (`crates/sim/tests/fuzz_corpus.rs`), so
//! that CI replays every kept input through exactly the code the fuzzer exercised.
//!
//! [`world_map`] reads the bytes as a little program of map operations — views with arbitrary
//! observations, body paths, queries — and runs it on a fresh [`WorldMap`], checking after every
//! step the map's invariants:
//! - the mesh is a valid triangulation holding every feature (Euler's formula, every id mapped);
//! - the construction lines are exactly the mesh edges, each with Co in [0, 1];
//! - every feature has a finite position and anchor, a finite covariance, Cf in [0, 1] and
//!   S ≥ V (it was in view at least every time it was observed);
//! - rejected input (`Err`) leaves the map as it was.
//!
//! Coordinates come from 16-bit integers times a per-program scale (1 mm to 1 m per unit), so
//! short programs reach duplicate, collinear and nearly coincident features as easily as
//! spread-out ones; one operation takes raw `f64` bits to reach huge and non-finite values.

use crate::world_map::{FeatureObservation, WorldMap, WorldMapConfig};
use vantage_geometry::{Pose, Vec2};

/// Most operations one program runs (keeps each fuzz input fast).
pub const MAX_OPS: usize = 64;

/// Most observations in one view.
pub const MAX_OBSERVATIONS: usize = 16;

/// Scales (metres per coordinate unit) a program may choose with its first byte.
pub const SCALES_M: [f64; 4] = [0.001, 0.01, 0.1, 1.0];

/// Variances (m²) an observation may choose, including degenerate ones (zero, negative, huge).
pub const VARIANCES_M2: [f64; 8] = [1e-4, 0.0, 1e-6, 1e-2, 1.0, 1e6, -1e-4, 1e-12];

struct Bytes<'a> {
    data: &'a [u8],
}

impl Bytes<'_> {
    fn u8(&mut self) -> Option<u8> {
        let (&b, rest) = self.data.split_first()?;
        self.data = rest;
        Some(b)
    }
    fn i16(&mut self) -> Option<i16> {
        Some(i16::from_le_bytes([self.u8()?, self.u8()?]))
    }
    fn f64_bits(&mut self) -> Option<f64> {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.u8()?;
        }
        Some(f64::from_le_bytes(b))
    }
}

/// Runs the bytes as a program of world-map operations, panicking on a broken invariant (see
/// the module docs).
pub fn world_map(data: &[u8]) {
    let mut bytes = Bytes { data };
    let Some(scale_pick) = bytes.u8() else {
        return;
    };
    let scale = SCALES_M[usize::from(scale_pick) % SCALES_M.len()];
    let mut map = WorldMap::new(WorldMapConfig::default());
    let trace = std::env::var_os("VANTAGE_FUZZ_TRACE").is_some();
    for _ in 0..MAX_OPS {
        let Some(op) = bytes.u8() else {
            break;
        };
        if step(&mut map, &mut bytes, op, scale, trace).is_none() {
            break; // ran out of bytes mid-operation
        }
        if trace {
            let features: Vec<_> = map.features().iter().map(|f| f.position).collect();
            eprintln!("  features {features:?}, mesh {}", map.mesh().len());
        }
        check_map(&map);
    }
}

fn step(map: &mut WorldMap, b: &mut Bytes<'_>, op: u8, scale: f64, trace: bool) -> Option<()> {
    let point = |b: &mut Bytes<'_>| -> Option<Vec2> {
        Some(Vec2::new(
            f64::from(b.i16()?) * scale,
            f64::from(b.i16()?) * scale,
        ))
    };
    match op % 4 {
        0 | 1 => {
            let camera = point(b)?;
            let heading = f64::from(b.u8()?) / 256.0 * std::f64::consts::TAU;
            let fov = f64::from(b.u8()?) / 255.0 * std::f64::consts::TAU;
            let range = f64::from(b.u8()?) / 10.0;
            let n = usize::from(b.u8()?) % (MAX_OBSERVATIONS + 1);
            let mut obs = Vec::with_capacity(n);
            for _ in 0..n {
                let position = point(b)?;
                let var = b.u8()?;
                let v = VARIANCES_M2[usize::from(var) % VARIANCES_M2.len()];
                let corr = f64::from(var >> 4) / 8.0 - 1.0; // -1 ..= 0.875
                let conf = b.u8()?;
                obs.push(FeatureObservation {
                    position,
                    covariance: [[v, corr * v.abs()], [corr * v.abs(), v]],
                    confidence: (conf >= 128).then(|| f64::from(conf - 128) / 100.0),
                });
            }
            if trace {
                eprintln!("view from {camera} heading {heading} fov {fov} range {range}: {obs:?}");
            }
            integrate_checked(
                map,
                Pose::new(camera.x, camera.y, heading),
                fov,
                range,
                &obs,
            );
        }
        2 => {
            let from = point(b)?;
            let to = point(b)?;
            let radius = f64::from(b.u8()?) / 100.0;
            if trace {
                eprintln!("body path {from} -> {to} radius {radius}");
            }
            map.add_body_path(from, to, radius);
        }
        _ => {
            // Raw values: huge, tiny, infinite and NaN coordinates, fields of view and ranges.
            let camera = Pose::new(b.f64_bits()?, b.f64_bits()?, b.f64_bits()?);
            let fov = b.f64_bits()?;
            let range = b.f64_bits()?;
            let position = Vec2::new(b.f64_bits()?, b.f64_bits()?);
            let obs = [FeatureObservation {
                position,
                covariance: [[1e-4, 0.0], [0.0, 1e-4]],
                confidence: None,
            }];
            if trace {
                eprintln!("raw view from {camera:?} fov {fov} range {range}: {obs:?}");
            }
            integrate_checked(map, camera, fov, range, &obs);
            let (from, to) = (camera.position, position);
            let _ = map.path_is_safe(from, to, 0.25);
            let _ = map.is_visible(from, to, None);
        }
    }
    Some(())
}

fn integrate_checked(
    map: &mut WorldMap,
    camera: Pose,
    fov_rad: f64,
    range_m: f64,
    obs: &[FeatureObservation],
) {
    let before = (map.features().len(), map.views().len());
    if let Err(e) = map.integrate(camera, fov_rad, range_m, obs) {
        assert_eq!(
            (map.features().len(), map.views().len()),
            before,
            "a rejected view ({e}) changed the map: camera {camera:?}, observations {obs:?}"
        );
    }
}

/// Panics unless the map satisfies its invariants (see the module docs).
pub fn check_map(map: &WorldMap) {
    let n = map.features().len() as u32;
    let missing: Vec<u32> = (0..n).filter(|&id| !map.mesh().contains(id)).collect();
    assert!(
        missing.is_empty(),
        "features {missing:?} are not in the mesh: {:?}",
        missing
            .iter()
            .map(|&id| map.features()[id as usize].position)
            .collect::<Vec<_>>()
    );
    assert!(
        map.mesh().is_valid_with(0..n),
        "the mesh is not a valid triangulation of the {n} features"
    );
    for f in map.features() {
        assert!(f.position.is_finite(), "feature {} at {}", f.id, f.position);
        assert!(map.anchor(f.id).is_finite(), "anchor of feature {}", f.id);
        assert!(
            f.covariance.iter().flatten().all(|c| c.is_finite()),
            "feature {} covariance {:?}",
            f.id,
            f.covariance
        );
        let cf = f.confidence();
        assert!((0.0..=1.0).contains(&cf), "feature {} Cf {cf}", f.id);
        assert!(
            f.seen >= f.votes,
            "feature {} S {} < V {}",
            f.id,
            f.seen,
            f.votes
        );
    }
    let edges = map.mesh().edges();
    let lines: Vec<_> = map.lines().collect();
    assert_eq!(
        lines.iter().map(|l| (l.a, l.b)).collect::<Vec<_>>(),
        edges,
        "construction lines differ from the mesh edges"
    );
    for l in &lines {
        assert!(
            (0.0..=1.0).contains(&l.co),
            "line {}–{} Co {}",
            l.a,
            l.b,
            l.co
        );
    }
}
