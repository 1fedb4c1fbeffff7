//! A step's energies and ratchet state, booked after rapier's step: with the contact ratchet
//! each torque's work along the step's actual turn and the shaft assembly's balance; with a
//! joint-limit ratchet each torque's work with the step's mean speed and the limit's impulse
//! times the mean slip (the module doc of [`super`] gives the formulation).

use super::{BaseState, Run, StepInputs};
use crate::rigid::state::beam_sample;
use crate::rigid::{ROTOR, SHAFT, WINGS};
use crate::trace::ContactSample;
use rapier3d_f64::prelude::*;

impl Run {
    /// A contact step's energies (each torque's work along the step's actual turn; the
    /// ratchet's, the shaft assembly's balance) and the mechanism's state.
    pub(super) fn book_contact_step(
        &mut self,
        step: &StepInputs,
        theta: &[f64; 3],
        omega: &[f64; 3],
    ) {
        let Some(c) = &mut self.contact_run else {
            return;
        };
        let (s, diag, izz) = (&mut self.s, &mut self.diag, self.izz);
        let (dt, e, drag, friction, torques) =
            (step.dt, step.e, step.drag, step.friction, step.torques);
        let m = c.ratchet.measure(&self.world.world).clone();
        c.events
            .observe(step.t0 + step.dt, &m, theta[ROTOR], theta[SHAFT]);
        // Work of each torque along the step's actual turn.
        let turn = |i: usize| theta[i] - s.theta[i];
        s.e_in += e.p_net * dt;
        s.e_heat += e.p_heat * dt;
        s.e_aero += drag * turn(WINGS);
        s.e_loss -= friction * turn(WINGS) + step.coil_loss * turn(ROTOR);
        let stop = &self.l.coil_stop;
        s.e_stop -=
            step.stop * turn(ROTOR) + (stop.energy(theta[ROTOR]) - stop.energy(s.theta[ROTOR]));
        let on_stop = stop.is_present() && stop.penetration(theta[ROTOR]) > 0.0;
        // The shaft assembly's balance: what the ring gave it through the contacts and the
        // steel spring's pull on the shaft, less what it stored, was dissipated.
        let e_assembly =
            |kin_shaft: f64, link_kin: f64, beam_spring: f64| kin_shaft + link_kin + beam_spring;
        let before = e_assembly(
            0.5 * izz[SHAFT] * s.omega[SHAFT] * s.omega[SHAFT],
            s.link_kinetic,
            s.beam_spring,
        );
        let after = e_assembly(
            0.5 * izz[SHAFT] * omega[SHAFT] * omega[SHAFT],
            m.link_kinetic_uj,
            m.spring_energy_uj,
        );
        let absorbed = m.ring_work_uj + torques[SHAFT] * turn(SHAFT) - (after - before);
        s.e_ratchet += absorbed;
        diag.e_ratchet_uj += absorbed;
        s.link_kinetic = m.link_kinetic_uj;
        s.beam_spring = m.spring_energy_uj;
        s.note_stop(on_stop);
        s.note_engagement(m.loaded_beams > 0, dt);
        s.ratchet_torque = m.tip_torque_sum_unm;
        let miss = m.tip_torque_sum_unm - m.transmitted_torque_unm;
        if miss.is_finite() {
            diag.max_torque_mismatch_unm = diag.max_torque_mismatch_unm.max(miss.abs());
            c.mismatch_sq += miss * miss;
            c.transmitted_sq += m.transmitted_torque_unm * m.transmitted_torque_unm;
            c.steps += 1;
        }
        s.contact = ContactSample {
            loaded_beams: f64::from(m.loaded_beams),
            tunnelling: s.contact.tunnelling + f64::from(m.new_tunnelling_events),
            max_overlap: m.max_overlap_mm,
            e_friction: s.contact.e_friction + m.friction_dissipation_uj,
        };
        std::mem::swap(&mut c.prev, &mut c.now);
        c.now.clear();
        c.now.extend(m.beams.iter().map(beam_sample));
    }

