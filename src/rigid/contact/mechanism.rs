//! The contact ratchet's numbers and the solver settings it needs: the pseudo-rigid-body
//! [`Mechanism`] derived from `[contact]` and the part geometry, rapier's integration parameters
//! for a contact run, and the refusals of the settings known to fail (DESIGN §7, the contact spike).
//!
//! Units: mm, mg, ms, rad (mN, µN·m, µJ).

use crate::geometry::PartGeometry;
use crate::params::{fmt_value, RobotFile};
use crate::rigid::RigidError;
use rapier3d_f64::prelude::*;
use std::f64::consts::{PI, TAU};

/// Fastest tip speed relative to the ring the guards assume, mm/ms: a link snapping off a hill
/// reaches ≈ 13 mm/ms, its normal approach to the next face stays below ≈ 10 mm/ms (measured in
/// the contact spike).
pub const MAX_TIP_SPEED_MM_PER_MS: f64 = 10.0;
/// Smallest contact natural frequency, 1/ms, at which f_wing has converged (spike: 100 → −11 %;
/// 300, 1000 and 3000 within 0.05 % of each other).
pub const MIN_CONTACT_FREQUENCY_PER_MS: f64 = 300.0;
/// PGS sweeps (substeps × PGS iterations) needed per 10 µs (spike: 2 let the tips' valley wedges
/// give way, 641 tunnelling events in 0.5 s; 3 hold at 300/ms contacts but not at 100/ms; 4 hold).
pub const MIN_SWEEPS_PER_10_US: f64 = 4.0;
/// Largest ω_beam·dt: the beam springs are integrated explicitly, stable below 2, accurate below
/// ≈ 0.6 (spike: 20 µs steps tunnelled).
pub const MAX_BEAM_OMEGA_DT: f64 = 0.6;
/// Largest substep for a shaft heavier than [`HEAVY_SHAFT_MG_MM2`], µs (spike: the Table III
/// shaft, 6.86 mg·mm², jams at 10 µs × 4 substeps; 2.5 µs × 4 and 5 µs × 8 agree to 1e-4).
pub const HEAVY_SHAFT_MAX_SUBSTEP_US: f64 = 0.625;
/// A shaft above this inertia, mg·mm², needs the fine substeps of [`HEAVY_SHAFT_MAX_SUBSTEP_US`].
pub const HEAVY_SHAFT_MG_MM2: f64 = 1.0;

/// The numbers of the mechanism derived from the robot file and the part geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mechanism {
    /// Pseudo-rigid-body spring of each beam, K = γ·K_Θ·E·I/L, µN·m/rad.
    pub k_beam: f64,
    /// Link length γL, mm.
    pub link_length_mm: f64,
    /// Link mass (the beam's Kapton over γL), mg.
    pub link_mass_mg: f64,
    /// Link inertia about its pivot, mg·mm².
    pub link_pivot_inertia: f64,
    /// Beam natural frequency on a fixed shaft, Hz.
    pub beam_frequency_hz: f64,
    /// Euler buckling load of the real cantilever, π²EI/(4L²), mN: the PRBM link is axially rigid
    /// and cannot buckle, so tip forces above this are a limit of the model.
    pub buckling_load_mn: f64,
    /// Tip contact area estimate for a contact-pressure figure: the beam's end face
    /// (thickness × height), mm².
    pub tip_area_mm2: f64,
}

impl Mechanism {
    /// Derives the mechanism and checks that it fits the ring (tip ball in the valley corner,
    /// trailing tips), each failure naming its key.
    pub fn new(f: &RobotFile, g: &PartGeometry) -> Result<Self, RigidError> {
        let c = &f.contact;
        let b = &g.beams;
        crate::laws::pawl::check_fit(f, g).map_err(|e| RigidError::Invalid {
            key: e.key,
            value: e.value,
            reason: e.reason,
        })?;
        let link = b.link_length();
        let e = c.youngs_modulus_gpa * 1e6; // GPa → mN/mm²
        let second_moment = b.height * b.thickness.powi(3) / 12.0;
        let ei = e * second_moment;
        let k_beam = c.prbm_gamma * c.prbm_k_theta * ei / b.length;
        let link_mass = c.density_mg_per_mm3 * link * b.thickness * b.height;
        let i_pivot = link_mass * (link * link + b.thickness * b.thickness) / 3.0;
        Ok(Self {
            k_beam,
            link_length_mm: link,
            link_mass_mg: link_mass,
            link_pivot_inertia: i_pivot,
            beam_frequency_hz: (k_beam / i_pivot).sqrt() / TAU * 1000.0,
            buckling_load_mn: PI * PI * ei / (4.0 * b.length * b.length),
            tip_area_mm2: b.thickness * b.height,
        })
    }
}

