//! `spinwing sweep`, `sweep-merge`, `calibrate` and `scale`: design studies.

use super::args::{progress_bar, RobotArgs, RunArgs};
use super::simulate::metrics_table;
use spinwing::output::{ensure_dir, ensure_parent, write_atomic, write_bytes};
use spinwing::study::calibrate::{calibrate, FitParam, Target};
use spinwing::study::sweep::{self, Row, Shard, Vary};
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
    /// Output folder: sweep.csv (or sweep-shard-i-of-n.csv) and plots.
    #[arg(long, default_value = "renders/sweep")]
    pub out: PathBuf,
}

fn column(rows: &[Row], name: &str) -> Vec<Option<f64>> {
    rows.iter()
        .map(|r| {
            r.metrics
                .iter()
                .find(|(k, _)| k == name)
                .and_then(|(_, v)| v.parse().ok())
        })
        .collect()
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
    let base = a.run.load(&[])?;
    let model = a.run.model();
    base.check(model)?;
    ensure_dir(&a.out)?;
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
    let name = if shard.count == 1 {
        "sweep.csv".to_string()
    } else {
        format!("sweep-shard-{}-of-{}.csv", shard.index, shard.count)
    };
    let csv = a.out.join(&name);
    write_atomic(&csv, |w| sweep::write_csv(&varies, &rows, w))?;
    let mut written = vec![csv];
    let failed = rows.iter().filter(|r| r.status != "ok").count();
    println!(
        "{} points ({} failed) with the {model} model in {:.2} s on {} threads",
        rows.len(),
        failed,
        started.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    );
    if shard.count == 1 {
        written.extend(sweep_plots(&a.out, &varies, &rows)?);
    }
    for p in &written {
        println!("wrote {}", p.display());
    }
    Ok(written)
}

