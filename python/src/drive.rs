//! `spinwing.resonance`, `spinwing.control`, `spinwing.hover` and `spinwing.keys`: the
//! resonance search, the closed loops and the robot file's keys, as `spinwing resonance`,
//! `spinwing control`, `spinwing hover` and `spinwing keys` give them.

use crate::robot::{model_of, PyRobot};
use crate::trace::PyTrace;
use crate::{errors, interrupt};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use spinwing::study::resonance;

/// Steps the drive frequency from ``from_`` to ``to`` Hz in steps of ``step`` Hz, each point
/// run from rest (in parallel), as ``spinwing resonance``; returns a dict: ``drive_hz`` and
/// every column of resonance.csv as float64 arrays (NaN where a point failed), ``status``
/// (``"ok"`` or why), ``coil`` and ``f_wing`` (the peaks: ``drive_hz``, ``value``,
/// ``at_edge``; ``None`` if no point ran), ``summary`` (the text the CLI prints); ``csv``
/// writes resonance.csv.
#[pyfunction]
#[pyo3(signature = (robot, from_ = 480.0, to = 530.0, step = 1.0, model = "reduced", duration = None, csv = None))]
#[allow(clippy::too_many_arguments)]
pub fn resonance_search<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    from_: f64,
    to: f64,
    step: f64,
    model: &str,
    duration: Option<f64>,
    csv: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = model_of(model)?;
    let freqs = resonance::frequencies(from_, to, step)
        .map_err(|e| errors::bad(format!("from_ {from_}, to {to}, step {step}: {e}")))?;
    let r = robot.with_duration(duration)?;
    r.check(model).map_err(|e| errors::sim(&e))?;
    if let Some(p) = &csv {
        spinwing::output::check_file(p).map_err(|e| errors::output(&e))?;
    }
    let rr = r.clone();
    let found = interrupt::run_here(py, move |_| resonance::run(&rr, model, &freqs, &|| {}))?
        .map_err(|e| errors::sim(&e))?;
    let out = PyDict::new(py);
    let col = |f: &dyn Fn(&spinwing::trace::Metrics) -> f64| -> Vec<f64> {
        found
            .points
            .iter()
            .map(|p| p.result.as_ref().map_or(f64::NAN, f))
            .collect()
    };
    out.set_item(
        "drive_hz",
        PyArray1::from_vec(py, found.points.iter().map(|p| p.drive_hz).collect()),
    )?;
    out.set_item(
        "coil_frequency_hz",
        PyArray1::from_vec(py, col(&|m| m.coil_frequency_hz)),
    )?;
    out.set_item(
        "theta_coil_abs_max_deg",
        PyArray1::from_vec(py, col(&|m| m.theta_coil_abs_max_deg)),
    )?;
    out.set_item(
        "f_wing_rev_s",
        PyArray1::from_vec(py, col(&|m| m.f_wing_rev_s)),
    )?;
    out.set_item("lift_mg", PyArray1::from_vec(py, col(&|m| m.lift_mg)))?;
    out.set_item("p_net_mw", PyArray1::from_vec(py, col(&|m| m.p_net_mw)))?;
    out.set_item(
        "lift_to_power_g_per_w",
        PyArray1::from_vec(py, col(&|m| m.lift_to_power_g_per_w)),
    )?;
    let status: Vec<String> = found
        .points
        .iter()
        .map(|p| match &p.result {
            Ok(_) => "ok".to_string(),
            Err(e) => e.clone(),
        })
        .collect();
    out.set_item("status", PyList::new(py, status)?)?;
    for (name, peak) in [("coil", found.coil), ("f_wing", found.f_wing)] {
        match peak {
            Some(p) => {
                let d = PyDict::new(py);
                d.set_item("drive_hz", p.drive_hz)?;
                d.set_item("value", p.value)?;
                d.set_item("at_edge", p.at_edge)?;
                out.set_item(name, d)?;
            }
            None => out.set_item(name, py.None())?,
        }
    }
    out.set_item("summary", found.summary())?;
    if let Some(p) = csv {
        let text = found.csv(&r.provenance(model).comment_lines());
        spinwing::output::write_atomic(&p, |w| w.write_all(text.as_bytes()))
            .map_err(|e| errors::output(&e))?;
    }
    Ok(out)
}

