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
/// overrides keys of the calibrated, the printed and the mechanism robot, as ``--set`` does;
/// ``mechanism=False`` leaves out the mechanism's rows (``--no-mechanism``: its contact-ratchet
/// run takes about a minute).
#[pyfunction]
#[pyo3(signature = (set = None, mechanism = true))]
pub fn paper<'py>(
    py: Python<'py>,
    set: Option<&Bound<'_, PyDict>>,
    mechanism: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let set = overrides_of(set)?;
    let cal = PyRobot::load("calibrated", set.clone())?.robot;
    let printed = PyRobot::load("printed", set.clone())?.robot;
    let mech = if mechanism {
        Some(PyRobot::load("mechanism", set)?.robot)
    } else {
        None
    };
    let scaled = spinwing::study::scale::scale_robot(&cal, 2.0, 0.0)
        .map_err(|e| errors::robot("scaling the calibrated robot", &e))?;
    let rows = interrupt::run(py, move |stop| {
        let (mut rows, mc) = spinwing::paper::run(&cal, &printed, &scaled, &|r: &Robot| {
            r.simulate(ModelKind::Reduced, &mut |_| stop.check())
        })?;
        if let Some(mech) = &mech {
            let t = mech.simulate(ModelKind::Rigid, &mut |_| stop.check())?;
            let mm = mech.metrics(&t)?;
            rows.extend(spinwing::paper::mechanism_rows(
                &mc,
                &mm,
                mech.file.structure.max_coil_angle_deg,
            ));
        }
        Ok::<_, spinwing::robot::SimError>(rows)
    })?
    .map_err(|e| errors::sim(&e))?;
    let text = serde_json::to_string(&rows)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}
