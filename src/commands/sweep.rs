//! `sweep`: the grid of `--vary` values (or a shard of it) in parallel → sweep.csv and its plots,
//! the points that meet `--where`, the best by `--best`, and a chosen few re-run with the full
//! contact ratchet (`--contact-check`).

use super::{CommandError, Runner};
use crate::output::FileSet;
use crate::params::ArgNames;
use crate::robot::Robot;
use crate::study::contact_check::{self, Checked};
use crate::study::select::{point_warnings, select, Condition, Goal, Selection};
use crate::study::sweep::{self, Row, Shard, Vary};
use crate::trace::ModelKind;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The most points `--contact-check` re-runs (each is tens of seconds of the contact ratchet).
pub const MAX_CONTACT_CHECK: usize = 20;

/// What to sweep and what to pick out of it.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// The swept keys and their values (the grid is their product).
    pub varies: Vec<Vary>,
    /// The slice of the grid to run.
    pub shard: Shard,
    /// Constraints every chosen point meets.
    pub conditions: Vec<Condition>,
    /// The metric to make largest or smallest among the points that meet them.
    pub goal: Option<Goal>,
    /// How many chosen points to run again with the contact ratchet (1 to
    /// [`MAX_CONTACT_CHECK`]).
    pub contact_check: Option<usize>,
    /// How the caller's front end names the arguments (for messages).
    pub args: &'static ArgNames,
}

/// What the sweep found and wrote.
#[derive(Debug, Clone)]
pub struct Swept {
    /// Every point of the shard, in grid order.
    pub rows: Vec<Row>,
    /// Which rows meet the constraints, and the best.
    pub selection: Selection,
    /// The contact check's points, when asked for.
    pub checked: Option<Vec<Checked>>,
    /// The sweep's CSV (sweep.csv, or the shard's file), provenance comment first.
    pub csv: String,
    /// The contact check's CSV (contact-check.csv), when asked for.
    pub checked_csv: Option<String>,
    /// The warned points, as the front ends say them before the summary.
    pub warnings: Vec<String>,
    /// Seconds the sweep's points took.
    pub seconds: f64,
    /// The files written (the CSV, the plots of a whole grid, contact-check.csv), when an
    /// output folder was given.
    pub written: Vec<PathBuf>,
}

impl SweepSpec {
    /// Checks the contact check against the shard and every point's parameters (a bad key or
    /// value fails before any work).
    pub fn check(&self) -> Result<(), CommandError> {
        let n = self.args;
        if self.contact_check == Some(0)
            || self.contact_check.is_some_and(|c| c > MAX_CONTACT_CHECK)
        {
            return Err(CommandError::Input(format!(
                "{}: 1 to {MAX_CONTACT_CHECK} points (each runs the contact ratchet: tens of \
                 seconds)",
                n.contact_check
            )));
        }
        if self.contact_check.is_some() && self.shard.count != 1 {
            return Err(CommandError::Input(format!(
                "{} needs the whole grid: leave out {}, or check the merged sweep's points with \
                 the contact ratchet (ratchet.kind = \"contact\", rigid model)",
                n.contact_check, n.shard
            )));
        }
        sweep::check_grid(&self.varies).map_err(CommandError::Sweep)
    }

    /// The sweep's file name: sweep.csv, or the shard's `sweep-shard-I-of-N.csv`.
    #[must_use]
    pub fn file_name(&self) -> String {
        if self.shard.count == 1 {
            "sweep.csv".to_string()
        } else {
            format!(
                "sweep-shard-{}-of-{}.csv",
                self.shard.index, self.shard.count
            )
        }
    }
}

