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
//! The step loop and its phases, one method each on `Run` in the order a step takes them (the
//! order of springs, ratchet, contact measurement and sampling within a step is the physics):
//! the torques in `torques.rs`, the step's energies in `ledger.rs`, the samples and the finished
//! run in `record.rs`, the free base (`flight.mode = "free"`) in `flight.rs`.

mod flight;
pub(crate) use flight::check_free;
mod ledger;
mod record;
mod torques;

pub(crate) use self::flight::BaseState;

use super::contact::{ContactRatchet, Mechanism};
use super::ratchet::RatchetLimit;
use super::scene::RapierScene;
use super::settings::{check, RigidError, RigidSettings};
use super::state::{sample, spin_increment, ContactRun, State};
use super::{ROTOR, SHAFT, WINGS};
use crate::geometry::PartGeometry;
use crate::laws::pawl::PawlLaw;
use crate::laws::Laws;
use crate::params::{RatchetKind, RobotFile};
use crate::trace::{BeamSample, ContactChannels, ContactSample, Sample, Trace};
use glam::{DQuat, DVec3};
use rapier3d_f64::prelude::*;
use std::sync::Arc;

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

/// Simulates the robot file `f` with its laws `l` and settings `set`, calling `progress` with the
/// fraction done now and then. The trace's `robot` name is left empty for the caller
/// ([`crate::robot::Robot`]) to fill.
///
/// Each step, in this order (the order is the physics, see the module doc): the contact
/// ratchet takes over at its step (`Run::switch_to_contacts`); the torques from the state at
/// the step's start (`Run::apply_torques`); rapier's step and the bodies read back, with the
/// stick rule (`Run::advance`); the step's energies and ratchet state
/// (`Run::book_contact_step` or `Run::book_limit_step`); the new state checked; the trace
/// samples that fall in the step (`Run::record`).
pub fn simulate(
    f: &RobotFile,
    l: &Laws,
    g: &PartGeometry,
    set: &RigidSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<RigidRun, RigidError> {
    let mut run = Run::new(
        Arc::new(f.clone()),
        Arc::new(l.clone()),
        Arc::new(g.clone()),
        *set,
    )?;
    while run.n < run.n_steps {
        let n = run.n;
        run.step()?;
        if n.is_multiple_of(4096) {
            progress(n as f64 / run.n_steps as f64);
        }
    }
    progress(1.0);
    Ok(run.finish())
}

/// One rigid run in progress: the rapier world and its bodies, the ratchet, the state at the
/// last step boundary, and what is recorded.
pub(crate) struct Run {
    f: Arc<RobotFile>,
    /// The laws; the drive may change between steps ([`crate::sim`]).
    pub(crate) l: Arc<Laws>,
    g: Arc<PartGeometry>,
    set: RigidSettings,
    /// The next step's number.
    pub(crate) n: u64,
    izz: [f64; 3],
    /// The contact ratchet runs after the warm start.
    contact: bool,
    ratchet: RatchetLimit,
    /// The compliant-pawl law (`ratchet.kind = "compliant"`): the limit follows its locks and
    /// its torque acts between ring and shaft.
    pawl: Option<Arc<PawlLaw>>,
    world: RapierScene,
    /// Steps: all at `dt1`; or, with contacts, `n1` at `dt1` (the warm start) then the rest at
    /// `dt2`.
    n1: u64,
    pub(crate) n_steps: u64,
    dt1: f64,
    dt2: f64,
    t_switch: f64,
    n_samples: usize,
    pub(crate) samples: Vec<Sample>,
    next_sample: usize,
    /// The contact channels before the contacts take over (the beams at rest).
    channels: Option<ContactChannels>,
    contact_run: Option<ContactRun>,
    /// The beams at rest.
    rest: Vec<BeamSample>,
    s: State,
    last_q: [DQuat; 3],
    rest_com_z: [f64; 3],
    max_tilt_sq: f64,
    max_off_axis_sq: f64,
    stuck: bool,
    diag: RigidDiagnostics,
    /// The free base (`flight.mode = "free"`).
    flight: Option<flight::Flight>,
}

/// What a step starts from: its time and length, the supply, the coil's electrical state and
/// the torques applied (the dissipative ones too, for the energies).
struct StepInputs {
    t0: f64,
    dt: f64,
    v_s: f64,
    e: crate::laws::CoilElectrical,
    drag: f64,
    friction: f64,
    /// The coil stop's torque on the rotor (part of `torques[ROTOR]`).
    stop: f64,
    /// The coil's damping torque (`losses.coil_power_mw`; part of `torques[ROTOR]`).
    coil_loss: f64,
    torques: [f64; 3],
    /// The compliant-pawl law's torque on the shaft (the ring feels its opposite; not in
    /// `torques`, so the limit's energy check stays the ratchet's).
    pawl: f64,
    /// Free base only: the torque on the base (the reactions, the table's friction), µN·m, and
    /// the lift on the wings, mN.
    base_torque: f64,
    /// Free base only: the table's friction torque on it (part of `base_torque`), µN·m.
    table: f64,
    lift: f64,
}

impl Run {
    pub(crate) fn new(
        fa: Arc<RobotFile>,
        la: Arc<Laws>,
        ga: Arc<PartGeometry>,
        set: RigidSettings,
    ) -> Result<Self, RigidError> {
        let (f, l, g) = (&*fa, &*la, &*ga);
        let set = &set;
        let inertias = check(f, l, g, set)?;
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
        let pawl = if set.ratchet && f.ratchet.kind == RatchetKind::Compliant {
            // The law of this ratchet and geometry tabulated once per process (a sweep's points
            // and both models share it; equal to a fresh one, tested in laws/pawl).
            Some(PawlLaw::shared(f, g).map_err(|e| RigidError::Invalid {
                key: e.key,
                value: e.value,
                reason: e.reason,
            })?)
        } else {
            None
        };
        let ratchet = match &pawl {
            Some(law) => RatchetLimit::with_law(law, -theta0),
            None => RatchetLimit::new(limit_kind, g.catches_per_turn(), -theta0),
        };
        let (free_base, flight) = flight::Flight::setup(f, g, &inertias, contact)?;
        let world = RapierScene::new(&inertias, set, &ratchet, free_base);
        let (n1, dt2, n2) = if contact {
            let n1 = (f.contact.start_s * 1000.0 / dt1).round() as u64;
            let dt2 = f.contact.step_us / 1000.0;
            let n2 = ((set.duration_ms - n1 as f64 * dt1) / dt2).round().max(1.0) as u64;
            (n1, dt2, n2)
        } else {
            ((set.duration_ms / dt1).round().max(1.0) as u64, dt1, 0)
        };
        let t_switch = n1 as f64 * dt1;
        let t_end = t_switch + n2 as f64 * dt2;
        let n_samples = set.clock.count(t_end) as usize;
        let beams = g.beams.count as usize;
        let s = State {
            base: flight.as_ref().map(|fl| fl.state),
            theta: [theta0, 0.0, 0.0],
            v_s: l.actuator.supply(0.5 * dt1),
            beam_spring: pawl
                .as_ref()
                .map_or(0.0, |law| law.energy(theta0) - law.energy(0.0)),
            ..State::default()
        };
        let bodies = &world.world.bodies;
        let last_q = world.bodies.map(|b| {
            bodies
                .get(b)
                .map_or(DQuat::IDENTITY, |rb| rb.position().rotation)
        });
        let rest_com_z = world
            .bodies
            .map(|b| bodies.get(b).map_or(0.0, |rb| rb.center_of_mass().z));
        // Capacity capped: the count is bounded by the caller's checks, and a larger one grows.
        let mut samples = Vec::with_capacity(n_samples.min(1 << 20));
        samples.push(sample(l, &izz, &s));
        let mut flight = flight;
        if let (Some(fl), Some(b)) = (&mut flight, s.base) {
            let first = fl.sample(&b, &b, 0.0, 0.0, 0.0);
            fl.samples.push(first);
        }
        let rest = vec![BeamSample::default(); beams];
        let mut channels = contact.then(|| ContactChannels::new(beams, t_switch));
        if let Some(c) = &mut channels {
            c.push(&rest, ContactSample::default());
        }
        Ok(Self {
            f: Arc::clone(&fa),
            l: Arc::clone(&la),
            g: Arc::clone(&ga),
            set: *set,
            n: 0,
            izz,
            contact,
            ratchet,
            pawl,
            world,
            n1,
            n_steps: n1 + n2,
            dt1,
            dt2,
            t_switch,
            n_samples,
            samples,
            next_sample: 1,
            channels,
            contact_run: None,
            rest,
            s,
            last_q,
            rest_com_z,
            max_tilt_sq: 0.0,
            max_off_axis_sq: 0.0,
            stuck: true,
            diag: RigidDiagnostics {
                izz,
                ..RigidDiagnostics::default()
            },
            flight,
        })
    }

    /// The contact ratchet takes over: no more limit; beams and teeth from here.
    fn switch_to_contacts(&mut self) -> Result<(), RigidError> {
        let (fa, ga) = (Arc::clone(&self.f), Arc::clone(&self.g));
        let (f, g) = (&*fa, &*ga);
        let scene = &mut self.world;
        if let Some(j) = scene.ratchet.take() {
            scene.world.impulse_joints.remove(j, true);
        }
        scene.world.integration_parameters = super::contact::integration_parameters(f);
        let mechanism = Mechanism::new(f, g)?;
        self.diag.mechanism = Some(mechanism);
        let h = scene.bodies;
        let r = ContactRatchet::build(&mut scene.world, h[ROTOR], h[SHAFT], f, g, mechanism)?;
        let substeps = f64::from(f.contact.substeps.max(1));
        let mut ch = self.channels.take().unwrap_or_default();
        ch.catch_positions_per_turn = g.catches_per_turn();
        ch.tip_area_mm2 = mechanism.tip_area_mm2;
        ch.buckling_load_mn = mechanism.buckling_load_mn;
        self.contact_run = Some(ContactRun {
            ratchet: r,
            channels: ch,
            prev: self.rest.clone(),
            now: self.rest.clone(),
            alpha: (substeps - 1.0) / (2.0 * substeps),
            mismatch_sq: 0.0,
            transmitted_sq: 0.0,
            steps: 0,
            events: super::contact::EventDetector::new(
                self.rest.len(),
                f.contact.load_threshold_unm,
                f.contact.max_overlap_mm,
                g.catches_per_turn(),
            ),
        });
        self.s.engaged = false;
        Ok(())
    }

    /// Steps the world and reads the bodies back: unwrapped angles and speeds (θ, ω), the spin
    /// axis's hold; the wheel sticks when it stopped within the step (the reduced model's
    /// ω_wing ↓ 0) and is held while stuck.
    fn advance(&mut self) -> ([f64; 3], [f64; 3]) {
        let scene = &mut self.world;
        scene.world.step();
        let (h, izz) = (scene.bodies, self.izz);
        // The free base's turn and yaw rate, and its rise (the bodies' angles and speeds are
        // kept relative to it; 0 when clamped).
        let (base_turn, base_rate, base_dz) =
            match (&mut self.flight, scene.world.bodies.get(scene.base)) {
                (Some(fl), Some(rb)) => {
                    let q = rb.position().rotation;
                    let turn = spin_increment(fl.last_q, q);
                    fl.last_q = q;
                    let st = &mut fl.state;
                    st.yaw += turn;
                    st.yaw_rate = rb.angvel().z;
                    st.height = -rb.position().translation.z;
                    st.climb = -rb.linvel().z;
                    st.on_table = st.height < 1e-6;
                    (turn, st.yaw_rate, -st.height)
                }
                _ => (0.0, 0.0, 0.0),
            };
        let mut theta = [0.0; 3];
        let mut omega = [0.0; 3];
        for i in 0..3 {
            let Some(rb) = scene.world.bodies.get(h[i]) else {
                continue;
            };
            let q = rb.position().rotation;
            theta[i] = self.s.theta[i] + spin_increment(self.last_q[i], q);
            self.last_q[i] = q;
            omega[i] = rb.angvel().z;
            if self.flight.is_some() {
                theta[i] -= base_turn;
                omega[i] -= base_rate;
            }
            let com = rb.center_of_mass();
            self.max_tilt_sq = self.max_tilt_sq.max(q.x * q.x + q.y * q.y);
            self.max_off_axis_sq = self.max_off_axis_sq.max(com.x * com.x + com.y * com.y);
            self.diag.max_axial_mm = self
                .diag
                .max_axial_mm
                .max((com.z - base_dz - self.rest_com_z[i]).abs());
        }
        let ww = self.s.omega[WINGS];
        if self.flight.is_some() {
            self.stick_to_free_base(&mut omega);
            return (theta, omega);
        }
        if !self.stuck && ww > 0.0 && omega[WINGS] <= 0.0 {
            // The wheel stopped within the step: it sticks (the reduced model's ω_wing ↓ 0).
            if let Some(rb) = scene.world.bodies.get_mut(h[WINGS]) {
                rb.set_angvel(DVec3::ZERO, false);
            }
            self.s.e_loss += 0.5 * izz[WINGS] * omega[WINGS] * omega[WINGS];
            omega[WINGS] = 0.0;
            self.stuck = true;
        }
        if self.stuck && omega[WINGS] != 0.0 {
            // Held by friction: any speed left is the joint solver's rounding.
            if let Some(rb) = scene.world.bodies.get_mut(h[WINGS]) {
                rb.set_angvel(DVec3::ZERO, false);
            }
            omega[WINGS] = 0.0;
        }
        (theta, omega)
    }

    /// Takes step `self.n` (the contact ratchet takes over at its step).
    pub(crate) fn step(&mut self) -> Result<(), RigidError> {
        let n = self.n;
        if self.contact && n == self.n1 {
            self.switch_to_contacts()?;
        }
        let step = self.apply_torques(n);
        let (theta, omega) = self.advance();
        let prev = self.s;
        if self.contact_run.is_some() {
            self.book_contact_step(&step, &theta, &omega);
        } else {
            self.book_limit_step(&step, &theta, &omega);
        }
        let s = &mut self.s;
        s.theta = theta;
        s.omega = omega;
        s.v_s = step.v_s;
        s.t = step.t0 + step.dt;
        if !(theta.iter().chain(&omega).all(|x| x.is_finite())) {
            return Err(RigidError::NonFinite { t_ms: s.t });
        }
        self.l.actuator.check_coil_angle(s.t, theta[ROTOR])?;
        if let Some(fl) = &self.flight {
            if fl.state.height >= fl.arena - 1e-9 {
                return Err(RigidError::LeftArena {
                    t_ms: s.t,
                    arena_mm: fl.arena,
                });
            }
        }
        self.record(&prev, &step);
        self.diag.steps = n + 1;
        self.n = n + 1;
        Ok(())
    }

    /// The end time of step `n`, ms.
    pub(crate) fn step_end(&self, n: u64) -> f64 {
        if self.contact && n >= self.n1 {
            self.t_switch + (n + 1 - self.n1) as f64 * self.dt2
        } else {
            (n + 1) as f64 * self.dt1
        }
    }

    /// The time of the last step's end, ms.
    pub(crate) fn now_ms(&self) -> f64 {
        self.s.t
    }

    /// The sample of every channel at the last step's end.
    pub(crate) fn sample_now(&self) -> Sample {
        sample(&self.l, &self.izz, &self.s)
    }

    /// The free body's recorded flight.csv rows so far (empty when clamped).
    pub(crate) fn flight_samples(&self) -> &[crate::trace::FlightSample] {
        self.flight.as_ref().map_or(&[], |f| &f.samples[..])
    }

    /// The free body at the last step's end, as flight.csv's row (None when clamped).
    pub(crate) fn flight_now(&self) -> Option<crate::trace::FlightSample> {
        let (fl, b) = (self.flight.as_ref()?, self.s.base?);
        Some(fl.sample(&b, &b, self.s.t, 1.0, self.sample_now().omega_wing))
    }
}
