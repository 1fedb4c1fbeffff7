//! The robot file's larger sections, each checked by one function: the contact ratchet, the
//! simulation's settings, the ratchet and its tooth profile, the part geometry, the drive's
//! waveforms and the closed loop.

use super::{MAX_DRIVE_HALF_PERIODS, MAX_DURATION_S, MAX_TRACE_SAMPLES, MAX_VOLTAGE_V};
use crate::params::checker::{fmt_sig, fmt_value, not_above, Checker};
use crate::params::file::RobotFile;

/// The contact ratchet's material, contact and solver settings (their fit with the ring and the
/// step is checked by the rigid model, which knows the geometry).
pub(super) fn check_contact(c: &mut Checker, f: &RobotFile) {
    let k = &f.contact;
    for (key, v) in [
        ("contact.youngs_modulus_gpa", k.youngs_modulus_gpa),
        ("contact.density_mg_per_mm3", k.density_mg_per_mm3),
        ("contact.prbm_k_theta", k.prbm_k_theta),
        ("contact.tip_radius_mm", k.tip_radius_mm),
        ("contact.ring_backing_mm", k.ring_backing_mm),
        ("contact.step_us", k.step_us),
        (
            "contact.contact_frequency_per_ms",
            k.contact_frequency_per_ms,
        ),
        ("contact.contact_damping_ratio", k.contact_damping_ratio),
        ("contact.prediction_distance_mm", k.prediction_distance_mm),
        ("contact.max_overlap_mm", k.max_overlap_mm),
    ] {
        c.positive(key, v);
    }
    c.at_most(
        "contact.youngs_modulus_gpa",
        k.youngs_modulus_gpa,
        1e4,
        " GPa",
    );
    c.at_most(
        "contact.density_mg_per_mm3",
        k.density_mg_per_mm3,
        100.0,
        " mg/mm³",
    );
    c.between("contact.prbm_gamma", k.prbm_gamma, 0.0, 1.0);
    for (key, v) in [
        ("contact.tip_clearance_mm", k.tip_clearance_mm),
        ("contact.friction_steep", k.friction_steep),
        ("contact.friction_gentle", k.friction_gentle),
        ("contact.restitution", k.restitution),
        ("contact.load_threshold_unm", k.load_threshold_unm),
        ("contact.start_s", k.start_s),
    ] {
        c.non_negative(key, v);
    }
    c.at_most("contact.friction_steep", k.friction_steep, 10.0, "");
    c.at_most("contact.friction_gentle", k.friction_gentle, 10.0, "");
    c.at_most("contact.restitution", k.restitution, 1.0, "");
    c.at_least("contact.substeps", k.substeps, 1);
    c.at_most_count("contact.substeps", k.substeps, 64);
    c.at_least("contact.pgs_iterations", k.pgs_iterations, 1);
    c.at_most_count("contact.pgs_iterations", k.pgs_iterations, 64);
    c.at_most_count(
        "contact.stabilization_iterations",
        k.stabilization_iterations,
        64,
    );
    c.require(
        !k.contact_recycling,
        "contact.contact_recycling",
        || "true".into(),
        "false: recycled contacts (rapier's 50 µm drift threshold) let the tips tunnel through \
         the steep faces, cut f_wing 6 % and break the energy ledger (DESIGN §7)",
    );
    c.require(
        k.start_s < f.simulation.duration_s,
        "contact.start_s",
        || fmt_value(k.start_s),
        "earlier than simulation.duration_s (the contact window starts inside the run)",
    );
}

