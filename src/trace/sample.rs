//! One row of a [`super::Trace`]: every channel at one instant, in house units.

/// Every channel of a trace at one instant (house units of DESIGN.md §1; angles in rad).
///
/// Angles are unwrapped and measured anticlockwise seen from below (the wings' drive sense,
/// §II): the spin axis is +z and positive angles turn the wings the way the robot flies.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Time, ms.
    pub t: f64,
    /// Coil rotor angle θ_coil (titanium spring deflection), rad.
    pub theta_coil: f64,
    /// Coil rotor speed, rad/ms.
    pub omega_coil: f64,
    /// Steel spring deflection θ_con = θ_shaft − θ_wing, rad (≥ 0 in the reduced model, Eq. 13;
    /// the rigid model's shaft has inertia and rings slightly either side of 0 while free).
    pub theta_con: f64,
    /// Ratchet inner shaft angle, rad.
    pub theta_shaft: f64,
    /// Wing assembly angle, rad.
    pub theta_wing: f64,
    /// Wing speed, rad/ms.
    pub omega_wing: f64,
    /// Ratchet engaged (1) or free (0).
    pub engaged: f64,
    /// Supply voltage V_s, V.
    pub v_s: f64,
    /// Back-emf, V.
    pub v_emf: f64,
    /// Coil current, mA.
    pub current: f64,
    /// Mechanical power V_emf·I, mW.
    pub p_mech: f64,
    /// Joule heat, mW.
    pub p_heat: f64,
    /// Electrical power V_s·I, mW.
    pub p_net: f64,
    /// Lift of the wings, mN.
    pub lift: f64,
    /// Aerodynamic drag torque on the wings, µN·m.
    pub drag_torque: f64,
    /// Torque transmitted through the ratchet from ring to shaft, µN·m.
    pub ratchet_torque: f64,
    /// Cumulative electrical energy in ∫V_s·I dt, µJ.
    pub e_in: f64,
    /// Cumulative Joule heat, µJ.
    pub e_heat: f64,
    /// Cumulative aerodynamic work, µJ.
    pub e_aero: f64,
    /// Cumulative work of the loss torque, µJ.
    pub e_loss: f64,
    /// Kinetic energy of all moving bodies, µJ.
    pub e_kinetic: f64,
    /// Energy stored in both springs, µJ.
    pub e_spring: f64,
    /// Cumulative time the ratchet has been engaged, ms.
    pub t_engaged: f64,
}

/// A column of the CSV: header (name with unit) and how to read it from a [`Sample`].
pub struct Column {
    /// Header text, `name_unit`.
    pub header: &'static str,
    /// Value in the CSV's unit.
    pub get: fn(&Sample) -> f64,
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The CSV columns, in order. Angles in degrees, speeds in rev/s, the rest in house units.
pub const COLUMNS: &[Column] = &[
    Column {
        header: "t_ms",
        get: |s| s.t,
    },
    Column {
        header: "theta_coil_deg",
        get: |s| s.theta_coil * DEG,
    },
    Column {
        header: "omega_coil_rad_per_ms",
        get: |s| s.omega_coil,
    },
    Column {
        header: "theta_con_deg",
        get: |s| s.theta_con * DEG,
    },
    Column {
        header: "theta_shaft_deg",
        get: |s| s.theta_shaft * DEG,
    },
    Column {
        header: "theta_wing_deg",
        get: |s| s.theta_wing * DEG,
    },
    Column {
        header: "f_wing_rev_s",
        get: |s| crate::units::rev_per_s_from_rad_per_ms(s.omega_wing),
    },
    Column {
        header: "engaged",
        get: |s| s.engaged,
    },
    Column {
        header: "v_s_v",
        get: |s| s.v_s,
    },
    Column {
        header: "v_emf_v",
        get: |s| s.v_emf,
    },
    Column {
        header: "i_ma",
        get: |s| s.current,
    },
    Column {
        header: "p_mech_mw",
        get: |s| s.p_mech,
    },
    Column {
        header: "p_heat_mw",
        get: |s| s.p_heat,
    },
    Column {
        header: "p_net_mw",
        get: |s| s.p_net,
    },
    Column {
        header: "lift_mn",
        get: |s| s.lift,
    },
    Column {
        header: "drag_torque_unm",
        get: |s| s.drag_torque,
    },
    Column {
        header: "ratchet_torque_unm",
        get: |s| s.ratchet_torque,
    },
    Column {
        header: "e_in_uj",
        get: |s| s.e_in,
    },
    Column {
        header: "e_heat_uj",
        get: |s| s.e_heat,
    },
    Column {
        header: "e_aero_uj",
        get: |s| s.e_aero,
    },
    Column {
        header: "e_loss_uj",
        get: |s| s.e_loss,
    },
    Column {
        header: "e_kinetic_uj",
        get: |s| s.e_kinetic,
    },
    Column {
        header: "e_spring_uj",
        get: |s| s.e_spring,
    },
    Column {
        header: "t_engaged_ms",
        get: |s| s.t_engaged,
    },
];
