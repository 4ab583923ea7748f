//! The font plots are drawn with: DejaVu Sans from the `dejavu` crate, registered once, so
//! plots work on machines with no system fonts.

use std::sync::Once;

static REGISTER: Once = Once::new();

/// The family name used in every plot.
pub const FAMILY: &str = "sans-serif";

/// Registers the font with plotters (idempotent).
pub fn ensure_registered() {
    REGISTER.call_once(|| {
        // The font is embedded and known to parse; a failure would only make text invisible.
        let _ = plotters::style::register_font(
            FAMILY,
            plotters::style::FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}
