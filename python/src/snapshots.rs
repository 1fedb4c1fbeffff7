//! `spinwing.snapshots`: the still set of `spinwing snapshots`, from the library's plan
//! (`spinwing::commands::snapshots`), written into a folder.

use crate::errors::{self, Int};
use crate::interrupt;
use crate::render::{backend_of, check_size};
use crate::report::{command_error, say, PyReport};
use crate::robot::{model_of, PyRobot};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spinwing::commands::snapshots::{snapshots as run_snapshots, SnapshotOptions};
use spinwing::commands::Runner;
use spinwing::render::RenderOptions;
use spinwing::trace::moment::Moment;
use std::path::PathBuf;

/// Renders the snapshot set of ``spinwing snapshots`` into the folder ``out`` and returns a dict
/// of file name → path: ``hero.png``, ``bottom.png``, ``side.png``, ``hero-blurred.png``,
/// ``scale.png``, ``exploded.png``, ``ratchet-engaged.png``, ``ratchet-free.png``,
/// ``steel-spring.png``, ``frames`` frames of one coil cycle (``cycle-00.png`` …) and their
/// contact sheet ``cycle-sheet.png`` — the CLI's bytes for the same arguments. The model runs
/// the robot's ``simulation.duration_s``; the cycle is the last whole one, or the one around
/// ``at`` (seconds, or a moment's name: ``"catch:3"``, ``"slip"``, …). ``exposure_us`` blurs
/// every still as ``--exposure-us``. ``RuntimeError`` without a graphics adapter; ``ValueError``
/// for a bad size, frame count, moment, exposure or backend.
#[pyfunction]
#[pyo3(signature = (robot, out, model = "reduced", frames = 8, at = None, width = Int(Some(1280)),
    height = Int(Some(720)), backend = "auto", exposure_us = 0.0),
    text_signature = "(robot, out, model='reduced', frames=8, at=None, width=1280, height=720, backend='auto', exposure_us=0.0)")]
#[allow(clippy::too_many_arguments)]
pub fn snapshots<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    out: PathBuf,
    model: &str,
    frames: usize,
    at: Option<&Bound<'py, PyAny>>,
    width: Int,
    height: Int,
    backend: &str,
    exposure_us: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (width, height) = check_size(width, height)?;
    let exposure_ms =
        spinwing::render::exposure_ms_from_us("exposure_us", exposure_us).map_err(errors::bad)?;
    let moment: Option<Moment> = match at {
        None => None,
        Some(a) => {
            let text = match a.extract::<f64>() {
                Ok(s) => s.to_string(),
                Err(_) => a.extract::<String>().map_err(|_| {
                    errors::bad("at: expected seconds (a float) or a moment's name (`catch:2`)")
                })?,
            };
            Some(
                text.parse()
                    .map_err(|e: String| errors::bad(format!("at {e}")))?,
            )
        }
    };
    let options = SnapshotOptions {
        render: RenderOptions {
            width,
            height,
            backend: backend_of(backend)?,
        },
        exposure_ms,
        frames,
        at: moment,
        args: &spinwing::params::PYTHON_ARGS,
    };
    let model = model_of(model)?;
    let r = robot.robot.clone();
    let dir = out.clone();
    let (result, said) = interrupt::run(py, move |stop| {
        let report = PyReport::new(stop);
        let result = run_snapshots(&Runner::new(&report), &r, model, &options, &dir);
        (result, report.said())
    })?;
    say(py, said)?;
    let set = result.map_err(|e| command_error(&e))?;
    let d = PyDict::new(py);
    for p in set.written {
        if let Some(n) = p.file_name() {
            d.set_item(n.to_string_lossy(), &p)?;
        }
    }
    Ok(d)
}
