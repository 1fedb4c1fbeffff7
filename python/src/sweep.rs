//! `spinwing.sweep`'s native half: the CLI's sweep (`spinwing sweep --vary …`) over the grid of
//! the given values, in parallel, returning its table (the Python half makes numpy arrays).

use crate::report::{command_error, PyReport};
use crate::robot::{model_of, PyRobot};
use crate::{errors, interrupt};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyString};
use spinwing::commands::sweep::{sweep, SweepSpec};
use spinwing::commands::Runner;
use spinwing::study::sweep::{self, Shard, Vary};
use std::path::PathBuf;

/// One swept key's values as the texts a `--vary key=…` would give: numbers as the CLI writes a
/// range's (`2:3.5:7` and `numpy.linspace(2, 3.5, 7)` give the same texts), strings as they are.
fn vary_of(key: &str, values: &Bound<'_, PyAny>) -> PyResult<Vary> {
    let mut texts = Vec::new();
    for v in values.try_iter().map_err(|_| {
        errors::bad(format!(
            "vary {key}: expected a sequence of values (a list or a numpy array)"
        ))
    })? {
        let v = v?;
        let text = if v.is_instance_of::<PyBool>() {
            if v.extract::<bool>()? {
                "true"
            } else {
                "false"
            }
            .to_string()
        } else if v.is_instance_of::<PyString>() {
            v.extract::<String>()?
        } else if let Ok(x) = v.extract::<f64>() {
            if !x.is_finite() {
                return Err(errors::bad(format!(
                    "vary {key}: {x} is not a finite number"
                )));
            }
            sweep::short(x)
        } else {
            return Err(errors::bad(format!(
                "vary {key}: expected numbers or strings, got {}",
                v.get_type().name()?
            )));
        };
        texts.push(text);
    }
    if texts.is_empty() {
        return Err(errors::bad(format!("vary {key}: empty list of values")));
    }
    Ok(Vary {
        key: spinwing::params::resolve_alias(key.trim()).to_string(),
        values: texts,
    })
}

/// What [`sweep_table`] returns: sweep.csv's header and rows (every cell as its text), which
/// rows meet `where`, the best row's position by `best`, and the contact check's rows (as
/// contact-check.csv's header and rows).
type SweepTable = (
    Vec<String>,
    Vec<Vec<String>>,
    Vec<bool>,
    Option<usize>,
    Option<(Vec<String>, Vec<Vec<String>>)>,
);

/// Runs the sweep; returns [`SweepTable`] and writes sweep.csv to `csv` if given. `where_` are
/// `--where` conditions (`lift_mg>133`), `best` is `--best` (`max:f_wing_rev_s`), `shard` is
/// `--shard I/N`, `contact_check` is `--contact-check N`.
#[pyfunction]
#[pyo3(signature = (robot, vary, model = "reduced", duration = None, csv = None, where_ = None, best = None, shard = None, contact_check = None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_table(
    py: Python<'_>,
    robot: &PyRobot,
    vary: Vec<(String, Bound<'_, PyAny>)>,
    model: &str,
    duration: Option<f64>,
    csv: Option<PathBuf>,
    where_: Option<Vec<String>>,
    best: Option<String>,
    shard: Option<String>,
    contact_check: Option<usize>,
) -> PyResult<SweepTable> {
    use spinwing::study::select::{Condition, Goal};
    let varies: Vec<Vary> = vary
        .iter()
        .map(|(k, v)| vary_of(k, v))
        .collect::<PyResult<_>>()?;
    if varies.is_empty() {
        return Err(errors::bad("vary: give at least one key and its values"));
    }
    let conditions: Vec<Condition> = where_
        .unwrap_or_default()
        .iter()
        .map(|c| Condition::parse(c))
        .collect::<Result<_, _>>()
        .map_err(|e| errors::sweep(&e))?;
    let goal = best
        .as_deref()
        .map(Goal::parse)
        .transpose()
        .map_err(|e| errors::sweep(&e))?;
    let shard = shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(|e| errors::sweep(&e))?
        .unwrap_or_else(Shard::all);
    let spec = SweepSpec {
        varies,
        shard,
        conditions,
        goal,
        contact_check,
        args: &spinwing::params::PYTHON_ARGS,
    };
    spec.check().map_err(|e| command_error(&e))?;
    let model = model_of(model)?;
    let base = robot.with_duration(duration)?;
    base.check(model).map_err(|e| errors::sim(&e))?;
    if let Some(p) = &csv {
        spinwing::output::check_file(p).map_err(|e| errors::output(&e))?;
    }
    let s = spec.clone();
    let swept = interrupt::run(py, move |stop| {
        let report = PyReport::new(stop);
        sweep(&Runner::new(&report), &base, model, &s, None)
    })?
    .map_err(|e| command_error(&e))?;
    // `spinwing.sweep` (python/spinwing/__init__.py) wraps this: the warning is its caller's.
    errors::warn_all_at(py, &swept.warnings, 2)?;
    if let Some(p) = &csv {
        spinwing::output::ensure_parent(p).map_err(|e| errors::output(&e))?;
        spinwing::output::write_bytes(p, swept.csv.as_bytes()).map_err(|e| errors::output(&e))?;
    }
    // The table as the CSV has it, parsed back with the CSV's own reader (so quoting is undone
    // exactly as `sweep-merge` undoes it).
    let (header, table) = table_of(&swept.csv);
    let checked = swept.checked_csv.as_deref().map(table_of);
    Ok((
        header,
        table,
        swept.selection.passes,
        swept.selection.best,
        checked,
    ))
}

/// A CSV's header and rows (its `#` lines left out), each cell as its text.
fn table_of(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().map(sweep::csv_cells).unwrap_or_default();
    (header, lines.map(sweep::csv_cells).collect())
}

/// Joins the shard CSVs of one sweep (`paths`) into the CSV the unsharded sweep writes, as
/// `spinwing sweep-merge`; writes it to `out` if given and returns its text.
#[pyfunction]
#[pyo3(signature = (paths, out = None))]
pub fn sweep_merge(paths: Vec<PathBuf>, out: Option<PathBuf>) -> PyResult<String> {
    let mut files = Vec::new();
    for p in &paths {
        let text =
            std::fs::read_to_string(p).map_err(|e| errors::bad(format!("{}: {e}", p.display())))?;
        files.push((p.display().to_string(), text));
    }
    if let Some(o) = &out {
        let target = std::fs::canonicalize(o).ok();
        if target.is_some()
            && paths
                .iter()
                .any(|p| std::fs::canonicalize(p).ok() == target)
        {
            return Err(errors::bad(format!(
                "out {} is one of the shards being merged: choose another file",
                o.display()
            )));
        }
        spinwing::output::check_file(o).map_err(|e| errors::output(&e))?;
    }
    let merged = sweep::merge(&files).map_err(|e| errors::sweep(&e))?;
    if let Some(o) = &out {
        spinwing::output::ensure_parent(o).map_err(|e| errors::output(&e))?;
        spinwing::output::write_bytes(o, merged.as_bytes()).map_err(|e| errors::output(&e))?;
    }
    Ok(merged)
}
