//! A step's user torques from the shared laws: the springs, the Lorentz torque, drag, losses,
//! the coil stop and the compliant pawls, applied to the bodies before rapier's step.

use super::{Run, StepInputs};
use crate::rigid::{ROTOR, SHAFT, WINGS};
use glam::DVec3;
use rapier3d_f64::prelude::*;
use std::sync::Arc;

impl Run {
    /// Step `n`'s inputs from the state at its start: the ratchet's limit moved, the springs
    /// (at the predicted state under substeps), the drive, drag and the stick rule; the torques
    /// applied to the bodies (and the beams' springs, with contacts).
    pub(super) fn apply_torques(&mut self, n: u64) -> StepInputs {
        let la = Arc::clone(&self.l);
        let (l, set) = (&*la, self.set);
        let act = &l.actuator;
        let in_contact = self.contact_run.is_some();
        let (t0, dt) = if in_contact {
            (self.t_switch + (n - self.n1) as f64 * self.dt2, self.dt2)
        } else {
            (n as f64 * self.dt1, self.dt1)
        };
        let v_s = if set.drive {
            act.supply(t0 + 0.5 * dt)
        } else {
            0.0
        };
        let [tc, ts, tw] = self.s.theta;
        let [wc, ws, ww] = self.s.omega;
        // A free base turns the wings' and the coil's speeds in the air by its yaw rate.
        let yaw_rate = self.flight.as_ref().map_or(0.0, |fl| fl.state.yaw_rate);
        let scene = &mut self.world;
        if let Some(j) = scene.ratchet {
            let before = self.ratchet.lower();
            // Touch the joint only when its limit moves. (rapier re-lays out its joints after
            // any change to a jointed body, which the torques below make every step anyway.)
            let lo = match &self.pawl {
                Some(law) => self.ratchet.update_law(law, ts - tc),
                None => self.ratchet.update(ts - tc),
            };
            if lo != before {
                if let Some(joint) = scene.world.impulse_joints.get_mut(j, false) {
                    joint
                        .data
                        .set_limits(JointAxis::AngX, self.ratchet.joint_limits());
                }
            }
        }
        let e = if set.drive {
            act.electrical(tc, wc, v_s)
        } else {
            Default::default()
        };
        // Springs at the step's start, or, under substeps, at the predicted state.
        let alpha = self.contact_run.as_ref().map_or(0.0, |c| c.alpha);
        let (tc_s, con_s) = if in_contact {
            (tc + alpha * dt * wc, (ts - tw) + alpha * dt * (ws - ww))
        } else {
            (tc, ts - tw)
        };
        // The steel spring's torque on the wings; the shaft feels its opposite.
        let tau_con = -l.steel_spring.torque(con_s);
        let (lift, drag) = match &self.flight {
            None => (0.0, l.aero.drag_torque(ww)),
            Some(fl) => {
                let w_air = ww + yaw_rate;
                fl.air(l.aero.lift(w_air), l.aero.drag_torque(w_air), w_air)
            }
        };
        let applied = tau_con - drag;
        // Stick rule (§II-F): a wheel at rest stays at rest until the drive exceeds τ_losses.
        if self.stuck && l.losses.breakaway_margin(applied) > 0.0 {
            self.stuck = false;
        }
        let friction = l.losses.friction(ww, applied, self.stuck);
        // The arm on the support base past θ_stop (§II-F): the shared contact law.
        let stop = l.coil_stop.torque(tc_s, wc);
        let coil_loss = if self.flight.is_some() {
            l.losses.coil_torque(wc + yaw_rate)
        } else {
            l.losses.coil_torque(wc)
        };
        let torques = [
            l.titanium_spring.torque(tc_s) + e.torque + stop + coil_loss,
            -tau_con,
            applied + friction,
        ];
        // The compliant pawls' torque on the shaft (the ring feels its opposite): Coulomb
        // friction solved implicitly, as a time-stepping solver does — the torque that would
        // bring ring and shaft to one speed by the step's end, clamped to the band the tips can
        // give sliding back and sliding on, [τ(φ, −1), τ(φ, +1)]; the ring advancing onto a
        // lock is the limit joint's.
        let pawl = self.pawl.as_ref().map_or(0.0, |law| {
            let (i_c, i_s) = (self.izz[ROTOR], self.izz[SHAFT]);
            let phi = tc - ts;
            let rel_acc = torques[ROTOR] / i_c - torques[SHAFT] / i_s;
            let need = ((wc - ws) / dt + rel_acc) / (1.0 / i_c + 1.0 / i_s);
            let back = law.torque(phi, -1.0);
            let on = law.torque(phi, 1.0);
            let on = if law.locked(phi) { on.max(back) } else { on };
            need.clamp(back, on.max(back))
        });
        for (i, torque) in torques.iter().enumerate() {
            if let Some(rb) = scene.world.bodies.get_mut(scene.bodies[i]) {
                let extra = match i {
                    ROTOR => -pawl,
                    SHAFT => pawl,
                    _ => 0.0,
                };
                rb.reset_torques(false);
                rb.add_torque(DVec3::new(0.0, 0.0, *torque + extra), false);
            }
        }
        // The free base: the reactions of the rotor's and the wings' torques on it (the coil's
        // damping is the air's, the steel spring's and the pawls' are between moving bodies),
        // the table's friction, and the lift on the wings.
        let (base_torque, table) = match &self.flight {
            Some(fl) => {
                let others = -(torques[ROTOR] - coil_loss) - friction;
                let table = fl.table_torque(others, lift, dt);
                (others + table, table)
            }
            None => (0.0, 0.0),
        };
        if self.flight.is_some() {
            if let Some(rb) = scene.world.bodies.get_mut(scene.base) {
                rb.reset_torques(false);
                rb.add_torque(DVec3::new(0.0, 0.0, base_torque), false);
            }
            if let Some(rb) = scene.world.bodies.get_mut(scene.bodies[WINGS]) {
                rb.reset_forces(false);
                rb.add_force(DVec3::new(0.0, 0.0, -lift), false);
            }
        }
        if let Some(c) = &mut self.contact_run {
            c.ratchet.apply_beam_springs(&mut scene.world, c.alpha);
            c.ratchet.begin_step(&scene.world);
        }
        StepInputs {
            t0,
            dt,
            v_s,
            e,
            drag,
            friction,
            stop,
            coil_loss,
            torques,
            pawl,
            base_torque,
            table,
            lift,
        }
    }
}
