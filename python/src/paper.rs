//! `spinwing.paper`: every number in the paper's text beside spinwing's, as `spinwing paper`
//! writes them to paper.json.

use crate::robot::{overrides_of, PyRobot};
use crate::{errors, interrupt};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spinwing::robot::Robot;
use spinwing::trace::ModelKind;

/// The paper's table as ``spinwing paper`` makes it: a list of dicts (``quantity``,
/// ``section``, ``paper``, ``spinwing``, ``verdict``, ``note``), exactly ``paper.json``. ``set``
/// overrides keys of both the calibrated and the printed robot, as ``--set`` does.
#[pyfunction]
#[pyo3(signature = (set = None))]
pub fn paper<'py>(py: Python<'py>, set: Option<&Bound<'_, PyDict>>) -> PyResult<Bound<'py, PyAny>> {
    let set = overrides_of(set)?;
    let cal = PyRobot::load("calibrated", set.clone())?.robot;
    let printed = PyRobot::load("printed", set)?.robot;
    let scaled = spinwing::study::scale::scale_robot(&cal, 2.0, 0.0)
        .map_err(|e| errors::robot("scaling the calibrated robot", &e))?;
    let (rows, _) = interrupt::run(py, move |stop| {
        spinwing::paper::run(&cal, &printed, &scaled, &|r: &Robot| {
            r.simulate(ModelKind::Reduced, &mut |_| stop.check())
        })
    })?
    .map_err(|e| errors::sim(&e))?;
    let text = serde_json::to_string(&rows)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}
