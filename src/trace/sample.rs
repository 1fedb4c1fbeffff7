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
    /// Cumulative number of engagements (free → engaged switches) since t = 0: more than one per
    /// coil cycle means the ratchet chatters.
    pub engagements: f64,
    /// Cumulative energy the ratchet itself dissipated (its catches, and for the contact ratchet
    /// the friction and impacts at the beam tips), µJ; 0 in the reduced model, whose massless
    /// shaft locks without loss.
    pub e_ratchet: f64,
}

impl Sample {
    /// Blends two samples at fraction `u` ∈ [0, 1]: continuous channels linearly (angles are
    /// unwrapped, so this is exact for them to first order), the discrete ones (`engaged`, `v_s`,
    /// `engagements`) taken from `a` so a blend never mixes two ratchet states.
    #[must_use]
    pub fn lerp(a: &Sample, b: &Sample, u: f64) -> Sample {
        let l = |x: f64, y: f64| x + (y - x) * u;
        Sample {
            t: l(a.t, b.t),
            theta_coil: l(a.theta_coil, b.theta_coil),
            omega_coil: l(a.omega_coil, b.omega_coil),
            theta_con: l(a.theta_con, b.theta_con),
            theta_shaft: l(a.theta_shaft, b.theta_shaft),
            theta_wing: l(a.theta_wing, b.theta_wing),
            omega_wing: l(a.omega_wing, b.omega_wing),
            engaged: a.engaged,
            v_s: a.v_s,
            v_emf: l(a.v_emf, b.v_emf),
            current: l(a.current, b.current),
            p_mech: l(a.p_mech, b.p_mech),
            p_heat: l(a.p_heat, b.p_heat),
            p_net: l(a.p_net, b.p_net),
            lift: l(a.lift, b.lift),
            drag_torque: l(a.drag_torque, b.drag_torque),
            ratchet_torque: l(a.ratchet_torque, b.ratchet_torque),
            e_in: l(a.e_in, b.e_in),
            e_heat: l(a.e_heat, b.e_heat),
            e_aero: l(a.e_aero, b.e_aero),
            e_loss: l(a.e_loss, b.e_loss),
            e_kinetic: l(a.e_kinetic, b.e_kinetic),
            e_spring: l(a.e_spring, b.e_spring),
            t_engaged: l(a.t_engaged, b.t_engaged),
            engagements: a.engagements,
            e_ratchet: l(a.e_ratchet, b.e_ratchet),
        }
    }
}

/// A column of the CSV: header (name with unit) and how to read it from a [`Sample`].
pub struct Column {
    /// Header text, `name_unit`.
    pub header: &'static str,
    /// Value in the CSV's unit.
    pub get: fn(&Sample) -> f64,
}

impl Column {
    /// Returns the column's unit as its header's suffix spells it (`theta_coil_deg` → `deg`,
    /// `drag_torque_unm` → `µN·m`); `""` for a flag or a count (`engaged`, `engagements`).
    #[must_use]
    pub fn unit(&self) -> &'static str {
        // Longest suffixes first: `_rad_per_ms` before `_ms`.
        const SUFFIXES: [(&str, &str); 10] = [
            ("_rad_per_ms", "rad/ms"),
            ("_rev_s", "rev/s"),
            ("_deg", "deg"),
            ("_unm", "µN·m"),
            ("_ms", "ms"),
            ("_mw", "mW"),
            ("_mn", "mN"),
            ("_uj", "µJ"),
            ("_ma", "mA"),
            ("_v", "V"),
        ];
        SUFFIXES
            .iter()
            .find(|(suffix, _)| self.header.ends_with(suffix))
            .map_or("", |(_, unit)| unit)
    }
}

use crate::units::DEG_PER_RAD as DEG;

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
    Column {
        header: "engagements",
        get: |s| s.engagements,
    },
    Column {
        header: "e_ratchet_uj",
        get: |s| s.e_ratchet,
    },
    Column {
        header: "ring_minus_shaft_deg",
        get: |s| (s.theta_coil - s.theta_shaft) * DEG,
    },
];

#[cfg(test)]
mod tests {
    use super::COLUMNS;

    /// Every column but the ratchet's flag and count carries a unit, and the units are the ones
    /// DESIGN.md §1 names for these quantities.
    #[test]
    fn every_column_has_its_unit() {
        let unit = |h: &str| COLUMNS.iter().find(|c| c.header == h).map(|c| c.unit());
        assert_eq!(unit("t_ms"), Some("ms"));
        assert_eq!(unit("omega_coil_rad_per_ms"), Some("rad/ms"));
        assert_eq!(unit("f_wing_rev_s"), Some("rev/s"));
        assert_eq!(unit("v_s_v"), Some("V"));
        assert_eq!(unit("drag_torque_unm"), Some("µN·m"));
        assert_eq!(unit("t_engaged_ms"), Some("ms"));
        let unitless: Vec<&str> = COLUMNS
            .iter()
            .filter(|c| c.unit().is_empty())
            .map(|c| c.header)
            .collect();
        assert_eq!(unitless, ["engaged", "engagements"]);
    }
}
