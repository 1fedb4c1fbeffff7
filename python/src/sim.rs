//! `spinwing.Simulation`: the step-by-step API (`spinwing::sim::Simulation`) — reset, step,
//! set the drive between steps, read the state and the trace so far.

use crate::errors;
use crate::robot::{model_of, PyRobot};
use crate::trace::PyTrace;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spinwing::laws::Shape;
use spinwing::sim::{Saved, Simulation, StepError};
use spinwing::trace::{Sample, Trace};
use std::sync::Arc;

/// The state vector's components, in order (``Simulation.state``).
const STATE: [&str; 6] = [
    "theta_coil_deg",
    "omega_coil_rad_s",
    "theta_con_deg",
    "theta_wing_deg",
    "f_wing_rev_s",
    "v_s_v",
];

fn step_error(e: StepError) -> PyErr {
    use spinwing::InputError;
    match &e {
        StepError::Sim(s) => errors::sim(s),
        _ if e.is_input_error() => errors::bad(errors::error_text(&e)),
        _ => pyo3::exceptions::PyRuntimeError::new_err(errors::error_text(&e)),
    }
}

/// A run advanced call by call, the drive set between calls (``spinwing::sim``):
/// ``Simulation(robot, model="reduced", duration=None)``.
///
/// ``step(dt)`` and ``advance_to(t)`` take seconds; ``set_input(voltage=…, frequency_hz=…)``
/// sets the drive from the time reached on; ``state`` is the state vector (``STATE`` names its
/// components and units), ``sample()`` every channel now as a dict, ``trace`` the run so far as
/// a :class:`Trace`. Without input changes any sequence of calls gives the bits of
/// ``Robot.simulate``. The run ends at ``duration`` (``None``: the file's
/// ``simulation.duration_s``); a call past it raises ``ValueError``.
#[pyclass(module = "spinwing", name = "Simulation")]
pub struct PySimulation {
    robot: Arc<spinwing::robot::Robot>,
    sim: Simulation,
}

/// A saved run (``Simulation.save()``), for ``Simulation.restore``.
#[pyclass(module = "spinwing", name = "SavedRun", frozen)]
pub struct PySaved {
    saved: Saved,
}

#[pymethods]
impl PySimulation {
    #[new]
    #[pyo3(signature = (robot, model = "reduced", duration = None))]
    fn new(robot: &PyRobot, model: &str, duration: Option<f64>) -> PyResult<Self> {
        let model = model_of(model)?;
        let robot = robot.with_duration(duration)?;
        let sim = Simulation::new(&robot, model).map_err(step_error)?;
        Ok(Self { robot, sim })
    }

