//! The one PNG encoder: renders, frames, plots and contact sheets all go through it (fast
//! compression with adaptive filters: ~3 ms for a 1280×720 frame, DESIGN.md §7; never Fast +
//! NoFilter, which writes uncompressed files).

use image::{ExtendedColorType, ImageEncoder, RgbImage, RgbaImage};

/// Encodes raw pixels of `color` layout as PNG bytes.
fn encode(
    pixels: &[u8],
    width: u32,
    height: u32,
    color: ExtendedColorType,
) -> Result<Vec<u8>, image::ImageError> {
    let mut out = Vec::with_capacity(pixels.len() / 4);
    image::codecs::png::PngEncoder::new_with_quality(
        &mut out,
        image::codecs::png::CompressionType::Fast,
        image::codecs::png::FilterType::Adaptive,
    )
    .write_image(pixels, width, height, color)?;
    Ok(out)
}

/// Encodes an RGBA image as PNG.
pub fn encode_rgba(img: &RgbaImage) -> Result<Vec<u8>, image::ImageError> {
    encode(
        img.as_raw(),
        img.width(),
        img.height(),
        ExtendedColorType::Rgba8,
    )
}

/// Encodes an RGB image as PNG.
pub fn encode_rgb(img: &RgbImage) -> Result<Vec<u8>, image::ImageError> {
    encode(
        img.as_raw(),
        img.width(),
        img.height(),
        ExtendedColorType::Rgb8,
    )
}
