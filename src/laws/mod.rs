//! The physical laws, written once and shared by the reduced and the rigid-body model.
//!
//! [`Laws`] bundles the aero law (Eq. 1–4, 12), the actuator (Eq. 5–9) with its B(y) coupling
//! table, the loss torque and its stick rule, the two torsion springs and the inertias of the
//! reduced model.

mod actuator;
mod aero;
pub mod field;
mod field_presets;
pub mod flight;
mod losses;
pub mod pawl;
mod ratchet;
mod spring;
mod stop;
pub mod waveform;

pub use self::actuator::{Actuator, CoilElectrical, CoilOutOfRange};
pub use self::aero::Aero;
pub use self::field::{CouplingTable, WindingGeometry};
pub use self::losses::Losses;
pub use self::ratchet::RatchetState;
pub use self::spring::TorsionSpring;
pub use self::stop::CoilStop;
pub use self::waveform::{Shape, Waveform};

use crate::params::{BScale, RobotFile};
use crate::units::{per_ms_from_hz, rad_per_ms_from_rev_per_s};
use std::sync::Arc;

/// Why the laws cannot be built from a (range-checked) robot file: the physics the numbers imply
/// is impossible.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LawError {
    /// No B(y) scale factor reaches the target mechanical power of the prescribed kinematics.
    #[error(
        "key `field_fit.p_mech_mw` = {}: no B(y) scale gives this P_mech under the \
         prescribed kinematics (the most any scale gives is {} mW, set by field_fit.voltage_v, \
         coil.resistance_ohm, field_fit.y_max_mm and field_fit.coil_frequency_hz); lower the \
         target, change those, or give field_fit.b_scale a number",
        crate::params::fmt_value(*target_mw),
        crate::params::fmt_sig(*max_mw)
    )]
    FieldFit {
        /// The target, mW.
        target_mw: f64,
        /// The largest P_mech any scale gives, mW.
        max_mw: f64,
    },
    /// The magnet's geometric field through the coil is zero or not finite: nothing to scale.
    #[error(
        "key `field_fit.b_scale` = \"fit\": the magnet's geometric coupling through the coil \
         peaks at κ = {} N/A, zero, too small or not finite to scale; check \
         `magnet.remanence_t` and the magnet and coil dimensions (`magnet.diameter_mm`, \
         `magnet.height_mm`, `coil.*`)",
        crate::params::fmt_sig(*peak_n_per_a)
    )]
    FieldTooWeak {
        /// The geometric table's peak coupling, N/A.
        peak_n_per_a: f64,
    },
    /// The field is there, but the prescribed swing the fit measures P_mech on moves the coil too
    /// little (or too fast) for a power to come out: nothing to fit the scale to.
    #[error(
        "key `field_fit.y_max_mm` = {}: the prescribed swing (±field_fit.y_max_mm at \
         field_fit.coil_frequency_hz = {} Hz) gives no finite back-emf to fit the B(y) scale \
         against (the field itself peaks at κ = {} N/A); set field_fit.y_max_mm to the \
         swing the coil makes (the presets take §II-B's) or give field_fit.b_scale a number",
        crate::params::fmt_value(*y_max_mm),
        crate::params::fmt_value(*coil_frequency_hz),
        crate::params::fmt_sig(*peak_n_per_a)
    )]
    FitSwing {
        /// The prescribed swing's amplitude, mm.
        y_max_mm: f64,
        /// The prescribed swing's frequency, Hz.
        coil_frequency_hz: f64,
        /// The geometric table's peak coupling, N/A.
        peak_n_per_a: f64,
    },
    /// The drag coefficient C_D = offset − amplitude·cos 2α (Eq. 2) is not positive.
    #[error(
        "key `aero.drag_coefficient_offset` = {}: C_D = aero.drag_coefficient_offset − \
         aero.drag_coefficient_amplitude ({}) · cos 2α, α = aero.angle_of_attack_deg ({}°), must \
         be > 0 (here {}); raise the offset or lower the amplitude",
        crate::params::fmt_value(*offset),
        crate::params::fmt_value(*amplitude),
        crate::params::fmt_value(*alpha_deg),
        crate::params::fmt_sig(*c_d)
    )]
    DragCoefficient {
        /// The offset in the file.
        offset: f64,
        /// The amplitude in the file.
        amplitude: f64,
        /// The C_D it gives.
        c_d: f64,
        /// The angle of attack, degrees.
        alpha_deg: f64,
    },
}

impl crate::InputError for LawError {
    fn is_input_error(&self) -> bool {
        true
    }
}

