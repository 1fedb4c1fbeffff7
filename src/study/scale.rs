//! Geometric scaling of the whole robot by a mass factor, to test the paper's §IV claim that at
//! 260 mg (twice the mass) the lift-to-power ratio rises by (2²)^(1/3) to 3.6 g/W.
//!
//! With the length factor s = (mass factor)^(1/3), every quantity scales as a power of s:
//!
//! | quantity | law | why |
//! |---|---|---|
//! | lengths (wings, coil, magnet, springs, arm radius, shaft, y_max) | s | geometric similarity |
//! | masses | s³ | same materials |
//! | inertias (I_wing; I_coil follows from masses and radius) | s⁵ | m·L² |
//! | spring stiffnesses k_coil, k_con | s³ | flexure beams: k ∝ E·w·t³/l |
//! | drive and resonance frequencies | 1/s | √(k/I) ∝ √(s³/s⁵): keeps the coil at resonance |
//! | coil resistance (same turns, wire diameter ∝ s) | 1/s | R ∝ length / area ∝ s / s² |
//! | drive voltage | s^e (`voltage_exponent`, default 0) | the paper's low-voltage drive kept |
//! | loss torque τ_losses | s³ | the same fraction of the spring torques |
//! | loss reference speed | 1/s | wings turn at the scaled frequency ratio |
//! | B(y) | recomputed from the scaled geometry, same fitted factor | same magnet grade |
//! | air density, C_L, C_D, p̂, α, A_r, remanence | 1 | same air, same shapes |
//! | part dimensions (`[geometry]`, the ratchet's ring, shaft and beams) | s | geometric similarity |

use crate::params::{BScale, RobotFile};
use crate::robot::{Robot, RobotError};

/// Returns the robot scaled to `mass_factor` times the mass, with the drive voltage scaled by
/// s^`voltage_exponent` (s = mass_factor^(1/3)).
pub fn scale_robot(
    base: &Robot,
    mass_factor: f64,
    voltage_exponent: f64,
) -> Result<Robot, RobotError> {
    if !(mass_factor.is_finite() && mass_factor > 0.0) {
        return Err(crate::params::ParamError::OutOfRange {
            key: "--mass-factor".into(),
            value: crate::params::fmt_value(mass_factor),
            expected: "a finite number > 0".into(),
        }
        .into());
    }
    if !voltage_exponent.is_finite() {
        return Err(crate::params::ParamError::OutOfRange {
            key: "--voltage-exponent".into(),
            value: crate::params::fmt_value(voltage_exponent),
            expected: "a finite number".into(),
        }
        .into());
    }
    let s = mass_factor.cbrt();
    let mut f = base.file.clone();
    f.name = format!(
        "{} × {mass_factor} mass (geometric scaling, s = {s:.4})",
        f.name
    );
    scale_actuator(
        &mut f,
        s,
        voltage_exponent,
        base.laws.actuator.coupling.scale(),
    );
    scale_mechanism(&mut f, s);
    scale_drawing(&mut f.geometry, s);
    let mut scaled = Robot::from_file(&format!("{} scaled ×{mass_factor}", base.origin), f)?;
    scaled.overrides = base.overrides.clone();
    Ok(scaled)
}

/// The wings' length, the coil, the magnet, the drive and the field fit scaled by `s` (lengths
/// s, masses s³, resistance and frequencies 1/s, voltage s^`voltage_exponent`), keeping the base
/// robot's fitted field factor `b_scale` (a property of the field model, not of size).
fn scale_actuator(f: &mut RobotFile, s: f64, voltage_exponent: f64, b_scale: f64) {
    let s3 = s.powi(3);
    f.aero.wing_length_mm *= s;
    let c = &mut f.coil;
    c.wire_diameter_mm *= s;
    c.inner_diameter_mm *= s;
    c.outer_diameter_mm *= s;
    c.height_mm *= s;
    c.paper_average_radius_mm *= s;
    c.arm_radius_mm *= s;
    c.resistance_ohm /= s;
    c.mass_mg *= s3;
    c.dead_coil_mass_mg *= s3;
    let m = &mut f.magnet;
    m.diameter_mm *= s;
    m.height_mm *= s;
    m.mass_mg *= s3;
    f.drive.frequency_hz /= s;
    f.drive.voltage_v *= s.powf(voltage_exponent);
    f.field_fit.b_scale = BScale::Value(b_scale);
    f.field_fit.y_max_mm *= s;
    f.field_fit.coil_frequency_hz /= s;
    f.field_fit.table_half_range_mm *= s;
}

