//! The library call itself, timed in Rust, for the overhead benchmark
//! (`python/bench/simulate_overhead.py` compares `Robot.simulate` from Python with it).

use crate::robot::{model_of, PyRobot};
use pyo3::prelude::*;

/// Times `Robot::simulate(model)` of the library `runs` times, without Python in the loop (GIL
/// released); returns each run's wall time, seconds, the trace's drop included.
#[pyfunction]
#[pyo3(signature = (robot, model = "reduced", runs = 20))]
pub fn library_simulate_seconds(
    py: Python<'_>,
    robot: &PyRobot,
    model: &str,
    runs: usize,
) -> PyResult<Vec<f64>> {
    let model = model_of(model)?;
    let r = robot.robot.clone();
    py.allow_threads(move || {
        (0..runs)
            .map(|_| {
                let t0 = std::time::Instant::now();
                // Dropped inside the timing, as the Python loop drops its Trace.
                let ok = r.simulate(model, &mut |_| {}).map(drop);
                let dt = t0.elapsed().as_secs_f64();
                ok.map(|()| dt).map_err(|e| crate::errors::sim(&e))
            })
            .collect()
    })
}
