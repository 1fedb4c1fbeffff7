//! The `spinwing` command line: raw arguments (clap) → validated values → one function per command.
//!
//! Exit codes: 0 success, 2 bad input (robot file, flags, parameters, output folder, no GPU
//! adapter), 1 anything else.

mod common;
mod render;
mod simulate;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub use self::common::{BadInput, RobotArgs};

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
    /// Render one still of the robot at time T from a camera preset into a PNG.
    Render(render::RenderArgs),
    /// Render the paper's figures: hero, exploded, ratchet close-ups and a strip across one coil
    /// cycle (frames plus a contact sheet).
    Snapshots(render::SnapshotsArgs),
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
        Command::Simulate(a) => simulate::run(&a),
        Command::Render(a) => render::run_render(&a),
        Command::Snapshots(a) => render::run_snapshots(&a),
    }?;
    Ok(ExitCode::SUCCESS)
}

/// The exit code for an error: 2 when the input was at fault, else 1.
#[must_use]
pub fn exit_code(e: &anyhow::Error) -> u8 {
    let bad_input = e.chain().any(|c| {
        c.is::<BadInput>()
            || c.is::<crate::params::ParamError>()
            || c.is::<crate::reduced::SimError>()
            || c.downcast_ref::<crate::render::RenderError>()
                .is_some_and(crate::render::RenderError::is_input_error)
    });
    if bad_input {
        2
    } else {
        1
    }
}
