//! The free base (`flight.mode = "free"`, the issue "Untethered"): the support base a dynamic
//! body on a table, free to rise and to yaw (drift and tilt held: the first stage of free flight;
//! one rotor on its axis has no tilting moment to drive). What it adds to a step:
//!
//! - every internal torque acts between bodies: the titanium spring, the Lorentz torque (on the
//!   magnets) and the coil stop between rotor and base; the wings' bearing losses between wings
//!   and base; the steel spring and the ratchet between shaft and wings or ring, as clamped;
//! - the air acts on the wings at their speed relative to the air (the base's yaw rate added
//!   to their speed on it): the lift of Eq. (1) with the inflow and ground-effect factors of
//!   [`crate::laws::flight`], applied to the wing body (on the axis: the two centres of
//!   pressure are opposite), and the drag torque of Eq. (3) with its inflow factor; the coil's
//!   aerodynamic damping likewise at the coil's speed in the air;
//! - gravity on every body (the world's), and the table: a limit the base cannot pass below,
//!   with Coulomb friction against yaw while it stands there (normal force: weight less lift).
//!
//! The trace keeps its meaning: angles and speeds relative to the base (what the clamped robot
//! reports), the lift and drag the air gives, and a ledger that still closes — kinetic energy of
//! every body in the air's frame, the height's potential energy stored with the springs, the
//! lift's work on the rising body booked against the aero work (the air does work on the body),
//! the table's friction with the losses.

use super::Run;
use crate::geometry::PartGeometry;
use crate::laws::flight::Inflow;
use crate::params::{FlightMode, RobotFile};
use crate::rigid::bodies::BodyInertias;
use crate::rigid::scene::FreeBase;
use crate::rigid::{RigidError, ROTOR, SHAFT, WINGS};
use crate::trace::FlightSample;
use crate::units::{rev_per_s_from_rad_per_ms, STANDARD_GRAVITY_MM_PER_MS2};
use glam::DQuat;
use glam::DVec3;

/// What the free base carries from step to step.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct BaseState {
    /// Yaw angle (accumulated), rad; yaw rate, rad/ms.
    pub(crate) yaw: f64,
    pub(crate) yaw_rate: f64,
    /// Height above the table, mm; climb speed, mm/ms.
    pub(crate) height: f64,
    pub(crate) climb: f64,
    /// The step's lift (mN), drag torque (µN·m) and ground factor.
    pub(crate) lift: f64,
    pub(crate) drag: f64,
    pub(crate) ground: f64,
    pub(crate) on_table: bool,
    /// Kinetic energy beyond the bodies' spin relative to the base (the base's yaw and every
    /// body's rise, the bodies' spin in the air's frame), µJ; the height's potential, µJ.
    pub(crate) extra_kinetic: f64,
    pub(crate) potential: f64,
}

/// The free base of a run.
pub(crate) struct Flight {
    inflow: Inflow,
    ground_effect: bool,
    friction: f64,
    /// The box's mean distance from the axis over its footprint (a thin square wall of half
    /// side a: a·(√2 + ln(1 + √2))/2), mm: the Coulomb torque's lever.
    friction_radius: f64,
    /// Yaw inertia of the base, mg·mm².
    pub(crate) izz: f64,
    /// The whole robot's mass, mg; its weight, mN.
    pub(crate) mass: f64,
    pub(crate) weight: f64,
    /// The rotor's height above the base's bottom face, mm.
    wing_height: f64,
    pub(crate) arena: f64,
    pub(crate) last_q: DQuat,
    pub(crate) state: BaseState,
    pub(crate) samples: Vec<FlightSample>,
}
impl Flight {
    /// The free base of robot `f`: its yaw inertia `izz`, the robot's mass `mass`, the rotor at
    /// `wing_height` above the base's bottom face, the box's half side `half_side` (mm).
    pub(crate) fn new(
        f: &RobotFile,
        izz: f64,
        mass: f64,
        wing_height: f64,
        half_side: f64,
    ) -> Self {
        let sqrt2 = std::f64::consts::SQRT_2;
        let state = BaseState {
            ground: 1.0,
            on_table: true,
            ..BaseState::default()
        };
        Self {
            inflow: Inflow::new(&f.aero),
            ground_effect: f.flight.ground_effect,
            friction: f.flight.table_friction,
            friction_radius: half_side * (sqrt2 + (1.0 + sqrt2).ln()) / 2.0,
            izz,
            mass,
            weight: mass * STANDARD_GRAVITY_MM_PER_MS2,
            wing_height,
            arena: f.flight.arena_height_mm,
            last_q: DQuat::IDENTITY,
            state,
            samples: Vec::new(),
        }
    }

