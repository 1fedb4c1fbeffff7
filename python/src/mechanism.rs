//! `spinwing.ratchet_study` and `spinwing.lockin`: the contact ratchet's studies, as
//! `spinwing ratchet` and `spinwing lockin` run and write them.

use crate::report::{command_error, PyReport};
use crate::robot::PyRobot;
use crate::{errors, interrupt};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use spinwing::commands::studies::{lockin_study as lockin_run, ratchet_study as ratchet_run};
use spinwing::commands::Runner;
use spinwing::study::lockin;
use spinwing::trace::Metrics;
use std::path::PathBuf;

/// A run's metrics as a dict (metrics.json's), or `None` with its error.
fn metrics_or_none<'py>(
    py: Python<'py>,
    result: &Result<Metrics, String>,
) -> PyResult<(Bound<'py, PyAny>, String)> {
    match result {
        Ok(m) => {
            let text = serde_json::to_string(m)
                .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
            Ok((
                py.import("json")?.call_method1("loads", (text,))?,
                "ok".into(),
            ))
        }
        Err(e) => Ok((py.None().into_bound(py), e.clone())),
    }
}

/// The contact ratchet's studies (§II-E), as ``spinwing ratchet``: the ideal clutch, the
/// paper's ratchet, staggered tooth counts and the reference's 2 mm / 6-beam design, each run
/// from rest with the rigid model for ``duration`` s (default: the robot file's; the contact
/// ratchet settles in ≈ 1.4 s), in parallel. Returns a dict: ``markdown`` (ratchet.md's text)
/// and ``cases`` (one dict a case: ``name``, ``label``, ``overrides``, ``status`` — ``"ok"`` or
/// why it failed — and ``metrics``, metrics.json's dict or ``None``). ``out`` writes
/// ratchet.md, ratchet.csv, ratchet.png and ratchet.svg there, the CLI's bytes.
#[pyfunction]
#[pyo3(signature = (robot, duration = None, out = None))]
pub fn ratchet_study<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    duration: Option<f64>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = robot.with_duration(duration)?;
    let study = interrupt::run(py, move |stop| {
        let report = PyReport::new(stop);
        ratchet_run(&Runner::new(&report), &base, out.as_deref())
    })?
    .map_err(|e| command_error(&e))?;
    let (outcomes, md) = (study.outcomes, study.markdown);
    let cases = PyList::empty(py);
    for o in &outcomes {
        let d = PyDict::new(py);
        d.set_item("name", o.case.name)?;
        d.set_item("label", o.case.label)?;
        d.set_item("overrides", o.case.overrides.clone())?;
        let (metrics, status) = metrics_or_none(py, &o.result)?;
        d.set_item("status", status)?;
        d.set_item("metrics", metrics)?;
        cases.append(d)?;
    }
    let result = PyDict::new(py);
    result.set_item("markdown", md)?;
    result.set_item("cases", cases)?;
    Ok(result)
}

/// Why the contact ratchet behaves as it does, as ``spinwing lockin``: every drive voltage in
/// ``voltages`` (``(LO, HI, N)``: N evenly spaced volts, the CLI's ``--voltages LO:HI:N``) for
/// the ideal clutch, and × every tooth count in ``teeth`` for the toothed joint limit and the
/// contact ratchet, each from rest for ``duration`` s (rigid model), beside the catch-lock
/// speeds n·p·f_coil. Returns a dict: ``markdown`` (lockin.md's text) and ``points`` (one dict
/// a point with lockin.csv's columns — ``kind``, ``teeth``, ``voltage_v``, ``pitch_deg``,
/// ``lock_1_rev_s``, ``lock_n``, ``locked``, ``status`` — and ``metrics``, metrics.json's dict
/// or ``None``). ``out`` writes lockin.md, lockin.csv, lockin.png and lockin.svg there, the
/// CLI's bytes.
#[pyfunction]
#[pyo3(signature = (robot, voltages = (2.4, 3.4, 6), teeth = vec![20, 45], duration = None, out = None))]
pub fn lockin_study<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    voltages: (f64, f64, u32),
    teeth: Vec<u32>,
    duration: Option<f64>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let (lo, hi, n) = voltages;
    let volts = lockin::voltage_grid(lo, hi, n)
        .map_err(|why| errors::bad(format!("voltages ({lo}, {hi}, {n}): {why}")))?;
    if teeth.is_empty() || teeth.contains(&0) {
        return Err(errors::bad(
            "teeth: expected one or more tooth counts ≥ 1, e.g. [20, 45]",
        ));
    }
    let base = robot.with_duration(duration)?;
    let study = interrupt::run(py, move |stop| {
        let report = PyReport::new(stop);
        lockin_run(&Runner::new(&report), &base, &volts, &teeth, out.as_deref())
    })?
    .map_err(|e| command_error(&e))?;
    let (outcomes, md) = (study.outcomes, study.markdown);
    let list = PyList::empty(py);
    for o in &outcomes {
        let d = PyDict::new(py);
        d.set_item("kind", o.point.kind.name())?;
        d.set_item("teeth", o.point.teeth)?;
        d.set_item("voltage_v", o.point.voltage_v)?;
        d.set_item("pitch_deg", o.pitch_deg)?;
        d.set_item("lock_1_rev_s", o.lock_1_rev_s)?;
        d.set_item("lock_n", o.lock_n())?;
        d.set_item("locked", o.locked())?;
        let (metrics, status) = metrics_or_none(py, &o.result)?;
        d.set_item("status", status)?;
        d.set_item("metrics", metrics)?;
        list.append(d)?;
    }
    let result = PyDict::new(py);
    result.set_item("markdown", md)?;
    result.set_item("points", list)?;
    Ok(result)
}
