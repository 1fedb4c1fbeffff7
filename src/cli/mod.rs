//! The `spinwing` command line: raw arguments (clap) → a checked [`spinwing::robot::Robot`] and
//! plain library values → one function per command. The only place that knows clap or anyhow.
//!
//! Exit codes: 0 success, 2 bad input (robot file, flags, parameters, output folder, no GPU
//! adapter), 1 anything else.

mod args;
mod compare;
mod control;
mod demo;
mod export;
mod flight;
mod hover;
mod keys;
mod lockin;
mod plot;
mod render;
mod resonance;
mod simulate;
mod study;
mod video;

use clap::{Parser, Subcommand};
use spinwing::InputError;
use std::process::ExitCode;

pub use self::args::BadInput;

/// Headless simulator of the Bhushan & Tomlin insect-scale spinning-wing robot.
#[derive(Debug, Parser)]
#[command(name = "spinwing", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate one robot with one model: writes DIR/trace.csv and DIR/metrics.json.
    Simulate(simulate::SimulateArgs),
    /// Run both models on one robot: writes DIR/compare.csv, DIR/compare.md, both traces and an
    /// overlay plot DIR/compare.png.
    Compare(compare::CompareArgs),
    /// Hold f_wing at control.target_f_wing_rev_s with a PI loop on the drive voltage (the
    /// step-by-step API): writes DIR/control.csv, DIR/control.png/.svg, the trace and metrics.
    Control(control::ControlArgs),
    /// Hold the free robot at hover.target_height_mm by its drive voltage (height → wing speed
    /// → voltage, gravity fed forward; rigid model): writes DIR/hover.csv, DIR/hover.png/.svg,
    /// the trace, flight.csv and metrics.
    Hover(hover::HoverArgs),
    /// Plot the paper's Fig. 5 (dynamics) and Fig. 3 (back-emf, current) as PNG and SVG.
    Plot(plot::PlotArgs),
    /// Print every number in the paper's text beside what spinwing computes.
    Paper(plot::PaperArgs),
    /// Sweep robot-file parameters over a grid in parallel: CSV + plots.
    Sweep(study::SweepArgs),
    /// Join the CSVs of `sweep --shard i/n` runs into one.
    SweepMerge(study::MergeArgs),
    /// Fit parameters to measured metrics by least squares; writes a new robot file.
    Calibrate(study::CalibrateArgs),
    /// Study the contact ratchet (§II-E): the reference's 2 mm / 6-beam design against the
    /// paper's, tooth count and beam phasing, and what the ratchet costs; writes DIR/ratchet.md,
    /// DIR/ratchet.csv and a figure.
    Ratchet(study::RatchetArgs),
    /// Why the contact ratchet behaves as it does: drive voltage × tooth count for the ideal
    /// clutch, the toothed joint limit and the contact ratchet, beside the catch-lock speeds
    /// n·p·f_coil; writes DIR/lockin.md, DIR/lockin.csv and a figure (`--robot mechanism`).
    Lockin(lockin::LockinArgs),
    /// §V's untethered robot: the robot let go, its lift margin and liftoff against the drive
    /// voltage, and §V's lighter wing with the payload it frees; writes DIR/flight.md,
    /// DIR/flight.csv and a figure.
    Flight(flight::FlightArgs),
    /// Find the loaded coil resonance and the drive of peak f_wing by stepping the drive
    /// frequency, as §III did: writes DIR/resonance.csv and DIR/resonance.png/.svg.
    Resonance(resonance::ResonanceArgs),
    /// Scale the robot geometrically by a mass factor and compare with the paper's §IV claim.
    Scale(study::ScaleArgs),
    /// The paper's robot end to end: simulations, plots, tables (and renders) into one folder.
    Demo(demo::DemoArgs),
    /// Render one still of the robot at time T from a camera preset into a PNG.
    Render(render::RenderArgs),
    /// Render the paper's figures: hero, exploded, ratchet close-ups and a strip across one coil
    /// cycle (frames plus a contact sheet).
    Snapshots(render::SnapshotsArgs),
    /// Render a simulation as a video or image sequence: slow motion, stroboscopic, or the ratchet
    /// debug view (3D close-up beside live plots).
    Video(video::VideoArgs),
    /// Export the animated robot as binary glTF 2.0 (one node per moving body, rotations sampled
    /// from the trace) for Blender, three.js or any glTF viewer.
    Export(export::ExportArgs),
    /// List every robot-file key with its unit, value, range and source (and the paper's symbols
    /// for it); `spinwing keys stiffness` lists the matching ones.
    Keys(keys::KeysArgs),
}

/// Parses the command line and runs the command.
pub fn run() -> anyhow::Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return Ok(ExitCode::from(code));
        }
    };
    match cli.command {
        Command::Simulate(a) => simulate::run(&a)?,
        Command::Compare(a) => compare::run(&a)?,
        Command::Control(a) => control::run(&a)?,
        Command::Hover(a) => hover::run(&a)?,
        Command::Plot(a) => drop(plot::run_plot(&a)?),
        Command::Paper(a) => drop(plot::run_paper(&a)?),
        Command::Demo(a) => demo::run(&a)?,
        Command::Sweep(a) => drop(study::run_sweep(&a)?),
        Command::SweepMerge(a) => study::run_merge(&a)?,
        Command::Calibrate(a) => study::run_calibrate(&a)?,
        Command::Scale(a) => study::run_scale(&a)?,
        Command::Ratchet(a) => study::run_ratchet(&a)?,
        Command::Lockin(a) => lockin::run(&a)?,
        Command::Flight(a) => flight::run(&a)?,
        Command::Resonance(a) => resonance::run(&a)?,
        Command::Render(a) => render::run_render(&a)?,
        Command::Snapshots(a) => drop(render::run_snapshots(&a)?),
        Command::Video(a) => video::run(&a)?,
        Command::Keys(a) => keys::run(&a)?,
        Command::Export(a) => export::run(&a)?,
    };
    Ok(ExitCode::SUCCESS)
}

/// Whether one error of a chain was caused by the user's input: each library error type answers
/// for itself ([`spinwing::InputError`]); this only finds them.
fn is_input(e: &(dyn std::error::Error + 'static)) -> bool {
    macro_rules! classify {
        ($($t:ty),* $(,)?) => {
            $(if let Some(x) = e.downcast_ref::<$t>() {
                return x.is_input_error();
            })*
        };
    }
    if e.is::<BadInput>() {
        return true;
    }
    classify!(
        spinwing::robot::RobotError,
        spinwing::robot::SimError,
        spinwing::params::ParamError,
        spinwing::laws::LawError,
        spinwing::reduced::ReducedError,
        spinwing::rigid::RigidError,
        spinwing::output::OutputError,
        spinwing::plot::PlotError,
        spinwing::render::RenderError,
        spinwing::video::VideoError,
        spinwing::video::VideoJobError,
        spinwing::export::ExportError,
        spinwing::record::RecordError,
        spinwing::study::sweep::SweepError,
        spinwing::study::calibrate::CalibrateError,
        spinwing::commands::CommandError,
    );
    false
}

/// The exit code for an error: 2 when the input was at fault, else 1.
#[must_use]
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if e.chain().any(is_input) {
        2
    } else {
        1
    }
}