/// The springs (stiffness s³), the flywheel (inertia s⁵), the ratchet, the losses and the
/// structure scaled by `s`.
fn scale_mechanism(f: &mut RobotFile, s: f64) {
    let (s3, s5) = (s.powi(3), s.powi(5));
    let t = &mut f.titanium_spring;
    t.stiffness *= s3;
    t.beam_length_mm *= s;
    t.beam_width_mm *= s;
    t.beam_thickness_mm *= s;
    t.mass_mg *= s3;
    let w = &mut f.flywheel;
    w.inertia_mg_mm2 *= s5;
    w.wing_mass_mg *= s3;
    w.sheet_thickness_mm *= s;
    w.assembly_mass_mg *= s3;
    let r = &mut f.ratchet;
    for len in [
        &mut r.shaft_diameter_mm,
        &mut r.shaft_height_mm,
        &mut r.beam_thickness_mm,
        &mut r.beam_height_mm,
        &mut r.ring_tooth_tip_diameter_mm,
        &mut r.ring_tooth_root_diameter_mm,
        &mut r.ring_outer_diameter_mm,
        &mut r.ring_height_mm,
    ] {
        *len *= s;
    }
    r.shaft_mass_mg *= s3;
    r.ring_mass_mg *= s3;
    let st = &mut f.steel_spring;
    st.stiffness *= s3;
    st.designed_stiffness *= s3;
    st.beam_length_mm *= s;
    st.beam_width_mm *= s;
    st.beam_thickness_mm *= s;
    st.mass_mg *= s3;
    // τ = P/ω_ref scales as s³ while ω_ref scales as 1/s, so P scales as s².
    f.losses.power_mw *= s * s;
    f.losses.reference_speed_rev_s /= s;
    f.structure.support_base_mass_mg *= s3;
    f.structure.total_mass_mg *= s3;
    if f.rigid.shaft_inertia_mg_mm2 > 0.0 {
        f.rigid.shaft_inertia_mg_mm2 *= s5;
    }
}

/// The drawing's dimensions: every length ×`s` (counts, fractions and angles stay).
fn scale_drawing(g: &mut crate::params::GeometryParams, s: f64) {
    for len in [
        &mut g.cf_rod_diameter_mm,
        &mut g.kapton_tube_length_mm,
        &mut g.kapton_tube_inner_diameter_mm,
        &mut g.kapton_tube_outer_diameter_mm,
        &mut g.base_side_mm,
        &mut g.base_height_mm,
        &mut g.base_wall_thickness_mm,
        &mut g.titanium_beam_radius_mm,
        &mut g.steel_beam_radius_mm,
        &mut g.spring_plate_thickness_mm,
        &mut g.arm_width_mm,
        &mut g.arm_thickness_mm,
        &mut g.magnet_holder_diameter_mm,
        &mut g.wing_hub_diameter_mm,
        &mut g.wing_hub_height_mm,
        &mut g.wing_root_radius_mm,
        &mut g.stop_post_diameter_mm,
    ] {
        *len *= s;
    }
}

/// Both robots run with the reduced model and set side by side, as `spinwing scale` reports
/// them (scale.md): the original's and the scaled robot's metrics and the markdown comparing
/// them with the paper's §IV claim.
pub fn compare(
    base: &Robot,
    scaled: &Robot,
    mass_factor: f64,
    voltage_exponent: f64,
) -> Result<(crate::trace::Metrics, crate::trace::Metrics, String), crate::robot::SimError> {
    let reduced = crate::trace::ModelKind::Reduced;
    let mb = base.metrics(&base.simulate(reduced, &mut |_| {})?)?;
    let ms = scaled.metrics(&scaled.simulate(reduced, &mut |_| {})?)?;
    let claim = mb.lift_to_power_g_per_w * (mass_factor * mass_factor).cbrt();
    let mut md = format!(
        "# Scaling the robot ×{} in mass (s = {:.4})\n\nScaling laws: see `src/study/scale.rs` (lengths s, masses s³, inertias s⁵, \
         stiffness s³, frequencies 1/s, resistance 1/s, voltage s^{}).\n\n| | original | scaled |\n|---|---|---|\n",
        mass_factor,
        mass_factor.cbrt(),
        voltage_exponent
    );
    type Get = fn(&crate::trace::Metrics, &crate::robot::Robot) -> f64;
    let rows: [(&str, Get); 8] = [
        ("total mass (mg)", |_, r| r.file.structure.total_mass_mg),
        ("drive frequency (Hz)", |_, r| r.file.drive.frequency_hz),
        ("f_wing (rev/s)", |m, _| m.f_wing_rev_s),
        ("lift (mN)", |m, _| m.lift_mn),
        ("P_net (mW)", |m, _| m.p_net_mw),
        ("P_mech (mW)", |m, _| m.p_mech_mw),
        ("θ_coil max (°)", |m, _| m.theta_coil_max_deg),
        ("lift-to-power (g/W)", |m, _| m.lift_to_power_g_per_w),
    ];
    for (name, f) in rows {
        md.push_str(&format!(
            "| {name} | {:.4} | {:.4} |\n",
            f(&mb, base),
            f(&ms, scaled)
        ));
    }
    md.push_str(&format!(
        "\nThe paper's claim (§IV): lift-to-power × (m²)^(1/3) = {:.3} g/W from the original's {:.3} g/W (the paper: 2.3 → 3.6). \
         The model gives {:.3} g/W.\n",
        claim, mb.lift_to_power_g_per_w, ms.lift_to_power_g_per_w
    ));
    Ok((mb, ms, md))
}