/// Mean powers of the coil under prescribed sinusoidal kinematics (§II-B), mW.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PrescribedPowers {
    /// Mean mechanical power V_emf·I.
    pub p_mech: f64,
    /// Mean Joule heat I²R.
    pub p_heat: f64,
    /// Mean electrical power V_s·I.
    pub p_net: f64,
}

/// Every law with its constants, derived once from a validated robot file.
#[derive(Debug, Clone)]
pub struct Laws {
    /// Wing aerodynamics.
    pub aero: Aero,
    /// Coil, field and drive.
    pub actuator: Actuator,
    /// Friction torque on the flywheel, and the coil rotor's damping.
    pub losses: Losses,
    /// The titanium spring k_coil between the base and the coil rotor (§II-C).
    pub titanium_spring: TorsionSpring,
    /// The steel spring k_con between the ratchet's shaft and the wings (§II-F).
    pub steel_spring: TorsionSpring,
    /// The coil's stop: the arm meets the support base past `structure.max_coil_angle_deg`
    /// (§II-F).
    pub coil_stop: CoilStop,
    /// Coil rotor inertia of the reduced model I_coil = 2·m_coil·r² (§II-C), mg·mm².
    pub i_coil: f64,
    /// Flywheel inertia I_wing (§II-D), mg·mm².
    pub i_wing: f64,
    /// The geometric (unscaled) coupling peak (y mm, κ N/A), for reports.
    pub geometric_peak: (f64, f64),
    /// The powers of the prescribed kinematics of §II-B with the calibrated B(y).
    pub prescribed: PrescribedPowers,
}

impl Laws {
    /// Fills the channels of a trace sample that follow from its state through the laws —
    /// back-emf, current and the three coil powers, lift, drag torque, the springs' and the coil
    /// stop's energy and the stop's torque —
    /// from `theta_coil`, `omega_coil`, `v_s`, `omega_wing` and `theta_con`. Both models build
    /// their samples with this, so a channel cannot mean one thing in one model and another in
    /// the other.
    #[inline(always)]
    #[must_use]
    pub fn with_law_channels(&self, s: crate::trace::Sample) -> crate::trace::Sample {
        let e = self.actuator.electrical(s.theta_coil, s.omega_coil, s.v_s);
        crate::trace::Sample {
            v_emf: e.v_emf,
            current: e.current,
            p_mech: e.p_mech,
            p_heat: e.p_heat,
            p_net: e.p_net,
            lift: self.aero.lift(s.omega_wing),
            drag_torque: self.aero.drag_torque(s.omega_wing),
            e_spring: self.titanium_spring.energy(s.theta_coil)
                + self.steel_spring.energy(s.theta_con)
                + self.coil_stop.energy(s.theta_coil),
            stop_torque: self.coil_stop.torque(s.theta_coil, s.omega_coil),
            ..s
        }
    }

    /// Builds the laws from a validated file, fitting the B(y) scale if `field_fit.b_scale = "fit"`.
    pub fn new(f: &RobotFile) -> Result<Self, LawError> {
        let geometry = winding_geometry(f);
        // The presets' tables were computed at build time by the same code (field_presets).
        let geometric =
            field_presets::table(&geometry).unwrap_or_else(|| CouplingTable::geometric(&geometry));
        let geometric_peak = geometric.peak();
        let r = f.coil.arm_radius_mm;
        let resistance = f.coil.resistance_ohm;
        let fit = &f.field_fit;
        let (a, b) = prescribed_terms(
            &geometric,
            fit.y_max_mm,
            fit.coil_frequency_hz,
            fit.voltage_v,
            resistance,
        );
        let scale = match f.field_fit.b_scale {
            BScale::Value(v) => v,
            BScale::Keyword(_) => {
                // P_mech(c) = c·A − c²·B: take the smaller root (the weak-coupling branch the
                // paper's numbers lie on: heat ≫ mechanical power).
                if !(a.is_finite() && b.is_finite() && b > 0.0) {
                    let peak = geometric_peak.1;
                    return Err(if peak.is_finite() && peak > 0.0 {
                        LawError::FitSwing {
                            y_max_mm: fit.y_max_mm,
                            coil_frequency_hz: fit.coil_frequency_hz,
                            peak_n_per_a: peak,
                        }
                    } else {
                        LawError::FieldTooWeak { peak_n_per_a: peak }
                    });
                }
                let disc = a * a - 4.0 * b * fit.p_mech_mw;
                if disc < 0.0 {
                    return Err(LawError::FieldFit {
                        target_mw: fit.p_mech_mw,
                        max_mw: a * a / (4.0 * b),
                    });
                }
                (a - disc.sqrt()) / (2.0 * b)
            }
        };
        let coupling = Arc::new(geometric.scaled(scale));
        let actuator = Actuator {
            coupling,
            resistance,
            arm_radius: r,
            drive: waveform::from_params(&f.drive),
        };
        let prescribed = prescribed_powers(
            &actuator,
            fit.y_max_mm,
            fit.coil_frequency_hz,
            fit.voltage_v,
        );
        Ok(Self {
            aero: Aero::new(&f.aero)?,
            actuator,
            losses: Losses::from_power(
                f.losses.power_mw,
                rad_per_ms_from_rev_per_s(f.losses.reference_speed_rev_s),
            )
            .with_coil_power(
                f.losses.coil_power_mw,
                fit.y_max_mm / r,
                per_ms_from_hz(fit.coil_frequency_hz),
            ),
            titanium_spring: TorsionSpring {
                stiffness: f.titanium_spring.stiffness,
            },
            steel_spring: TorsionSpring {
                stiffness: f.steel_spring.stiffness,
            },
            coil_stop: CoilStop::new(
                f.structure.max_coil_angle_deg.to_radians(),
                f.structure.stop_stiffness,
                f.structure.stop_restitution,
                2.0 * f.coil.mass_mg * r * r,
            ),
            i_coil: 2.0 * f.coil.mass_mg * r * r,
            i_wing: f.flywheel.inertia_mg_mm2,
            geometric_peak,
            prescribed,
        })
    }
}