/// The simulation settings, and the work they ask for.
pub(super) fn check_simulation(c: &mut Checker, f: &RobotFile) {
    let sim = &f.simulation;
    c.positive("simulation.duration_s", sim.duration_s);
    c.at_most(
        "simulation.duration_s",
        sim.duration_s,
        MAX_DURATION_S,
        " s",
    );
    c.between(
        "simulation.initial_coil_angle_deg",
        sim.initial_coil_angle_deg,
        -30.0,
        30.0,
    );
    c.between("simulation.rtol", sim.rtol, 1e-14, 1e-2);
    c.positive("simulation.output_rate_hz", sim.output_rate_hz);
    c.at_most(
        "simulation.output_rate_hz",
        sim.output_rate_hz,
        1.0e6,
        " Hz",
    );
    c.at_least("simulation.steady_cycles", sim.steady_cycles, 1);
    c.at_most_count("simulation.steady_cycles", sim.steady_cycles, 1_000_000);
    if let crate::params::file::RigidStep::Value(us) = sim.rigid_step_us {
        c.positive("simulation.rigid_step_us", us);
    }
    // The work: bounded before any table is built or sample allocated.
    let samples = sim.duration_s * sim.output_rate_hz;
    c.require(
        not_above(samples, MAX_TRACE_SAMPLES),
        "simulation.output_rate_hz",
        || fmt_value(sim.output_rate_hz),
        &format!(
            "at most {} samples in all, simulation.duration_s × simulation.output_rate_hz \
             (here {} s × {} Hz = {} samples, {:.1} GB); above it, lower either",
            fmt_value(MAX_TRACE_SAMPLES),
            fmt_value(sim.duration_s),
            fmt_value(sim.output_rate_hz),
            fmt_value(samples),
            samples * 200.0 / 1e9
        ),
    );
    // A trace of one sample spans no time: every metric would be read off t = 0 alone (and
    // the warnings would call a 2 s run 0 ms long). Two samples, at the start and the end, are
    // the least that spans the run.
    c.require(
        samples >= 1.0,
        "simulation.output_rate_hz",
        || fmt_value(sim.output_rate_hz),
        &format!(
            "at least two samples in the run, one at its start and one at its end: \
             simulation.duration_s × simulation.output_rate_hz (here {} s × {} Hz = {}) must be \
             at least 1; raise either",
            fmt_value(sim.duration_s),
            fmt_value(sim.output_rate_hz),
            fmt_sig(samples)
        ),
    );
    let half_periods = 2.0 * f.drive.frequency_hz.max(f.drive.chirp_end_hz) * sim.duration_s;
    c.require(
        not_above(half_periods, MAX_DRIVE_HALF_PERIODS),
        "drive.frequency_hz",
        || fmt_value(f.drive.frequency_hz),
        &format!(
            "at most {} square-wave half-periods in a run, 2 × drive.frequency_hz × \
             simulation.duration_s (the larger of it and drive.chirp_end_hz; here {}); above \
             it, lower either",
            fmt_value(MAX_DRIVE_HALF_PERIODS),
            fmt_value(half_periods)
        ),
    );
}

/// The ratchet's counts and dimensions, and that ring, teeth, shaft and beams fit together.
pub(super) fn check_ratchet(c: &mut Checker, f: &RobotFile) {
    let r = &f.ratchet;
    c.at_least("ratchet.beams", r.beams, 1);
    c.at_most_count("ratchet.beams", r.beams, 100);
    c.at_least("ratchet.ring_teeth", r.ring_teeth, 3);
    c.at_most_count("ratchet.ring_teeth", r.ring_teeth, 500);
    for (key, v) in [
        ("ratchet.shaft_diameter_mm", r.shaft_diameter_mm),
        ("ratchet.shaft_height_mm", r.shaft_height_mm),
        ("ratchet.beam_thickness_mm", r.beam_thickness_mm),
        ("ratchet.beam_height_mm", r.beam_height_mm),
        (
            "ratchet.ring_tooth_tip_diameter_mm",
            r.ring_tooth_tip_diameter_mm,
        ),
        (
            "ratchet.ring_tooth_root_diameter_mm",
            r.ring_tooth_root_diameter_mm,
        ),
        ("ratchet.ring_outer_diameter_mm", r.ring_outer_diameter_mm),
        ("ratchet.ring_height_mm", r.ring_height_mm),
    ] {
        c.positive(key, v);
        c.at_most(key, v, 100.0, " mm");
    }
    c.positive("ratchet.shaft_mass_mg", r.shaft_mass_mg);
    c.positive("ratchet.ring_mass_mg", r.ring_mass_mg);
    c.between(
        "ratchet.ring_steep_fraction",
        r.ring_steep_fraction,
        0.0,
        1.0,
    );
    c.between("ratchet.beam_lean_deg", r.beam_lean_deg, -85.0, 85.0);
    c.require(
        r.beam_lean_deg.abs() >= 1.0,
        "ratchet.beam_lean_deg",
        || fmt_value(r.beam_lean_deg),
        "at least 1° from radial either way (a radial beam has no free direction)",
    );
    c.above(
        "ratchet.ring_tooth_tip_diameter_mm",
        r.ring_tooth_tip_diameter_mm,
        r.shaft_diameter_mm,
        "larger than ratchet.shaft_diameter_mm (the hills clear the shaft)",
    );
    c.above(
        "ratchet.ring_tooth_root_diameter_mm",
        r.ring_tooth_root_diameter_mm,
        r.ring_tooth_tip_diameter_mm,
        "larger than ratchet.ring_tooth_tip_diameter_mm",
    );
    c.above(
        "ratchet.ring_outer_diameter_mm",
        r.ring_outer_diameter_mm,
        r.ring_tooth_root_diameter_mm,
        "larger than ratchet.ring_tooth_root_diameter_mm",
    );
    c.above(
        "ratchet.shaft_height_mm",
        r.shaft_height_mm,
        r.beam_height_mm,
        "larger than ratchet.beam_height_mm (the beams are glued into the shaft)",
    );
}

