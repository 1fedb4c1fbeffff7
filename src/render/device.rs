//! The device's fixed formats and sizes, and its recorded errors: what the renderer, its set-up,
//! its targets and its uniforms share (a leaf: it uses none of them).

use super::error::RenderError;

/// MSAA samples per pixel where the adapter allows (lavapipe allows 1 or 4, DESIGN.md §7).
pub(super) const SAMPLES: u32 = 4;
pub(super) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
pub(super) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Side of the key light's shadow map, texels (chosen: 0.05 mm a texel over the hero view's
/// caster sphere, about a pixel of the 1280×720 hero view).
pub(super) const SHADOW_MAP_SIZE: u32 = 1024;

/// The first device error reported by wgpu, if any.
pub(super) type DeviceErrors = std::sync::Arc<std::sync::Mutex<Option<String>>>;

/// Turns a recorded device error into a [`RenderError::Device`].
pub(super) fn check_errors(errors: &DeviceErrors) -> Result<(), RenderError> {
    let first = errors
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .take();
    match first {
        Some(e) => Err(RenderError::Device(e)),
        None => Ok(()),
    }
}