/// Plots of a whole sweep: resonance curve (when the drive frequency is swept), f_wing against
/// the first parameter otherwise, lift against power with g/W iso-lines, and a heatmap of f_wing
/// and of lift-to-power for two-parameter grids.
fn sweep_plots(
    out: &std::path::Path,
    varies: &[Vary],
    rows: &[Row],
) -> anyhow::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let f_wing = column(rows, "f_wing_rev_s");
    let lift = column(rows, "lift_mn");
    let p_net = column(rows, "p_net_mw");
    let num = |s: &str| s.parse::<f64>().ok();
    // Lines: x = the drive frequency if swept, else the first key; one line per other combination.
    let xi = varies
        .iter()
        .position(|v| v.key == "drive.frequency_hz")
        .unwrap_or(0);
    let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (r, f) in rows.iter().zip(&f_wing) {
        let (Some(x), Some(f)) = (num(&r.point.values[xi].1), *f) else {
            continue;
        };
        let label: Vec<String> = r
            .point
            .values
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != xi)
            .map(|(_, (k, v))| format!("{k}={v}"))
            .collect();
        let label = label.join(", ");
        match lines.iter_mut().find(|l| l.0 == label) {
            Some(l) => l.1.push((x, f)),
            None => lines.push((label, vec![(x, f)])),
        }
    }
    let key = &varies[xi].key;
    let (stem, title) = if key == "drive.frequency_hz" {
        (
            "resonance",
            "Resonance curve: wing speed against drive frequency".to_string(),
        )
    } else {
        ("f-wing", format!("Wing speed against {key}"))
    };
    written.extend(
        spinwing::plot::sweep::curve(&title, key, "f_wing (rev/s)", lines)
            .write(&out.join(stem))?,
    );
    let pts: Vec<(f64, f64)> = p_net
        .iter()
        .zip(&lift)
        .filter_map(|(p, l)| Some(((*p)?, (*l)?)))
        .collect();
    written.extend(spinwing::plot::sweep::lift_vs_power(&pts).write(&out.join("lift-vs-power"))?);
    if varies.len() == 2 {
        let xs: Vec<f64> = varies[1].values.iter().filter_map(|v| num(v)).collect();
        let ys: Vec<f64> = varies[0].values.iter().filter_map(|v| num(v)).collect();
        if xs.len() == varies[1].values.len() && ys.len() == varies[0].values.len() {
            for (metric, stem, title) in [
                ("f_wing_rev_s", "heatmap-f-wing", "f_wing (rev/s)"),
                (
                    "lift_to_power_g_per_w",
                    "heatmap-lift-to-power",
                    "lift-to-power (g/W)",
                ),
            ] {
                let col = column(rows, metric);
                let grid: Vec<Vec<Option<f64>>> = (0..ys.len())
                    .map(|iy| (0..xs.len()).map(|ix| col[iy * xs.len() + ix]).collect())
                    .collect();
                let png = spinwing::plot::sweep::heatmap_png(
                    title,
                    &xs,
                    &ys,
                    &varies[1].key,
                    &varies[0].key,
                    &grid,
                )?;
                let p = out.join(format!("{stem}.png"));
                write_bytes(&p, &png)?;
                written.push(p);
            }
        }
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
    let mut files = Vec::new();
    for p in &a.shards {
        let text = std::fs::read_to_string(p).map_err(|e| sweep::SweepError::Merge {
            file: p.display().to_string(),
            message: e.to_string(),
        })?;
        files.push((p.display().to_string(), text));
    }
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
    let base = a.run.load(&[])?;
    let model = a.run.model();
    base.check(model)?;
    ensure_parent(&a.out)?;
    let pb = progress_bar(0, "calibrate");
    pb.set_length(a.grid.pow(params.len() as u32) as u64 + 40);
    let fit = calibrate(
        &base,
        &params,
        &targets,
        &|r| r.simulate(model, &mut |_| {}),
        a.grid,
        &|| pb.inc(1),
    )?;
    pb.finish_and_clear();
    println!(
        "fit after {} model runs (cost ½Σr² = {:.3e}, relative residuals):",
        fit.evaluations, fit.cost
    );
    for (k, v, e) in &fit.params {
        let start = spinwing::study::metric_value_of_key(&base, k)
            .map(|s| format!(" (was {s})"))
            .unwrap_or_default();
        match e {
            Some(e) => println!("  {k} = {v:.6} ± {e:.3}{start}"),
            None => println!(
                "  {k} = {v:.6}{start} (uncertainty undetermined: as many targets as parameters)"
            ),
        }
    }
    println!("targets:");
    for (m, t, got) in &fit.residuals {
        println!(
            "  {m}: target {t}, model {got:.5} ({:+.3} %)",
            100.0 * (got - t) / t
        );
    }
    let mut text = format!(
        "# Written by `spinwing calibrate` from `{}`: fitted {} to {}.\n",
        a.run.robot.robot,
        fit.params
            .iter()
            .map(|(k, v, _)| format!("{k} = {v:.6}"))
            .collect::<Vec<_>>()
            .join(", "),
        fit.residuals
            .iter()
            .map(|(m, t, _)| format!("{m} = {t}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    text.push_str(&fit.robot.to_toml()?);
    write_bytes(&a.out, text.as_bytes())?;
    println!("wrote {}", a.out.display());
    Ok(())
}

/// Arguments of `scale`.
#[derive(Debug, clap::Args)]
pub struct ScaleArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Mass of the scaled robot relative to the original (2 → the paper's 260 mg, §IV).
    #[arg(long, default_value_t = 2.0)]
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
    let scaled = spinwing::study::scale::scale_robot(&base, a.mass_factor, a.voltage_exponent)?;
    ensure_dir(&a.out)?;
    let reduced = spinwing::trace::ModelKind::Reduced;
    let mb = base.metrics(&base.simulate(reduced, &mut |_| {})?);
    let ms = scaled.metrics(&scaled.simulate(reduced, &mut |_| {})?);
    let claim = mb.lift_to_power_g_per_w * (a.mass_factor * a.mass_factor).cbrt();
    let mut md = format!(
        "# Scaling the robot ×{} in mass (s = {:.4})\n\nScaling laws: see `src/study/scale.rs` (lengths s, masses s³, inertias s⁵, \
         stiffness s³, frequencies 1/s, resistance 1/s, voltage s^{}).\n\n| | original | scaled |\n|---|---|---|\n",
        a.mass_factor,
        a.mass_factor.cbrt(),
        a.voltage_exponent
    );
    type Get = fn(&spinwing::trace::Metrics, &spinwing::robot::Robot) -> f64;
    let rows: [(&str, Get); 8] = [
        ("total mass (mg)", |_, r| r.file.structure.total_mass_mg),
        ("drive frequency (Hz)", |_, r| r.file.drive.frequency_hz),
        ("f_wing (rev/s)", |m, _| m.f_wing_rev_s),
        ("lift (mN)", |m, _| m.lift_mn),
        ("P_net (mW)", |m, _| m.p_net_mw),
        ("P_mech (mW)", |m, _| m.p_mech_mw),
        ("θ_coil max (°)", |m, _| m.theta_coil_max_deg),
        ("lift-to-power (g/W)", |m, _| m.lift_to_power_g_per_w),
    ];
    for (name, f) in rows {
        md.push_str(&format!(
            "| {name} | {:.4} | {:.4} |\n",
            f(&mb, &base),
            f(&ms, &scaled)
        ));
    }
    md.push_str(&format!(
        "\nThe paper's claim (§IV): lift-to-power × (m²)^(1/3) = {:.3} g/W from the original's {:.3} g/W (the paper: 2.3 → 3.6). \
         The model gives {:.3} g/W.\n",
        claim, mb.lift_to_power_g_per_w, ms.lift_to_power_g_per_w
    ));
    print!("{md}");
    println!("scaled robot:\n{}", metrics_table(&ms));
    write_bytes(&a.out.join("scale.md"), md.as_bytes())?;
    write_bytes(
        &a.out.join("scaled-robot.toml"),
        scaled.to_toml()?.as_bytes(),
    )?;
    println!(
        "wrote {} and {}",
        a.out.join("scale.md").display(),
        a.out.join("scaled-robot.toml").display()
    );
    Ok(())
}
