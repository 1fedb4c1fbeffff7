//! `spinwing.Trace`: a run's time series as numpy arrays, its metrics, and the CLI's files.

use crate::{errors, interrupt};
use numpy::PyArray1;
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spinwing::robot::Robot;
use spinwing::trace::{unit_of, Metrics, ModelKind, Trace};
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

/// A simulation's time series (``Robot.simulate`` makes one).
///
/// ``trace["f_wing_rev_s"]`` is a channel as a float64 numpy array, named and in the units of
/// ``trace.csv``'s columns (``trace.channels`` maps each name to its unit); the values are the
/// model's own doubles (the CSV holds their float32 rounding). ``trace.time_s`` is the sample
/// times in seconds.
#[pyclass(module = "spinwing", name = "Trace", frozen)]
pub struct PyTrace {
    /// The robot that produced it (with the duration and ratchet overrides applied).
    pub robot: Arc<Robot>,
    /// The trace.
    pub trace: Arc<Trace>,
    /// Its metrics, computed once when first asked for.
    metrics: OnceLock<Result<Metrics, String>>,
}

impl PyTrace {
    /// Runs `model` on `robot` as `spinwing simulate` does (the model's settings checked first),
    /// the GIL released.
    pub fn run(py: Python<'_>, robot: Arc<Robot>, model: ModelKind) -> PyResult<Self> {
        robot.check(model).map_err(|e| errors::sim(&e))?;
        let r = robot.clone();
        let trace = interrupt::run_here(py, move |poll| r.simulate(model, &mut |_| poll()))?
            .map_err(|e| errors::sim(&e))?;
        Ok(Self {
            robot,
            trace: Arc::new(trace),
            metrics: OnceLock::new(),
        })
    }

    /// A trace `robot` produced.
    pub fn new(robot: Arc<Robot>, trace: Trace) -> Self {
        Self {
            robot,
            trace: Arc::new(trace),
            metrics: OnceLock::new(),
        }
    }

    /// The metrics (computed once), or the error as a Python exception.
    pub fn metrics_checked(&self) -> PyResult<&Metrics> {
        match self.metrics.get_or_init(|| {
            self.robot
                .metrics(&self.trace)
                .map_err(|e| errors::error_text(&e))
        }) {
            Ok(m) => Ok(m),
            Err(text) => Err(pyo3::exceptions::PyRuntimeError::new_err(text.clone())),
        }
    }

    /// metrics.json's text, as the CLI writes it (pretty JSON and a final newline).
    fn metrics_text(&self) -> PyResult<String> {
        let m = self.metrics_checked()?;
        serde_json::to_string_pretty(m)
            .map(|s| s + "\n")
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    fn channel<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let Some(values) = self.trace.column(name) else {
            let names = self.trace.column_names();
            let near = spinwing::params::suggest::nearest(name, names.iter().map(String::as_str));
            let hint = if near.is_empty() {
                " (trace.channels lists them)".to_string()
            } else {
                format!(" (did you mean `{}`?)", near.join("`, `"))
            };
            return Err(PyKeyError::new_err(format!(
                "`{name}` is not a trace channel{hint}"
            )));
        };
        Ok(PyArray1::from_vec(py, values))
    }
}

