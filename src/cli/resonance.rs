//! `spinwing resonance`: the drive frequency stepped across a band
//! ([`spinwing::commands::drive::resonance`]) → resonance.csv and its figure, the peaks printed.

use super::args::{BadInput, RunArgs};
use spinwing::commands::drive::{resonance as search, Band};
use spinwing::commands::wrote;
use spinwing::study::resonance;
use std::path::PathBuf;

/// Arguments of `resonance`.
#[derive(Debug, clap::Args)]
pub struct ResonanceArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// The band's lowest drive frequency, Hz (2·f_coil).
    #[arg(long, default_value_t = 480.0, allow_negative_numbers = true)]
    pub from: f64,
    /// The band's highest drive frequency, Hz.
    #[arg(long, default_value_t = 530.0, allow_negative_numbers = true)]
    pub to: f64,
    /// The step between frequencies, Hz.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub step: f64,
    /// Output folder: resonance.csv, resonance.png and resonance.svg.
    #[arg(long, default_value = "renders/resonance")]
    pub out: PathBuf,
}

/// Runs `resonance`.
pub fn run(a: &ResonanceArgs) -> anyhow::Result<()> {
    // The band first, so that its error names the flags.
    resonance::frequencies(a.from, a.to, a.step).map_err(|e| {
        BadInput(format!(
            "--from {} --to {} --step {}: {e}",
            a.from, a.to, a.step
        ))
    })?;
    let robot = a.run.load(&[])?;
    let band = Band {
        from_hz: a.from,
        to_hz: a.to,
        step_hz: a.step,
    };
    let s = search(
        super::args::runner(),
        &robot,
        a.run.model(),
        band,
        Some(&a.out),
    )?;
    print!("{}{}", s.found.summary(), wrote(&s.written));
    Ok(())
}
