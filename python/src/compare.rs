//! `spinwing.compare`: the reduced and the rigid-body model on one robot, as `spinwing compare`.

use crate::robot::PyRobot;
use crate::trace::PyTrace;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use spinwing::study::compare;
use spinwing::trace::ModelKind;

/// Runs both models on ``robot`` (``duration`` seconds, or the file's) as ``spinwing compare``
/// does and returns a dict: ``rows`` (one dict per metric of compare.csv: ``metric``,
/// ``reduced``, ``rigid``, ``difference``, ``relative`` — ``None`` where a relative difference
/// means nothing), ``reduced`` and ``rigid`` (the two ``Trace``s) and ``markdown`` (compare.md's
/// text). A robot with the mechanism (``ratchet.kind`` ``"compliant"`` or ``"contact"``) gets
/// the third run ``spinwing compare`` makes, the rigid model with the other mechanism: its
/// ``Trace`` as ``third`` and, in each row, ``third``, ``third_difference`` and
/// ``third_relative`` (differences from the reduced model).
#[pyfunction]
#[pyo3(signature = (robot, duration = None))]
pub fn compare_models<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    duration: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let run_robot = robot.with_duration(duration)?;
    // Both checked before either runs, as the CLI checks the rigid model's settings first.
    run_robot
        .check(ModelKind::Rigid)
        .map_err(|e| crate::errors::sim(&e))?;
    let third_robot = match compare::third_kind(run_robot.file.ratchet.kind) {
        Some(kind) => {
            let r = run_robot
                .with_overrides(&[format!("ratchet.kind={}", kind.name())])
                .map_err(|e| crate::errors::robot("the third run's robot", &e))?;
            r.check(ModelKind::Rigid)
                .map_err(|e| crate::errors::sim(&e))?;
            Some(r)
        }
        None => None,
    };
    let reduced = PyTrace::run(py, run_robot.clone(), ModelKind::Reduced)?;
    let rigid = PyTrace::run(py, run_robot, ModelKind::Rigid)?;
    let third = match third_robot {
        Some(r) => Some(PyTrace::run(py, std::sync::Arc::new(r), ModelKind::Rigid)?),
        None => None,
    };
    let (ma, mb) = (reduced.metrics_checked()?, rigid.metrics_checked()?);
    let mc = match &third {
        Some(t) => Some(t.metrics_checked()?),
        None => None,
    };
    let rows = compare::rows3(ma, mb, mc);
    let list = PyList::empty(py);
    for r in &rows {
        let row = PyDict::new(py);
        row.set_item("metric", r.metric)?;
        row.set_item("reduced", r.reduced)?;
        row.set_item("rigid", r.rigid)?;
        row.set_item("difference", r.difference())?;
        row.set_item("relative", r.relative())?;
        if mc.is_some() {
            row.set_item("third", r.third)?;
            row.set_item("third_difference", r.third_difference())?;
            row.set_item("third_relative", r.third_relative())?;
        }
        list.append(row)?;
    }
    let markdown = spinwing::units::tidy_negative_zeros(&compare::markdown3(ma, mb, mc, &rows));
    let out = PyDict::new(py);
    out.set_item("rows", list)?;
    out.set_item("markdown", markdown)?;
    out.set_item("reduced", Py::new(py, reduced)?)?;
    out.set_item("rigid", Py::new(py, rigid)?)?;
    if let Some(t) = third {
        out.set_item("third", Py::new(py, t)?)?;
    }
    Ok(out)
}