    /// A joint-limit step's energies (each torque's work with the step's mean speed, so each
    /// body's kinetic energy balances its torques; the limit's, its impulse times the mean
    /// slip) and the ratchet's state from the limit's impulse.
    pub(super) fn book_limit_step(
        &mut self,
        step: &StepInputs,
        theta: &[f64; 3],
        omega: &[f64; 3],
    ) {
        let scene = &self.world;
        let impulse = scene
            .ratchet
            .and_then(|j| scene.world.impulse_joints.get(j))
            .and_then(|j| j.data.limits(JointAxis::AngX))
            .map_or(0.0, |lim| lim.impulse);
        let (s, izz) = (&mut self.s, self.izz);
        let (dt, e, drag, friction, torques) =
            (step.dt, step.e, step.drag, step.friction, step.torques);
        // Energies of the step.
        let mean = |i: usize, w: &[f64; 3]| 0.5 * (s.omega[i] + w[i]);
        let mut work_user = 0.0;
        let mut d_kin = 0.0;
        for i in 0..3 {
            work_user += torques[i] * mean(i, omega) * dt;
            d_kin += 0.5 * izz[i] * (omega[i] * omega[i] - s.omega[i] * s.omega[i]);
        }
        // A free base: the same balance in the air's frame (every torque's work at the bodies'
        // speeds in it, the base's torque and the lift and weight on the rising body, and the
        // kinetic energy of every body in that frame); `extra` is what the air's frame adds.
        let extra = self.flight.as_ref().map(|fl| {
            let (a, b) = (s.base.unwrap_or_default(), fl.state);
            let yaw_mean = 0.5 * (a.yaw_rate + b.yaw_rate);
            let climb_mean = 0.5 * (a.climb + b.climb);
            let work = (torques.iter().sum::<f64>() + step.base_torque) * yaw_mean * dt
                + (step.lift - fl.weight) * climb_mean * dt;
            let kinetic = |w: &[f64; 3], base: &BaseState| {
                let spin: f64 = (0..3)
                    .map(|i| 0.5 * izz[i] * ((w[i] + base.yaw_rate).powi(2) - w[i] * w[i]))
                    .sum();
                spin + 0.5 * fl.izz * base.yaw_rate * base.yaw_rate
                    + 0.5 * fl.mass * base.climb * base.climb
            };
            let (k0, k1) = (kinetic(&s.omega, &a), kinetic(omega, &b));
            (work, k1 - k0, k1, yaw_mean, climb_mean)
        });
        if let Some((work, dk, ..)) = extra {
            work_user += work;
            d_kin += dk;
        }
        self.diag.e_ratchet_uj += work_user - d_kin;
        let w_mean = mean(WINGS, omega);
        s.e_in += e.p_net * dt;
        s.e_heat += e.p_heat * dt;
        s.e_aero += drag * w_mean * dt;
        s.e_loss -= friction * w_mean * dt + step.coil_loss * mean(ROTOR, omega) * dt;
        if let (Some((_, _, kinetic, yaw_mean, climb_mean)), Some(fl)) = (extra, &self.flight) {
            // The air's torques at the speeds in its frame; the air's lift does work on the
            // rising body (booked against the aero work); the table's friction is a loss.
            s.e_aero += drag * yaw_mean * dt - step.lift * climb_mean * dt;
            s.e_loss -= step.coil_loss * yaw_mean * dt + step.table * yaw_mean * dt;
            s.base = Some(BaseState {
                lift: step.lift,
                drag,
                extra_kinetic: kinetic,
                potential: fl.weight * fl.state.height,
                ground: fl.ground_factor(),
                ..fl.state
            });
        }
        // The stop's work on the rotor (with the mean speed, as the other torques') less what
        // its contact holds elastically is what it dissipated.
        let stop = &self.l.coil_stop;
        let theta_end = theta[ROTOR];
        s.e_stop -= step.stop * mean(ROTOR, omega) * dt
            + (stop.energy(theta_end) - stop.energy(s.theta[ROTOR]));
        s.note_stop(stop.is_present() && stop.penetration(theta_end) > 0.0);
        // The limit's angular impulse on the shaft is −impulse (it pushes the shaft ahead of
        // the ring); its work is that times the step's mean slip speed ω_shaft − ω_ring.
        let slip = 0.5 * ((s.omega[SHAFT] - s.omega[ROTOR]) + (omega[SHAFT] - omega[ROTOR]));
        s.e_ratchet += impulse * slip;
        // The compliant pawls: the work the bodies did on them (−τ·slip), less what their
        // beams store; the limit's energy check gets it too (their torque is not in
        // `torques`).
        if let Some(law) = &self.pawl {
            let phi = |th: &[f64; 3]| th[ROTOR] - th[SHAFT];
            let beams = law.energy(phi(theta)) - law.energy(0.0);
            let absorbed = -step.pawl * slip * dt - (beams - s.beam_spring);
            s.e_ratchet += absorbed;
            self.diag.e_ratchet_uj -= beams - s.beam_spring;
            s.beam_spring = beams;
        }
        s.note_engagement(impulse < 0.0, dt);
        s.ratchet_torque = -impulse / dt + step.pawl;
    }
}
