//! The step loop of the rigid model: user torques from the shared laws, one rapier step, the
//! ratchet (a moving limit, or the contact mechanism), energies and the trace.
//!
//! Per step with a joint-limit ratchet (symplectic Euler, `num_solver_iterations = 1`,
//! DESIGN §7):
//! 1. read angles (`2·atan2(q.z, q.w)`, unwrapped, accumulated step by step with
//!    [`spin_increment`]) and speeds (`angvel().z`);
//! 2. move the ratchet's limit (see [`super::ratchet`]);
//! 3. apply user torques from the state at the step's start: titanium spring −k_coil·θ_coil and
//!    the Lorentz torque on the rotor (its reaction on the fixed base needs no body), the steel
//!    spring ∓k_con·θ_con on shaft and wings (equal and opposite), aero drag and the loss torque
//!    on the wings with the stick rule of the reduced model;
//! 4. step; read the ratchet's limit impulse (engaged when it pushes, torque = impulse/dt);
//! 5. accumulate energies: electrical in and heat at the step's current, mechanical work of each
//!    dissipative torque with the step's mean speed (so each body's kinetic energy balances
//!    its torques exactly over the step), and the energy the limit absorbed: its angular impulse
//!    times the step's mean ring–shaft slip speed (the work of an impulse in an inelastic catch).
//!
//! With the contact ratchet (`ratchet.kind = "contact"`, [`super::contact`]) the run is the
//! ideal clutch up to `contact.start_s` (a warm start; 0: none), then the limit joint is removed,
//! the beams and the ring's colliders are built with the bodies where they are, and the steps
//! take `contact.step_us` with `contact.substeps` substeps. The springs (titanium, steel, and the
//! beams') are then evaluated at the predicted state θ + (N−1)/(2N)·dt·ω, the only form that keeps
//! them energy-honest under rapier's N-substep integrator (DESIGN §7); each torque's work is
//! booked along the step's actual turn; the ratchet's dissipation is the shaft assembly's
//! balance (the ring's contact work, less the steel spring's pull and the change of the shaft's,
//! links' and beam springs' energy), its friction part measured at the contacts. The engaged
//! state is "a beam carries load", the transmitted torque the sum of the tips' torques.
//!
//! Long file: the step loop is one function by design (the order of springs, ratchet, contact
//! measurement and sampling within a step is the physics); its helpers stay beside it.

use super::contact::{ContactRatchet, Mechanism};
use super::ratchet::RatchetLimit;
use super::scene::RapierScene;
use super::settings::{check, RigidError, RigidSettings};
use super::{ROTOR, SHAFT, WINGS};
use crate::geometry::PartGeometry;
use crate::laws::Laws;
use crate::params::{RatchetKind, RobotFile};
use crate::trace::{BeamSample, ContactChannels, ContactSample, ModelKind, Sample, Trace};
use glam::{DQuat, DVec3};
use rapier3d_f64::prelude::*;

/// What a rigid run measures besides its trace: how well the joints held the spin axis, and the
/// energy the ratchet's constraint absorbed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RigidDiagnostics {
    /// Largest tilt of any moving body's spin axis from world z, rad.
    pub max_tilt_rad: f64,
    /// Largest distance of any moving body's centre of mass from the spin axis, mm.
    pub max_off_axis_mm: f64,
    /// Largest axial displacement of any moving body's centre of mass from its rest position
    /// (gravity sag), mm.
    pub max_axial_mm: f64,
    /// Energy absorbed by the ratchet (the constraint's work, ΔE_kinetic − Σ user-torque work
    /// per step, for a joint-limit ratchet; the trace's `e_ratchet` for the contact one),
    /// cumulative, µJ: an independent check of the trace's `e_ratchet`.
    pub e_ratchet_uj: f64,
    /// Steps taken.
    pub steps: u64,
    /// Spin-axis inertias in use (rotor, shaft, wings), mg·mm².
    pub izz: [f64; 3],
    /// The contact ratchet's derived numbers (contact runs only).
    pub mechanism: Option<Mechanism>,
    /// Largest Σ tip torque − transmitted torque (the shaft assembly's momentum balance) seen in
    /// any step, µN·m (contact runs only): how closely the contact forces read back account for
    /// what the shaft received.
    pub max_torque_mismatch_unm: f64,
    /// RMS of the same over the contact steps, µN·m, beside the RMS transmitted torque.
    pub rms_torque_mismatch_unm: f64,
    /// RMS transmitted torque over the contact steps, µN·m.
    pub rms_transmitted_torque_unm: f64,
}