    /// The names of ``state``'s components, with their units in the names.
    #[classattr]
    #[allow(non_snake_case)]
    fn STATE() -> Vec<&'static str> {
        STATE.to_vec()
    }

    /// Back to t = 0 with the robot file's drive.
    fn reset(&mut self) -> PyResult<()> {
        self.sim.reset().map_err(step_error)
    }

    /// Advances by ``dt`` seconds (> 0); the GIL is released while it runs.
    fn step(&mut self, py: Python<'_>, dt: f64) -> PyResult<()> {
        let sim = &mut self.sim;
        py.allow_threads(|| sim.step(dt)).map_err(step_error)
    }

    /// Advances to ``t`` seconds (at or after ``time``, at most ``duration``).
    fn advance_to(&mut self, py: Python<'_>, t: f64) -> PyResult<()> {
        let sim = &mut self.sim;
        py.allow_threads(|| sim.advance_to(t)).map_err(step_error)
    }

    /// Sets the drive from the time reached on: ``voltage`` (V_max, V), ``frequency_hz`` (the
    /// drive's, 2·f_coil; its phase goes on without a jump) and/or ``waveform`` (``"square"``,
    /// ``"sine"``, ``"pwm"`` with ``duty`` in (0, 1), or ``"table"`` where the robot file's drive
    /// has one; amplitude, frequency and phase kept). ``ValueError`` for a non-finite or
    /// out-of-range value, nothing changed.
    #[pyo3(signature = (voltage = None, frequency_hz = None, waveform = None, duty = None))]
    fn set_input(
        &mut self,
        voltage: Option<f64>,
        frequency_hz: Option<f64>,
        waveform: Option<&str>,
        duty: Option<f64>,
    ) -> PyResult<()> {
        // The waveform's name and its duty read here; every value checked by the library
        // before any is set.
        let shape = match (waveform, duty) {
            (None, None) => None,
            (Some("square"), None) => Some(Shape::Square),
            (Some("sine"), None) => Some(Shape::Sine),
            (Some("table"), None) => Some(Shape::Table),
            (Some("pwm"), Some(d)) => Some(Shape::Pwm(d)),
            (Some("pwm"), None) => {
                return Err(errors::bad(
                    "waveform = \"pwm\" needs duty, a duty cycle in (0, 1)",
                ))
            }
            (None | Some("square" | "sine" | "table"), Some(_)) => {
                return Err(errors::bad(
                    "duty is the pulse width of waveform = \"pwm\" only",
                ))
            }
            (Some(w), _) => {
                return Err(errors::bad(format!(
                    "waveform = \"{w}\": expected \"square\", \"sine\", \"pwm\" or \"table\""
                )))
            }
        };
        self.sim
            .set_inputs(voltage, frequency_hz, shape)
            .map_err(step_error)
    }

    /// The drive now: ``{"voltage": V, "frequency_hz": Hz, "waveform": name, "duty": duty or None}``.
    #[getter]
    fn input<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let w = self.sim.drive();
        d.set_item("voltage", w.voltage)?;
        d.set_item(
            "frequency_hz",
            w.frequency_at(self.sim.time_s() * 1000.0) * 1000.0,
        )?;
        let (name, duty) = match w.shape {
            Shape::Square => ("square", None),
            Shape::Sine => ("sine", None),
            Shape::Pwm(d) => ("pwm", Some(d)),
            Shape::Table => ("table", None),
        };
        d.set_item("waveform", name)?;
        d.set_item("duty", duty)?;
        Ok(d)
    }

    /// The time reached, s.
    #[getter]
    fn time(&self) -> f64 {
        self.sim.time_s()
    }

    /// The end of the run, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.sim.duration_s()
    }

    /// The state now as a float64 array: θ_coil (°), ω_coil (rad/s), θ_con (°), θ_wing (°),
    /// f_wing (rev/s), V_s (V) — ``Simulation.STATE`` names them.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let s = self.sim.state();
        let deg = spinwing::units::DEG_PER_RAD;
        PyArray1::from_vec(
            py,
            vec![
                s.theta_coil * deg,
                s.omega_coil * 1000.0,
                s.theta_con * deg,
                s.theta_wing * deg,
                spinwing::units::rev_per_s_from_rad_per_ms(s.omega_wing),
                s.v_s,
            ],
        )
    }

    /// Every channel now, by its ``trace.csv`` name, in its unit.
    fn sample<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s: Sample = self.sim.state();
        let one = Trace {
            samples: vec![s],
            ..self.sim.trace_head()
        };
        let d = PyDict::new(py);
        for name in one.column_names() {
            if let Some(v) = one.column(&name) {
                d.set_item(name, v[0])?;
            }
        }
        Ok(d)
    }

    /// The free body now (``flight.csv``'s channels by name, in their units) for a rigid run
    /// with ``flight.mode = "free"``; ``None`` for a clamped robot or the reduced model.
    fn flight<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(f) = self.sim.flight() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        for (name, v) in spinwing::trace::FLIGHT_COLUMNS.iter().zip(f.values()) {
            d.set_item(*name, v)?;
        }
        Ok(Some(d))
    }

    /// The run so far as a :class:`Trace` (every sample at or before ``time``).
    #[getter]
    fn trace(&self) -> PyTrace {
        PyTrace::new(self.robot.clone(), self.sim.trace())
    }

    /// A copy of the run now (reduced model), for ``restore``.
    fn save(&self) -> PyResult<PySaved> {
        Ok(PySaved {
            saved: self.sim.save().map_err(step_error)?,
        })
    }

    /// Goes back to a run ``save()`` returned.
    fn restore(&mut self, saved: &PySaved) {
        self.sim.restore(&saved.saved);
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulation({}, t = {} s of {} s)",
            self.sim.model(),
            self.sim.time_s(),
            self.sim.duration_s()
        )
    }
}