/// Runs `spec`'s points of `base` with `model` in parallel and, when `out` is given, writes the
/// CSV there with (for a whole grid) its plots and the contact check. A sweep whose every
/// point failed is refused (each fails on its own parameters), nothing written.
pub fn sweep(
    runner: &Runner<'_>,
    base: &Robot,
    model: ModelKind,
    spec: &SweepSpec,
    out: Option<&Path>,
) -> Result<Swept, CommandError> {
    spec.check()?;
    super::check_run(base, model, out)?;
    let report = runner.report();
    let n_points = sweep::grid(&spec.varies)
        .iter()
        .filter(|p| p.index % spec.shard.count == spec.shard.index)
        .count() as u64;
    let done = AtomicU64::new(0);
    let started = std::time::Instant::now();
    let rows = sweep::run(
        base,
        &spec.varies,
        spec.shard,
        &|r| r.simulate(model, &mut |_| report.poll()),
        &|| report.progress("sweep", done.fetch_add(1, Ordering::Relaxed) + 1, n_points),
    )?;
    report.finished("sweep");
    let seconds = started.elapsed().as_secs_f64();
    if rows.iter().all(|r| r.status != "ok") && !rows.is_empty() {
        return Err(CommandError::Input(format!(
            "every point of the sweep failed (the first: {}); nothing written",
            rows[0].status
        )));
    }
    let comment = sweep::csv_header_comment(&base.provenance(model), &spec.varies, spec.shard);
    let mut text = Vec::new();
    sweep::write_csv(&comment, &spec.varies, &rows, &mut text).map_err(|source| {
        crate::output::OutputError::Write {
            path: spec.file_name(),
            source,
        }
    })?;
    let csv = String::from_utf8_lossy(&text).into_owned();
    let selection = select(&rows, &spec.conditions, spec.goal.as_ref());
    let checked = match spec.contact_check {
        Some(n) => {
            let picked = contact_check::pick(&rows, &selection, spec.goal.as_ref(), n);
            let total = picked.len() as u64;
            let mut i = 0;
            let checked = contact_check::run(base, model, &rows, &picked, &mut || {
                i += 1;
                report.progress("contact check", i, total);
            })?;
            report.finished("contact check");
            Some(checked)
        }
        None => None,
    };
    let checked_csv = checked.as_ref().map(|c| contact_check::csv(&comment, c));
    let mut written = Vec::new();
    if let Some(dir) = out {
        let mut set = FileSet::begin(dir)?;
        written.push(set.write_bytes(&spec.file_name(), csv.as_bytes())?);
        if spec.shard.count == 1 {
            let caption = format!(
                "{}; {}",
                base.provenance(model).summary(),
                spec.varies
                    .iter()
                    .map(|v| format!("--vary {}={}", v.key, v.values.join(",")))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
            written.extend(crate::plot::sweep::write_plots(
                &mut set,
                &caption,
                &spec.varies,
                &rows,
                &selection,
            )?);
        }
        if let Some(c) = &checked_csv {
            written.push(set.write_bytes("contact-check.csv", c.as_bytes())?);
        }
        set.commit()?;
    }
    Ok(Swept {
        warnings: point_warnings(&rows),
        rows,
        selection,
        checked,
        csv,
        checked_csv,
        seconds,
        written,
    })
}

impl Swept {
    /// What the command line prints after the warnings: the points run, those that meet
    /// `conditions` (as the user wrote them), the best point's key metrics and the contact
    /// check's table.
    #[must_use]
    pub fn summary(
        &self,
        model: ModelKind,
        spec: &SweepSpec,
        conditions_text: &[String],
    ) -> String {
        let rows = &self.rows;
        let failed = rows.iter().filter(|r| r.status != "ok").count();
        let mut s = format!(
            "{} point{} ({} failed) with the {model} model in {:.2} s on {} threads\n",
            rows.len(),
            if rows.len() == 1 { "" } else { "s" },
            failed,
            self.seconds,
            rayon::current_num_threads()
        );
        if !spec.conditions.is_empty() {
            s += &format!(
                "{} of {} points meet {}\n",
                self.selection.passes.iter().filter(|&&p| p).count(),
                rows.len(),
                conditions_text.join(" and ")
            );
        }
        if let Some(g) = &spec.goal {
            s += &best_text(rows, self.selection.best, g, &spec.conditions);
        }
        if let Some(c) = &self.checked {
            if c.is_empty() {
                s += "contact check: no finished point meets the constraints\n";
            } else {
                s += &contact_check::table(c);
            }
        }
        s
    }
}

/// The best point by `goal` and its key metrics (those of the goal, the constraints and the
/// lift-to-power trade), or that none meets the constraints.
fn best_text(rows: &[Row], best: Option<usize>, goal: &Goal, conditions: &[Condition]) -> String {
    let Some(i) = best else {
        return "best: no point meets the constraints\n".into();
    };
    let r = &rows[i];
    let mut s = format!(
        "best ({} {}): point {} with {}\n",
        match goal {
            Goal::Max(_) => "largest",
            Goal::Min(_) => "smallest",
        },
        goal.metric(),
        r.point.index,
        r.point.overrides().join(" ")
    );
    for (k, v) in r.metrics.iter().filter(|(k, _)| {
        k == goal.metric()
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
        s += &format!("  {k} = {v}\n");
    }
    s
}
