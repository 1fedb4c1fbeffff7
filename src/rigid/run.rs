//! The step loop of the rigid model: user torques from the shared laws, one rapier step, the
//! ratchet's limit, energies and the trace.
//!
//! Per step (symplectic Euler, `num_solver_iterations = 1`, DESIGN §7):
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
//!    its torques exactly over the step).
//!
//! The ratchet's inelastic catches absorb a little energy that no law accounts for. It is
//! measured as the constraint's work (ΔE_kinetic − Σ user-torque work, per step) in
//! [`RigidDiagnostics::e_ratchet_uj`] and deliberately left out of `e_loss`: it shows in the
//! ledger's residual, which therefore checks that it stays small.

use super::ratchet::RatchetLimit;
use super::scene::RapierScene;
use super::settings::{check, RigidError, RigidSettings};
use super::{ROTOR, SHAFT, WINGS};
use crate::geometry::PartGeometry;
use crate::laws::Laws;
use crate::params::RobotFile;
use crate::trace::{ModelKind, Sample, Trace};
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
    /// Energy absorbed by the ratchet's constraint (inelastic catches), cumulative, µJ.
    pub e_ratchet_uj: f64,
    /// Steps taken.
    pub steps: u64,
    /// Spin-axis inertias in use (rotor, shaft, wings), mg·mm².
    pub izz: [f64; 3],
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
    t_engaged: f64,
    engagements: u64,
}

fn sample(l: &Laws, izz: &[f64; 3], s: &State) -> Sample {
    let theta_con = s.theta[SHAFT] - s.theta[WINGS];
    l.with_law_channels(Sample {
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
        ..Sample::default()
    })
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

/// Simulates the robot file `f` with its laws `l` and settings `set`, calling `progress` with the
/// fraction done now and then. The trace's `robot` name is left empty for the caller
/// ([`crate::robot::Robot`]) to fill.
pub fn simulate(
    f: &RobotFile,
    l: &Laws,
    g: &PartGeometry,
    set: &RigidSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<RigidRun, RigidError> {
    let inertias = check(f, l, g, set)?;
    let act = &l.actuator;
    let dt = set.dt_ms;
    let izz = inertias.izz;

    let theta0 = set.initial_coil_angle;
    let mut ratchet = RatchetLimit::new(f.ratchet.kind, g.catches_per_turn(), -theta0);
    let RapierScene {
        mut world,
        bodies: h,
        ratchet: ratchet_joint,
    } = RapierScene::new(&inertias, set, &ratchet);
    let n_steps = (set.duration_ms / dt).round().max(1.0) as u64;
    let t_end = n_steps as f64 * dt;
    let n_samples = set.clock.count(t_end) as usize;
    // Capacity capped: the count is bounded by the caller's checks, and a larger one grows.
    let mut samples = Vec::with_capacity(n_samples.min(1 << 20));

    let mut s = State {
        theta: [theta0, 0.0, 0.0],
        v_s: act.supply(0.5 * dt),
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
    let mut next_sample = 1usize;

    for n in 0..n_steps {
        let t0 = n as f64 * dt;
        let v_s = if set.drive {
            act.supply(t0 + 0.5 * dt)
        } else {
            0.0
        };
        let [tc, ts, tw] = s.theta;
        let [wc, _, ww] = s.omega;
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
        // The steel spring's torque on the wings; the shaft feels its opposite.
        let tau_con = -l.steel_spring.torque(ts - tw);
        let drag = l.aero.drag_torque(ww);
        let applied = tau_con - drag;
        // Stick rule (§II-F): a wheel at rest stays at rest until the drive exceeds τ_losses.
        if stuck && l.losses.breakaway_margin(applied) > 0.0 {
            stuck = false;
        }
        let friction = l.losses.friction(ww, applied, stuck);
        let torques = [
            l.titanium_spring.torque(tc) + e.torque,
            -tau_con,
            applied + friction,
        ];
        for i in 0..3 {
            if let Some(rb) = world.bodies.get_mut(h[i]) {
                rb.reset_torques(false);
                rb.add_torque(DVec3::new(0.0, 0.0, torques[i]), false);
            }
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
        let prev = s;
        s.e_in += e.p_net * dt;
        s.e_heat += e.p_heat * dt;
        s.e_aero += drag * w_mean * dt;
        s.e_loss -= friction * w_mean * dt;
        let engaged = impulse < 0.0;
        if engaged {
            s.t_engaged += dt;
            if !s.engaged {
                s.engagements += 1;
            }
        }
        s.engaged = engaged;
        s.ratchet_torque = -impulse / dt;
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
    progress(1.0);
    Ok(RigidRun {
        trace: Trace {
            model: ModelKind::Rigid,
            provenance: Default::default(),
            drive_frequency_hz: act.drive_frequency * 1000.0,
            samples,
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
