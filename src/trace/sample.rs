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
    /// Cumulative energy the coil's stop dissipated (the arm's hits on the support base past
    /// `structure.max_coil_angle_deg`, §II-F), µJ; its elastic part while pressed is in
    /// `e_spring`.
    pub e_stop: f64,
    /// Cumulative number of hits on the coil's stop since t = 0.
    pub stop_hits: f64,
    /// Torque of the coil's stop on the coil rotor, µN·m (0 while the arm is clear).
    pub stop_torque: f64,
}

impl Sample {
    /// The largest magnitude [`Self::is_bounded`] lets through: far enough below `f64::MAX` that
    /// no column's unit conversion (×180/π, rad/ms → rev/s, a difference of two angles in
    /// degrees) can overflow it (tested).
    pub const BOUND: f64 = 1e300;

    /// Every channel, in field order (destructured, so a new field must be added here).
    #[inline]
    #[must_use]
    pub fn channels(&self) -> [f64; 29] {
        // Each field named once: bound by the destructuring, then listed in the array.
        macro_rules! all {
            ($($field:ident),* $(,)?) => {{
                let Sample { $($field),* } = *self;
                [$($field),*]
            }};
        }
        all!(
            t,
            theta_coil,
            omega_coil,
            theta_con,
            theta_shaft,
            theta_wing,
            omega_wing,
            engaged,
            v_s,
            v_emf,
            current,
            p_mech,
            p_heat,
            p_net,
            lift,
            drag_torque,
            ratchet_torque,
            e_in,
            e_heat,
            e_aero,
            e_loss,
            e_kinetic,
            e_spring,
            t_engaged,
            engagements,
            e_ratchet,
            e_stop,
            stop_hits,
            stop_torque,
        )
    }

    /// Whether every channel is finite and below [`Self::BOUND`] in magnitude: then every CSV
    /// column is finite too (a quick pass before the per-column search for the first that is not).
    #[inline]
    #[must_use]
    pub fn is_bounded(&self) -> bool {
        // `<` is false for NaN and ±∞. `fold` with `&` rather than `all`, so it vectorises.
        self.channels()
            .iter()
            .fold(true, |ok, x| ok & (x.abs() < Self::BOUND))
    }

    /// Blends two samples at fraction `u` ∈ [0, 1]: continuous channels linearly (angles are
    /// unwrapped, so this is exact for them to first order), the discrete ones (`engaged`, `v_s`,
    /// `engagements`, `stop_hits`) taken from `a` so a blend never mixes two ratchet states.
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
            e_stop: l(a.e_stop, b.e_stop),
            stop_hits: a.stop_hits,
            stop_torque: l(a.stop_torque, b.stop_torque),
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
        unit_of(self.header)
    }
}

/// The unit a CSV header's suffix spells (`theta_coil_deg` → `deg`, `max_overlap_mm` → `mm`);
/// `""` for a flag or a count (`engaged`, `loaded_beams`, `beam0_contact`).
#[must_use]
pub fn unit_of(header: &str) -> &'static str {
    // Longest suffixes first: `_rad_per_ms` before `_ms`.
    const SUFFIXES: [(&str, &str); 11] = [
        ("_rad_per_ms", "rad/ms"),
        ("_rev_s", "rev/s"),
        ("_deg", "deg"),
        ("_unm", "µN·m"),
        ("_ms", "ms"),
        ("_mm", "mm"),
        ("_mw", "mW"),
        ("_mn", "mN"),
        ("_uj", "µJ"),
        ("_ma", "mA"),
        ("_v", "V"),
    ];
    SUFFIXES
        .iter()
        .find(|(suffix, _)| header.ends_with(suffix))
        .map_or("", |(_, unit)| unit)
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
        header: "e_stop_uj",
        get: |s| s.e_stop,
    },
    Column {
        header: "stop_hits",
        get: |s| s.stop_hits,
    },
    Column {
        header: "stop_torque_unm",
        get: |s| s.stop_torque,
    },
    Column {
        header: "ring_minus_shaft_deg",
        get: |s| (s.theta_coil - s.theta_shaft) * DEG,
    },
];

#[cfg(test)]
mod tests {
    use super::{Sample, COLUMNS};

    /// A sample just inside [`Sample::BOUND`] in every channel, with the signs that make the
    /// differenced column largest, gives finite values in every column: the quick check's bound
    /// is safe for every column there is.
    #[test]
    fn bounded_samples_have_finite_columns() {
        let b = Sample::BOUND * (1.0 - 1e-15);
        for sign in [1.0, -1.0] {
            let s = Sample {
                theta_shaft: -sign * b,
                ..bounded_everywhere(sign * b)
            };
            assert!(s.is_bounded());
            for c in COLUMNS {
                assert!((c.get)(&s).is_finite(), "{}", c.header);
            }
        }
        let mut over = bounded_everywhere(1.0);
        over.e_ratchet = Sample::BOUND;
        assert!(!over.is_bounded());
        over.e_ratchet = f64::NAN;
        assert!(!over.is_bounded());
    }

    fn bounded_everywhere(v: f64) -> Sample {
        let s = Sample {
            t: v,
            theta_coil: v,
            omega_coil: v,
            theta_con: v,
            theta_shaft: v,
            theta_wing: v,
            omega_wing: v,
            engaged: v,
            v_s: v,
            v_emf: v,
            current: v,
            p_mech: v,
            p_heat: v,
            p_net: v,
            lift: v,
            drag_torque: v,
            ratchet_torque: v,
            e_in: v,
            e_heat: v,
            e_aero: v,
            e_loss: v,
            e_kinetic: v,
            e_spring: v,
            t_engaged: v,
            engagements: v,
            e_ratchet: v,
            e_stop: v,
            stop_hits: v,
            stop_torque: v,
        };
        assert!(s.channels().iter().all(|&x| x == v));
        s
    }

    /// Every column but the ratchet's flag and the two counts carries a unit, and the units are the ones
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
        assert_eq!(unitless, ["engaged", "engagements", "stop_hits"]);
    }
}
