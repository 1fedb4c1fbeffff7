//! `calibrate`: fit robot-file keys so the model's metrics reach measured values
//! ([`crate::study::calibrate`]), then write the robot file with the fitted lines changed in
//! place — every other line, and every citation, as it was.

use super::{run_files::metrics_table, CommandError, Runner};
use crate::params::edit::{edit_text, Edit};
use crate::params::{fmt_value, resolve_alias, ArgNames};
use crate::robot::{Robot, RobotError};
use crate::study::calibrate::{calibrate as fit, relative_miss, FitParam, FitResult, Target};
use crate::study::metric_value_of_key;
use crate::trace::ModelKind;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// What to fit, to what, and how closely.
#[derive(Debug, Clone)]
pub struct CalibrateSpec {
    /// The fitted keys and their bounds.
    pub params: Vec<FitParam>,
    /// The metrics and their measured values.
    pub targets: Vec<Target>,
    /// Grid points per key of the first scan.
    pub grid: usize,
    /// How close (relative) every target must be reached for the file to be written.
    pub tolerance: f64,
    /// How the caller's front end names the arguments (for messages).
    pub args: &'static ArgNames,
}

/// A calibration that reached its targets.
#[derive(Debug, Clone)]
pub struct Calibrated {
    /// The fit: values, uncertainties, residuals, the fitted robot and its metrics.
    pub fit: FitResult,
    /// The report the command line prints: the fitted values, the targets, the fitted robot.
    pub report: String,
    /// The fitted robot file's text.
    pub text: String,
    /// Where it was written, when asked.
    pub written: Option<PathBuf>,
}

/// Fits `spec` on `base` with `model` and, when `out` is given, writes the fitted robot file
/// there: `source`, the text of the file `base` was loaded from, with the fitted lines changed
/// (its text checked to load back first). A fit that misses a target by more than the
/// tolerance writes nothing: [`CommandError::NotReached`] carries the report.
pub fn calibrate(
    runner: &Runner<'_>,
    base: &Robot,
    source: &str,
    model: ModelKind,
    spec: &CalibrateSpec,
    out: Option<&Path>,
) -> Result<Calibrated, CommandError> {
    let a = spec.args;
    crate::study::calibrate::check_settings(a.grid, spec.grid, a.tolerance, spec.tolerance)
        .map_err(CommandError::Input)?;
    base.check(model)?;
    if let Some(p) = out {
        crate::output::check_file(p)?;
    }
    let report = runner.report();
    let total = (spec.grid as u64)
        .saturating_pow(spec.params.len() as u32)
        .min(400)
        + 40;
    let done = AtomicU64::new(0);
    let result = fit(
        base,
        &spec.params,
        &spec.targets,
        &|r| r.simulate(model, &mut |_| report.poll()),
        spec.grid,
        &|| report.progress("calibrate", done.fetch_add(1, Ordering::Relaxed) + 1, total),
    )?;
    report.finished("calibrate");
    let text_report = report_text(base, &result);
    let missed = result.missed(spec.tolerance);
    if !missed.is_empty() {
        return Err(CommandError::NotReached {
            message: format!(
                "calibrate did not reach its targets within {} {} ({}): nothing written{}; widen \
                 the {} bounds, fit another key, or check that the target is reachable",
                a.tolerance,
                spec.tolerance,
                missed.join(", "),
                out.map_or(String::new(), |p| format!(" to {}", p.display())),
                a.fit
            ),
            report: text_report,
        });
    }
    let text = fitted_file(base, source, model, &result)?;
    if let Some(p) = out {
        // What is written must load back as the fitted robot.
        Robot::from_toml(&p.display().to_string(), &text, &[])?;
        crate::output::ensure_parent(p)?;
        crate::output::write_bytes(p, text.as_bytes())?;
    }
    Ok(Calibrated {
        fit: result,
        report: text_report,
        text,
        written: out.map(Path::to_path_buf),
    })
}

/// The fitted values (with their uncertainty and what they were), the targets against what
/// the model reached, and the fitted robot's metrics.
fn report_text(base: &Robot, fit: &FitResult) -> String {
    let mut report = String::new();
    let was = |k: &str| metric_value_of_key(base, k).unwrap_or_default();
    let _ = writeln!(
        report,
        "fit after {} model runs (cost ½Σr² = {:.3e}, relative residuals):",
        fit.evaluations, fit.cost
    );
    for (k, v, e) in &fit.params {
        let _ = match e {
            Some(e) => writeln!(
                report,
                "  {k} = {} ± {e:.3} (was {})",
                fmt_value(*v),
                was(k)
            ),
            None => writeln!(
                report,
                "  {k} = {} (was {}; uncertainty undetermined: as many targets as parameters)",
                fmt_value(*v),
                was(k)
            ),
        };
    }
    let _ = writeln!(report, "targets:");
    for (m, t, got) in &fit.residuals {
        let _ = writeln!(
            report,
            "  {m}: target {}, model {got:.5} ({:+.3} %)",
            fmt_value(*t),
            100.0 * relative_miss(*t, *got)
        );
    }
    let _ = writeln!(report, "the fitted robot:");
    report + &metrics_table(&fit.metrics)
}

/// `source`, the robot file `base` came from, with the fitted (and overridden) lines changed in
/// place, each marked FITTED or SET, under a header naming the fit.
fn fitted_file(
    base: &Robot,
    source: &str,
    model: ModelKind,
    fit: &FitResult,
) -> Result<String, CommandError> {
    let was = |k: &str| metric_value_of_key(base, k).unwrap_or_default();
    let targets_text = fit
        .residuals
        .iter()
        .map(|(m, t, _)| format!("{m} = {t}"))
        .collect::<Vec<_>>()
        .join(", ");
    let mut edits: Vec<Edit> = base
        .overrides
        .iter()
        .filter_map(|o| o.split_once('='))
        .map(|(k, v)| Edit {
            key: resolve_alias(k.trim()).to_string(),
            value: was(resolve_alias(k.trim())),
            note: format!("SET (--set {}={}) when calibrating", k.trim(), v.trim()),
        })
        .collect();
    for (k, v, _) in &fit.params {
        edits.retain(|e| e.key != *k);
        edits.push(Edit {
            key: k.clone(),
            value: fmt_value(*v),
            note: format!(
                "FITTED by spinwing calibrate to {targets_text} (was {})",
                was(k)
            ),
        });
    }
    let body = edit_text(source, &edits).map_err(RobotError::from)?;
    Ok(format!(
        "# Written by `spinwing calibrate` from `{}`: fitted {} to {targets_text} with the {} \
         model.\n# {}\n# Lines marked FITTED (or SET) changed; every other line is the source's.\n{body}",
        base.origin,
        fit.params
            .iter()
            .map(|(k, v, _)| format!("{k} = {}", fmt_value(*v)))
            .collect::<Vec<_>>()
            .join(", "),
        model,
        fit.metrics.provenance.summary(),
    ))
}
