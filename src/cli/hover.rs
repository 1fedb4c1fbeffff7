//! `spinwing hover`: the free robot held at `hover.target_height_mm` by a cascade on its drive
//! voltage ([`spinwing::commands::drive::hover`]), and its log, figure, trace and flight channels.

use super::args::{ModelArg, RobotArgs, RunArgs};
use spinwing::commands::drive::hover;
use spinwing::commands::wrote;
use std::path::PathBuf;

/// Arguments of `hover`.
#[derive(Debug, clap::Args)]
pub struct HoverArgs {
    /// The robot (the calibrated one by default); `hover` sets its `flight.mode` to "free".
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Simulated time from rest, seconds (the height loop settles in ≈ 3 s at its defaults).
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Output folder: hover.csv, hover.png/.svg, trace.csv, flight.csv, metrics.json.
    #[arg(long, default_value = "renders/hover")]
    pub out: PathBuf,
}

/// Runs `hover` (the rigid model: the free body is rapier's).
pub fn run(a: &HoverArgs) -> anyhow::Result<()> {
    let robot = RunArgs {
        robot: a.robot.clone(),
        model: ModelArg::Rigid,
        duration: Some(a.duration),
    }
    .load(&["flight.mode=free".into()])?;
    let h = hover(super::args::runner(), &robot, Some(&a.out))?;
    print!("{}{}", h.text, wrote(&h.written));
    Ok(())
}
