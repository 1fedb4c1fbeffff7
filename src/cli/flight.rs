//! `spinwing flight`: §V's untethered robot — the robot let go, its lift margin and liftoff
//! against the drive voltage, and §V's lighter wing with the payload it frees
//! ([`spinwing::study::flight`]) → flight.md, flight.csv and a figure.

use super::args::{ModelArg, RobotArgs, RunArgs};
use std::path::PathBuf;

/// Arguments of `flight`.
#[derive(Debug, clap::Args)]
pub struct FlightArgs {
    /// The base robot (the calibrated one by default; its `[flight]` is set by the study).
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Simulated time of each run from rest, seconds (the held robot lifts off at ≈ 0.2 s and
    /// climbs ≈ 0.3 m in the first second).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Drive voltages as LO:HI:N (N evenly spaced, volts).
    #[arg(long, default_value = "2.0:3.5:7")]
    pub voltages: String,
    /// Output folder: flight.md, flight.csv, flight.png and flight.svg.
    #[arg(long, default_value = "renders/flight")]
    pub out: PathBuf,
}

/// Runs `flight`.
pub fn run(a: &FlightArgs) -> anyhow::Result<()> {
    let volts = super::lockin::voltages(&a.voltages)?;
    let base = RunArgs {
        robot: a.robot.clone(),
        model: ModelArg::Rigid,
        duration: Some(a.duration),
    }
    .load(&[])?;
    let study = spinwing::commands::studies::flight_study(
        super::args::runner(),
        &base,
        &volts,
        Some(&a.out),
    )?;
    print!("{}", study.markdown);
    println!("wrote {}", a.out.join("flight.md").display());
    Ok(())
}
