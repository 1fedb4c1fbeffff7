//! What the step loop of [`super::run`] carries from step to step: the state at a step boundary,
//! the contact mechanism's run, and the helpers that turn them into trace samples.

use super::contact::ContactRatchet;
use super::run::BaseState;
use super::{ROTOR, SHAFT, WINGS};
use crate::laws::Laws;
use crate::trace::{BeamSample, ContactChannels, ContactSample, Sample};
use glam::DQuat;

/// Mechanical state at a step boundary plus the cumulative quantities of the trace.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct State {
    pub(super) t: f64,
    pub(super) theta: [f64; 3],
    pub(super) omega: [f64; 3],
    pub(super) v_s: f64,
    pub(super) engaged: bool,
    pub(super) ratchet_torque: f64,
    pub(super) e_in: f64,
    pub(super) e_heat: f64,
    pub(super) e_aero: f64,
    pub(super) e_loss: f64,
    pub(super) e_ratchet: f64,
    pub(super) t_engaged: f64,
    pub(super) engagements: u64,
    /// Cumulative energy the coil's stop dissipated, µJ.
    pub(super) e_stop: f64,
    /// Hits on the coil's stop so far, and whether the arm is on it now.
    pub(super) stop_hits: u64,
    pub(super) on_stop: bool,
    /// Kinetic energy of the contact ratchet's links, µJ.
    pub(super) link_kinetic: f64,
    /// Energy in the beam springs, µJ.
    pub(super) beam_spring: f64,
    /// The contact channels' per-step values.
    pub(super) contact: ContactSample,
    /// The free base (`flight.mode = "free"`); `None` clamped.
    pub(super) base: Option<BaseState>,
}

impl State {
    /// Books a step of `dt` ms that ended `engaged` or not: the engaged time, and a new
    /// engagement when the ratchet was free before.
    pub(super) fn note_engagement(&mut self, engaged: bool, dt: f64) {
        if engaged {
            self.t_engaged += dt;
            if !self.engaged {
                self.engagements += 1;
            }
        }
        self.engaged = engaged;
    }

    /// Books whether the arm ended a step on the coil's stop: a new hit when it was clear.
    pub(super) fn note_stop(&mut self, on_stop: bool) {
        if on_stop && !self.on_stop {
            self.stop_hits += 1;
        }
        self.on_stop = on_stop;
    }
}

/// The trace sample of state `s` (spin inertias `izz`), its law channels from `l`.
pub(super) fn sample(l: &Laws, izz: &[f64; 3], s: &State) -> Sample {
    let theta_con = s.theta[SHAFT] - s.theta[WINGS];
    let mut x = l.with_law_channels(Sample {
        t: s.t,
        theta_coil: s.theta[ROTOR],
        omega_coil: s.omega[ROTOR],
        theta_con,
        theta_shaft: s.theta[SHAFT],
        theta_wing: s.theta[WINGS],
        omega_wing: s.omega[WINGS],
        engaged: if s.engaged { 1.0 } else { 0.0 },
        v_s: s.v_s,
        ratchet_torque: s.ratchet_torque,
        e_in: s.e_in,
        e_heat: s.e_heat,
        e_aero: s.e_aero,
        e_loss: s.e_loss,
        e_kinetic: (0..3).map(|i| 0.5 * izz[i] * s.omega[i] * s.omega[i]).sum(),
        t_engaged: s.t_engaged,
        engagements: s.engagements as f64,
        e_ratchet: s.e_ratchet,
        e_stop: s.e_stop,
        stop_hits: s.stop_hits as f64,
        ..Sample::default()
    });
    if s.link_kinetic != 0.0 || s.beam_spring != 0.0 {
        x.e_kinetic += s.link_kinetic;
        x.e_spring += s.beam_spring;
    }
    if let Some(b) = &s.base {
        // The air's lift and drag, energies in the air's frame, the height stored with the
        // springs (see run/flight.rs).
        x.lift = b.lift;
        x.drag_torque = b.drag;
        x.e_kinetic += b.extra_kinetic;
        x.e_spring += b.potential;
    }
    x
}

