//! Pictures: every PNG Vantage writes is drawn here, with plotters on a bitmap and a font
//! embedded in the binary (so pictures work on machines without system fonts).

pub mod canvas;
pub mod coverage;
pub mod map;
pub mod nbv;
pub mod scene;
pub mod style;
pub mod vision;

/// The font family name every chart uses; registered once from embedded bytes.
pub const FONT: &str = "sans-serif";

/// Registers the embedded font with plotters. Idempotent; call before drawing text.
pub fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font shipped by the crate; failure here is a build bug.
        let _ = plotters::style::register_font(
            FONT,
            plotters::style::FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        );
    });
}
