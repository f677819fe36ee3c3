//! A camera renderer for scenes: what the robot's camera sees (for the vision pipeline of
//! thesis Chapter 2).
//!
//! The scene's walls stand as vertical planes `wall_height_m` tall on a flat floor; the camera is
//! a pinhole at `camera_height_m` looking horizontally (pan only, §2.2) with the intrinsics of
//! [`CameraIntrinsics`] (`Ku·f`, `U0`) and square pixels. Rendering is ray casting in plan view:
//! one ray per image column (several per column, averaged, so edges fall at sub-pixel
//! positions as in a real camera), and per image row the height at which that ray meets the
//! wall decides between wall, floor and ceiling.
//!
//! Appearance, chosen so the vision pipeline has what real rooms give it:
//! - every wall piece (each segment of each polyline) has its own deterministic colour (hues a
//!   golden-ratio step apart, so neighbouring pieces differ strongly) and a faint, smooth
//!   texture along its length (too gentle to make edges of its own);
//! - Lambertian-like shading by the angle between the wall and the ray, so the two faces of a
//!   thin wall and the pieces of a polyline look different;
//! - the light level changes a little from frame to frame (`lighting_variation`), and every
//!   pixel gets seeded Gaussian noise (`noise_sigma`, grey levels): the same seed and frame index
//!   give the same image bit for bit;
//! - the floor is a grey checkerboard of 0.5 m tiles, the ceiling a flat light grey.
//!
//! The vision pipeline reads only the five central rows (§2.3): [`render_scan_lines`] renders just
//! those; [`render_floor_rows`] the rows below the horizon, where the floor boundary lies;
//! [`render_scan_lines_and_floor`] both from one frame; [`render_frame`] a full picture.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use vantage_explorer::vision::{
    CameraIntrinsics, FloorImage, ScanLines, camera::ray_direction_in_world,
};
use vantage_geometry::{Pose, Vec2};
use vantage_scene::Scene;

/// Rendering settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RenderConfig {
    /// The camera (width, `Ku·f`, `U0`). Default: 320 px, 60° field of view.
    pub intrinsics: CameraIntrinsics,
    /// Image height, pixels (square pixels, principal row in the middle). Default 240.
    pub height_px: usize,
    /// Camera height above the floor, metres. Default 0.4 (the Pioneer is 40 cm high).
    pub camera_height_m: f64,
    /// Wall height, metres. Default 1.5.
    pub wall_height_m: f64,
    /// Rays per pixel column (anti-aliasing). Default 4.
    pub samples_per_pixel: usize,
    /// σ of the pixel noise, grey levels. Default 2.
    pub noise_sigma: f64,
    /// σ of the frame-to-frame light level, as a fraction. Default 0.03.
    pub lighting_variation: f64,
    /// A fixed factor on every frame's light level (an exposure jump when far from 1).
    /// Default 1; left out of the serialised form at 1.
    #[serde(skip_serializing_if = "is_one")]
    pub exposure: f64,
    /// Seed of the noise and lighting.
    pub seed: u64,
}

impl Default for RenderConfig {
    fn default() -> Self {
        Self {
            intrinsics: CameraIntrinsics::default(),
            height_px: 240,
            camera_height_m: 0.4,
            wall_height_m: 1.5,
            samples_per_pixel: 4,
            noise_sigma: 2.0,
            lighting_variation: 0.03,
            exposure: 1.0,
            seed: 1,
        }
    }
}

fn is_one(x: &f64) -> bool {
    x.to_bits() == 1f64.to_bits()
}

/// A full RGB picture, row-major, 3 bytes a pixel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RgbFrame {
    /// Width, pixels.
    pub width_px: usize,
    /// Height, pixels.
    pub height_px: usize,
    /// `width × height × 3` bytes.
    pub rgb: Vec<u8>,
}

/// The base colour of wall piece `index` (0–255 per channel).
pub fn wall_colour(index: usize) -> [f64; 3] {
    let hue = (index as f64 * 0.618_033_988_75 + 0.1).fract();
    let saturation = if index.is_multiple_of(2) { 0.65 } else { 0.45 };
    let value = if index.is_multiple_of(3) { 0.85 } else { 0.7 };
    hsv_to_rgb(hue, saturation, value).map(|c| c * 255.0)
}

