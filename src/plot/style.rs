//! Colours shared by every picture, so the same thing looks the same everywhere.

use plotters::style::RGBColor;

/// Ground-truth walls.
pub const WALL: RGBColor = RGBColor(40, 40, 40);
/// Seen area.
pub const SEEN: RGBColor = RGBColor(190, 225, 190);
/// Camera views and the path.
pub const PATH: RGBColor = RGBColor(0, 150, 60);
/// World features.
pub const FEATURE: RGBColor = RGBColor(210, 30, 30);

/// Wall faces seen on the floor boundary.
pub const WALL_FACE: RGBColor = RGBColor(235, 130, 0);
/// Construction lines on their clockwise side (thesis Fig 4.8: grey levels).
pub const LINE_CW: RGBColor = RGBColor(0, 0, 0);
/// Construction lines on their counter-clockwise side (thesis Fig 4.8: blue levels).
pub const LINE_CCW: RGBColor = RGBColor(20, 60, 220);
/// A planner's path, target and tour (as in report.html).
pub const PLAN: RGBColor = RGBColor(14, 154, 167);
/// Background.
pub const BACKGROUND: RGBColor = RGBColor(255, 255, 255);

/// The colour of a construction line of obstacle confidence `co` (1 = full colour, 0 = white).
pub fn by_confidence(base: RGBColor, co: f64) -> RGBColor {
    let c = co.clamp(0.0, 1.0);
    let mix = |b: u8| (255.0 - (255.0 - f64::from(b)) * c).round() as u8;
    RGBColor(mix(base.0), mix(base.1), mix(base.2))
}

/// Colours of the series of a chart, in order (colour-blind-safe first).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(140, 86, 75),
];
