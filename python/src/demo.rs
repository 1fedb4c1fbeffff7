//! `spinwing.demo`: the demo of `spinwing demo` ([`spinwing::commands::demo`]) into a folder.

use crate::interrupt;
use crate::report::{command_error, say, PyReport};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use spinwing::commands::demo::{demo as run_demo, DemoOptions};
use spinwing::commands::Runner;
use std::path::PathBuf;

/// Runs ``spinwing demo`` into the folder ``out``: the calibrated and printed robots, the
/// rigid model beside the reduced one, the figures, the resonance search and the PI loop, the
/// mechanism (contact ratchet, rigid model) with its snapshots, four videos and the paper's
/// table, each run ``duration`` seconds of simulated time (2 s reproduces the paper's figures;
/// shorten for a quick look) — the CLI's bytes for the same ``duration``. Returns a dict:
/// ``index`` (the folder's README.md, which lists and shows every file) and ``files`` (a list
/// of dicts ``path``, ``what``, in the index's order). About 3 minutes on 2 cores for 2 s; stops
/// on Ctrl-C. The runs' warnings are ``SpinwingWarning``s. ``ValueError`` for a bad
/// ``duration``, ``OSError`` for an unusable ``out``, ``RuntimeError`` without a graphics
/// adapter.
#[pyfunction]
#[pyo3(signature = (out = PathBuf::from("renders"), duration = 2.0),
    text_signature = "(out='renders', duration=2.0)")]
pub fn demo<'py>(py: Python<'py>, out: PathBuf, duration: f64) -> PyResult<Bound<'py, PyDict>> {
    let options = DemoOptions {
        out,
        duration_s: duration,
        args: &spinwing::params::PYTHON_ARGS,
    };
    let (result, said) = interrupt::run(py, move |stop| {
        let report = PyReport::new(stop);
        let result = run_demo(&Runner::new(&report), &options);
        (result, report.said())
    })?;
    say(py, said)?;
    let d = result.map_err(|e| command_error(&e))?;
    let files = PyList::empty(py);
    for e in &d.entries {
        let f = PyDict::new(py);
        f.set_item("path", &e.path)?;
        f.set_item("what", &e.what)?;
        files.append(f)?;
    }
    let out = PyDict::new(py);
    out.set_item("index", &d.index)?;
    out.set_item("files", files)?;
    Ok(out)
}