/// Holds f_wing at ``[control]``'s target with the PI loop of ``spinwing control`` (its gains
/// the robot file's ``control.*`` keys: ``Robot(set={"control.target_f_wing_rev_s": 35})``);
/// returns a dict: ``t_s``, ``f_wing_rev_s``, ``target_rev_s``, ``voltage_v``,
/// ``theta_coil_abs_max_deg`` (control.csv's columns, float64 arrays), ``summary`` (``settle_s``
/// or ``None``, ``overshoot_rev_s``, ``final_f_wing_rev_s``, ``final_voltage_v``,
/// ``saturated_fraction``) and ``trace`` (the run's :class:`Trace`).
#[pyfunction]
#[pyo3(signature = (robot, model = "reduced", duration = None))]
pub fn control<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    model: &str,
    duration: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = model_of(model)?;
    let r = robot.with_duration(duration)?;
    r.check(model).map_err(|e| errors::sim(&e))?;
    let rr = r.clone();
    let run = interrupt::run_here(py, move |poll| {
        spinwing::sim::control::hold_f_wing(&rr, model, &mut |_| poll())
    })?
    .map_err(|e| step_error(&e))?;
    let out = PyDict::new(py);
    let col = |f: &dyn Fn(&spinwing::sim::control::ControlRow) -> f64| {
        PyArray1::from_vec(py, run.rows.iter().map(f).collect())
    };
    out.set_item("t_s", col(&|x| x.t_s))?;
    out.set_item("f_wing_rev_s", col(&|x| x.f_wing_rev_s))?;
    out.set_item("target_rev_s", col(&|x| x.target_rev_s))?;
    out.set_item("voltage_v", col(&|x| x.voltage_v))?;
    out.set_item("theta_coil_abs_max_deg", col(&|x| x.theta_coil_abs_max_deg))?;
    let s = &run.summary;
    let d = PyDict::new(py);
    d.set_item("target_rev_s", s.target_rev_s)?;
    d.set_item("settle_s", s.settle_s)?;
    d.set_item("overshoot_rev_s", s.overshoot_rev_s)?;
    d.set_item("final_f_wing_rev_s", s.final_f_wing_rev_s)?;
    d.set_item("final_voltage_v", s.final_voltage_v)?;
    d.set_item("saturated_fraction", s.saturated_fraction)?;
    out.set_item("summary", d)?;
    out.set_item("trace", Py::new(py, PyTrace::new(r, run.trace))?)?;
    Ok(out)
}

/// Holds the free robot at ``[hover]``'s target height with the cascade of ``spinwing hover``
/// (height → wing speed → drive voltage, gravity fed forward; the rigid model, with
/// ``flight.mode`` set to ``"free"``; gains the ``hover.*`` keys); returns a dict of hover.csv's
/// columns (float64 arrays: ``t_s``, ``height_mm``, ``target_mm``, ``reference_mm``,
/// ``climb_m_per_s``,
/// ``accel_cmd_m_per_s2``, ``f_cmd_rev_s``, ``f_wing_rev_s``, ``voltage_v``,
/// ``yaw_rate_rev_s``, ``lift_to_weight``, ``on_table``), ``summary`` (the CLI's numbers by
/// name) and ``trace`` (the run's :class:`Trace`, whose ``flight()`` is flight.csv).
#[pyfunction]
#[pyo3(signature = (robot, duration = None))]
pub fn hover<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    duration: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut extra = Vec::new();
    if let Some(d) = duration {
        extra.push(crate::robot::duration_override(
            "duration (simulation.duration_s)",
            d,
            true,
        )?);
    }
    extra.push("flight.mode=free".to_string());
    let r = robot.with_extra(&extra)?;
    let model = spinwing::trace::ModelKind::Rigid;
    r.check(model).map_err(|e| errors::sim(&e))?;
    let rr = r.clone();
    let run = interrupt::run_here(py, move |poll| {
        spinwing::sim::hover::hold_height(&rr, &mut |_| poll())
    })?
    .map_err(|e| step_error(&e))?;
    let out = PyDict::new(py);
    let col = |f: &dyn Fn(&spinwing::sim::hover::HoverRow) -> f64| {
        PyArray1::from_vec(py, run.rows.iter().map(f).collect())
    };
    out.set_item("t_s", col(&|x| x.t_s))?;
    out.set_item("height_mm", col(&|x| x.height_mm))?;
    out.set_item("target_mm", col(&|x| x.target_mm))?;
    out.set_item("reference_mm", col(&|x| x.reference_mm))?;
    out.set_item("climb_m_per_s", col(&|x| x.climb_m_per_s))?;
    out.set_item("accel_cmd_m_per_s2", col(&|x| x.accel_cmd_m_per_s2))?;
    out.set_item("f_cmd_rev_s", col(&|x| x.f_cmd_rev_s))?;
    out.set_item("f_wing_rev_s", col(&|x| x.f_wing_rev_s))?;
    out.set_item("voltage_v", col(&|x| x.voltage_v))?;
    out.set_item("yaw_rate_rev_s", col(&|x| x.yaw_rate_rev_s))?;
    out.set_item("lift_to_weight", col(&|x| x.lift_to_weight))?;
    out.set_item("on_table", col(&|x| x.on_table))?;
    let s = &run.summary;
    let d = PyDict::new(py);
    d.set_item("target_height_mm", s.target_height_mm)?;
    d.set_item("hover_f_wing_rev_s", s.hover_f_wing_rev_s)?;
    d.set_item("rotor_time_constant_s", s.rotor_time_constant_s)?;
    d.set_item("omega_n_tau", s.omega_n_tau)?;
    d.set_item("liftoff_s", s.liftoff_s)?;
    d.set_item("settle_s", s.settle_s)?;
    d.set_item("overshoot_mm", s.overshoot_mm)?;
    d.set_item("final_height_mm", s.final_height_mm)?;
    d.set_item("final_error_rms_mm", s.final_error_rms_mm)?;
    d.set_item("final_f_wing_rev_s", s.final_f_wing_rev_s)?;
    d.set_item("final_voltage_v", s.final_voltage_v)?;
    d.set_item("final_yaw_rate_rev_s", s.final_yaw_rate_rev_s)?;
    d.set_item("saturated_fraction", s.saturated_fraction)?;
    out.set_item("summary", d)?;
    out.set_item("trace", Py::new(py, PyTrace::new(r, run.trace))?)?;
    Ok(out)
}

