//! Off-screen rendering of the robot with wgpu (Mesa's lavapipe/llvmpipe where there is no GPU):
//! [`Renderer`] draws [`Frame`]s (a trace [`crate::trace::Sample`], a [`View`], [`Overlay`]s)
//! into `image::RgbaImage`s, one at a time or as a double-buffered stream.
//!
//! ```no_run
//! use spinwing::render::{CameraPreset, Frame, Overlay, RenderOptions, Renderer};
//! let robot = spinwing::robot::Robot::load("calibrated", &[]).unwrap();
//! let mut renderer = Renderer::new(&robot, &RenderOptions::default()).unwrap();
//! let frame = Frame {
//!     sample: Default::default(), // a trace's `Trace::at(t)`
//!     view: CameraPreset::Ratchet.view(renderer.geometry()),
//!     overlay: Overlay::all(),
//! };
//! let image = renderer.render(&frame).unwrap();
//! image.save("ratchet.png").unwrap();
//! ```

mod camera;
pub mod overlay;
mod renderer;
pub mod shaders;

pub use self::camera::{explode_offset, Camera, CameraPreset, View};
pub use self::overlay::Timeline;
pub use self::renderer::{
    encode_png, Backend, Frame, Overlay, RenderError, RenderOptions, Renderer, APT_HINT,
    ENGAGED_TINT, FREE_TINT,
};
