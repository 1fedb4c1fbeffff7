//! `spinwing control`: hold f_wing at `control.target_f_wing_rev_s` with a PI loop on the drive
//! voltage ([`spinwing::commands::drive::control`]), and write its log, figure and trace.

use super::args::RunArgs;
use spinwing::commands::drive::control;
use spinwing::commands::wrote;
use std::path::PathBuf;

/// Arguments of `control`.
#[derive(Debug, clap::Args)]
pub struct ControlArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// Output folder.
    #[arg(long, default_value = "renders/control")]
    pub out: PathBuf,
}

/// Runs `control`: control.csv, control.png/.svg, trace.csv and metrics.json.
pub fn run(a: &ControlArgs) -> anyhow::Result<()> {
    let robot = a.run.load(&[])?;
    let c = control(super::args::runner(), &robot, a.run.model(), Some(&a.out))?;
    print!("{}{}", c.text, wrote(&c.written));
    Ok(())
}