    /// The rotor's height above the table now, mm, for the ground effect (`None` with
    /// `flight.ground_effect = false`).
    fn rotor_height(&self) -> Option<f64> {
        self.ground_effect
            .then_some(self.state.height + self.wing_height)
    }

    /// The air's lift (mN) and drag torque (µN·m) on wings turning at `w_air` rad/ms relative
    /// to the air, with Eq. (1)'s lift and Eq. (3)'s drag at that speed.
    pub(crate) fn air(&self, lift_eq1: f64, drag_eq3: f64, w_air: f64) -> (f64, f64) {
        let h = self.rotor_height();
        let k = self.inflow.factors(w_air, lift_eq1, self.state.climb, h);
        (lift_eq1 * k.lift, drag_eq3 * k.drag)
    }

    /// The ground effect's factor on the lift now (1 with `flight.ground_effect = false`).
    pub(crate) fn ground_factor(&self) -> f64 {
        self.rotor_height()
            .map_or(1.0, |h| self.inflow.ground_effect(h))
    }

    /// The table's Coulomb torque on the base this step (µN·m): what would stop its yaw over
    /// `dt` against the other torques `others` on it, within ±μ·N·r while it stands on the
    /// table (N = weight − lift, ≥ 0); 0 in the air.
    pub(crate) fn table_torque(&self, others: f64, lift: f64, dt: f64) -> f64 {
        let s = &self.state;
        if !s.on_table {
            return 0.0;
        }
        let limit = self.friction * (self.weight - lift).max(0.0) * self.friction_radius;
        let need = -(self.izz * s.yaw_rate / dt + others);
        need.clamp(-limit, limit)
    }

    /// The sample of the free body between two step ends at fraction `u`.
    pub(crate) fn sample(
        &self,
        a: &BaseState,
        b: &BaseState,
        t_ms: f64,
        u: f64,
        wing_rel: f64,
    ) -> FlightSample {
        let l = |x: f64, y: f64| x + (y - x) * u;
        let yaw_rate = l(a.yaw_rate, b.yaw_rate);
        FlightSample {
            t_ms,
            height_mm: l(a.height, b.height),
            climb_m_per_s: l(a.climb, b.climb),
            yaw_deg: l(a.yaw, b.yaw).to_degrees(),
            yaw_rate_rev_s: rev_per_s_from_rad_per_ms(yaw_rate),
            wing_air_rev_s: rev_per_s_from_rad_per_ms(wing_rel + yaw_rate),
            lift_mn: l(a.lift, b.lift),
            weight_mn: self.weight,
            ground_factor: l(a.ground, b.ground),
            on_table: if b.on_table { 1.0 } else { 0.0 },
        }
    }
}

/// Refuses what the free base cannot run: the contact ratchet (`contact`: its beam bodies are
/// built) on a free base.
pub(crate) fn check_free(f: &RobotFile, contact: bool) -> Result<(), RigidError> {
    if f.flight.mode == FlightMode::Free && contact {
        return Err(RigidError::Invalid {
            key: "flight.mode".into(),
            value: "\"free\"".into(),
            reason: "the free base runs with the ideal, toothed or compliant ratchet; the \
                     contact ratchet on a free base is not built yet (use ratchet.kind = \
                     \"compliant\", the same beams and teeth as a law)"
                .into(),
        });
    }
    Ok(())
}

impl Flight {
    /// The free base of robot `f` with geometry `g` and moving bodies `inertias` (`None`, `None`
    /// when clamped); the contact ratchet on a free base is refused with its key.
    pub(crate) fn setup(
        f: &RobotFile,
        g: &PartGeometry,
        inertias: &BodyInertias,
        contact: bool,
    ) -> Result<(Option<FreeBase>, Option<Self>), RigidError> {
        check_free(f, contact)?;
        let free = f.flight.mode == FlightMode::Free;
        let free_base = free.then(|| FreeBase {
            mass: crate::rigid::bodies::free_base(f, g),
            arena_mm: f.flight.arena_height_mm,
        });
        let flight = free_base.map(|b| {
            let moving: f64 = [inertias.rotor, inertias.shaft, inertias.wings]
                .iter()
                .map(|m| m.mass())
                .sum();
            Flight::new(
                f,
                crate::rigid::bodies::yaw_inertia(&b.mass),
                moving + b.mass.mass(),
                g.wings.center,
                g.base.half_side,
            )
        });
        Ok((free_base, flight))
    }
}

