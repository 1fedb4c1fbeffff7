//! `spinwing sweep`, `sweep-merge`, `calibrate` and `scale`: design studies.
//!
//! Long file: the study commands' flags and their mapping onto the library (sweep, sweep-merge,
//! calibrate, scale, ratchet), each a short function sharing the argument checks above them.

use super::args::{RobotArgs, RunArgs, RunLength};
use spinwing::commands::calibrate::{calibrate, CalibrateSpec};
use spinwing::commands::metrics_table;
use spinwing::commands::sweep::{sweep, SweepSpec};
use spinwing::commands::wrote;
use spinwing::output::{check_file, ensure_parent, write_bytes};
use spinwing::study::calibrate::{FitParam, Target};
use spinwing::study::select::{Condition, Goal};
use spinwing::study::sweep::{self, Shard, Vary};
use std::path::PathBuf;

/// Arguments of `sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// A swept key: `key=a:b:n` (n values from a to b) or `key=v1,v2,…`; repeat for a full grid.
    #[arg(long, required = true, value_name = "KEY=SPEC")]
    pub vary: Vec<String>,
    /// Run only the deterministic slice `i/n` of the grid (points whose index ≡ i mod n).
    #[arg(long)]
    pub shard: Option<String>,
    /// A constraint on the points: `metric>value` (or >=, <, <=) on any column of metrics.json,
    /// e.g. `--where 'lift_mg>133'` (repeatable; all must hold).
    #[arg(long = "where", value_name = "METRIC>VALUE")]
    pub conditions: Vec<String>,
    /// Print (and mark on the plots) the point meeting the constraints with the largest value of
    /// METRIC (`min:METRIC` for the smallest).
    #[arg(long, value_name = "METRIC")]
    pub best: Option<String>,
    /// Output folder: sweep.csv (or sweep-shard-i-of-n.csv) and plots.
    #[arg(long, default_value = "renders/sweep")]
    pub out: PathBuf,
    /// Run N chosen points again with the rigid model and the contact ratchet (the best N by
    /// `--best` among those meeting `--where`, or the first N meeting it) and print and write
    /// (contact-check.csv) each beside the sweep's numbers: a sweep on the compliant law,
    /// checked where it matters with full contacts (tens of seconds a point).
    #[arg(long, value_name = "N")]
    pub contact_check: Option<usize>,
}

/// Runs `sweep`.
pub fn run_sweep(a: &SweepArgs) -> anyhow::Result<Vec<PathBuf>> {
    let spec = SweepSpec {
        varies: a
            .vary
            .iter()
            .map(|v| Vary::parse(v))
            .collect::<Result<_, _>>()?,
        shard: a
            .shard
            .as_deref()
            .map(Shard::parse)
            .transpose()?
            .unwrap_or_else(Shard::all),
        conditions: a
            .conditions
            .iter()
            .map(|c| Condition::parse(c))
            .collect::<Result<_, _>>()?,
        goal: a.best.as_deref().map(Goal::parse).transpose()?,
        contact_check: a.contact_check,
        args: &spinwing::params::CLI_ARGS,
    };
    // The specification before the robot file, so that its errors name their flags first.
    spec.check()?;
    let base = a.run.load(&[])?;
    let model = a.run.model();
    let swept = sweep(super::args::runner(), &base, model, &spec, Some(&a.out))?;
    for w in &swept.warnings {
        eprintln!("WARNING {w}");
    }
    print!(
        "{}{}",
        swept.summary(model, &spec, &a.conditions),
        wrote(&swept.written)
    );
    Ok(swept.written)
}

/// Arguments of `sweep-merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard CSVs written by `sweep --shard i/n`.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// The merged CSV.
    #[arg(long, default_value = "renders/sweep/sweep.csv")]
    pub out: PathBuf,
}

/// Runs `sweep-merge`.
pub fn run_merge(a: &MergeArgs) -> anyhow::Result<()> {
    // The merged file must not overwrite one of the shards it is made from.
    let out = std::fs::canonicalize(&a.out).ok();
    for p in &a.shards {
        if out.is_some() && std::fs::canonicalize(p).ok() == out {
            anyhow::bail!(super::BadInput(format!(
                "--out {} is one of the shards being merged: choose another file",
                a.out.display()
            )));
        }
    }
    let mut files = Vec::new();
    for p in &a.shards {
        let text = std::fs::read_to_string(p).map_err(|e| sweep::SweepError::Merge {
            file: p.display().to_string(),
            message: e.to_string(),
        })?;
        files.push((p.display().to_string(), text));
    }
    check_file(&a.out)?;
    let merged = sweep::merge(&files)?;
    ensure_parent(&a.out)?;
    write_bytes(&a.out, merged.as_bytes())?;
    println!(
        "merged {} shards ({} rows) into {}",
        a.shards.len(),
        merged.lines().count() - 1,
        a.out.display()
    );
    Ok(())
}

