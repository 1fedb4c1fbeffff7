//! The library's command calls (`spinwing::commands`) from Python: a [`Report`] that stops the
//! work on Ctrl-C and keeps the warnings and notes for `warnings.warn` once the GIL is back, and
//! the mapping of a command's error onto Python's exceptions.

use crate::errors;
use crate::interrupt::Stop;
use pyo3::prelude::*;
use spinwing::commands::{CommandError, Report};
use std::sync::Mutex;

/// What a command said while it ran without the GIL.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Said {
    /// A warning about the robot or its run (`SpinwingWarning`).
    Warning(String),
    /// A note about the run (`UserWarning`, as the CLI's stderr NOTE).
    Note(String),
}

/// Reports to Python: progress checks the stop flag (unwinding the work on Ctrl-C); warnings
/// and notes are kept; printed results are dropped (the call returns them as values).
pub struct PyReport<'s> {
    stop: &'s Stop,
    said: Mutex<Vec<Said>>,
}

impl<'s> PyReport<'s> {
    /// A report that looks at `stop`.
    pub fn new(stop: &'s Stop) -> Self {
        Self {
            stop,
            said: Mutex::new(Vec::new()),
        }
    }

    /// What was said, in order.
    pub fn said(self) -> Vec<Said> {
        self.said.into_inner().unwrap_or_default()
    }
}

impl Report for PyReport<'_> {
    fn progress(&self, _what: &str, _done: u64, _total: u64) {
        self.stop.check();
    }

    fn poll(&self) {
        self.stop.check();
    }

    fn note(&self, line: &str) {
        // The demo's "[demo] …" stage lines are for a terminal; the run's notes are kept.
        if !line.starts_with("[demo]") {
            if let Ok(mut s) = self.said.lock() {
                s.push(Said::Note(line.to_string()));
            }
        }
    }

    fn warn(&self, line: &str) {
        if let Ok(mut s) = self.said.lock() {
            s.push(Said::Warning(line.to_string()));
        }
    }

    fn stop_requested(&self) -> bool {
        self.stop.requested()
    }
}

/// Says each of `said` as a Python warning, in order.
pub fn say(py: Python<'_>, said: Vec<Said>) -> PyResult<()> {
    for s in said {
        match s {
            Said::Warning(w) => errors::warn_all(py, &[w])?,
            Said::Note(n) => errors::warn_note(py, n)?,
        }
    }
    Ok(())
}

/// A command's error as Python's exception: bad arguments and robot files `ValueError`, an
/// unwritable output `OSError`, no graphics adapter or a failed run `RuntimeError`.
pub fn command_error(e: &CommandError) -> PyErr {
    use spinwing::InputError;
    match e {
        CommandError::Robot(r) => errors::robot("loading the robot", r),
        CommandError::Sim(s) => errors::sim(s),
        CommandError::Output(o) => errors::output(o),
        CommandError::Render(r) => errors::render(r),
        CommandError::Video(spinwing::video::VideoJobError::Sim(s)) => errors::sim(s),
        CommandError::Video(spinwing::video::VideoJobError::Render(r)) => errors::render(r),
        CommandError::Video(spinwing::video::VideoJobError::Video(
            spinwing::video::VideoError::Output(o),
        )) => errors::output(o),
        _ if e.is_input_error() => errors::bad(errors::error_text(e)),
        _ => pyo3::exceptions::PyRuntimeError::new_err(errors::error_text(e)),
    }
}