/// rapier's integration parameters for a contact run, from `[contact]`.
#[must_use]
pub fn integration_parameters(f: &RobotFile) -> IntegrationParameters {
    let c = &f.contact;
    let mut ip = IntegrationParameters {
        dt: c.step_us / 1000.0,
        length_unit: 1.0,
        num_solver_iterations: c.substeps as usize,
        num_internal_pgs_iterations: c.pgs_iterations as usize,
        num_internal_stabilization_iterations: c.stabilization_iterations as usize,
        contact_recycling: c.contact_recycling,
        normalized_prediction_distance: c.prediction_distance_mm,
        normalized_allowed_linear_error: 0.001,
        normalized_max_corrective_velocity: 3.0,
        max_ccd_substeps: 0,
        friction_model: FrictionModel::Coulomb,
        ..IntegrationParameters::default()
    };
    ip.contact_softness =
        SpringCoefficients::new(c.contact_frequency_per_ms, c.contact_damping_ratio);
    ip.static_contact_softness = ip.contact_softness;
    ip
}

/// Refuses the settings known to break the contact ratchet (DESIGN §7, the contact spike), each
/// with its key and the fix; `i_shaft` is the shaft's spin inertia, mg·mm².
pub fn check_settings(f: &RobotFile, m: &Mechanism, i_shaft: f64) -> Result<(), RigidError> {
    let c = &f.contact;
    let invalid = |key: &str, value: f64, reason: String| RigidError::Invalid {
        key: key.into(),
        value: fmt_value(value),
        reason,
    };
    let dt = c.step_us / 1000.0;
    if c.contact_frequency_per_ms < MIN_CONTACT_FREQUENCY_PER_MS {
        return Err(invalid(
            "contact.contact_frequency_per_ms",
            c.contact_frequency_per_ms,
            format!(
                "at least {MIN_CONTACT_FREQUENCY_PER_MS}: softer contacts sink the tips 10–30 µm \
                 into the teeth and cut f_wing (100 → −11 %; rapier's default 30 lets them tunnel)"
            ),
        ));
    }
    let need = MAX_TIP_SPEED_MM_PER_MS * dt;
    if c.prediction_distance_mm < need {
        return Err(invalid(
            "contact.prediction_distance_mm",
            c.prediction_distance_mm,
            format!(
                "at least {} mm at contact.step_us = {}: a tip snapping off a hill travels \
                 {MAX_TIP_SPEED_MM_PER_MS} mm/ms × the step, and a contact it has not predicted \
                 is one it tunnels through",
                fmt_value(need),
                fmt_value(c.step_us)
            ),
        ));
    }
    let sweeps = f64::from(c.substeps * c.pgs_iterations);
    let need_sweeps = (MIN_SWEEPS_PER_10_US * c.step_us / 10.0).ceil().max(1.0);
    if sweeps < need_sweeps {
        return Err(invalid(
            "contact.substeps",
            f64::from(c.substeps),
            format!(
                "contact.substeps × contact.pgs_iterations = {sweeps} < {need_sweeps}: the solver \
                 needs {MIN_SWEEPS_PER_10_US} sweeps per 10 µs or the tips' wedges in the valleys \
                 give way under load (tunnelling); raise contact.substeps"
            ),
        ));
    }
    let w = TAU * m.beam_frequency_hz / 1000.0;
    if w * dt > MAX_BEAM_OMEGA_DT {
        return Err(invalid(
            "contact.step_us",
            c.step_us,
            format!(
                "ω_beam·dt = {:.2} > {MAX_BEAM_OMEGA_DT}: the {:.1} kHz beam mode needs a step of \
                 at most {:.2} µs (the mode is the Kapton beams' pseudo-rigid spring on their \
                 links: contact.youngs_modulus_gpa, contact.prbm_k_theta, contact.prbm_gamma, \
                 contact.tip_radius_mm and the ratchet.beam_* dimensions set it); lower \
                 contact.step_us",
                w * dt,
                m.beam_frequency_hz / 1000.0,
                MAX_BEAM_OMEGA_DT / w * 1000.0
            ),
        ));
    }
    let substep_us = c.step_us / f64::from(c.substeps);
    if i_shaft > HEAVY_SHAFT_MG_MM2 && substep_us > HEAVY_SHAFT_MAX_SUBSTEP_US {
        return Err(invalid(
            "contact.substeps",
            f64::from(c.substeps),
            format!(
                "a shaft of {} mg·mm² (rigid.shaft_inertia_mg_mm2) needs substeps of at most \
                 {HEAVY_SHAFT_MAX_SUBSTEP_US} µs (contact.step_us / contact.substeps = {} µs): \
                 at coarser ones the tips jam (the spike's Table III shaft ran at 0.2 rev/s); \
                 e.g. contact.step_us = 5 with contact.substeps = 8",
                fmt_value(i_shaft),
                fmt_value(substep_us)
            ),
        ));
    }
    Ok(())
}
