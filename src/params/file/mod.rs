//! The robot file as written: serde structs mirroring `assets/*.toml`, unknown keys rejected.
//!
//! Every field is in the house units of DESIGN.md §1 unless its name carries a unit. These structs are
//! only *read*; they are checked by [`RobotFile::validate`] and composed with the laws built from
//! them into a [`crate::robot::Robot`].
//!
//! The schema reads top to bottom as the TOML does: the file, its drive side (aero, coil, magnet,
//! drive, the field fit) here, its mechanism (springs, flywheel, ratchet, structure) and the
//! models' settings (simulation, rigid, contact, geometry) in `mechanism`.

mod flight;
mod hover;
mod mechanism;

pub use self::flight::{FlightMode, FlightParams};
pub use self::hover::HoverParams;
pub use self::mechanism::*;
use serde::{Deserialize, Serialize};

/// The whole robot file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct RobotFile {
    /// Free-text name of this robot, printed in reports.
    pub name: String,
    pub aero: AeroParams,
    pub coil: CoilParams,
    pub magnet: MagnetParams,
    pub drive: DriveParams,
    pub field_fit: FieldFitParams,
    pub titanium_spring: TitaniumSpringParams,
    pub flywheel: FlywheelParams,
    pub ratchet: RatchetParams,
    pub steel_spring: SteelSpringParams,
    pub losses: LossParams,
    pub structure: StructureParams,
    pub simulation: SimulationParams,
    /// Rigid-body model settings; absent means the defaults.
    #[serde(default)]
    pub rigid: RigidParams,
    /// Dimensions neither model's physics depends on; absent means the defaults.
    #[serde(default)]
    pub geometry: GeometryParams,
    /// The contact-resolved ratchet (`ratchet.kind = "contact"`, rigid model); absent means the
    /// calibrated preset's table.
    pub contact: ContactParams,
    /// The f_wing controller of `spinwing control`; absent means the defaults.
    #[serde(default)]
    pub control: ControlParams,
    /// Clamped to the stand or a free body on a table; absent means clamped.
    #[serde(default)]
    pub flight: FlightParams,
    /// The height-hold loop of `spinwing hover`; absent means the defaults.
    #[serde(default)]
    pub hover: HoverParams,
}

/// `spinwing control`: a PI loop on the drive voltage that holds f_wing at a target (none of
/// these are in the paper; all chosen).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlParams {
    /// The wing speed to hold, rev/s (chosen default: 40, below the calibrated robot's 47.6 at
    /// 2.75 V, so the loop has voltage in hand).
    pub target_f_wing_rev_s: f64,
    /// Proportional gain, V per rev/s of error (chosen: 0.2, tuned on the calibrated robot with
    /// `ki_v_per_rev` = 2: within 2 % of 40 rev/s from 0.27 s on, no overshoot; tried 0.05–0.2
    /// against 0.5–2; the plant gains ≈ 17 rev/s per V near 2.75 V).
    pub kp_v_per_rev_s: f64,
    /// Integral gain, V per rev of accumulated error (rev/s × s) (chosen: 2, an integral time
    /// kp/ki = 0.1 s, below the flywheel's ≈ 0.2 s spin-up).
    pub ki_v_per_rev: f64,
    /// The loop's period in coil cycles (2/drive.frequency_hz each): f_wing is the mean over
    /// the last period, which removes the ratchet's ripple (chosen: 1).
    pub period_cycles: f64,
    /// The lowest voltage the driver gives, V (chosen: 0).
    pub voltage_min_v: f64,
    /// The highest voltage the driver gives, V (chosen: 5.5, §III's V_pp).
    pub voltage_max_v: f64,
}

impl Default for ControlParams {
    fn default() -> Self {
        Self {
            target_f_wing_rev_s: 40.0,
            kp_v_per_rev_s: 0.2,
            ki_v_per_rev: 2.0,
            period_cycles: 1.0,
            voltage_min_v: 0.0,
            voltage_max_v: 5.5,
        }
    }
}

/// Wing aerodynamics, paper §II-A Eq. (1)–(4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroParams {
    /// Air density ρ_air, mg/mm³ (§II-A: 1.22 kg/m³ = 1.22e-3 mg/mm³).
    pub air_density_mg_per_mm3: f64,
    /// Length R of one wing from the spin axis, mm (§II-A: 20).
    pub wing_length_mm: f64,
    /// Aspect ratio A_r, so the wing chord is R/A_r (§II-A: 4).
    pub aspect_ratio: f64,
    /// Angle of attack α, degrees (§II-A: 30).
    pub angle_of_attack_deg: f64,
    /// Centre of pressure p̂ as a fraction of R (§II-A: 0.46).
    pub center_of_pressure: f64,
    /// Amplitude of C_L = a·sin 2α (§II-A Eq. 2: 1.8).
    pub lift_coefficient_amplitude: f64,
    /// Offset of C_D = c − d·cos 2α (§II-A Eq. 2: 1.9).
    pub drag_coefficient_offset: f64,
    /// Amplitude d of C_D = c − d·cos 2α (§II-A Eq. 2: 1.5).
    pub drag_coefficient_amplitude: f64,
    /// Number of wings (§II-A Eq. 1: 2).
    pub wing_count: u32,
}

