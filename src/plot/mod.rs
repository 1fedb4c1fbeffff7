//! Plots of traces (PNG and SVG) with a bundled font.

mod compare;

pub use self::compare::{compare_overlay_png, OverlayStyle};

use std::sync::OnceLock;

/// The bundled font (DejaVu Sans, `assets/fonts/DejaVuSans.ttf`; licence beside it).
const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font as plotters' "sans-serif" once per process.
pub fn register_fonts() -> anyhow::Result<()> {
    static RESULT: OnceLock<Result<(), String>> = OnceLock::new();
    RESULT
        .get_or_init(|| {
            plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, FONT)
                .map_err(|_| {
                    "the bundled font assets/fonts/DejaVuSans.ttf is not a valid font".into()
                })
        })
        .clone()
        .map_err(anyhow::Error::msg)
}
