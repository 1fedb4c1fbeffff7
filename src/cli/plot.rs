//! `spinwing plot` and `spinwing paper`: the paper's figures and its numbers beside ours
//! ([`spinwing::commands::figures`]).

use super::args::{RobotArgs, RunArgs};
use spinwing::commands::figures::{paper, plot, PaperRobots};
use spinwing::commands::wrote;
use std::path::PathBuf;

/// Arguments of `plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// Output folder.
    #[arg(long, default_value = "renders/plots")]
    pub out: PathBuf,
}

/// Runs `plot`: fig5-dynamics, fig3-back-emf and drive (V_s and i), each .png and .svg.
pub fn run_plot(a: &PlotArgs) -> anyhow::Result<Vec<PathBuf>> {
    let robot = a.run.load(&[])?;
    let (_, written) = plot(super::args::runner(), &robot, a.run.model(), &a.out)?;
    print!("{}", wrote(&written));
    Ok(written)
}

/// Arguments of `paper`.
#[derive(Debug, clap::Args)]
pub struct PaperArgs {
    /// Extra overrides applied to both the calibrated and the printed robot.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output folder for paper.md and paper.json.
    #[arg(long, default_value = "renders")]
    pub out: PathBuf,
    /// Leave out the rows of the mechanism (`--robot mechanism`, the contact ratchet in the
    /// rigid model: about a minute of work for its 2 s from rest).
    #[arg(long)]
    pub no_mechanism: bool,
}

/// Runs `paper`: prints the table, writes paper.md and paper.json.
pub fn run_paper(a: &PaperArgs) -> anyhow::Result<Vec<PathBuf>> {
    let load = |name: &str| {
        RobotArgs {
            robot: name.into(),
            set: a.set.clone(),
        }
        .load(None, &[])
    };
    let robots = PaperRobots {
        calibrated: load("calibrated")?,
        printed: load("printed")?,
        mechanism: if a.no_mechanism {
            None
        } else {
            Some(load("mechanism")?)
        },
    };
    // The files first, then the table: `spinwing paper | head` still writes everything.
    let table = paper(super::args::runner(), &robots, Some(&a.out))?;
    print!("{}", table.printed());
    Ok(table.written)
}
