//! `spinwing._spinwing`: the Python extension module over the `spinwing` library (PyO3).
//!
//! Thin on purpose: each function checks its arguments as the matching CLI command does, calls
//! the same library functions in the same order, and converts the results (channels to numpy
//! arrays, metrics to dicts, frames to `(H, W, 4)` arrays). No physics lives here, so a result
//! from Python is the CLI's, byte for byte. Long work runs without the GIL and stops on Ctrl-C
//! (`interrupt.rs`); library errors become `ValueError` / `RuntimeError` / `OSError` (`errors.rs`).

mod bench;
mod calibrate;
mod compare;
mod demo;
mod drive;
mod errors;
mod export;
mod interrupt;
mod mechanism;
mod paper;
mod plot;
mod render;
mod report;
mod robot;
mod sim;
mod snapshots;
mod sweep;
mod trace;
mod video;

use pyo3::prelude::*;

/// The native half of the `spinwing` package (import `spinwing`, not this).
#[pymodule]
fn _spinwing(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SPINWING_VERSION", spinwing::trace::Provenance::version())?;
    m.add(
        "SpinwingWarning",
        m.py().get_type::<errors::SpinwingWarning>(),
    )?;
    m.add_class::<robot::PyRobot>()?;
    m.add_class::<trace::PyTrace>()?;
    m.add_class::<sim::PySimulation>()?;
    m.add_class::<sim::PySaved>()?;
    m.add_function(wrap_pyfunction!(calibrate::calibrate_fit, m)?)?;
    m.add_function(wrap_pyfunction!(compare::compare_models, m)?)?;
    m.add_function(wrap_pyfunction!(demo::demo, m)?)?;
    m.add_function(wrap_pyfunction!(export::export, m)?)?;
    m.add_function(wrap_pyfunction!(drive::resonance_search, m)?)?;
    m.add_function(wrap_pyfunction!(drive::control, m)?)?;
    m.add_function(wrap_pyfunction!(drive::hover, m)?)?;
    m.add_function(wrap_pyfunction!(drive::keys, m)?)?;
    m.add_function(wrap_pyfunction!(drive::scale, m)?)?;
    m.add_function(wrap_pyfunction!(mechanism::ratchet_study, m)?)?;
    m.add_function(wrap_pyfunction!(mechanism::lockin_study, m)?)?;
    m.add_function(wrap_pyfunction!(paper::paper, m)?)?;
    m.add_function(wrap_pyfunction!(plot::plot, m)?)?;
    m.add_function(wrap_pyfunction!(render::render, m)?)?;
    m.add_function(wrap_pyfunction!(render::save_png, m)?)?;
    m.add_function(wrap_pyfunction!(snapshots::snapshots, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_table, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_merge, m)?)?;
    m.add_function(wrap_pyfunction!(video::video, m)?)?;
    m.add_function(wrap_pyfunction!(bench::library_simulate_seconds, m)?)?;
    Ok(())
}
