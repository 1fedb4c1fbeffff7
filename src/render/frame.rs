//! What one frame asks for: the robot's state, the view, the debug overlays; and the options the
//! renderer is created with.

use super::adapter::Backend;
use super::camera::View;
use super::canvas::Timeline;
use crate::trace::Sample;

/// What the renderer is asked for once.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderOptions {
    /// Image width, pixels (any value: rows are unpadded on readback).
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Graphics API.
    pub backend: Backend,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            width: 1280,
            height: 720,
            backend: Backend::Auto,
        }
    }
}

/// Debug overlays of one frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Overlay {
    /// Tint the ring and Kapton beams green when the ratchet is engaged, red when free.
    pub engagement: bool,
    /// Colour the steel spring by θ_con (blue relaxed → red at its rotation limit).
    pub spring: bool,
    /// Print t, f_wing, θ_coil, θ_con and the mode in the top-left corner.
    pub hud: bool,
    /// A strip of the engaged channel with a cursor along the bottom.
    pub timeline: Option<Timeline>,
    /// A caption in the top-right corner (e.g. a snapshot's label).
    pub caption: Option<String>,
}

impl Overlay {
    /// Every overlay on (no timeline, no caption).
    #[must_use]
    pub fn all() -> Self {
        Self {
            engagement: true,
            spring: true,
            hud: true,
            timeline: None,
            caption: None,
        }
    }
}

/// One frame to draw: the robot's state, the view and the overlays.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The state (angles and channels) to draw.
    pub sample: Sample,
    /// From where, with what hidden or exploded.
    pub view: View,
    /// Debug overlays.
    pub overlay: Overlay,
    /// The poses seen while the shutter is open (a motion-blurred frame averages their renders;
    /// [`crate::render::Shutter::samples`] picks them from a trace). Empty: an instant,
    /// `sample` alone.
    pub subframes: Vec<Sample>,
    /// Each Kapton beam's deflection about its pivot, rad (a contact-ratchet trace's
    /// `Trace::beams_at`). Empty: each beam bends just enough to keep its tip clear of the teeth.
    pub beam_deflections: Vec<f32>,
}

impl Frame {
    /// An instant (no exposure) of `sample` seen through `view` with `overlay`.
    #[must_use]
    pub fn instant(sample: Sample, view: View, overlay: Overlay) -> Self {
        Self {
            sample,
            view,
            overlay,
            subframes: Vec::new(),
            beam_deflections: Vec::new(),
        }
    }

    /// The frame of `trace` at `t_ms`: its sample and, for a contact-ratchet trace, the beams'
    /// simulated deflections; an instant.
    #[must_use]
    pub fn from_trace(
        trace: &crate::trace::Trace,
        t_ms: f64,
        view: View,
        overlay: Overlay,
    ) -> Self {
        Self {
            beam_deflections: trace
                .beams_at(t_ms)
                .map(|b| b.iter().map(|x| x.deflection).collect())
                .unwrap_or_default(),
            ..Self::instant(trace.at(t_ms), view, overlay)
        }
    }
}

/// The tint of an engaged ratchet (linear RGB) — tests look for it.
pub const ENGAGED_TINT: [f32; 3] = [0.02, 0.80, 0.08];
/// The tint of a free ratchet (linear RGB).
pub const FREE_TINT: [f32; 3] = [0.85, 0.10, 0.03];