/// Range checks of the `[geometry]` section, and that its parts fit together.
pub(super) fn check_geometry(c: &mut Checker, f: &RobotFile) {
    let g = &f.geometry;
    let lengths = [
        ("geometry.cf_rod_diameter_mm", g.cf_rod_diameter_mm),
        ("geometry.kapton_tube_length_mm", g.kapton_tube_length_mm),
        (
            "geometry.kapton_tube_inner_diameter_mm",
            g.kapton_tube_inner_diameter_mm,
        ),
        (
            "geometry.kapton_tube_outer_diameter_mm",
            g.kapton_tube_outer_diameter_mm,
        ),
        ("geometry.base_side_mm", g.base_side_mm),
        ("geometry.base_height_mm", g.base_height_mm),
        ("geometry.base_wall_thickness_mm", g.base_wall_thickness_mm),
        (
            "geometry.titanium_beam_radius_mm",
            g.titanium_beam_radius_mm,
        ),
        ("geometry.steel_beam_radius_mm", g.steel_beam_radius_mm),
        (
            "geometry.spring_plate_thickness_mm",
            g.spring_plate_thickness_mm,
        ),
        ("geometry.arm_width_mm", g.arm_width_mm),
        ("geometry.arm_thickness_mm", g.arm_thickness_mm),
        (
            "geometry.magnet_holder_diameter_mm",
            g.magnet_holder_diameter_mm,
        ),
        ("geometry.wing_hub_diameter_mm", g.wing_hub_diameter_mm),
        ("geometry.wing_hub_height_mm", g.wing_hub_height_mm),
        ("geometry.wing_root_radius_mm", g.wing_root_radius_mm),
        ("geometry.stop_post_diameter_mm", g.stop_post_diameter_mm),
    ];
    for (key, v) in lengths {
        c.positive(key, v);
        // A drawing scale sanity bound: the whole robot is ~40 mm across.
        c.at_most(key, v, 100.0, " mm");
    }
    c.between(
        "geometry.magnet_post_angle_deg",
        g.magnet_post_angle_deg,
        -180.0,
        180.0,
    );
    c.require(
        !(g.wing_root_radius_mm.is_finite()
            && g.wing_root_radius_mm >= 0.9 * f.aero.wing_length_mm),
        "geometry.wing_root_radius_mm",
        || fmt_value(g.wing_root_radius_mm),
        "less than 0.9 × aero.wing_length_mm",
    );
    c.above(
        "geometry.kapton_tube_inner_diameter_mm",
        g.kapton_tube_inner_diameter_mm,
        g.cf_rod_diameter_mm,
        "larger than geometry.cf_rod_diameter_mm (the rod turns in the tube)",
    );
    c.above(
        "geometry.kapton_tube_outer_diameter_mm",
        g.kapton_tube_outer_diameter_mm,
        g.kapton_tube_inner_diameter_mm,
        "larger than geometry.kapton_tube_inner_diameter_mm",
    );
    c.above(
        "geometry.titanium_beam_radius_mm",
        g.titanium_beam_radius_mm,
        f.titanium_spring.beam_width_mm / 2.0 + g.kapton_tube_outer_diameter_mm / 2.0,
        "larger than half titanium_spring.beam_width_mm plus the Kapton tube radius",
    );
    c.above(
        "geometry.steel_beam_radius_mm",
        g.steel_beam_radius_mm,
        f.steel_spring.beam_width_mm / 2.0 + g.kapton_tube_outer_diameter_mm / 2.0,
        "larger than half steel_spring.beam_width_mm plus the Kapton tube radius",
    );
    // The key is the arm's radius; the bound comes from two other keys, so the message shows
    // the arm's own value and names both.
    let arm = f.coil.arm_radius_mm;
    let clear = f.coil.outer_diameter_mm / 2.0 + f.ratchet.ring_outer_diameter_mm / 2.0;
    c.require(
        !(arm.is_finite() && clear.is_finite() && arm <= clear),
        "coil.arm_radius_mm",
        || fmt_value(arm),
        &format!(
            "large enough that the coil's winding clears the ratchet ring: more than \
             coil.outer_diameter_mm / 2 + ratchet.ring_outer_diameter_mm / 2, here {} + {} = {}",
            fmt_value(f.coil.outer_diameter_mm / 2.0),
            fmt_value(f.ratchet.ring_outer_diameter_mm / 2.0),
            fmt_value(clear)
        ),
    );
}

