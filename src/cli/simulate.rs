//! `spinwing simulate`: one model, one robot → trace.csv + metrics.json + a printed table.

use super::args::{simulate, RunArgs};
use spinwing::commands::{metrics_table, write_run};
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
    if trace.contact.is_some() || trace.flight.is_some() {
        let second = if trace.contact.is_some() {
            "events.csv"
        } else {
            "flight.csv"
        };
        println!(
            "wrote {}, {} and {}",
            a.out.join("trace.csv").display(),
            a.out.join(second).display(),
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
