//! The `spinwing` command line: raw arguments (clap) → validated values → one function per command.
//!
//! Exit codes: 0 success, 2 bad input (robot file, flags, parameters, output folder, no GPU
//! adapter), 1 anything else.

mod common;
mod compare;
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
    /// Run both models on one robot: writes DIR/compare.csv, DIR/compare.md, both traces and an
    /// overlay plot DIR/compare.png.
    Compare(compare::CompareArgs),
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
        Command::Compare(a) => compare::run(&a),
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
            || c.is::<crate::rigid::RigidError>()
    });
    if bad_input {
        2
    } else {
        1
    }
}
