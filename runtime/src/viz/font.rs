//! The embedded font (DejaVu Sans; license in `runtime/assets/DejaVuSans-LICENSE.txt`).

use plotters::style::FontStyle;
use std::sync::Once;

/// DejaVu Sans, embedded so that no system font library is needed at build or run time.
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Registers the embedded font with plotters as `sans-serif` (all styles fall back to it).
///
/// Every drawing function of this module calls it; it does its work once per process and is
/// cheap afterwards. Call it yourself only if you draw with plotters directly.
pub fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        for name in ["sans-serif", "serif", "monospace"] {
            // The font is a valid TTF compiled into the binary; a failure is a build defect.
            if plotters::style::register_font(name, FontStyle::Normal, DEJAVU_SANS).is_err() {
                panic!("embedded DejaVu Sans font is not a valid TTF");
            }
        }
    });
}