/// The most rows of a `drive.table` waveform (chosen: 1 000 000, 16 MB; a 2 s waveform
/// sampled at 100 kHz is 200 000).
pub const MAX_DRIVE_TABLE_ROWS: usize = 1_000_000;

/// The waveform keys of `[drive]`.
pub(super) fn drive(c: &mut Checker, d: &crate::params::file::DriveParams) {
    use crate::params::file::WaveformKind;
    c.between("drive.duty", d.duty, 0.0, 1.0);
    c.non_negative("drive.chirp_end_hz", d.chirp_end_hz);
    c.non_negative("drive.chirp_s", d.chirp_s);
    c.require(
        d.chirp_end_hz == 0.0 || (d.chirp_s.is_finite() && d.chirp_s > 0.0),
        "drive.chirp_s",
        || fmt_value(d.chirp_s),
        "a duration > 0 when drive.chirp_end_hz sets a chirp",
    );
    c.at_most("drive.chirp_s", d.chirp_s, MAX_DURATION_S, " s");
    c.non_negative("drive.ramp_s", d.ramp_s);
    c.at_most("drive.ramp_s", d.ramp_s, MAX_DURATION_S, " s");
    let is_table = d.waveform == WaveformKind::Table;
    c.require(
        !is_table || !d.table.is_empty(),
        "drive.table",
        || "[]".into(),
        "at least one (time s, volts) row when drive.waveform = \"table\" (or a drive.table_csv)",
    );
    c.require(
        d.table.len() <= MAX_DRIVE_TABLE_ROWS,
        "drive.table",
        || format!("{} rows", d.table.len()),
        &format!("at most {MAX_DRIVE_TABLE_ROWS} rows"),
    );
    let bad = d.table.iter().position(|[t, v]| {
        !(t.is_finite() && v.is_finite() && *t >= 0.0 && v.abs() <= MAX_VOLTAGE_V)
    });
    c.require(
        bad.is_none(),
        "drive.table",
        || {
            let i = bad.unwrap_or(0);
            format!("row {} = [{}, {}]", i + 1, d.table[i][0], d.table[i][1])
        },
        "rows of a finite time ≥ 0 s and finite volts within ±1000 V",
    );
    let unsorted = d.table.windows(2).position(|w| w[1][0] <= w[0][0]);
    c.require(
        unsorted.is_none(),
        "drive.table",
        || {
            let i = unsorted.unwrap_or(0);
            format!(
                "row {} at {} s after row {} at {} s",
                i + 2,
                d.table[i + 1][0],
                i + 1,
                d.table[i][0]
            )
        },
        "times strictly increasing row by row",
    );
}

/// `[control]`: finite gains, a period and a voltage range the loop can use.
pub(super) fn control(c: &mut Checker, k: &crate::params::file::ControlParams) {
    c.non_negative("control.target_f_wing_rev_s", k.target_f_wing_rev_s);
    c.at_most(
        "control.target_f_wing_rev_s",
        k.target_f_wing_rev_s,
        1000.0,
        " rev/s",
    );
    c.non_negative("control.kp_v_per_rev_s", k.kp_v_per_rev_s);
    c.non_negative("control.ki_v_per_rev", k.ki_v_per_rev);
    c.at_most(
        "control.kp_v_per_rev_s",
        k.kp_v_per_rev_s,
        1000.0,
        " V/(rev/s)",
    );
    c.at_most("control.ki_v_per_rev", k.ki_v_per_rev, 1.0e6, " V/rev");
    c.positive("control.period_cycles", k.period_cycles);
    c.at_most(
        "control.period_cycles",
        k.period_cycles,
        10_000.0,
        " cycles",
    );
    voltage_range(c, "control", k.voltage_min_v, k.voltage_max_v);
}

/// A loop's `SECTION.voltage_min_v` and `SECTION.voltage_max_v`: finite, within ±1000 V, the
/// highest above the lowest.
pub(super) fn voltage_range(c: &mut Checker, section: &str, lo: f64, hi: f64) {
    c.require(
        lo.is_finite() && lo.abs() <= MAX_VOLTAGE_V,
        &format!("{section}.voltage_min_v"),
        || fmt_value(lo),
        "a finite voltage within ±1000 V",
    );
    c.require(
        hi.is_finite() && hi <= MAX_VOLTAGE_V && hi > lo,
        &format!("{section}.voltage_max_v"),
        || fmt_value(hi),
        &format!(
            "a finite voltage ≤ 1000 V above {section}.voltage_min_v, here {}",
            fmt_value(lo)
        ),
    );
}