#[pymethods]
impl PyTrace {
    /// A channel by its ``trace.csv`` column name, as a float64 array.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.channel(py, name)
    }

    fn __contains__(&self, name: &str) -> bool {
        self.trace.column_names().iter().any(|c| c == name)
    }

    fn __len__(&self) -> usize {
        self.trace.samples.len()
    }

    /// Sample times, seconds.
    #[getter]
    fn time_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let t: Vec<f64> = self.trace.samples.iter().map(|s| s.t / 1000.0).collect();
        PyArray1::from_vec(py, t)
    }

    /// Every channel's name (the ``trace.csv`` columns, in order: a contact-ratchet trace's
    /// mechanism and per-beam columns too) and unit (``""`` for a flag or a count).
    #[getter]
    fn channels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for name in self.trace.column_names() {
            let unit = unit_of(&name);
            d.set_item(name, unit)?;
        }
        Ok(d)
    }

    /// The free body's channels (``flight.csv``'s columns → float64 arrays, one value per
    /// sample) for a rigid run with ``flight.mode = "free"``; ``None`` for a clamped robot.
    #[getter]
    fn flight<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(f) = &self.trace.flight else {
            return Ok(None);
        };
        let mut columns = vec![Vec::with_capacity(f.len()); spinwing::trace::FLIGHT_COLUMNS.len()];
        for sample in f {
            for (column, v) in columns.iter_mut().zip(sample.values()) {
                column.push(v);
            }
        }
        let d = PyDict::new(py);
        for (name, column) in spinwing::trace::FLIGHT_COLUMNS.iter().zip(columns) {
            d.set_item(*name, PyArray1::from_vec(py, column))?;
        }
        Ok(Some(d))
    }

    /// ``"reduced"`` or ``"rigid"``.
    #[getter]
    fn model(&self) -> String {
        self.trace.model.to_string()
    }

    /// The simulated time, seconds.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.robot.file.simulation.duration_s
    }

    /// What produced the trace (robot, overrides, model, step, version), as in metrics.json.
    #[getter]
    fn provenance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.trace.provenance)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The steady-state metrics as a dict: exactly ``metrics.json`` (``spinwing simulate``).
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.metrics_text()?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The text of ``metrics.json`` as ``spinwing simulate`` writes it.
    fn metrics_json(&self) -> PyResult<String> {
        self.metrics_text()
    }

    /// Writes the CLI's ``trace.csv`` (every channel; float32 shortest text) to ``path``,
    /// atomically; returns the path.
    fn to_csv(&self, py: Python<'_>, path: PathBuf) -> PyResult<PathBuf> {
        spinwing::output::check_file(&path).map_err(|e| errors::output(&e))?;
        let trace = self.trace.clone();
        let p = path.clone();
        py.allow_threads(move || spinwing::output::write_atomic(&p, |w| trace.write_csv(w)))
            .map_err(|e| errors::output(&e))?;
        Ok(path)
    }

    /// Writes the run as a Rerun recording (``spinwing simulate --record PATH``: the parts and
    /// their poses, the beams and tip forces, every channel, the events and warnings; ``every``
    /// as ``--record-every``); returns the path. ``ValueError`` for a path that is not a
    /// writable ``.rrd`` file or a decimation past the recording's bound.
    #[pyo3(signature = (path, every = None))]
    fn record(&self, py: Python<'_>, path: PathBuf, every: Option<usize>) -> PyResult<PathBuf> {
        let to = spinwing::record::RecordTo {
            path: path.clone(),
            every,
        };
        let record_error = |e: spinwing::record::RecordError| {
            use spinwing::InputError;
            let text = errors::error_text(&e);
            if e.is_input_error() {
                errors::bad(text)
            } else {
                pyo3::exceptions::PyRuntimeError::new_err(text)
            }
        };
        to.check(self.trace.samples.len()).map_err(record_error)?;
        let warnings = self
            .metrics_checked()
            .map(|m| m.warnings.clone())
            .unwrap_or_default();
        let (robot, trace) = (self.robot.clone(), self.trace.clone());
        py.allow_threads(move || to.write(&robot.geometry, &trace, &warnings))
            .map_err(record_error)?;
        Ok(path)
    }

    /// Writes ``trace.csv`` and ``metrics.json`` (and a contact run's ``events.csv``, a free
    /// run's ``flight.csv``) into the
    /// folder ``out`` as ``spinwing simulate --out DIR`` does (together, or neither); returns
    /// the paths of the first two.
    fn save(&self, py: Python<'_>, out: PathBuf) -> PyResult<(PathBuf, PathBuf)> {
        spinwing::output::check_dir(&out).map_err(|e| errors::output(&e))?;
        let json = self.metrics_text()?;
        let trace = self.trace.clone();
        let dir = out.clone();
        py.allow_threads(move || -> Result<(), spinwing::output::OutputError> {
            let mut set = spinwing::output::FileSet::begin(&dir)?;
            set.write("trace.csv", |w| trace.write_csv(w))?;
            if let Some(c) = &trace.contact {
                let comment = trace.provenance.comment_lines();
                set.write("events.csv", |w| c.events.write_csv(&comment, w))?;
            }
            if let Some(f) = &trace.flight {
                let comment = trace.provenance.comment_lines();
                set.write("flight.csv", |w| {
                    spinwing::trace::write_flight_csv(&comment, f, w)
                })?;
            }
            set.write_bytes("metrics.json", json.as_bytes())?;
            set.commit().map(drop)
        })
        .map_err(|e| errors::output(&e))?;
        Ok((out.join("trace.csv"), out.join("metrics.json")))
    }

    fn __repr__(&self) -> String {
        format!(
            "Trace({}, {} samples over {} s, {})",
            self.trace.model,
            self.trace.samples.len(),
            spinwing::params::fmt_value(self.robot.file.simulation.duration_s),
            self.trace.provenance.summary()
        )
    }
}
