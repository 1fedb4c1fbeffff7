//! Range checks for every field of a [`RobotFile`], each error naming the key path; and the
//! bounds on the work a file asks for (samples, table points, drive cycles), checked before
//! anything is allocated or run. Every rule is recorded with its key as it is applied, so
//! [`rules`] can list each key's accepted range (`spinwing keys`) from the one set of checks.
//!
//! Every rule of the robot file goes through one checker, so `spinwing keys` lists each key's
//! range from the one set of checks; the larger sections' rules are in `sections`, the free body's in `free_body`.

mod free_body;
mod sections;

use self::free_body::{flight, hover};
pub use self::sections::MAX_DRIVE_TABLE_ROWS;
use self::sections::{
    check_contact, check_geometry, check_ratchet, check_simulation, control, drive,
};
use super::checker::{fmt_sig, fmt_value, not_at_least, Checker};
use super::file::{BScale, RobotFile};
use super::ParamError;

/// The most trace samples a run may keep: duration × output rate (chosen: 10 million, 2 GB of
/// samples; a 2 s run at 10 kHz keeps 20 001).
pub const MAX_TRACE_SAMPLES: f64 = 1.0e7;
/// The most points of the B(y) table (chosen: 100 000, ~2.5 s to tabulate; the presets use 801).
pub const MAX_TABLE_POINTS: u32 = 100_000;
/// The most square-wave half-periods a run may span: the reduced model takes at least eight
/// steps in each (chosen: 1e7, ≈ 10 s of solver work; 2 s at 500 Hz is 2000).
pub const MAX_DRIVE_HALF_PERIODS: f64 = 1.0e7;
pub use super::checker::MAX_DURATION_S;

/// The largest drive voltage any key or input takes, V (chosen: 1000 V, far past the paper's
/// 2.75 V and any coil's insulation: a bound that catches a typo, not a design limit).
pub const MAX_VOLTAGE_V: f64 = 1000.0;

