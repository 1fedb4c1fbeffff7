//! `spinwing.calibrate`: the CLI's `spinwing calibrate` (least squares on model runs) from
//! Python, returning the fitted robot instead of writing a robot file.

use crate::errors::{self, Int};
use crate::interrupt;
use crate::report::{command_error, PyReport};
use crate::robot::{model_of, PyRobot};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spinwing::commands::calibrate::{calibrate as run_calibrate, CalibrateSpec};
use spinwing::commands::Runner;
use spinwing::study::calibrate::{CalibrateError, FitParam, Target};
use std::sync::Arc;

/// A calibration error as a Python exception: bad input `ValueError`, a model that failed
/// `RuntimeError`.
fn calibrate_error(e: &CalibrateError) -> PyErr {
    use spinwing::InputError;
    let text = errors::error_text(e);
    if e.is_input_error() {
        errors::bad(text)
    } else {
        pyo3::exceptions::PyRuntimeError::new_err(text)
    }
}

/// Fits robot-file keys so the model's metrics reach measured values, as ``spinwing calibrate``
/// does (a grid scan of ``grid`` points per key, then Levenberg–Marquardt).
///
/// ``fit`` maps each key (or the paper's symbol) to its ``(lo, hi)`` bounds; ``target`` maps
/// each metric of ``metrics.json`` to its measured value. Returns a dict: ``robot`` (the fitted
/// ``Robot``), ``params`` (key → ``(value, standard error or None)``), ``targets`` (metric →
/// ``(target, achieved)``), ``cost`` (½Σ relative residual²), ``evaluations`` (model runs) and
/// ``metrics`` (the fitted robot's, as ``metrics.json``). Raises ``ValueError`` when a target is
/// not reached within ``tolerance`` (relative), as the CLI then writes nothing.
#[pyfunction]
#[pyo3(signature = (robot, fit, target, model = "reduced", grid = Int(Some(21)),
    tolerance = 1e-3, out = None),
    text_signature = "(robot, fit, target, model='reduced', grid=21, tolerance=0.001, out=None)")]
#[allow(clippy::too_many_arguments)]
pub fn calibrate_fit<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    fit: Vec<(String, (f64, f64))>,
    target: Vec<(String, f64)>,
    model: &str,
    grid: Int,
    tolerance: f64,
    out: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    // A negative or enormous grid is refused in check_settings' words, naming the value given.
    let grid = match grid.within(0..=i64::MAX) {
        Some(n) => usize::try_from(n).unwrap_or(usize::MAX),
        None => {
            return Err(errors::bad(format!(
                "grid {grid}: expected at least 2 points per parameter (the scan is capped at \
                 about 400 runs in all)"
            )))
        }
    };
    spinwing::study::calibrate::check_settings("grid", grid, "tolerance", tolerance)
        .map_err(errors::bad)?;
    // Through the CLI's parsers, so bounds and metrics are checked and named as there (`{}`
    // of an f64 reads back as the same number).
    let params: Vec<FitParam> = fit
        .iter()
        .map(|(k, (lo, hi))| FitParam::parse(&format!("{k}={lo}:{hi}")))
        .collect::<Result<_, _>>()
        .map_err(|e| calibrate_error(&e))?;
    let targets: Vec<Target> = target
        .iter()
        .map(|(m, v)| Target::parse(&format!("{m}={v}")))
        .collect::<Result<_, _>>()
        .map_err(|e| calibrate_error(&e))?;
    let model = model_of(model)?;
    let spec = CalibrateSpec {
        params,
        targets,
        grid,
        tolerance,
        args: &spinwing::params::PYTHON_ARGS,
    };
    let base = robot.robot.clone();
    let source = robot.file_text()?;
    let result = interrupt::run(py, move |stop| {
        let report = PyReport::new(stop);
        run_calibrate(
            &Runner::new(&report),
            &base,
            &source,
            model,
            &spec,
            out.as_deref(),
        )
    })?
    .map_err(|e| command_error(&e))?;
    let text = result.text;
    let result = result.fit;
    let d = PyDict::new(py);
    let params = PyDict::new(py);
    for (k, v, e) in &result.params {
        params.set_item(k, (*v, *e))?;
    }
    let targets = PyDict::new(py);
    for (m, t, got) in &result.residuals {
        targets.set_item(m, (*t, *got))?;
    }
    let metrics = serde_json::to_string(&result.metrics)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    d.set_item("params", params)?;
    d.set_item("targets", targets)?;
    d.set_item("cost", result.cost)?;
    d.set_item("evaluations", result.evaluations)?;
    d.set_item(
        "metrics",
        py.import("json")?.call_method1("loads", (metrics,))?,
    )?;
    let fitted = PyRobot {
        source: robot.source.clone(),
        set: result.robot.overrides.clone(),
        robot: Arc::new(result.robot),
        text: robot.text.clone(),
    };
    d.set_item("robot", Py::new(py, fitted)?)?;
    d.set_item("text", text)?;
    Ok(d)
}