/// A rigid run: its trace and diagnostics.
#[derive(Debug, Clone)]
pub struct RigidRun {
    /// The trace (model = rigid), same channels as the reduced model's.
    pub trace: Trace,
    /// Axis hold and constraint energy.
    pub diagnostics: RigidDiagnostics,
}

/// Mechanical state at a step boundary plus the cumulative quantities of the trace.
#[derive(Debug, Clone, Copy, Default)]
struct State {
    t: f64,
    theta: [f64; 3],
    omega: [f64; 3],
    v_s: f64,
    engaged: bool,
    ratchet_torque: f64,
    e_in: f64,
    e_heat: f64,
    e_aero: f64,
    e_loss: f64,
    e_ratchet: f64,
    t_engaged: f64,
    engagements: u64,
    /// Kinetic energy of the contact ratchet's links, µJ.
    link_kinetic: f64,
    /// Energy in the beam springs, µJ.
    beam_spring: f64,
    /// The contact channels' per-step values.
    contact: ContactSample,
}

fn sample(l: &Laws, izz: &[f64; 3], s: &State) -> Sample {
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
        ..Sample::default()
    });
    if s.link_kinetic != 0.0 || s.beam_spring != 0.0 {
        x.e_kinetic += s.link_kinetic;
        x.e_spring += s.beam_spring;
    }
    x
}