/// The geometry that fixes a robot file's κ(y). `build.rs` reads the same keys from the presets
/// and applies the same arithmetic, so that a preset's key matches its build-time table.
pub(crate) fn winding_geometry(f: &RobotFile) -> WindingGeometry {
    WindingGeometry {
        magnet_radius: 0.5 * f.magnet.diameter_mm,
        magnet_height: f.magnet.height_mm,
        remanence: f.magnet.remanence_t,
        inner_radius: 0.5 * f.coil.inner_diameter_mm,
        outer_radius: 0.5 * f.coil.outer_diameter_mm,
        height: f.coil.height_mm,
        turns: f64::from(f.coil.turns_axial) * f64::from(f.coil.turns_radial),
        half_range: f.field_fit.table_half_range_mm,
        points: f.field_fit.table_points as usize,
    }
}

/// Quadrature over one period of y = y_max·sin(2πft) with V_s = V·square(2ft): returns
/// (A, B) with P_mech(c) = c·A − c²·B for a coupling c·κ(y), mW.
fn prescribed_terms(
    kappa: &CouplingTable,
    y_max: f64,
    f_hz: f64,
    v: f64,
    r_ohm: f64,
) -> (f64, f64) {
    let (mut a, mut b) = (0.0, 0.0);
    prescribed_quadrature(y_max, f_hz, |y, ydot, sign, w| {
        let emf = kappa.eval(y) * ydot;
        a += w * sign * v * emf;
        b += w * emf * emf;
    });
    (1000.0 * a / r_ohm, 1000.0 * b / r_ohm)
}

/// Computes the mean powers of the prescribed kinematics of §II-B for this actuator.
#[must_use]
pub fn prescribed_powers(act: &Actuator, y_max: f64, f_hz: f64, v: f64) -> PrescribedPowers {
    let mut p = PrescribedPowers {
        p_mech: 0.0,
        p_heat: 0.0,
        p_net: 0.0,
    };
    prescribed_quadrature(y_max, f_hz, |y, ydot, sign, w| {
        let e = act.electrical_with_coupling(act.coupling.eval(y), ydot / act.arm_radius, sign * v);
        p.p_mech += w * e.p_mech;
        p.p_heat += w * e.p_heat;
        p.p_net += w * e.p_net;
    });
    p
}

/// Visits Gauss–Legendre points of one coil period as (y mm, ẏ mm/ms, supply sign, weight), the
/// weights summing to 1. The period is split into its four quarters because the square wave
/// `square(2ft)` switches at each (+ in the 1st and 3rd quarter, − in the 2nd and 4th).
fn prescribed_quadrature(y_max: f64, f_hz: f64, mut visit: impl FnMut(f64, f64, f64, f64)) {
    let nodes = field::gauss_legendre(64);
    let w_coil = 2.0 * std::f64::consts::PI * per_ms_from_hz(f_hz);
    let quarter = 0.25 / per_ms_from_hz(f_hz);
    for q in 0..4 {
        let sign = if q % 2 == 0 { 1.0 } else { -1.0 };
        for &(x, w) in &nodes {
            let t = quarter * (q as f64 + 0.5 * (x + 1.0));
            let (s, c) = (w_coil * t).sin_cos();
            // Each quarter's weights sum to 2; four quarters → divide by 8.
            visit(y_max * s, y_max * w_coil * c, sign, w / 8.0);
        }
    }
}