fn hsv_to_rgb(h: f64, s: f64, v: f64) -> [f64; 3] {
    let i = (h * 6.0).floor();
    let f = h * 6.0 - i;
    let (p, q, t) = (v * (1.0 - s), v * (1.0 - f * s), v * (1.0 - (1.0 - f) * s));
    match (i as i64).rem_euclid(6) {
        0 => [v, t, p],
        1 => [q, v, p],
        2 => [p, v, t],
        3 => [p, q, v],
        4 => [t, p, v],
        _ => [v, p, q],
    }
}

/// What one ray sees in plan view.
#[derive(Debug, Clone, Copy)]
struct Hit {
    distance_m: f64,
    colour: [f64; 3],
}

fn cast(scene: &Scene, origin: Vec2, direction: Vec2) -> Option<Hit> {
    let mut best: Option<(f64, usize, f64)> = None;
    for (i, ws) in scene.segments().iter().enumerate() {
        let q = ws.segment.delta();
        let denom = direction.perp_dot(q);
        if denom.abs() < 1e-12 {
            continue;
        }
        let w = ws.segment.a - origin;
        let t = w.perp_dot(q) / denom;
        let u = w.perp_dot(direction) / denom;
        if t > 1e-6 && (0.0..=1.0).contains(&u) && best.is_none_or(|b| t < b.0) {
            best = Some((t, i, u));
        }
    }
    let (t, i, u) = best?;
    let seg = scene.segments()[i].segment;
    let along_m = u * seg.length();
    let normal = seg.left_normal();
    let incidence = normal.dot(direction).abs();
    // Faint texture along the wall; shading by incidence (and which face is seen).
    let texture = 1.0 + 0.03 * (along_m * std::f64::consts::TAU / 0.7).sin();
    let face = if normal.dot(direction) < 0.0 {
        1.0
    } else {
        0.9
    };
    let shade = (0.7 + 0.3 * incidence) * face * texture;
    Some(Hit {
        distance_m: t,
        colour: wall_colour(i).map(|c| c * shade),
    })
}

/// The distance from `origin` along the unit `direction` to the nearest wall in plan view, as
/// the renderer sees it (`None`: no wall that way).
pub fn wall_distance_m(scene: &Scene, origin: Vec2, direction: Vec2) -> Option<f64> {
    cast(scene, origin, direction).map(|h| h.distance_m)
}

fn floor_colour(p: Vec2) -> [f64; 3] {
    let checker = ((p.x / 0.5).floor() as i64 + (p.y / 0.5).floor() as i64).rem_euclid(2);
    if checker == 0 { [120.0; 3] } else { [95.0; 3] }
}

const CEILING: [f64; 3] = [215.0, 215.0, 210.0];

/// One column's samples: (direction, hit) per sub-pixel ray.
fn column_samples(
    scene: &Scene,
    camera_in_world: &Pose,
    config: &RenderConfig,
    column: usize,
) -> Vec<(Vec2, Option<Hit>)> {
    let n = config.samples_per_pixel.max(1);
    (0..n)
        .map(|s| {
            let x = column as f64 - 0.5 + (s as f64 + 0.5) / n as f64;
            let dir = ray_direction_in_world(&config.intrinsics, camera_in_world, x);
            (dir, cast(scene, camera_in_world.position, dir))
        })
        .collect()
}

/// The colour of image row `row` for one sample ray.
fn shade_row(
    camera_in_world: &Pose,
    config: &RenderConfig,
    row: usize,
    dir: Vec2,
    hit: Option<Hit>,
) -> [f64; 3] {
    let v0 = (config.height_px as f64 - 1.0) / 2.0;
    // Elevation of the row's ray per unit horizontal distance (up positive).
    let slope = (v0 - row as f64) / config.intrinsics.ku_f_px;
    // A pinhole maps height over *depth along the optical axis*, not over distance along the
    // ray: `cos_off` turns one into the other.
    let cos_off = dir.dot(camera_in_world.direction()).max(1e-6);
    let floor_at = |slope: f64| {
        let depth = config.camera_height_m / (-slope);
        floor_colour(camera_in_world.position + dir * (depth / cos_off))
    };
    match hit {
        Some(h) => {
            let z = config.camera_height_m + h.distance_m * cos_off * slope;
            if z < 0.0 {
                floor_at(slope)
            } else if z > config.wall_height_m {
                CEILING
            } else {
                h.colour
            }
        }
        None if slope < 0.0 => floor_at(slope),
        None => CEILING,
    }
}

