//! Arguments and helpers shared by every command.

use crate::params::Robot;
use anyhow::Context;

/// An error caused by the user's input (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// Which robot to use, and overrides.
#[derive(Debug, Clone, clap::Args)]
pub struct RobotArgs {
    /// `printed` (the paper as printed), `calibrated` (spins up like the paper), or a TOML file.
    #[arg(long, default_value = "calibrated")]
    pub robot: String,
    /// Override any robot-file key, e.g. `--set drive.voltage_v=2.5` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl RobotArgs {
    /// Loads and validates the robot with `extra` overrides applied after `--set`.
    pub fn load(&self, extra: &[String]) -> anyhow::Result<Robot> {
        let mut all = self.set.clone();
        all.extend_from_slice(extra);
        Robot::load(&self.robot, &all).with_context(|| format!("loading robot `{}`", self.robot))
    }
}

/// A progress bar on stderr, hidden when stderr is not a terminal.
#[must_use]
pub fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    let pb = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(len)
    } else {
        indicatif::ProgressBar::hidden()
    };
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg:>12} [{bar:40}] {percent:>3}% {elapsed}/{duration}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}
