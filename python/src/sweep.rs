//! `spinwing.sweep`'s native half: the CLI's sweep (`spinwing sweep --vary …`) over the grid of
//! the given values, in parallel, returning its table (the Python half makes numpy arrays).

use crate::robot::{model_of, PyRobot};
use crate::{errors, interrupt};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyString};
use spinwing::robot::Robot;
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

/// Runs the sweep; returns `(header, rows)` of the CLI's sweep.csv (every cell as its text) and
/// writes that CSV to `csv` if given.
#[pyfunction]
#[pyo3(signature = (robot, vary, model = "reduced", duration = None, csv = None))]
#[allow(clippy::type_complexity)]
pub fn sweep_table(
    py: Python<'_>,
    robot: &PyRobot,
    vary: Vec<(String, Bound<'_, PyAny>)>,
    model: &str,
    duration: Option<f64>,
    csv: Option<PathBuf>,
) -> PyResult<(Vec<String>, Vec<Vec<String>>)> {
    let varies: Vec<Vary> = vary
        .iter()
        .map(|(k, v)| vary_of(k, v))
        .collect::<PyResult<_>>()?;
    if varies.is_empty() {
        return Err(errors::bad("vary: give at least one key and its values"));
    }
    sweep::check_grid(&varies).map_err(|e| errors::sweep(&e))?;
    let model = model_of(model)?;
    let base = robot.with_duration(duration)?;
    base.check(model).map_err(|e| errors::sim(&e))?;
    if let Some(p) = &csv {
        spinwing::output::check_file(p).map_err(|e| errors::output(&e))?;
    }
    let b = base.clone();
    let v = varies.clone();
    let rows = interrupt::run(py, move |stop| {
        sweep::run(
            &b,
            &v,
            Shard::all(),
            &|r: &Robot| r.simulate(model, &mut |_| stop.check()),
            &|| {},
        )
    })?
    .map_err(|e| errors::sweep(&e))?;
    if !rows.is_empty() && rows.iter().all(|r| r.status != "ok") {
        return Err(errors::bad(format!(
            "every point of the sweep failed (the first: {}); nothing written",
            rows[0].status
        )));
    }
    // `spinwing.sweep` (python/spinwing/__init__.py) wraps this: the warning is its caller's.
    errors::warn_all_at(py, &spinwing::study::select::point_warnings(&rows), 2)?;
    let comment = sweep::csv_header_comment(&base.provenance(model), &varies, Shard::all());
    let mut text = Vec::new();
    sweep::write_csv(&comment, &varies, &rows, &mut text)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    if let Some(p) = &csv {
        spinwing::output::ensure_parent(p).map_err(|e| errors::output(&e))?;
        spinwing::output::write_bytes(p, &text).map_err(|e| errors::output(&e))?;
    }
    // The table as the CSV has it, parsed back with the CSV's own reader (so quoting is undone
    // exactly as `sweep-merge` undoes it).
    let text = String::from_utf8_lossy(&text);
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().map(sweep::csv_cells).unwrap_or_default();
    let table = lines.map(sweep::csv_cells).collect();
    Ok((header, table))
}
