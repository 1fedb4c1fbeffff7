//! A run's files (trace.csv, events.csv for the contact ratchet, metrics.json) and its metrics
//! as the aligned table `simulate`, `calibrate` and the demo's index print.

use crate::output::{FileSet, OutputError};
use crate::trace::{Metrics, Trace};

/// Formats the metrics as an aligned text table, warnings first.
#[must_use]
pub fn metrics_table(m: &Metrics) -> String {
    let mut rows: Vec<(&str, String)> = m.warnings.iter().map(|w| ("WARNING", w.clone())).collect();
    let steady = &m.steady_state;
    rows.extend([
        ("steady window", format!("{:.3}–{:.3} s ({} coil cycles; {}: block means drift {:+.3} %, spread {:.3} %)", m.window_start_s, m.window_end_s, m.window_cycles, if steady.steady { "steady" } else { "NOT steady" }, steady.drift_pct, steady.spread_pct)),
        ("coil frequency", format!("{:.3} Hz (drive/2 = {:.3} Hz, phase {:.1}° ± {:.2}°, {})", m.coil_frequency_hz, m.drive_coil_frequency_hz, m.coil_phase_deg, m.coil_phase_spread_deg, if m.phase_locked { "locked" } else { "NOT locked" })),
        ("f_wing", format!("{:.3} rev/s (min {:.3}, max {:.3}, ripple ±{:.2} %)", m.f_wing_rev_s, m.f_wing_min_rev_s, m.f_wing_max_rev_s, m.ripple_pct)),
        ("engaged", format!("{:.3} of a cycle ({:.3} ms per cycle, {:.2} engagements per cycle)", m.engaged_fraction, m.engaged_ms_per_cycle, m.engagements_per_cycle)),
        ("θ_coil", format!("max {:.2}°, min {:.2}°, |θ_coil| max {:.2}° (|min| − max = {:.2}°)", m.theta_coil_max_deg, m.theta_coil_min_deg, m.theta_coil_abs_max_deg, m.theta_coil_asymmetry_deg)),
        ("θ_con max", format!("{:.2}°", m.theta_con_max_deg)),
        ("coil stop", if m.stop_hits_per_s > 0.0 { format!("{:.0} hits/s, {:.3} mW absorbed", m.stop_hits_per_s, m.p_stop_mw) } else { "never reached".into() }),
        ("powers", format!("P_mech {:.3} mW, P_heat {:.3} mW, P_net {:.3} mW, P_aero {:.3} mW, P_loss {:.3} mW", m.p_mech_mw, m.p_heat_mw, m.p_net_mw, m.p_aero_mw, m.p_loss_mw)),
        ("lift", format!("{:.4} mN = {:.1} mg, {:.3} g/W", m.lift_mn, m.lift_mg, m.lift_to_power_g_per_w)),
        ("spin-up t95", m.t95_s.map_or("never (the wings do not spin up)".into(), |t| format!("{t:.3} s"))),
        ("energy ledger", format!("in {:.2} µJ = heat {:.2} + aero {:.2} + losses {:.2} + ratchet {:.3} + stop {:.3} + Δkin {:.3} + Δspring {:.3}; residual {:.2e} ({:.1e} of in)", m.ledger.e_in_uj, m.ledger.e_heat_uj, m.ledger.e_aero_uj, m.ledger.e_loss_uj, m.ledger.e_ratchet_uj, m.ledger.e_stop_uj, m.ledger.d_kinetic_uj, m.ledger.d_spring_uj, m.ledger.residual_uj, m.ledger.residual_relative)),
    ]);
    if let Some(f) = &m.flight {
        rows.extend([
            ("liftoff", match f.liftoff_s {
                Some(t) => format!("at {t:.3} s (lift over weight at most {:.3}, margin {:+.1} mg)", f.max_lift_to_weight, f.max_margin_mg),
                None => format!("never (lift over weight at most {:.3}, margin {:+.1} mg)", f.max_lift_to_weight, f.max_margin_mg),
            }),
            ("height", format!("max {:.3} mm, at the end {:.3} mm, fastest climb {:.3} m/s", f.max_height_mm, f.final_height_mm, f.max_climb_m_per_s)),
            ("body yaw", format!("{:+.3} rev/s at the end (largest |rate| {:.3} rev/s); wings in the air {:.3} rev/s", f.final_yaw_rate_rev_s, f.max_abs_yaw_rate_rev_s, f.final_wing_air_rev_s)),
        ]);
    }
    let w = rows
        .iter()
        .map(|(k, _)| k.chars().count())
        .max()
        .unwrap_or(0);
    let table: String = rows
        .iter()
        .map(|(k, v)| format!("  {k:<w$}  {v}\n"))
        .collect();
    crate::units::tidy_negative_zeros(&table)
}

/// Writes `prefix`trace.csv and `prefix`metrics.json into a set of files.
pub fn write_run(
    set: &mut FileSet,
    prefix: &str,
    trace: &Trace,
    m: &Metrics,
) -> Result<(), OutputError> {
    set.write(&format!("{prefix}trace.csv"), |w| trace.write_csv(w))?;
    if let Some(c) = &trace.contact {
        let comment = trace.provenance.comment_lines();
        set.write(&format!("{prefix}events.csv"), |w| {
            c.events.write_csv(&comment, w)
        })?;
    }
    if let Some(f) = &trace.flight {
        let comment = trace.provenance.comment_lines();
        set.write(&format!("{prefix}flight.csv"), |w| {
            crate::trace::write_flight_csv(&comment, f, w)
        })?;
    }
    set.write_json(&format!("{prefix}metrics.json"), m)?;
    Ok(())
}