/// The change of spin angle about z from rotation `a` to rotation `b`, rad, in (−π, π]: the
/// angle of (b.w + i·b.z)·conj(a.w + i·a.z), doubled, i.e. `2·atan2(b.z, b.w) − 2·atan2(a.z,
/// a.w)` wrapped (q and −q are the same rotation, so the product's sign is free). A step turns a
/// body by a few mrad at most, so the series of atan to x⁷ (error below x⁹/9 < 1e-19 for
/// |x| < 0.01) stands in for libm's atan2, which cost a tenth of the step.
#[inline]
pub(super) fn spin_increment(a: DQuat, b: DQuat) -> f64 {
    let mut dz = a.w * b.z - a.z * b.w;
    let mut dw = a.w * b.w + a.z * b.z;
    if dw < 0.0 {
        dz = -dz;
        dw = -dw;
    }
    if dz.abs() < 0.01 * dw {
        let x = dz / dw;
        let x2 = x * x;
        2.0 * x * (1.0 - x2 * (1.0 / 3.0 - x2 * (0.2 - x2 / 7.0)))
    } else {
        2.0 * dz.atan2(dw)
    }
}

/// The contact mechanism while it runs, and its per-beam channels of the last two steps.
pub(super) struct ContactRun {
    pub(super) ratchet: ContactRatchet,
    pub(super) channels: ContactChannels,
    pub(super) prev: Vec<BeamSample>,
    pub(super) now: Vec<BeamSample>,
    /// (N−1)/(2N): where the springs are evaluated within the step.
    pub(super) alpha: f64,
    pub(super) mismatch_sq: f64,
    pub(super) transmitted_sq: f64,
    pub(super) steps: u64,
    /// The ratchet's events, found step by step.
    pub(super) events: super::contact::EventDetector,
}

/// One beam's trace channels from its measured state.
pub(super) fn beam_sample(b: &super::contact::BeamState) -> BeamSample {
    let f = b.force_direction;
    BeamSample {
        deflection: b.deflection_rad as f32,
        force: [(f[0] * b.force_mn) as f32, (f[1] * b.force_mn) as f32],
        normal_force: b.normal_force_mn as f32,
        tip_torque: b.tip_torque_unm as f32,
        overlap: b.overlap_mm as f32,
        contact: if b.in_contact { 1.0 } else { 0.0 },
    }
}

/// The beams at fraction `u` between two steps' ends, `p` and `q`: continuous values blended,
/// the contact flag from the step's end.
pub(super) fn blend_beams(p: &[BeamSample], q: &[BeamSample], u: f64) -> Vec<BeamSample> {
    p.iter()
        .zip(q)
        .map(|(x, y)| BeamSample {
            contact: y.contact,
            ..BeamSample::lerp(x, y, u)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn spin_increment_is_the_wrapped_difference_of_atan2_angles() {
        let reference = |a: f64, b: f64| {
            let d = (b - a).rem_euclid(TAU);
            if d > PI {
                d - TAU
            } else {
                d
            }
        };
        for &a in &[0.0, 0.3, -2.9, 3.1, 40.0] {
            // Step sizes from rounding level to the series' limit, and large ones for the
            // atan2 fall-back; both signs.
            for &d in &[1e-12, 3e-4, 8.6e-3, 0.0199, 0.021, 0.5, 3.0] {
                for d in [d, -d] {
                    let (qa, qb) = (DQuat::from_rotation_z(a), DQuat::from_rotation_z(a + d));
                    let got = spin_increment(qa, qb);
                    let want = reference(a, a + d);
                    assert!((got - want).abs() < 1e-15 * (1.0 + want.abs()), "{a} {d}");
                    // q and −q are one rotation: the increment ignores the sign.
                    assert!((spin_increment(qa, -qb) - want).abs() < 1e-15 * (1.0 + want.abs()));
                }
            }
        }
    }
}
