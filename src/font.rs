//! The one embedded font (DejaVu Sans, `assets/fonts/`), for plots and image annotations alike:
//! no system font lookup, the same glyphs everywhere.

/// The font file's bytes.
pub const DEJAVU_SANS: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// The font, parsed for `ab_glyph`.
#[must_use]
pub fn dejavu_sans() -> ab_glyph::FontRef<'static> {
    // The bytes are a font file checked into the repository; failing to parse it is a build bug.
    ab_glyph::FontRef::try_from_slice(DEJAVU_SANS).expect("assets/fonts/DejaVuSans.ttf parses")
}
