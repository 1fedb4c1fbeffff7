//! Off-screen rendering of the robot with wgpu (Mesa's lavapipe/llvmpipe where there is no GPU):
//! [`Renderer`] draws [`Frame`]s (a trace [`crate::trace::Sample`], a [`View`], [`Overlay`]s)
//! into `image::RgbaImage`s, one at a time or as a double-buffered stream.
//!
//! ```no_run
//! use spinwing::render::{CameraPreset, Frame, Overlay, RenderOptions, Renderer};
//! let robot = spinwing::robot::Robot::load("calibrated", &[]).unwrap();
//! let mut renderer = Renderer::new(&robot, &RenderOptions::default()).unwrap();
//! let frame = Frame::instant(
//!     Default::default(), // a trace's `Trace::at(t)`; `Frame::of_trace` adds its beams
//!     CameraPreset::Ratchet.view(renderer.geometry()),
//!     Overlay::all(),
//! );
//! let image = renderer.render(&frame).unwrap();
//! image.save("ratchet.png").unwrap();
//! ```

mod adapter;
mod annotate;
mod background;
mod camera;
pub mod canvas;
mod device;
mod error;
mod exposure;
mod frame;
mod readback;
mod renderer;
mod setup;
pub mod shaders;
pub mod snapshots;
mod stage;
mod uniforms;

pub use self::adapter::{Backend, APT_HINT};
pub use self::camera::{explode_offset, project_to_pixel, Camera, CameraPreset, View};
pub use self::canvas::Timeline;
pub use self::error::RenderError;
pub use self::exposure::{
    exposure_ms_from_us, Shutter, MAX_EXPOSURE_US, MAX_SUBFRAMES, SUBFRAME_ARC_MM,
};
pub use self::frame::{
    BodyPose, Frame, Overlay, Pose, RenderOptions, ENGAGED_TINT, FREE_TINT, STOP_TINT,
};
pub use self::renderer::Renderer;
pub use self::stage::{
    coin_center, scale_foot, QUARTER_DIAMETER_MM, QUARTER_THICKNESS_MM, SCALE_HEIGHT_MM,
};
pub use self::uniforms::material_pbr;
