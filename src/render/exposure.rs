//! A camera's exposure: the poses a shutter open for a while sees (sub-frames sampled from the
//! trace), and accumulating their renders into one motion-blurred image.
//!
//! How many sub-frames: enough that no point of any moving part travels more than
//! [`SUBFRAME_ARC_MM`] between two of them, at most [`MAX_SUBFRAMES`]. At 47 rev/s a wing tip
//! (R = 20 mm) covers 17° (5.9 mm) in 1/1000 s: 17 sub-frames, one a degree, where the wing's own
//! width at its tip is 14° (5 mm chord), so every point of the blurred sector is swept by ~14
//! copies and its coverage steps by ≤ 1/14 — a smooth blur, not a fan of wings. A 1/60 s exposure
//! (282°) hits the cap: 64 sub-frames 4.4° apart, still 3 copies across the wing's width, which
//! reads as the translucent disc a person sees.

use super::background::srgb_byte;
use super::error::RenderError;
use super::frame::{Frame, Pose};
use super::readback::Readback;
use super::renderer::Renderer;
use crate::geometry::Part;
use crate::trace::{Sample, Trace};

/// The most any point may travel between two sub-frames, mm (1° at the 20 mm wing tip; chosen,
/// see the module doc).
pub const SUBFRAME_ARC_MM: f64 = 0.35;
/// The most sub-frames one exposure takes (each costs a render: 64 ≈ 6 s at 1280×720 on 2 CPU
/// cores; chosen).
pub const MAX_SUBFRAMES: usize = 64;
/// The longest exposure, µs (chosen: 0.1 s, a long hand-held exposure; [`MAX_SUBFRAMES`] keeps
/// its cost bounded).
pub const MAX_EXPOSURE_US: f64 = 100_000.0;

/// Checks an exposure given in µs by the option `name` (`--exposure-us`, `exposure_us`) and
/// returns it in ms, the trace's unit; the error names the option and the range.
pub fn exposure_ms_from_us(name: &str, us: f64) -> Result<f64, String> {
    if !(us.is_finite() && (0.0..=MAX_EXPOSURE_US).contains(&us)) {
        return Err(format!(
            "{name} {}: expected microseconds from 0 to {MAX_EXPOSURE_US}",
            crate::params::fmt_value(us)
        ));
    }
    Ok(us / 1000.0)
}

/// Points along the exposure at which the bodies' travel is measured (chosen: resolves a coil
/// reversal inside a 1/60 s exposure, ~4 coil cycles).
const TRAVEL_PROBES: usize = 256;

/// Picks the sub-frame poses of exposures for one robot (how far its parts reach from the axis
/// sets how many sub-frames a given motion needs). From [`Renderer::shutter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shutter {
    /// The largest distance from the spin axis of any part riding on each body, mm.
    reach: [f64; 4],
}

impl Shutter {
    /// Computes the sub-frame poses of an exposure of `exposure_ms` centred on `t_ms`, sampled
    /// from `trace`: `n` evenly spaced instants (mid-points of equal slices of the open shutter),
    /// `n` chosen by [`SUBFRAME_ARC_MM`] from how far the bodies travel. Empty for a zero (or
    /// negative) exposure: an instant. A contact-ratchet trace's beams come with each pose, so
    /// they blur as the shaft they ride on does.
    #[must_use]
    pub fn poses(&self, trace: &Trace, t_ms: f64, exposure_ms: f64) -> Vec<Pose> {
        if exposure_ms.is_nan() || exposure_ms <= 0.0 {
            return Vec::new();
        }
        let reach = self.reach;
        let t0 = t_ms - 0.5 * exposure_ms;
        let angles = |s: &Sample| [0.0, s.theta_coil, s.theta_shaft, s.theta_wing];
        let mut travel = [0.0f64; 4];
        let mut last = angles(&trace.at(t0));
        for k in 1..=TRAVEL_PROBES {
            let a = angles(&trace.at(t0 + exposure_ms * k as f64 / TRAVEL_PROBES as f64));
            for b in 0..4 {
                travel[b] += (a[b] - last[b]).abs();
            }
            last = a;
        }
        let arc = (0..4).map(|b| travel[b] * reach[b]).fold(0.0, f64::max);
        let n = ((arc / SUBFRAME_ARC_MM).ceil() as usize).clamp(1, MAX_SUBFRAMES);
        (0..n)
            .map(|k| {
                let t = t0 + exposure_ms * (k as f64 + 0.5) / n as f64;
                Pose {
                    sample: trace.at(t),
                    beams: trace.beams_at(t),
                    body: trace.flight_at(t).map(|f| super::frame::BodyPose::of(&f)),
                }
            })
            .collect()
    }
}

impl Renderer {
    /// The shutter of this robot's camera ([`Shutter::poses`] picks an exposure's poses).
    #[must_use]
    pub fn shutter(&self) -> Shutter {
        let mut reach = [0.0f64; 4];
        for part in Part::ALL {
            let (b0, b1) = part.bodies();
            let r = f64::from(self.part_bounds[part as usize].radius);
            for b in [b0, b1] {
                reach[b as usize] = reach[b as usize].max(r);
            }
        }
        Shutter { reach }
    }

    /// Renders every sub-frame of `frame` and averages them (in linear light, premultiplied by
    /// coverage, as the background is composited later) into one readback; the overlays are then
    /// drawn once, for the frame's own sample.
    pub(super) fn accumulate(&self, index: usize, frame: Frame) -> Result<Readback, RenderError> {
        let t = &self.targets;
        let n = frame.subframes.len();
        let mut sum = vec![0f32; (t.width * t.height * 4) as usize];
        let to_linear = self.background.to_linear();
        let mut add = |r: Readback| {
            for (acc, px) in sum.chunks_exact_mut(4).zip(r.pixels.chunks_exact(4)) {
                for k in 0..3 {
                    acc[k] += to_linear[px[k] as usize];
                }
                acc[3] += f32::from(px[3]) / 255.0;
            }
        };
        let mut pending = None;
        for (k, pose) in frame.subframes.iter().enumerate() {
            let sub = Frame {
                sample: pose.sample,
                beams: pose.beams.clone().or_else(|| frame.beams.clone()),
                body: pose.body.or(frame.body),
                subframes: Vec::new(),
                ..frame.clone()
            };
            let next = self.submit(k, k % 2, sub);
            if let Some(p) = pending.replace(next) {
                add(self.read_back(p)?);
            }
        }
        if let Some(p) = pending {
            add(self.read_back(p)?);
        }
        let inv = 1.0 / n.max(1) as f32;
        let pixels = sum
            .chunks_exact(4)
            .flat_map(|c| {
                [
                    srgb_byte(c[0] * inv),
                    srgb_byte(c[1] * inv),
                    srgb_byte(c[2] * inv),
                    (c[3] * inv * 255.0).round() as u8,
                ]
            })
            .collect();
        Ok(Readback {
            index,
            pixels,
            frame,
        })
    }

    /// Renders one frame (averaging its sub-frames if it has any) and reads it back.
    pub(super) fn render_readback(
        &self,
        index: usize,
        frame: Frame,
    ) -> Result<Readback, RenderError> {
        if frame.subframes.is_empty() {
            let p = self.submit(index, 0, frame);
            self.read_back(p)
        } else {
            self.accumulate(index, frame)
        }
    }
}
