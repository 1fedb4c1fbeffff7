//! `spinwing compare`: the reduced and the rigid-body model on one robot, side by side
//! ([`spinwing::commands::compare`]).

use super::args::{RobotArgs, RunLength};
use spinwing::commands::compare::compare;
use std::path::PathBuf;

/// Arguments of `compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Simulated time, seconds (default: the robot file's simulation.duration_s).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Output folder.
    #[arg(long, default_value = "renders/compare")]
    pub out: PathBuf,
}

/// Runs `compare`.
pub fn run(a: &CompareArgs) -> anyhow::Result<()> {
    if let Some(d) = a.duration {
        super::args::check_seconds(
            "--duration (simulation.duration_s)",
            d,
            0.0,
            true,
            spinwing::params::MAX_DURATION_S,
        )?;
    }
    let robot = a.robot.load(a.duration.map(RunLength::duration), &[])?;
    let c = compare(super::args::runner(), &robot, Some(&a.out))?;
    print!("{}", c.text(&a.out));
    Ok(())
}