/// Arguments of `calibrate`.
#[derive(Debug, clap::Args)]
pub struct CalibrateArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// A parameter to fit within bounds: `key=lo:hi` (repeatable).
    #[arg(long = "fit", required = true, value_name = "KEY=LO:HI")]
    pub fit: Vec<String>,
    /// A measured value: `metric=value`, metric as in metrics.json (repeatable).
    #[arg(long = "target", required = true, value_name = "METRIC=VALUE")]
    pub target: Vec<String>,
    /// Grid points per parameter in the initial scan.
    #[arg(long, default_value_t = 21)]
    pub grid: usize,
    /// How close (relative) every target must be reached for the robot file to be written.
    #[arg(long, default_value_t = 1e-3)]
    pub tolerance: f64,
    /// The robot file to write with the fitted values.
    #[arg(long, default_value = "renders/calibrated-fit.toml")]
    pub out: PathBuf,
}

/// Runs `calibrate`.
pub fn run_calibrate(a: &CalibrateArgs) -> anyhow::Result<()> {
    let spec = CalibrateSpec {
        params: a
            .fit
            .iter()
            .map(|f| FitParam::parse(f))
            .collect::<Result<_, _>>()?,
        targets: a
            .target
            .iter()
            .map(|t| Target::parse(t))
            .collect::<Result<_, _>>()?,
        grid: a.grid,
        tolerance: a.tolerance,
        args: &spinwing::params::CLI_ARGS,
    };
    spinwing::study::calibrate::check_settings("--grid", a.grid, "--tolerance", a.tolerance)
        .map_err(super::BadInput)?;
    let base = a.run.load(&[])?;
    let (_, source) = spinwing::params::read_robot(&a.run.robot.robot)?;
    // The report is printed after the file is written (or refused), so a closed stdout
    // (`calibrate … | head -1`) cannot stop the file.
    let runner = super::args::runner();
    match calibrate(runner, &base, &source, a.run.model(), &spec, Some(&a.out)) {
        Ok(c) => {
            print!("{}", c.report);
            println!("wrote {}", a.out.display());
            Ok(())
        }
        Err(e) => {
            if let spinwing::commands::CommandError::NotReached { report, .. } = &e {
                print!("{report}");
            }
            Err(e.into())
        }
    }
}

/// Arguments of `scale`.
#[derive(Debug, clap::Args)]
pub struct ScaleArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Mass of the scaled robot relative to the original (2 → the paper's 260 mg, §IV).
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub mass_factor: f64,
    /// The drive voltage scales as s^e with s = mass_factor^(1/3) (0: the same low voltage).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub voltage_exponent: f64,
    /// Output folder: scaled-robot.toml, scale.md.
    #[arg(long, default_value = "renders/scale")]
    pub out: PathBuf,
}

/// Runs `scale`.
pub fn run_scale(a: &ScaleArgs) -> anyhow::Result<()> {
    let base = a.robot.load(None, &[])?;
    let scaled = spinwing::study::scale::scale_robot(&base, a.mass_factor, a.voltage_exponent)
        .map_err(|e| {
            // A scaled key out of range is the factor's doing: say which factor made it.
            let flag = matches!(
                &e,
                spinwing::robot::RobotError::Param(spinwing::params::ParamError::OutOfRange { key, .. })
                    if key.starts_with("--")
            );
            if flag {
                anyhow::Error::new(e)
            } else {
                anyhow::Error::new(e).context(format!(
                    "the robot scaled by --mass-factor {} (lengths × {}, drive voltage × {}) \
                     is out of the robot file's ranges",
                    spinwing::params::fmt_value(a.mass_factor),
                    spinwing::params::fmt_sig(a.mass_factor.cbrt()),
                    spinwing::params::fmt_sig(a.mass_factor.cbrt().powf(a.voltage_exponent))
                ))
            }
        })?;
    let s = spinwing::commands::studies::scale(
        &base,
        scaled,
        a.mass_factor,
        a.voltage_exponent,
        Some(&a.out),
    )?;
    print!("{}", s.markdown);
    println!("scaled robot:\n{}", metrics_table(&s.scaled));
    println!(
        "wrote {} and {}",
        a.out.join("scale.md").display(),
        a.out.join("scaled-robot.toml").display()
    );
    Ok(())
}

/// Arguments of `ratchet`.
#[derive(Debug, clap::Args)]
pub struct RatchetArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Simulated time of each case, seconds (default: the robot file's simulation.duration_s;
    /// the contact ratchet reaches its steady state in ≈ 1.4 s).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Output folder: ratchet.md, ratchet.csv, ratchet.png and ratchet.svg.
    #[arg(long, default_value = "renders/ratchet")]
    pub out: PathBuf,
}

/// Runs `ratchet`.
pub fn run_ratchet(a: &RatchetArgs) -> anyhow::Result<()> {
    if let Some(d) = a.duration {
        super::args::check_seconds(
            "--duration (simulation.duration_s)",
            d,
            0.0,
            true,
            spinwing::params::MAX_DURATION_S,
        )?;
    }
    let base = a.robot.load(a.duration.map(RunLength::duration), &[])?;
    let study =
        spinwing::commands::studies::ratchet_study(super::args::runner(), &base, Some(&a.out))?;
    print!("{}", study.markdown);
    println!("wrote {}", a.out.join("ratchet.md").display());
    Ok(())
}
