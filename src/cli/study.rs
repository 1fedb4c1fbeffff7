//! `spinwing sweep`, `sweep-merge`, `calibrate` and `scale`: design studies.
//!
//! Long file: the study commands' flags and their mapping onto the library (sweep, sweep-merge,
//! calibrate, scale, ratchet), each a short function sharing the argument checks above them.

use super::args::{progress_bar, RobotArgs, RunArgs, RunLength};
use spinwing::commands::metrics_table;
use spinwing::output::{check_dir, check_file, ensure_parent, write_bytes, FileSet};
use spinwing::study::calibrate::{calibrate, FitParam, Target};
use spinwing::study::select::{select, Condition, Goal};
use spinwing::study::sweep::{self, Shard, Vary};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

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
    let varies: Vec<Vary> = a
        .vary
        .iter()
        .map(|v| Vary::parse(v))
        .collect::<Result<_, _>>()?;
    let shard = a
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()?
        .unwrap_or_else(Shard::all);
    let conditions: Vec<Condition> = a
        .conditions
        .iter()
        .map(|c| Condition::parse(c))
        .collect::<Result<_, _>>()?;
    let goal = a.best.as_deref().map(Goal::parse).transpose()?;
    if a.contact_check == Some(0) || a.contact_check.is_some_and(|n| n > 20) {
        anyhow::bail!(super::BadInput(
            "--contact-check: 1 to 20 points (each runs the contact ratchet: tens of seconds)"
                .into()
        ));
    }
    if a.contact_check.is_some() && shard.count != 1 {
        anyhow::bail!(super::BadInput(
            "--contact-check needs the whole grid: drop --shard, or check the merged sweep's \
             points with `simulate --model rigid --set ratchet.kind=contact`"
                .into()
        ));
    }
    sweep::check_grid(&varies)?;
    let base = a.run.load(&[])?;
    let model = a.run.model();
    base.check(model)?;
    check_dir(&a.out)?;
    let n_points = sweep::grid(&varies)
        .iter()
        .filter(|p| p.index % shard.count == shard.index)
        .count();
    let pb = progress_bar(n_points as u64, "sweep");
    let done = AtomicU64::new(0);
    let started = std::time::Instant::now();
    let rows = sweep::run(
        &base,
        &varies,
        shard,
        &|r| r.simulate(model, &mut |_| {}),
        &|| {
            pb.set_position(done.fetch_add(1, Ordering::Relaxed) + 1);
        },
    )?;
    pb.finish_and_clear();
    let swept_s = started.elapsed().as_secs_f64();
    let name = if shard.count == 1 {
        "sweep.csv".to_string()
    } else {
        format!("sweep-shard-{}-of-{}.csv", shard.index, shard.count)
    };
    let comment = sweep::csv_header_comment(&base.provenance(model), &varies, shard);
    let mut set = FileSet::begin(&a.out)?;
    let csv = set.write(&name, |w| sweep::write_csv(&comment, &varies, &rows, w))?;
    let mut written = vec![csv];
    let sel = select(&rows, &conditions, goal.as_ref());
    if shard.count == 1 {
        let caption = format!(
            "{}; {}",
            base.provenance(model).summary(),
            varies
                .iter()
                .map(|v| format!("--vary {}={}", v.key, v.values.join(",")))
                .collect::<Vec<_>>()
                .join(" ")
        );
        written.extend(spinwing::plot::sweep::write_plots(
            &mut set, &caption, &varies, &rows, &sel,
        )?);
    }
    if rows.iter().all(|r| r.status != "ok") && !rows.is_empty() {
        // Each point fails on its own parameters: an input error (exit 2).
        anyhow::bail!(super::BadInput(format!(
            "every point of the sweep failed (the first: {}); nothing written",
            rows[0].status
        )));
    }
    let checked = match a.contact_check {
        Some(n) => {
            let picked = spinwing::study::contact_check::pick(&rows, &sel, goal.as_ref(), n);
            let pb = progress_bar(picked.len() as u64, "contact check");
            let checked =
                spinwing::study::contact_check::run(&base, model, &rows, &picked, &mut || {
                    pb.inc(1)
                })?;
            pb.finish_and_clear();
            let text = spinwing::study::contact_check::csv(&comment, &checked);
            written.push(set.write_bytes("contact-check.csv", text.as_bytes())?);
            Some(checked)
        }
        None => None,
    };
    set.commit()?;
    for w in spinwing::study::select::point_warnings(&rows) {
        eprintln!("WARNING {w}");
    }
    let failed = rows.iter().filter(|r| r.status != "ok").count();
    println!(
        "{} point{} ({} failed) with the {model} model in {:.2} s on {} threads",
        rows.len(),
        if rows.len() == 1 { "" } else { "s" },
        failed,
        swept_s,
        rayon::current_num_threads()
    );
    if !conditions.is_empty() {
        println!(
            "{} of {} points meet {}",
            sel.passes.iter().filter(|&&p| p).count(),
            rows.len(),
            a.conditions.join(" and ")
        );
    }
    if let Some(g) = &goal {
        match sel.best {
            Some(i) => {
                let r = &rows[i];
                println!(
                    "best ({} {}): point {} with {}",
                    match g {
                        Goal::Max(_) => "largest",
                        Goal::Min(_) => "smallest",
                    },
                    g.metric(),
                    r.point.index,
                    r.point.overrides().join(" ")
                );
                for (k, v) in r.metrics.iter().filter(|(k, _)| {
                    k == g.metric()
                        || conditions.iter().any(|c| &c.metric == k)
                        || [
                            "f_wing_rev_s",
                            "lift_mg",
                            "p_net_mw",
                            "lift_to_power_g_per_w",
                            "warnings",
                        ]
                        .contains(&k.as_str())
                }) {
                    println!("  {k} = {v}");
                }
            }
            None => println!("best: no point meets the constraints"),
        }
    }
    if let Some(c) = &checked {
        if c.is_empty() {
            println!("contact check: no finished point meets the constraints");
        } else {
            print!("{}", spinwing::study::contact_check::table(c));
        }
    }
    for p in &written {
        println!("wrote {}", p.display());
    }
    Ok(written)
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
    let params: Vec<FitParam> = a
        .fit
        .iter()
        .map(|f| FitParam::parse(f))
        .collect::<Result<_, _>>()?;
    let targets: Vec<Target> = a
        .target
        .iter()
        .map(|t| Target::parse(t))
        .collect::<Result<_, _>>()?;
    spinwing::study::calibrate::check_settings("--grid", a.grid, "--tolerance", a.tolerance)
        .map_err(super::BadInput)?;
    let base = a.run.load(&[])?;
    let model = a.run.model();
    base.check(model)?;
    check_file(&a.out)?;
    let pb = progress_bar(0, "calibrate");
    pb.set_length((a.grid as u64).saturating_pow(params.len() as u32).min(400) + 40);
    let fit = calibrate(
        &base,
        &params,
        &targets,
        &|r| r.simulate(model, &mut |_| {}),
        a.grid,
        &|| pb.inc(1),
    )?;
    pb.finish_and_clear();
    // The report is printed after the file is written (or refused), so a closed stdout
    // (`calibrate … | head -1`) cannot stop the file.
    let mut report = String::new();
    let fmt = spinwing::params::fmt_value;
    let _ = writeln!(
        report,
        "fit after {} model runs (cost ½Σr² = {:.3e}, relative residuals):",
        fit.evaluations, fit.cost
    );
    let was = |k: &str| spinwing::study::metric_value_of_key(&base, k).unwrap_or_default();
    for (k, v, e) in &fit.params {
        let _ = match e {
            Some(e) => writeln!(report, "  {k} = {} ± {e:.3} (was {})", fmt(*v), was(k)),
            None => writeln!(
                report,
                "  {k} = {} (was {}; uncertainty undetermined: as many targets as parameters)",
                fmt(*v),
                was(k)
            ),
        };
    }
    let _ = writeln!(report, "targets:");
    for (m, t, got) in &fit.residuals {
        let off = spinwing::study::calibrate::relative_miss(*t, *got);
        let _ = writeln!(
            report,
            "  {m}: target {}, model {got:.5} ({:+.3} %)",
            fmt(*t),
            100.0 * off
        );
    }
    let missed = fit.missed(a.tolerance);
    let _ = writeln!(report, "the fitted robot:");
    report.push_str(&metrics_table(&fit.metrics));
    if !missed.is_empty() {
        print!("{report}");
        anyhow::bail!(super::BadInput(format!(
            "calibrate did not reach its targets within --tolerance {} ({}): nothing written to \
             {}; widen the --fit bounds, fit another key, or check that the target is reachable",
            a.tolerance,
            missed.join(", "),
            a.out.display()
        )));
    }
    // The written file is the starting file's text with the fitted (and --set) lines changed in
    // place: every other line, and every citation, as it was.
    let (_, source) = spinwing::params::read_robot(&a.run.robot.robot)?;
    let targets_text = fit
        .residuals
        .iter()
        .map(|(m, t, _)| format!("{m} = {t}"))
        .collect::<Vec<_>>()
        .join(", ");
    let mut edits: Vec<spinwing::params::edit::Edit> = base
        .overrides
        .iter()
        .filter_map(|o| o.split_once('='))
        .map(|(k, v)| spinwing::params::edit::Edit {
            key: spinwing::params::resolve_alias(k.trim()).to_string(),
            value: was(spinwing::params::resolve_alias(k.trim())),
            note: format!("SET (--set {}={}) when calibrating", k.trim(), v.trim()),
        })
        .collect();
    for (k, v, _) in &fit.params {
        edits.retain(|e| e.key != *k);
        edits.push(spinwing::params::edit::Edit {
            key: k.clone(),
            value: fmt(*v),
            note: format!(
                "FITTED by spinwing calibrate to {targets_text} (was {})",
                was(k)
            ),
        });
    }
    let body = spinwing::params::edit::edit_text(&source, &edits)?;
    let text = format!(
        "# Written by `spinwing calibrate` from `{}`: fitted {} to {targets_text} with the {} \
         model.\n# {}\n# Lines marked FITTED (or SET) changed; every other line is the source's.\n{body}",
        a.run.robot.robot,
        fit.params
            .iter()
            .map(|(k, v, _)| format!("{k} = {}", fmt(*v)))
            .collect::<Vec<_>>()
            .join(", "),
        model,
        fit.metrics.provenance.summary(),
    );
    // What is written must load back as the fitted robot.
    spinwing::robot::Robot::from_toml(&a.out.display().to_string(), &text, &[])?;
    ensure_parent(&a.out)?;
    write_bytes(&a.out, text.as_bytes())?;
    print!("{report}");
    println!("wrote {}", a.out.display());
    Ok(())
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
    check_dir(&a.out)?;
    let (_, ms, md) =
        spinwing::study::scale::compare(&base, &scaled, a.mass_factor, a.voltage_exponent)?;
    let mut set = FileSet::begin(&a.out)?;
    set.write_bytes("scale.md", md.as_bytes())?;
    set.write_bytes("scaled-robot.toml", scaled.to_toml()?.as_bytes())?;
    set.commit()?;
    print!("{md}");
    println!("scaled robot:\n{}", metrics_table(&ms));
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
    use spinwing::study::ratchet;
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
    check_dir(&a.out)?;
    let cases = ratchet::cases();
    let pb = progress_bar(cases.len() as u64, "ratchet cases");
    let outcomes = ratchet::run(&base, &cases, &|| pb.inc(1))?;
    pb.finish_and_clear();
    let provenance = base.provenance(spinwing::trace::ModelKind::Rigid).summary();
    let md = ratchet::markdown(&outcomes, &provenance);
    let mut set = FileSet::begin(&a.out)?;
    set.write_bytes("ratchet.md", md.as_bytes())?;
    let comment = base
        .provenance(spinwing::trace::ModelKind::Rigid)
        .comment_lines();
    set.write_bytes(
        "ratchet.csv",
        ratchet::csv_text(&outcomes, &comment).as_bytes(),
    )?;
    spinwing::plot::ratchet::figure(&outcomes, &provenance).write_into(&mut set, "ratchet")?;
    set.commit()?;
    print!("{md}");
    println!("wrote {}", a.out.join("ratchet.md").display());
    Ok(())
}
