//! The trace samples that fall in a step, interpolated between its two ends.

use super::{RigidRun, Run, StepInputs};
use crate::rigid::state::{blend_beams, sample, State};
use crate::trace::{ContactSample, Sample};
use crate::trace::{ModelKind, Trace};
use std::sync::Arc;

impl Run {
    /// The trace samples that fall in the step from `prev` to the current state: continuous
    /// channels interpolated, discrete ones from the step's end; the contact channels beside
    /// them (the beams blended between the step's two ends, at rest before the contacts).
    pub(super) fn record(&mut self, prev: &State, step: &StepInputs) {
        let la = Arc::clone(&self.l);
        let (l, izz, set) = (&*la, &self.izz, self.set);
        let (s, t0, dt) = (&self.s, step.t0, step.dt);
        let n_samples = self.n_samples;
        if !(self.next_sample < n_samples && set.clock.time(self.next_sample) <= s.t + 1e-9 * dt) {
            return;
        }
        let (a, b) = (sample(l, izz, prev), sample(l, izz, s));
        while self.next_sample < n_samples {
            let t_s = set.clock.time(self.next_sample);
            if t_s > s.t + 1e-9 * dt {
                break;
            }
            let u = ((t_s - t0) / dt).clamp(0.0, 1.0);
            let between = Sample::lerp(&a, &b, u);
            if let (Some(fl), Some(pa), Some(pb)) = (&mut self.flight, prev.base, s.base) {
                let fs = fl.sample(&pa, &pb, t_s, u, between.omega_wing);
                fl.samples.push(fs);
            }
            // Discrete channels from the step's end: the state the step ended in.
            self.samples.push(Sample {
                t: t_s,
                engaged: b.engaged,
                v_s: b.v_s,
                engagements: b.engagements,
                stop_hits: b.stop_hits,
                ..between
            });
            let ch = match &mut self.contact_run {
                Some(c) => Some((&mut c.channels, Some((&c.prev, &c.now)))),
                None => self.channels.as_mut().map(|c| (c, None)),
            };
            if let Some((ch, beams_now)) = ch {
                let extra = ContactSample {
                    e_friction: prev.contact.e_friction
                        + (s.contact.e_friction - prev.contact.e_friction) * u,
                    ..s.contact
                };
                match beams_now {
                    Some((p, q)) => ch.push(&blend_beams(p, q, u), extra),
                    None => ch.push(&self.rest, extra),
                }
            }
            self.next_sample += 1;
        }
    }

    /// The trace so far (a copy of the samples, the contact channels left out).
    pub(crate) fn trace_so_far(&self) -> Trace {
        Trace {
            model: ModelKind::Rigid,
            provenance: Default::default(),
            drive_frequency_hz: self.l.actuator.drive.frequency_at(self.set.duration_ms) * 1000.0,
            samples: self.samples.clone(),
            contact: None,
            flight: self.flight.as_ref().map(|f| f.samples.clone()),
        }
    }

    /// The finished run: the axis-hold figures, the contact channels' RMS figures, the trace.
    pub(crate) fn finish(mut self) -> RigidRun {
        let diag = &mut self.diag;
        diag.max_tilt_rad = 2.0 * self.max_tilt_sq.sqrt().min(1.0).asin();
        diag.max_off_axis_mm = self.max_off_axis_sq.sqrt();
        let contact_channels = match self.contact_run {
            Some(c) => {
                if c.steps > 0 {
                    diag.rms_torque_mismatch_unm = (c.mismatch_sq / c.steps as f64).sqrt();
                    diag.rms_transmitted_torque_unm = (c.transmitted_sq / c.steps as f64).sqrt();
                }
                let mut ch = c.channels;
                ch.events = c.events.log;
                Some(ch)
            }
            None => self.channels,
        };
        RigidRun {
            trace: Trace {
                model: ModelKind::Rigid,
                provenance: Default::default(),
                drive_frequency_hz: self.l.actuator.drive.frequency_at(self.set.duration_ms)
                    * 1000.0,
                samples: self.samples,
                contact: contact_channels,
                flight: self.flight.map(|f| f.samples),
            },
            diagnostics: self.diag,
        }
    }
}
