//! `spinwing simulate`: one model, one robot → trace.csv + metrics.json + a printed table.

use super::args::{simulate, RunArgs};
use spinwing::output::{check_dir, FileSet};
use spinwing::trace::{Metrics, Trace};
use std::path::PathBuf;

/// Arguments of `simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// Output folder.
    #[arg(long, default_value = "renders/simulate")]
    pub out: PathBuf,
    /// Print the contact ratchet's events (catches, slips, tunnelling, …: events.csv, written
    /// beside trace.csv for every contact run) counted, with the first slips; refused for a run
    /// without beams (another model or ratchet kind).
    #[arg(long)]
    pub events: bool,
    #[command(flatten)]
    pub record: super::args::RecordArgs,
}

/// Refuses `--events` for a run that has no beams to have events.
pub fn check_events_flag(
    robot: &spinwing::robot::Robot,
    model: spinwing::trace::ModelKind,
) -> anyhow::Result<()> {
    let contact = model == spinwing::trace::ModelKind::Rigid
        && robot.file.ratchet.kind == spinwing::params::RatchetKind::Contact;
    if !contact {
        anyhow::bail!(super::BadInput(format!(
            "--events: the {model} model with ratchet.kind = {} has no beams on teeth, so no \
             ratchet events; they come from the contact ratchet (--model rigid --set \
             ratchet.kind=contact, or --robot mechanism --model rigid)",
            robot.file.ratchet.kind.name()
        )));
    }
    Ok(())
}

/// The events' counts and the first few slips, as `--events` prints them.
#[must_use]
pub fn events_table(trace: &Trace, m: &Metrics) -> String {
    let Some(c) = &trace.contact else {
        return String::new();
    };
    let e = &m.contact.events;
    let n = |x: Option<u64>| x.unwrap_or(0);
    let mut s = format!(
        "events: {} catch, {} release, {} slip, {} tunnel, {} backswing, {} overlap (in the \
         window per coil cycle: {:.2} catches, {:.3} slips, {:.3} backswings)\n",
        n(e.catch),
        n(e.release),
        n(e.slip),
        n(e.tunnel),
        n(e.backswing),
        n(e.overlap),
        e.catches_per_cycle.unwrap_or(0.0),
        e.slips_per_cycle.unwrap_or(0.0),
        e.backswings_per_cycle.unwrap_or(0.0),
    );
    // The first few instants with a slip or tunnelling, the beams of each together.
    let crossings: Vec<_> = c
        .events
        .events
        .iter()
        .filter(|x| x.kind.is_crossing())
        .collect();
    let mut shown = 0;
    let mut i = 0;
    while i < crossings.len() && shown < 5 {
        let x = crossings[i];
        let mut j = i;
        while j < crossings.len() && crossings[j].t_ms == x.t_ms && crossings[j].kind == x.kind {
            j += 1;
        }
        let beams: Vec<String> = crossings[i..j]
            .iter()
            .filter_map(|e| e.beam.map(|b| b.to_string()))
            .collect();
        let deepest = crossings[i..j]
            .iter()
            .map(|e| e.overlap_mm)
            .fold(0.0, f64::max);
        s += &format!(
            "  {} at {:.4} ms, beam{} {}, φ = {:.2}°, deepest overlap {:.4} mm\n",
            x.kind,
            x.t_ms,
            if beams.len() == 1 { "" } else { "s" },
            beams.join(", "),
            x.phi_deg,
            deepest
        );
        shown += 1;
        i = j;
    }
    s
}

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
    let w = rows
        .iter()
        .map(|(k, _)| k.chars().count())
        .max()
        .unwrap_or(0);
    let table: String = rows
        .iter()
        .map(|(k, v)| format!("  {k:<w$}  {v}\n"))
        .collect();
    spinwing::units::tidy_negative_zeros(&table)
}

/// Writes `prefix`trace.csv and `prefix`metrics.json into a set of files.
pub fn write_run(
    set: &mut FileSet,
    prefix: &str,
    trace: &Trace,
    m: &Metrics,
) -> anyhow::Result<()> {
    set.write(&format!("{prefix}trace.csv"), |w| trace.write_csv(w))?;
    if let Some(c) = &trace.contact {
        let comment = trace.provenance.comment_lines();
        set.write(&format!("{prefix}events.csv"), |w| {
            c.events.write_csv(&comment, w)
        })?;
    }
    set.write_json(&format!("{prefix}metrics.json"), m)?;
    Ok(())
}

/// Runs `simulate`.
pub fn run(a: &SimulateArgs) -> anyhow::Result<()> {
    let robot = a.run.load(&[])?;
    let model = a.run.model();
    // Check the model's settings and the output folder before the work, so bad input fails fast.
    robot.check(model)?;
    if a.events {
        check_events_flag(&robot, model)?;
    }
    a.record.check(&robot)?;
    check_dir(&a.out)?;
    let trace = simulate(&robot, model)?;
    let m = robot.metrics(&trace)?;
    if let Some(t) = a.record.target() {
        spinwing::record::decimation(trace.samples.len(), t.every)?;
    }
    let mut set = FileSet::begin(&a.out)?;
    write_run(&mut set, "", &trace, &m)?;
    set.commit()?;
    println!("{}:", m.provenance.summary());
    print!("{}", metrics_table(&m));
    if a.events {
        print!("{}", events_table(&trace, &m));
    }
    a.record.write(&robot, &trace, &m.warnings)?;
    if trace.contact.is_some() {
        println!(
            "wrote {}, {} and {}",
            a.out.join("trace.csv").display(),
            a.out.join("events.csv").display(),
            a.out.join("metrics.json").display()
        );
    } else {
        println!(
            "wrote {} and {}",
            a.out.join("trace.csv").display(),
            a.out.join("metrics.json").display()
        );
    }
    Ok(())
}
