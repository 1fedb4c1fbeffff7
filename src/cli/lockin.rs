//! `spinwing lockin`: the drive voltage and the ring's tooth count swept for the ideal clutch,
//! the toothed joint limit and the contact ratchet ([`spinwing::study::lockin`]) → lockin.md,
//! lockin.csv and a figure.

use super::args::{BadInput, ModelArg, RobotArgs, RunArgs};
use spinwing::study::lockin;
use std::path::PathBuf;

/// Arguments of `lockin`.
#[derive(Debug, clap::Args)]
pub struct LockinArgs {
    /// The base robot (`--robot mechanism` for the calibrated mechanism, the study's subject).
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Simulated time of each point from rest, seconds (default: the robot file's
    /// simulation.duration_s).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Drive voltages as LO:HI:N (N evenly spaced, volts).
    #[arg(long, default_value = "2.4:3.4:6")]
    pub voltages: String,
    /// Ring tooth counts for the toothed and contact ratchets, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "20,45")]
    pub teeth: Vec<u32>,
    /// Output folder: lockin.md, lockin.csv, lockin.png and lockin.svg.
    #[arg(long, default_value = "renders/lockin")]
    pub out: PathBuf,
}

/// Parses `LO:HI:N` into N voltages (one when N = 1: LO).
pub(super) fn voltages(text: &str) -> anyhow::Result<Vec<f64>> {
    let bad = |why: &str| BadInput(format!("--voltages {text}: {why}"));
    let parts: Vec<&str> = text.split(':').collect();
    let [lo, hi, n] = parts[..] else {
        anyhow::bail!(bad("expected LO:HI:N, e.g. 2.4:3.4:6"));
    };
    let num = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    let (Some(lo), Some(hi)) = (num(lo), num(hi)) else {
        anyhow::bail!(bad("LO and HI must be numbers"));
    };
    let Ok(n) = n.trim().parse::<u32>() else {
        anyhow::bail!(bad("N must be a whole number"));
    };
    Ok(lockin::voltage_grid(lo, hi, n).map_err(|why| bad(&why))?)
}

/// Runs `lockin`.
pub fn run(a: &LockinArgs) -> anyhow::Result<()> {
    let volts = voltages(&a.voltages)?;
    if a.teeth.is_empty() || a.teeth.contains(&0) {
        anyhow::bail!(BadInput(
            "--teeth: expected one or more tooth counts ≥ 1, e.g. 20,45".into()
        ));
    }
    let base = RunArgs {
        robot: a.robot.clone(),
        model: ModelArg::Rigid,
        duration: a.duration,
    }
    .load(&[])?;
    let study = spinwing::commands::studies::lockin_study(
        super::args::runner(),
        &base,
        &volts,
        &a.teeth,
        Some(&a.out),
    )?;
    print!("{}", study.markdown);
    println!("wrote {}", a.out.join("lockin.md").display());
    Ok(())
}
