//! What one frame asks for: the robot's state, the view, the debug overlays; and the options the
//! renderer is created with.

use super::adapter::Backend;
use super::camera::View;
use super::canvas::Timeline;
use crate::trace::{BeamSample, Sample, Trace};
use glam::{Mat4, Vec3};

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
    /// Tint the ring and Kapton beams green when the ratchet is engaged, red when free, and the
    /// support base with its stop posts orange while the coil's arm is on its stop (§II-F).
    pub engagement: bool,
    /// Colour the steel spring by θ_con (blue relaxed → red at its rotation limit).
    pub spring: bool,
    /// Print t, f_wing, θ_coil, θ_con and the mode in the top-left corner.
    pub hud: bool,
    /// A strip of the engaged channel with a cursor along the bottom.
    pub timeline: Option<Timeline>,
    /// A caption in the top-right corner (e.g. a snapshot's label).
    pub caption: Option<String>,
    /// The ratchet's events to mark on the beams they happened to (with `engagement`): a ring
    /// round the tip and the event's name, in [`crate::render::canvas::event_color`]; a
    /// backswing at the shaft.
    pub marks: Vec<crate::trace::events::RatchetEvent>,
}

impl Overlay {
    /// The debug overlays of a still at `t` ms of `trace` (`render --overlay`): every overlay
    /// and a timeline of the three coil cycles before it and the one after.
    #[must_use]
    pub fn still(trace: &Trace, t: f64) -> Self {
        let p = trace.coil_period_ms();
        Self {
            timeline: Some(Timeline::from_trace(trace, t - 3.0 * p, t + p, t)),
            marks: Self::marks_at(trace, t - crate::trace::events::MARK_MS, t),
            ..Self::all()
        }
    }

    /// The events of `trace` a frame at `to` ms marks: those since `from` ms (none without the
    /// contact ratchet).
    #[must_use]
    pub fn marks_at(trace: &Trace, from: f64, to: f64) -> Vec<crate::trace::events::RatchetEvent> {
        trace
            .contact
            .as_ref()
            .map_or_else(Vec::new, |c| c.events.marks(from, to))
    }

    /// Every overlay on (no timeline, no caption).
    #[must_use]
    pub fn all() -> Self {
        Self {
            engagement: true,
            spring: true,
            hud: true,
            timeline: None,
            caption: None,
            marks: Vec::new(),
        }
    }
}

/// One frame to draw: the robot's state, the view and the overlays.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The state (angles and channels) to draw: angles relative to the base.
    pub sample: Sample,
    /// Each Kapton beam's simulated state (the contact ratchet's): its deflection (rad, the
    /// pseudo-rigid-body link turned about its pivot, positive in +θ) poses it, and the tip's
    /// contact force is drawn as an arrow with the ratchet overlays. `None` draws each beam pressed
    /// just clear of the teeth at the sample's ring–shaft angle
    /// ([`crate::geometry::PartGeometry::clear_deflection`]), the pose of the joint-limit
    /// ratchets, whose beams are not simulated.
    pub beams: Option<Vec<BeamSample>>,
    /// From where, with what hidden or exploded.
    pub view: View,
    /// Debug overlays.
    pub overlay: Overlay,
    /// The poses seen while the shutter is open (a motion-blurred frame averages their renders;
    /// [`crate::render::Shutter::poses`] picks them from a trace). Empty: an instant,
    /// `sample` alone.
    pub subframes: Vec<Pose>,
    /// Where the free body is (`flight.mode = "free"`): the whole robot raised off the table and
    /// turned in yaw; its parts keep their angles relative to the base. `None`: on the table,
    /// unturned (the clamped robot).
    pub body: Option<BodyPose>,
}

/// The free body's place (a flight trace's): height of the base above the table and its yaw.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyPose {
    /// Height of the base's bottom face above the table, mm.
    pub height_mm: f64,
    /// The base's yaw, rad (positive with the wings' spin, +θ about the spin axis).
    pub yaw: f64,
    /// The channels shown beside it (the HUD's height, climb, yaw rate and lift/weight).
    pub flight: crate::trace::FlightSample,
}

impl BodyPose {
    /// The pose of a flight sample.
    #[must_use]
    pub fn of(f: &crate::trace::FlightSample) -> Self {
        Self {
            height_mm: f.height_mm,
            yaw: f.yaw_deg.to_radians(),
            flight: *f,
        }
    }

    /// The robot's frame in the world's (z down, the house convention): turned by the yaw
    /// about the axis, then raised by the height.
    #[must_use]
    pub fn world_from_robot(&self) -> Mat4 {
        Mat4::from_translation(Vec3::new(0.0, 0.0, -self.height_mm as f32))
            * Mat4::from_rotation_z(self.yaw as f32)
    }
}

/// One pose a shutter sees: the sample, and the contact ratchet's beams at that instant
/// (`None`: the frame's own `beams`).
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// The state at that instant.
    pub sample: Sample,
    /// The beams at that instant.
    pub beams: Option<Vec<BeamSample>>,
    /// The free body's place at that instant (`None`: the frame's own `body`).
    pub body: Option<BodyPose>,
}

impl Frame {
    /// An instant (no exposure) of `sample` seen through `view` with `overlay`, its beams posed
    /// by the renderer's rule (`beams: None`).
    #[must_use]
    pub fn instant(sample: Sample, view: View, overlay: Overlay) -> Self {
        Self {
            sample,
            beams: None,
            view,
            overlay,
            subframes: Vec::new(),
            body: None,
        }
    }

    /// The camera this frame is seen through: the view's, raised with the free body when the
    /// view follows it ([`View::follow`]).
    #[must_use]
    pub fn camera(&self) -> super::camera::Camera {
        let mut c = self.view.camera;
        if let (true, Some(b)) = (self.view.follow, self.body) {
            let lift = Vec3::new(0.0, 0.0, -b.height_mm as f32);
            c.eye += lift;
            c.target += lift;
        }
        c
    }

    /// The robot's frame in the world's: the free body's pose, or the identity.
    #[must_use]
    pub fn world_from_robot(&self) -> Mat4 {
        self.body.map_or(Mat4::IDENTITY, |b| b.world_from_robot())
    }

    /// The frame of `trace` at `t` ms: its sample and, with the contact ratchet, its beams; an
    /// instant.
    #[must_use]
    pub fn of_trace(trace: &Trace, t: f64, view: View, overlay: Overlay) -> Self {
        Self {
            beams: trace.beams_at(t),
            body: trace.flight_at(t).map(|f| BodyPose::of(&f)),
            ..Self::instant(trace.at(t), view, overlay)
        }
    }
}

/// The tint of an engaged ratchet (linear RGB) — tests look for it.
pub const ENGAGED_TINT: [f32; 3] = [0.02, 0.80, 0.08];
/// The tint of a free ratchet (linear RGB).
pub const FREE_TINT: [f32; 3] = [0.85, 0.10, 0.03];
/// The support base's tint while the coil's arm is on its stop (§II-F), with the engagement
/// overlay.
pub const STOP_TINT: [f32; 3] = [1.0, 0.3, 0.0];