/// Checks every field of `f`; the first failure is returned with its key path.
pub(super) fn check(f: &RobotFile) -> Result<(), ParamError> {
    let c = run(f);
    match c.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// Every rule the checks apply, as (key, expected), in the order applied (a key may have
/// several).
#[must_use]
pub fn rules(f: &RobotFile) -> Vec<(String, String)> {
    run(f).rules
}

fn run(f: &RobotFile) -> Checker {
    let mut c = Checker::default();
    // In the file's order: `rules` (and so `spinwing keys`) lists the keys as checked.
    labels(&mut c, f);
    aero(&mut c, f);
    coil_and_magnet(&mut c, f);
    drive_and_control(&mut c, f);
    field_fit(&mut c, f);
    titanium_and_flywheel(&mut c, f);
    check_ratchet(&mut c, f);
    steel_losses_and_structure(&mut c, f);
    check_simulation(&mut c, f);
    rigid(&mut c, f);
    check_geometry(&mut c, f);
    check_contact(&mut c, f);
    c
}

/// The free-text labels.
fn labels(c: &mut Checker, f: &RobotFile) {
    // The free-text keys are one-line labels: every CSV's header comment, the Markdown tables
    // and the plots' captions carry them, and a newline in one would end a `# robot: …` comment
    // line and start a row no CSV reader expects.
    for (key, text) in [("name", &f.name), ("magnet.grade", &f.magnet.grade)] {
        let bad = text.char_indices().find(|(_, ch)| ch.is_control());
        c.require(
            bad.is_none(),
            key,
            || format!("{text:?}"),
            &match bad {
                Some((at, ch)) => format!(
                    "one line of text without control characters ({} at byte {at})",
                    ch.escape_default()
                ),
                None => "one line of text without control characters".into(),
            },
        );
    }
}

/// The wings' aerodynamics (§II-A).
fn aero(c: &mut Checker, f: &RobotFile) {
    let a = &f.aero;
    c.positive("aero.air_density_mg_per_mm3", a.air_density_mg_per_mm3);
    c.positive("aero.wing_length_mm", a.wing_length_mm);
    c.at_most("aero.wing_length_mm", a.wing_length_mm, 1000.0, " mm");
    c.positive("aero.aspect_ratio", a.aspect_ratio);
    c.between("aero.angle_of_attack_deg", a.angle_of_attack_deg, 0.0, 90.0);
    c.between("aero.center_of_pressure", a.center_of_pressure, 0.0, 1.0);
    c.non_negative(
        "aero.lift_coefficient_amplitude",
        a.lift_coefficient_amplitude,
    );
    c.non_negative("aero.drag_coefficient_offset", a.drag_coefficient_offset);
    c.non_negative(
        "aero.drag_coefficient_amplitude",
        a.drag_coefficient_amplitude,
    );
    c.at_least("aero.wing_count", a.wing_count, 1);
    c.at_most_count("aero.wing_count", a.wing_count, 16);
    // C_D > 0 at the file's angle of attack is the aero law's check (`laws::Aero::new`).
}

/// The coil and its magnet (§II-B, Table I).
fn coil_and_magnet(c: &mut Checker, f: &RobotFile) {
    let k = &f.coil;
    c.at_least("coil.turns_axial", k.turns_axial, 1);
    c.at_least("coil.turns_radial", k.turns_radial, 1);
    c.positive("coil.wire_diameter_mm", k.wire_diameter_mm);
    c.positive("coil.inner_diameter_mm", k.inner_diameter_mm);
    c.positive("coil.outer_diameter_mm", k.outer_diameter_mm);
    c.above(
        "coil.outer_diameter_mm",
        k.outer_diameter_mm,
        k.inner_diameter_mm,
        "larger than coil.inner_diameter_mm",
    );
    c.positive("coil.height_mm", k.height_mm);
    c.positive("coil.resistance_ohm", k.resistance_ohm);
    c.positive("coil.paper_average_radius_mm", k.paper_average_radius_mm);
    c.positive("coil.arm_radius_mm", k.arm_radius_mm);
    c.positive("coil.mass_mg", k.mass_mg);
    c.non_negative("coil.dead_coil_mass_mg", k.dead_coil_mass_mg);

    let m = &f.magnet;
    c.positive("magnet.diameter_mm", m.diameter_mm);
    c.require(
        not_at_least(m.diameter_mm, k.inner_diameter_mm),
        "magnet.diameter_mm",
        || fmt_value(m.diameter_mm),
        &format!(
            "smaller than coil.inner_diameter_mm, here {} (the magnet sits in the coil's bore)",
            fmt_value(k.inner_diameter_mm)
        ),
    );
    c.positive("magnet.height_mm", m.height_mm);
    c.positive("magnet.remanence_t", m.remanence_t);
    c.at_most("magnet.remanence_t", m.remanence_t, 10.0, " T");
    c.positive("magnet.mass_mg", m.mass_mg);
}

/// The drive and the closed loop's gains.
fn drive_and_control(c: &mut Checker, f: &RobotFile) {
    c.non_negative("drive.voltage_v", f.drive.voltage_v);
    c.at_most("drive.voltage_v", f.drive.voltage_v, MAX_VOLTAGE_V, " V");
    c.positive("drive.frequency_hz", f.drive.frequency_hz);
    drive(c, &f.drive);
    control(c, &f.control);
    flight(c, &f.flight);
    hover(c, &f.hover, f.flight.arena_height_mm);
}

/// The B(y) fit and its table.
fn field_fit(c: &mut Checker, f: &RobotFile) {
    let ff = &f.field_fit;
    if let BScale::Value(v) = ff.b_scale {
        c.positive("field_fit.b_scale", v);
        c.at_most("field_fit.b_scale", v, 1000.0, "");
    }
    c.positive("field_fit.y_max_mm", ff.y_max_mm);
    c.positive("field_fit.coil_frequency_hz", ff.coil_frequency_hz);
    c.positive("field_fit.voltage_v", ff.voltage_v);
    c.positive("field_fit.p_mech_mw", ff.p_mech_mw);
    c.positive("field_fit.table_half_range_mm", ff.table_half_range_mm);
    c.at_least("field_fit.table_points", ff.table_points, 16);
    c.at_most_count("field_fit.table_points", ff.table_points, MAX_TABLE_POINTS);
    c.require(
        not_at_least(ff.y_max_mm, ff.table_half_range_mm),
        "field_fit.y_max_mm",
        || fmt_value(ff.y_max_mm),
        &format!(
            "smaller than field_fit.table_half_range_mm, here {} (the table spans the prescribed \
             swing)",
            fmt_value(ff.table_half_range_mm)
        ),
    );
    // The table spans y = ±half range, the coil angle ±half range / arm radius: a coil that
    // starts outside it stops both models at t = 0.
    let covers_deg = (ff.table_half_range_mm / f.coil.arm_radius_mm).to_degrees();
    let start_deg = f.simulation.initial_coil_angle_deg.abs();
    c.require(
        !(covers_deg.is_finite() && start_deg.is_finite() && covers_deg <= start_deg),
        "field_fit.table_half_range_mm",
        || fmt_value(ff.table_half_range_mm),
        &format!(
            "large enough that the B(y) table covers the coil's starting angle: \
             field_fit.table_half_range_mm / coil.arm_radius_mm (here {} mm / {} mm) spans ±{}°, \
             not more than simulation.initial_coil_angle_deg = {}°; raise it or shorten \
             coil.arm_radius_mm",
            fmt_value(ff.table_half_range_mm),
            fmt_value(f.coil.arm_radius_mm),
            fmt_sig(covers_deg),
            fmt_value(f.simulation.initial_coil_angle_deg)
        ),
    );
}

/// The titanium spring and the flywheel (§II-C, §II-D).
fn titanium_and_flywheel(c: &mut Checker, f: &RobotFile) {
    let ti = &f.titanium_spring;
    c.positive("titanium_spring.stiffness", ti.stiffness);
    c.between(
        "titanium_spring.max_rotation_deg",
        ti.max_rotation_deg,
        0.0,
        180.0,
    );
    c.at_least("titanium_spring.beams", ti.beams, 1);
    c.at_most_count("titanium_spring.beams", ti.beams, 100);
    c.positive("titanium_spring.beam_length_mm", ti.beam_length_mm);
    c.positive("titanium_spring.beam_width_mm", ti.beam_width_mm);
    c.positive("titanium_spring.beam_thickness_mm", ti.beam_thickness_mm);
    c.positive("titanium_spring.youngs_modulus_gpa", ti.youngs_modulus_gpa);
    c.between(
        "titanium_spring.fatigue_strain",
        ti.fatigue_strain,
        0.0,
        1.0,
    );
    c.positive("titanium_spring.density_mg_per_mm3", ti.density_mg_per_mm3);
    c.positive("titanium_spring.mass_mg", ti.mass_mg);

    let fw = &f.flywheel;
    c.positive("flywheel.inertia_mg_mm2", fw.inertia_mg_mm2);
    c.positive("flywheel.wing_mass_mg", fw.wing_mass_mg);
    c.positive("flywheel.sheet_thickness_mm", fw.sheet_thickness_mm);
    c.positive("flywheel.assembly_mass_mg", fw.assembly_mass_mg);
}

/// The steel spring, the losses and the structure with its stop (§II-E, §II-F).
fn steel_losses_and_structure(c: &mut Checker, f: &RobotFile) {
    let st = &f.steel_spring;
    c.positive("steel_spring.stiffness", st.stiffness);
    c.positive("steel_spring.designed_stiffness", st.designed_stiffness);
    c.between(
        "steel_spring.max_rotation_deg",
        st.max_rotation_deg,
        0.0,
        180.0,
    );
    c.at_least("steel_spring.beams", st.beams, 1);
    c.at_most_count("steel_spring.beams", st.beams, 100);
    c.require(
        st.glued_beams < st.beams,
        "steel_spring.glued_beams",
        || st.glued_beams.to_string(),
        "fewer than steel_spring.beams",
    );
    c.positive("steel_spring.beam_length_mm", st.beam_length_mm);
    c.positive("steel_spring.beam_width_mm", st.beam_width_mm);
    c.positive("steel_spring.beam_thickness_mm", st.beam_thickness_mm);
    c.positive("steel_spring.mass_mg", st.mass_mg);

    c.non_negative("losses.power_mw", f.losses.power_mw);
    c.non_negative("losses.coil_power_mw", f.losses.coil_power_mw);
    c.positive(
        "losses.reference_speed_rev_s",
        f.losses.reference_speed_rev_s,
    );

    let s = &f.structure;
    c.positive("structure.support_base_mass_mg", s.support_base_mass_mg);
    c.positive("structure.total_mass_mg", s.total_mass_mg);
    c.between(
        "structure.max_coil_angle_deg",
        s.max_coil_angle_deg,
        0.0,
        90.0,
    );
    c.non_negative("structure.stop_stiffness", s.stop_stiffness);
    c.require(
        (0.0..=1.0).contains(&s.stop_restitution),
        "structure.stop_restitution",
        || fmt_value(s.stop_restitution),
        "a coefficient of restitution in [0, 1] (0: the arm stays on the base, 1: it bounces \
         back at its approach speed)",
    );
}

/// The rigid model's own settings.
fn rigid(c: &mut Checker, f: &RobotFile) {
    c.require(
        f.rigid.shaft_inertia_mg_mm2.is_finite() && f.rigid.shaft_inertia_mg_mm2 != 0.0,
        "rigid.shaft_inertia_mg_mm2",
        || fmt_value(f.rigid.shaft_inertia_mg_mm2),
        "a finite number > 0, or < 0 for the shaft's own shape",
    );
    c.positive(
        "rigid.min_steps_per_spring_period",
        f.rigid.min_steps_per_spring_period,
    );
}