fn frame_rng(config: &RenderConfig, frame: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(config.seed ^ frame.wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

/// Renders rows `rows` of the image seen from `camera_in_world`; `frame` picks the noise and the
/// light level. Returns the RGB bytes, row-major.
fn render_rows(
    scene: &Scene,
    camera_in_world: &Pose,
    config: &RenderConfig,
    frame: u64,
    rows: std::ops::Range<usize>,
) -> Vec<u8> {
    let mut rng = frame_rng(config, frame);
    let gain = config.exposure
        * (1.0
            + Normal::new(0.0, config.lighting_variation.max(0.0))
                .map_or(0.0, |n| n.sample(&mut rng)));
    let noise = Normal::new(0.0, config.noise_sigma.max(0.0)).ok();
    let w = config.intrinsics.width_px;
    let columns: Vec<Vec<(Vec2, Option<Hit>)>> = (0..w)
        .map(|c| column_samples(scene, camera_in_world, config, c))
        .collect();
    let mut out = Vec::with_capacity(rows.len() * w * 3);
    for row in rows {
        for samples in &columns {
            let mut acc = [0.0; 3];
            for (dir, hit) in samples {
                let c = shade_row(camera_in_world, config, row, *dir, *hit);
                for ch in 0..3 {
                    acc[ch] += c[ch];
                }
            }
            for a in acc {
                let n = noise.map_or(0.0, |n| n.sample(&mut rng));
                let v = a / samples.len() as f64 * gain + n;
                out.push(v.round().clamp(0.0, 255.0) as u8);
            }
        }
    }
    out
}

/// The full picture seen from `camera_in_world` (frame number `frame` for noise and light).
pub fn render_frame(
    scene: &Scene,
    camera_in_world: &Pose,
    config: &RenderConfig,
    frame: u64,
) -> RgbFrame {
    let h = config.height_px.max(5);
    RgbFrame {
        width_px: config.intrinsics.width_px,
        height_px: h,
        rgb: render_rows(scene, camera_in_world, config, frame, 0..h),
    }
}

/// The five central rows of the picture (what the edge detector reads, §2.3). They equal rows
/// `H/2 − 2 ..= H/2 + 2` of [`render_frame`] up to the noise, which is drawn per call.
pub fn render_scan_lines(
    scene: &Scene,
    camera_in_world: &Pose,
    config: &RenderConfig,
    frame: u64,
) -> ScanLines {
    let first = first_scan_row(config.height_px.max(5));
    let rgb = render_rows(scene, camera_in_world, config, frame, first..first + 5);
    scan_lines_of(config, &rgb)
}

/// The first row of the five central scan lines of an `h`-row image.
fn first_scan_row(h: usize) -> usize {
    (h / 2).saturating_sub(2).min(h - 5)
}

fn scan_lines_of(config: &RenderConfig, rgb: &[u8]) -> ScanLines {
    let pixels = rgb.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    // Sizes are consistent by construction.
    ScanLines::new(config.intrinsics.width_px, 5, pixels)
        .unwrap_or_else(|e| unreachable!("render: scan lines: {e}"))
}

fn floor_image_of(config: &RenderConfig, rgb: &[u8]) -> FloorImage {
    let w = config.intrinsics.width_px;
    let pixels: Vec<[u8; 3]> = rgb.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let rows = pixels.len() / w.max(1);
    // Sizes are consistent by construction.
    FloorImage::new(w, rows, pixels).unwrap_or_else(|e| unreachable!("render: floor rows: {e}"))
}

/// The rows from the horizon to the bottom of the picture ([`FloorImage::first_frame_row`]
/// on), where the floor boundary lies. They equal those rows of [`render_frame`] up to the
/// noise, which is drawn per call.
pub fn render_floor_rows(
    scene: &Scene,
    camera_in_world: &Pose,
    config: &RenderConfig,
    frame: u64,
) -> FloorImage {
    let h = config.height_px.max(5);
    let rgb = render_rows(
        scene,
        camera_in_world,
        config,
        frame,
        FloorImage::first_frame_row(h)..h,
    );
    floor_image_of(config, &rgb)
}

/// The five central scan lines and the floor rows of one frame, rendered together: the scan
/// lines are byte for byte those of [`render_scan_lines`] for the same frame, and the rows the
/// two share hold the same pixels (one light level, one noise draw).
pub fn render_scan_lines_and_floor(
    scene: &Scene,
    camera_in_world: &Pose,
    config: &RenderConfig,
    frame: u64,
) -> (ScanLines, FloorImage) {
    let h = config.height_px.max(5);
    let (first, floor) = (first_scan_row(h), FloorImage::first_frame_row(h));
    // The floor rows start at or below the scan lines' first row for every height ≥ 5, and
    // the noise is drawn row by row from the top, so the first five rows get the draws
    // `render_scan_lines` gives them.
    let rgb = render_rows(scene, camera_in_world, config, frame, first..h);
    let row_bytes = config.intrinsics.width_px * 3;
    (
        scan_lines_of(config, &rgb[..5 * row_bytes]),
        floor_image_of(config, &rgb[(floor - first) * row_bytes..]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use vantage_explorer::vision::camera::project;
    use vantage_explorer::vision::edges::{EdgeConfig, detect_vertical_edges};
    use vantage_scene::builtin;

    #[test]
    fn rendering_is_deterministic_and_noisy() {
        let scene = builtin::by_name("basic").unwrap();
        let cam = Pose::new(4.5, 4.0, 0.3);
        let cfg = RenderConfig::default();
        let a = render_scan_lines(&scene, &cam, &cfg, 3);
        assert_eq!(a, render_scan_lines(&scene, &cam, &cfg, 3));
        assert_ne!(a, render_scan_lines(&scene, &cam, &cfg, 4));
        let f = render_frame(&scene, &cam, &cfg, 0);
        assert_eq!(f.rgb.len(), 320 * 240 * 3);
    }

    #[test]
    fn detected_edges_fall_on_projected_vertices() {
        let scene = builtin::by_name("basic").unwrap();
        let cam = Pose::new(4.5, 5.0, -std::f64::consts::FRAC_PI_2);
        let cfg = RenderConfig::default();
        let edges = detect_vertical_edges(
            &render_scan_lines(&scene, &cam, &cfg, 0),
            &EdgeConfig::default(),
        );
        // The south wall's joints at x = 2.25 and 4.5 are in view, unoccluded, from 5 m away.
        for x in [2.25, 4.5] {
            let px = project(&cfg.intrinsics, &cam, Vec2::new(x, 0.0), 0.01).unwrap();
            let nearest = edges
                .iter()
                .map(|e| (e.pixel_x - px).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest < 0.5,
                "vertex at x={x}: pixel {px}, edges {edges:?}"
            );
        }
    }

    #[test]
    fn scan_lines_and_floor_rows_share_one_frame() {
        let scene = builtin::by_name("basic").unwrap();
        let cam = Pose::new(4.5, 4.0, 0.3);
        let cfg = RenderConfig::default();
        let (lines, floor) = render_scan_lines_and_floor(&scene, &cam, &cfg, 7);
        assert_eq!(lines, render_scan_lines(&scene, &cam, &cfg, 7));
        assert_eq!((floor.width_px(), floor.rows()), (320, 120));
        // Frame rows 120–122 are scan-line rows 2–4 and floor rows 0–2.
        for r in 0..3 {
            for c in 0..320 {
                assert_eq!(lines.pixel(r + 2, c), floor.pixel(r, c));
            }
        }
        let alone = render_floor_rows(&scene, &cam, &cfg, 7);
        assert_eq!(alone.rows(), 120);
        let dark = RenderConfig {
            exposure: 0.5,
            ..cfg
        };
        let mean = |f: &FloorImage| f.pixels().iter().map(|p| f64::from(p[0])).sum::<f64>();
        let ratio = mean(&render_floor_rows(&scene, &cam, &dark, 7)) / mean(&alone);
        assert!((ratio - 0.5).abs() < 0.01, "{ratio}");
    }
}