impl Run {
    /// The wheel stuck to the free base by its bearing's friction (it stopped within the step,
    /// or is held): wings and base take their common yaw rate, angular momentum kept, the
    /// kinetic energy of the difference the friction's; `omega` (relative to the base) follows.
    pub(super) fn stick_to_free_base(&mut self, omega: &mut [f64; 3]) {
        let (scene, izz, ww) = (&mut self.world, self.izz, self.s.omega[WINGS]);
        let h = scene.bodies;
        let Some(fl) = &mut self.flight else {
            return;
        };
        let stops = !self.stuck && ww > 0.0 && omega[WINGS] <= 0.0;
        if !(stops || (self.stuck && omega[WINGS] != 0.0)) {
            return;
        }
        let (iw, ib, rate) = (izz[WINGS], fl.izz, fl.state.yaw_rate);
        let w_air = omega[WINGS] + rate;
        let common = (iw * w_air + ib * rate) / (iw + ib);
        self.s.e_loss +=
            0.5 * iw * w_air * w_air + 0.5 * ib * rate * rate - 0.5 * (iw + ib) * common * common;
        for handle in [h[WINGS], scene.base] {
            if let Some(rb) = scene.world.bodies.get_mut(handle) {
                // A body whose centre of mass is off the axis (the base's magnet) turns about
                // the axis: its centre's speed goes with its rate.
                let axis = rb.position().translation;
                let arm = rb.center_of_mass() - axis;
                let spin = DVec3::new(0.0, 0.0, common);
                let rise = DVec3::new(0.0, 0.0, rb.linvel().z);
                rb.set_angvel(spin, false);
                rb.set_linvel(spin.cross(DVec3::new(arm.x, arm.y, 0.0)) + rise, false);
            }
        }
        omega[ROTOR] += rate - common;
        omega[SHAFT] += rate - common;
        omega[WINGS] = 0.0;
        fl.state.yaw_rate = common;
        self.stuck = true;
    }
}

#[cfg(test)]
mod tests {
    use super::super::Run;
    use crate::rigid::{ROTOR, SHAFT, WINGS};
    use std::sync::Arc;

    /// Angular momentum about the spin axis of every body, from rapier's velocities, and the
    /// sum of |I·ω| (its scale).
    fn momentum(run: &Run) -> (f64, f64) {
        let w = &run.world.world.bodies;
        let z = |h| w.get(h).map_or(0.0, |rb| rb.angvel().z);
        let h = run.world.bodies;
        let base = run.flight.as_ref().map_or(0.0, |f| f.izz);
        let parts = [
            run.izz[ROTOR] * z(h[ROTOR]),
            run.izz[SHAFT] * z(h[SHAFT]),
            run.izz[WINGS] * z(h[WINGS]),
            base * z(run.world.base),
        ];
        (parts.iter().sum(), parts.iter().map(|p| p.abs()).sum())
    }

    /// With no torque from outside (no table friction, no coil damping; the wings' drag is
    /// the only one, and it is ≈ 0 while they rest), the free robot's angular momentum about
    /// its axis stays 0 while the coil and the base swing against each other: every internal
    /// torque has its reaction, and the wheel stuck to the base moves with it (the base's
    /// centre of mass, 4 mm out with the magnet, moving with its rate). The robot is driven at
    /// the free base's resonance so both swing widely.
    #[test]
    fn the_free_base_keeps_angular_momentum() {
        let sets: Vec<String> = [
            "flight.mode=free",
            "flight.table_friction=0",
            "losses.coil_power_mw=0",
            "drive.frequency_hz=690",
            "simulation.duration_s=0.05",
        ]
        .map(String::from)
        .to_vec();
        // Built here, below `crate::robot` (the layers point one way).
        let f = crate::params::RobotFile::from_toml(
            "calibrated",
            crate::params::CALIBRATED_TOML,
            &sets,
        )
        .unwrap();
        let l = crate::laws::Laws::new(&f).unwrap();
        let g = crate::geometry::PartGeometry::new(&f);
        let set = crate::rigid::RigidSettings::new(&f, &l, &g);
        let mut run = Run::new(Arc::new(f), Arc::new(l), Arc::new(g), set).unwrap();
        let mut scale = 0.0_f64;
        while run.n < run.n_steps {
            run.step().unwrap();
            scale = scale.max(momentum(&run).1);
        }
        let (l, _) = momentum(&run);
        let yaw = run.flight.as_ref().unwrap().state.yaw;
        // The base swung (by more than a degree) and the coil with it.
        assert!(
            yaw.abs() > 1f64.to_radians() || scale > 1.0,
            "yaw {yaw}, scale {scale}"
        );
        // Symplectic Euler with one solver iteration keeps it to ≈ 1e-8 a step.
        assert!(l.abs() < 1e-4 * scale, "L = {l} against a scale of {scale}");
    }
}
