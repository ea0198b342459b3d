//! The font of every figure: DejaVu Sans (Bitstream Vera licence, `assets/fonts/LICENSE-DejaVu.txt`),
//! embedded in the binary and registered with plotters' `ab_glyph` renderer, so PNG text needs
//! no system font library and looks the same on every machine.

use super::error::PlotError;
use std::sync::OnceLock;

static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers the embedded font (once per process).
pub fn ensure_registered() -> Result<(), PlotError> {
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(
                super::style::FONT,
                plotters::style::FontStyle::Normal,
                FONT_BYTES,
            )
            .map_err(|_| "the embedded DejaVu Sans does not parse".to_string())
        })
        .clone()
        .map_err(PlotError::draw)
}