/// The change of spin angle about z from rotation `a` to rotation `b`, rad, in (−π, π]: the
/// angle of (b.w + i·b.z)·conj(a.w + i·a.z), doubled, i.e. `2·atan2(b.z, b.w) − 2·atan2(a.z,
/// a.w)` wrapped (q and −q are the same rotation, so the product's sign is free). A step turns a
/// body by a few mrad at most, so the series of atan to x⁷ (error below x⁹/9 < 1e-19 for
/// |x| < 0.01) stands in for libm's atan2, which cost a tenth of the step.
#[inline]
fn spin_increment(a: DQuat, b: DQuat) -> f64 {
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
struct ContactRun {
    ratchet: ContactRatchet,
    channels: ContactChannels,
    prev: Vec<BeamSample>,
    now: Vec<BeamSample>,
    /// (N−1)/(2N): where the springs are evaluated within the step.
    alpha: f64,
    mismatch_sq: f64,
    transmitted_sq: f64,
    steps: u64,
}

fn beam_sample(b: &super::contact::BeamState) -> BeamSample {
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

/// Simulates the robot file `f` with its laws `l` and settings `set`, calling `progress` with the
/// fraction done now and then. The trace's `robot` name is left empty for the caller
/// ([`crate::robot::Robot`]) to fill.
#[allow(clippy::too_many_lines)]
pub fn simulate(
    f: &RobotFile,
    l: &Laws,
    g: &PartGeometry,
    set: &RigidSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<RigidRun, RigidError> {
    let inertias = check(f, l, g, set)?;
    let act = &l.actuator;
    let dt1 = set.dt_ms;
    let izz = inertias.izz;
    let contact = set.ratchet && f.ratchet.kind == RatchetKind::Contact;

    let theta0 = set.initial_coil_angle;
    // The contact ratchet's warm start runs the ideal clutch.
    let limit_kind = if contact {
        RatchetKind::Ideal
    } else {
        f.ratchet.kind
    };
    let mut ratchet = RatchetLimit::new(limit_kind, g.catches_per_turn(), -theta0);
    let RapierScene {
        mut world,
        bodies: h,
        ratchet: mut ratchet_joint,
    } = RapierScene::new(&inertias, set, &ratchet);
    // Steps: all at dt1; or, with contacts, n1 at dt1 (the warm start) then n2 at dt2.
    let (n1, dt2, n2) = if contact {
        let n1 = (f.contact.start_s * 1000.0 / dt1).round() as u64;
        let dt2 = f.contact.step_us / 1000.0;
        let n2 = ((set.duration_ms - n1 as f64 * dt1) / dt2).round().max(1.0) as u64;
        (n1, dt2, n2)
    } else {
        ((set.duration_ms / dt1).round().max(1.0) as u64, dt1, 0)
    };
    let n_steps = n1 + n2;
    let t_switch = n1 as f64 * dt1;
    let t_end = t_switch + n2 as f64 * dt2;
    let n_samples = set.clock.count(t_end) as usize;
    // Capacity capped: the count is bounded by the caller's checks, and a larger one grows.
    let mut samples = Vec::with_capacity(n_samples.min(1 << 20));
    let beams = g.beams.count as usize;
    let mut contact_run: Option<ContactRun> = None;
    let mut channels = contact.then(|| ContactChannels::new(beams, t_switch));

    let mut s = State {
        theta: [theta0, 0.0, 0.0],
        v_s: act.supply(0.5 * dt1),
        ..State::default()
    };
    let mut last_q = h.map(|b| {
        world
            .bodies
            .get(b)
            .map_or(DQuat::IDENTITY, |rb| rb.position().rotation)
    });
    let rest_com_z = h.map(|b| world.bodies.get(b).map_or(0.0, |rb| rb.center_of_mass().z));
    let (mut max_tilt_sq, mut max_off_axis_sq) = (0.0_f64, 0.0_f64);
    let mut stuck = true;
    let mut diag = RigidDiagnostics {
        izz,
        ..RigidDiagnostics::default()
    };
    samples.push(sample(l, &izz, &s));
    let rest = vec![BeamSample::default(); beams];
    if let Some(c) = &mut channels {
        c.push(&rest, ContactSample::default());
    }
    let mut next_sample = 1usize;

    for n in 0..n_steps {
        if contact && n == n1 {
            // The contact ratchet takes over: no more limit; beams and teeth from here.
            if let Some(j) = ratchet_joint.take() {
                world.impulse_joints.remove(j, true);
            }
            world.integration_parameters = super::contact::integration_parameters(f);
            let mechanism = Mechanism::new(f, g)?;
            diag.mechanism = Some(mechanism);
            let r = ContactRatchet::build(&mut world, h[ROTOR], h[SHAFT], f, g, mechanism)?;
            let substeps = f64::from(f.contact.substeps.max(1));
            let mut ch = channels.take().unwrap_or_default();
            ch.catch_positions_per_turn = g.catches_per_turn();
            ch.tip_area_mm2 = mechanism.tip_area_mm2;
            ch.buckling_load_mn = mechanism.buckling_load_mn;
            contact_run = Some(ContactRun {
                ratchet: r,
                channels: ch,
                prev: rest.clone(),
                now: rest.clone(),
                alpha: (substeps - 1.0) / (2.0 * substeps),
                mismatch_sq: 0.0,
                transmitted_sq: 0.0,
                steps: 0,
            });
            s.engaged = false;
        }
        let in_contact = contact_run.is_some();
        let (t0, dt) = if in_contact {
            (t_switch + (n - n1) as f64 * dt2, dt2)
        } else {
            (n as f64 * dt1, dt1)
        };
        let v_s = if set.drive {
            act.supply(t0 + 0.5 * dt)
        } else {
            0.0
        };
        let [tc, ts, tw] = s.theta;
        let [wc, ws, ww] = s.omega;
        if let Some(j) = ratchet_joint {
            let before = ratchet.lower();
            // Touch the joint only when its limit moves. (rapier re-lays out its joints after
            // any change to a jointed body, which the torques below make every step anyway.)
            if ratchet.update(ts - tc) != before {
                if let Some(joint) = world.impulse_joints.get_mut(j, false) {
                    joint
                        .data
                        .set_limits(JointAxis::AngX, ratchet.joint_limits());
                }
            }
        }
        let e = if set.drive {
            act.electrical(tc, wc, v_s)
        } else {
            Default::default()
        };
        // Springs at the step's start, or, under substeps, at the predicted state.
        let alpha = contact_run.as_ref().map_or(0.0, |c| c.alpha);
        let (tc_s, con_s) = if in_contact {
            (tc + alpha * dt * wc, (ts - tw) + alpha * dt * (ws - ww))
        } else {
            (tc, ts - tw)
        };
        // The steel spring's torque on the wings; the shaft feels its opposite.
        let tau_con = -l.steel_spring.torque(con_s);
        let drag = l.aero.drag_torque(ww);
        let applied = tau_con - drag;
        // Stick rule (§II-F): a wheel at rest stays at rest until the drive exceeds τ_losses.
        if stuck && l.losses.breakaway_margin(applied) > 0.0 {
            stuck = false;
        }
        let friction = l.losses.friction(ww, applied, stuck);
        let torques = [
            l.titanium_spring.torque(tc_s) + e.torque,
            -tau_con,
            applied + friction,
        ];
        for i in 0..3 {
            if let Some(rb) = world.bodies.get_mut(h[i]) {
                rb.reset_torques(false);
                rb.add_torque(DVec3::new(0.0, 0.0, torques[i]), false);
            }
        }
        if let Some(c) = &mut contact_run {
            c.ratchet.apply_beam_springs(&mut world, c.alpha);
            c.ratchet.begin_step(&world);
        }
        world.step();

        let mut theta = [0.0; 3];
        let mut omega = [0.0; 3];
        for i in 0..3 {
            let Some(rb) = world.bodies.get(h[i]) else {
                continue;
            };
            let q = rb.position().rotation;
            theta[i] = s.theta[i] + spin_increment(last_q[i], q);
            last_q[i] = q;
            omega[i] = rb.angvel().z;
            let com = rb.center_of_mass();
            max_tilt_sq = max_tilt_sq.max(q.x * q.x + q.y * q.y);
            max_off_axis_sq = max_off_axis_sq.max(com.x * com.x + com.y * com.y);
            diag.max_axial_mm = diag.max_axial_mm.max((com.z - rest_com_z[i]).abs());
        }
        if !stuck && ww > 0.0 && omega[WINGS] <= 0.0 {
            // The wheel stopped within the step: it sticks (the reduced model's ω_wing ↓ 0).
            if let Some(rb) = world.bodies.get_mut(h[WINGS]) {
                rb.set_angvel(DVec3::ZERO, false);
            }
            s.e_loss += 0.5 * izz[WINGS] * omega[WINGS] * omega[WINGS];
            omega[WINGS] = 0.0;
            stuck = true;
        }
        if stuck && omega[WINGS] != 0.0 {
            // Held by friction: any speed left is the joint solver's rounding.
            if let Some(rb) = world.bodies.get_mut(h[WINGS]) {
                rb.set_angvel(DVec3::ZERO, false);
            }
            omega[WINGS] = 0.0;
        }

        let prev = s;
        if let Some(c) = &mut contact_run {
            let m = c.ratchet.measure(&world).clone();
            // Work of each torque along the step's actual turn.
            let turn = |i: usize| theta[i] - s.theta[i];
            s.e_in += e.p_net * dt;
            s.e_heat += e.p_heat * dt;
            s.e_aero += drag * turn(WINGS);
            s.e_loss -= friction * turn(WINGS);
            // The shaft assembly's balance: what the ring gave it through the contacts and the
            // steel spring's pull on the shaft, less what it stored, was dissipated.
            let e_assembly = |kin_shaft: f64, link_kin: f64, beam_spring: f64| {
                kin_shaft + link_kin + beam_spring
            };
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
            let engaged = m.loaded_beams > 0;
            if engaged {
                s.t_engaged += dt;
                if !s.engaged {
                    s.engagements += 1;
                }
            }
            s.engaged = engaged;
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
        } else {
            let impulse = ratchet_joint
                .and_then(|j| world.impulse_joints.get(j))
                .and_then(|j| j.data.limits(JointAxis::AngX))
                .map_or(0.0, |lim| lim.impulse);

            // Energies of the step.
            let mean = |i: usize, w: &[f64; 3]| 0.5 * (s.omega[i] + w[i]);
            let mut work_user = 0.0;
            let mut d_kin = 0.0;
            for i in 0..3 {
                work_user += torques[i] * mean(i, &omega) * dt;
                d_kin += 0.5 * izz[i] * (omega[i] * omega[i] - s.omega[i] * s.omega[i]);
            }
            diag.e_ratchet_uj += work_user - d_kin;
            let w_mean = mean(WINGS, &omega);
            s.e_in += e.p_net * dt;
            s.e_heat += e.p_heat * dt;
            s.e_aero += drag * w_mean * dt;
            s.e_loss -= friction * w_mean * dt;
            // The limit's angular impulse on the shaft is −impulse (it pushes the shaft ahead of
            // the ring); its work is that times the step's mean slip speed ω_shaft − ω_ring.
            let slip = 0.5 * ((s.omega[SHAFT] - s.omega[ROTOR]) + (omega[SHAFT] - omega[ROTOR]));
            s.e_ratchet += impulse * slip;
            let engaged = impulse < 0.0;
            if engaged {
                s.t_engaged += dt;
                if !s.engaged {
                    s.engagements += 1;
                }
            }
            s.engaged = engaged;
            s.ratchet_torque = -impulse / dt;
        }
        s.theta = theta;
        s.omega = omega;
        s.v_s = v_s;
        s.t = t0 + dt;

        if !(theta.iter().chain(&omega).all(|x| x.is_finite())) {
            return Err(RigidError::NonFinite { t_ms: s.t });
        }
        act.check_coil_angle(s.t, theta[ROTOR])?;
        if next_sample < n_samples && set.clock.time(next_sample) <= s.t + 1e-9 * dt {
            let (a, b) = (sample(l, &izz, &prev), sample(l, &izz, &s));
            while next_sample < n_samples {
                let t_s = set.clock.time(next_sample);
                if t_s > s.t + 1e-9 * dt {
                    break;
                }
                let u = ((t_s - t0) / dt).clamp(0.0, 1.0);
                // Discrete channels from the step's end: the state the step ended in.
                let x = Sample {
                    t: t_s,
                    engaged: b.engaged,
                    v_s: b.v_s,
                    engagements: b.engagements,
                    ..Sample::lerp(&a, &b, u)
                };
                samples.push(x);
                let ch = match &mut contact_run {
                    Some(c) => Some((&mut c.channels, Some((&c.prev, &c.now)))),
                    None => channels.as_mut().map(|c| (c, None)),
                };
                if let Some((ch, beams_now)) = ch {
                    let extra = ContactSample {
                        e_friction: prev.contact.e_friction
                            + (s.contact.e_friction - prev.contact.e_friction) * u,
                        ..s.contact
                    };
                    match beams_now {
                        Some((p, q)) => {
                            let blended: Vec<BeamSample> = p
                                .iter()
                                .zip(q.iter())
                                .map(|(x, y)| {
                                    let lerp = |a: f32, b: f32| a + (b - a) * u as f32;
                                    BeamSample {
                                        deflection: lerp(x.deflection, y.deflection),
                                        force: [
                                            lerp(x.force[0], y.force[0]),
                                            lerp(x.force[1], y.force[1]),
                                        ],
                                        normal_force: lerp(x.normal_force, y.normal_force),
                                        tip_torque: lerp(x.tip_torque, y.tip_torque),
                                        overlap: lerp(x.overlap, y.overlap),
                                        contact: y.contact,
                                    }
                                })
                                .collect();
                            ch.push(&blended, extra);
                        }
                        None => ch.push(&rest, extra),
                    }
                }
                next_sample += 1;
            }
        }
        diag.steps = n + 1;
        if n.is_multiple_of(4096) {
            progress(n as f64 / n_steps as f64);
        }
    }
    diag.max_tilt_rad = 2.0 * max_tilt_sq.sqrt().min(1.0).asin();
    diag.max_off_axis_mm = max_off_axis_sq.sqrt();
    let contact_channels = match contact_run {
        Some(c) => {
            if c.steps > 0 {
                diag.rms_torque_mismatch_unm = (c.mismatch_sq / c.steps as f64).sqrt();
                diag.rms_transmitted_torque_unm = (c.transmitted_sq / c.steps as f64).sqrt();
            }
            Some(c.channels)
        }
        None => channels,
    };
    progress(1.0);
    Ok(RigidRun {
        trace: Trace {
            model: ModelKind::Rigid,
            provenance: Default::default(),
            drive_frequency_hz: act.drive_frequency * 1000.0,
            samples,
            contact: contact_channels,
        },
        diagnostics: diag,
    })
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