/// The moving coil and its arm, §II-B, §II-C, Table III.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilParams {
    /// Winding layers along the coil axis (§II-B: 48 of the 48 × 8).
    pub turns_axial: u32,
    /// Winding layers across the winding (§II-B: 8 of the 48 × 8).
    pub turns_radial: u32,
    /// Copper wire diameter, mm (§II-B: 0.025).
    pub wire_diameter_mm: f64,
    /// Winding inner diameter, mm (§II-B: 1.9).
    pub inner_diameter_mm: f64,
    /// Winding outer diameter, mm (§II-B: 2.45).
    pub outer_diameter_mm: f64,
    /// Winding height along the coil axis, mm (§II-B: 1.6).
    pub height_mm: f64,
    /// Coil resistance R_coil, Ω (§II-B: 108).
    pub resistance_ohm: f64,
    /// The paper's r_coil,avg in l_coil = 2π r_coil,avg, mm (§II-B: 2.2). Reported only.
    pub paper_average_radius_mm: f64,
    /// Radius r of the coil's arc about the spin axis, mm (§II-B: 4).
    pub arm_radius_mm: f64,
    /// Coil mass, mg (Table III: 13).
    pub mass_mg: f64,
    /// Dead (balancing) coil mass, mg (Table III: 13).
    pub dead_coil_mass_mg: f64,
}

/// The fixed NdFeB magnet, §II-B, Table III.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MagnetParams {
    /// Grade, for reports (§II-B: N52).
    pub grade: String,
    /// Diameter, mm (§II-B: 1.6).
    pub diameter_mm: f64,
    /// Height along the magnetisation, mm (§II-B: 1.6).
    pub height_mm: f64,
    /// Remanence B_r, tesla (chosen: 1.45, N52 spans 1.42–1.48).
    pub remanence_t: f64,
    /// Magnet mass, mg (Table III: 24).
    pub mass_mg: f64,
}

/// The voltage drive: §II-B Eq. (6)'s square wave, or another waveform.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveParams {
    /// Square-wave amplitude V_max, volts (§II-B: 2.75).
    pub voltage_v: f64,
    /// Square-wave frequency 2·f_coil, Hz (§II-B: 500; §III measured resonance 505); a chirp's
    /// start.
    pub frequency_hz: f64,
    /// The carrier: `"square"` (§II-B Eq. 6, the default), `"sine"`, `"pwm"` or `"table"`.
    #[serde(default)]
    pub waveform: WaveformKind,
    /// PWM only: the fraction of each half-period the supply is on, in (0, 1) (chosen default:
    /// 0.5).
    #[serde(default = "default_duty")]
    pub duty: f64,
    /// The frequency a chirp sweeps to, linearly from `frequency_hz` over `chirp_s`, Hz (0: no
    /// chirp, the default).
    #[serde(default)]
    pub chirp_end_hz: f64,
    /// The chirp's duration, s (> 0 when `chirp_end_hz` is set); after it the drive holds
    /// `chirp_end_hz`.
    #[serde(default)]
    pub chirp_s: f64,
    /// Voltage envelope: the supply rises linearly from 0 to full over this long, s (0: none,
    /// the default).
    #[serde(default)]
    pub ramp_s: f64,
    /// `"table"` only: (time s, volts) rows, strictly increasing in time, interpolated linearly
    /// and held past either end; filled from `table_csv` when that is given.
    #[serde(default)]
    pub table: Vec<[f64; 2]>,
    /// `"table"` only: a CSV file of `time_s,volts` rows (a header line allowed), relative to
    /// the robot file; read into `table` when the file loads.
    #[serde(default)]
    pub table_csv: String,
}

fn default_duty() -> f64 {
    0.5
}

/// The drive's carrier (`drive.waveform`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WaveformKind {
    /// §II-B Eq. (6)'s ±V_max square wave.
    #[default]
    Square,
    /// V_max·sin(2π f t).
    Sine,
    /// ±V_max for `duty` of each half-period, 0 for the rest.
    Pwm,
    /// Volts from `drive.table`.
    Table,
}

/// How the B(y) scale factor is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum BScale {
    /// A fixed factor multiplying the geometric field.
    Value(f64),
    /// The word `"fit"`: fit the factor to `field_fit.p_mech_mw` under the prescribed kinematics.
    Keyword(FitKeyword),
}

/// The only keyword `b_scale` accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FitKeyword {
    /// Fit the factor.
    Fit,
}

/// The rigid model's time step: a number of µs, or `"auto"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum RigidStep {
    /// A fixed step, µs.
    Value(f64),
    /// The word `"auto"`: the largest step that resolves the robot's fastest spring mode with
    /// `rigid.min_steps_per_spring_period` steps per period.
    Keyword(AutoKeyword),
}

/// The only keyword `rigid_step_us` accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AutoKeyword {
    /// Derive the step.
    Auto,
}

/// Calibration of B(y) against the prescribed kinematics of §II-B.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldFitParams {
    /// `"fit"`, or a number that multiplies the geometric B(y).
    pub b_scale: BScale,
    /// Prescribed coil amplitude y_max, mm (§II-B: 1.8).
    pub y_max_mm: f64,
    /// Prescribed coil frequency f_coil, Hz (§II-B: 250).
    pub coil_frequency_hz: f64,
    /// Square-wave amplitude during the prescribed motion, volts (§II-B: 2.75).
    pub voltage_v: f64,
    /// Target mean mechanical power, mW (§II-B: 8.8).
    pub p_mech_mw: f64,
    /// The coupling table spans |y| ≤ this, mm (chosen: 4).
    pub table_half_range_mm: f64,
    /// Number of points in the coupling table (chosen: 801).
    pub table_points: u32,
}