/// Every robot-file key of ``robot`` as ``spinwing keys`` lists it, each a dict: ``key``,
/// ``unit``, ``value`` (TOML text), ``range`` (what the checks accept), ``source`` (the comment
/// citing it in the file), ``aliases`` (the paper's symbols for it); ``word`` keeps the keys
/// that contain it (``ValueError`` naming the nearest keys when none does).
#[pyfunction]
#[pyo3(signature = (robot, word = None))]
pub fn keys<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    word: Option<&str>,
) -> PyResult<Bound<'py, PyList>> {
    let text = robot.file_text()?;
    let table = spinwing::params::key_table(&robot.robot.file, &text);
    let keep: Vec<_> = match word {
        None => table.iter().collect(),
        Some(w) => {
            let w = spinwing::params::resolve_alias(w.trim());
            let hits: Vec<_> = table.iter().filter(|k| k.key.contains(w)).collect();
            if hits.is_empty() {
                let near = spinwing::params::suggest::did_you_mean(
                    w,
                    table.iter().map(|k| k.key.as_str()),
                );
                return Err(errors::bad(format!(
                    "no robot-file key contains `{w}`{near}"
                )));
            }
            hits
        }
    };
    let list = PyList::empty(py);
    for k in keep {
        let d = PyDict::new(py);
        d.set_item("key", &k.key)?;
        d.set_item("unit", k.unit)?;
        d.set_item("value", &k.value)?;
        d.set_item("range", &k.range)?;
        d.set_item("source", &k.source)?;
        d.set_item("aliases", k.aliases.clone())?;
        list.append(d)?;
    }
    Ok(list)
}

/// The robot scaled geometrically to ``mass_factor`` times its mass, as ``spinwing scale``
/// (lengths × s, masses × s³, … with s = mass_factor^(1/3), the drive voltage × s^
/// ``voltage_exponent``; ``src/study/scale.rs`` has every law), both run with the reduced model:
/// returns a dict with ``robot`` (the scaled :class:`Robot`, to simulate, render or sweep like
/// any other), ``markdown`` (scale.md's text: both side by side and the paper's §IV claim),
/// ``original`` and ``scaled`` (their metrics.json as dicts). ``out`` (a folder) also writes
/// the CLI's scale.md and scaled-robot.toml, byte for byte.
#[pyfunction]
#[pyo3(signature = (robot, mass_factor, voltage_exponent = 0.0, out = None))]
pub fn scale<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    mass_factor: f64,
    voltage_exponent: f64,
    out: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let scaled = spinwing::study::scale::scale_robot(&robot.robot, mass_factor, voltage_exponent)
        .map_err(|e| {
        errors::robot(
            &format!(
                "the robot scaled by mass_factor {} (lengths × {})",
                spinwing::params::fmt_value(mass_factor),
                spinwing::params::fmt_sig(mass_factor.cbrt())
            ),
            &e,
        )
    })?;
    let base = robot.robot.clone();
    let s = interrupt::run_here(py, move |_| {
        spinwing::commands::studies::scale(
            &base,
            scaled,
            mass_factor,
            voltage_exponent,
            out.as_deref(),
        )
    })?
    .map_err(|e| crate::report::command_error(&e))?;
    let (scaled, mb, ms, md) = (s.robot, s.original, s.scaled, s.markdown);
    let text = scaled
        .to_toml()
        .map_err(|e| errors::robot("writing the scaled robot", &e))?;
    let derived = PyRobot {
        source: scaled.origin.clone(),
        set: Vec::new(),
        robot: std::sync::Arc::new(scaled),
        text: Some(std::sync::Arc::new(text)),
    };
    let json = |m: &spinwing::trace::Metrics| -> PyResult<Bound<'py, PyAny>> {
        let t = serde_json::to_string(m)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (t,))
    };
    let out = PyDict::new(py);
    out.set_item("robot", Py::new(py, derived)?)?;
    out.set_item("markdown", md)?;
    out.set_item("original", json(&mb)?)?;
    out.set_item("scaled", json(&ms)?)?;
    Ok(out)
}

/// A closed loop's failure as Python sees it: the model's error as `spinwing.simulate` raises
/// it, bad input as `ValueError`, anything else as `RuntimeError`.
fn step_error(e: &spinwing::sim::StepError) -> PyErr {
    use spinwing::InputError;
    match e {
        spinwing::sim::StepError::Sim(s) => errors::sim(s),
        _ if e.is_input_error() => errors::bad(errors::error_text(e)),
        _ => pyo3::exceptions::PyRuntimeError::new_err(errors::error_text(e)),
    }
}
