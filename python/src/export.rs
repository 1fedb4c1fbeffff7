//! `spinwing.export`: the animated robot as binary glTF 2.0, as `spinwing export` writes it.

use crate::report::{command_error, say, PyReport};
use crate::robot::{model_of, PyRobot};
use crate::{errors, interrupt};
use pyo3::prelude::*;
use spinwing::commands::export::{export as run_export, ExportSpec};
use spinwing::commands::Runner;
use spinwing::params::PYTHON_ARGS;
use std::path::PathBuf;

/// Writes the robot animated over ``from_``…``to`` seconds of simulated time as a binary glTF
/// 2.0 file (``.glb``), as ``spinwing export`` does, and returns the path: one node per moving
/// body with the renderer's materials, each body's rotation keyed at every trace sample of the
/// window, played ``slowmo`` times slower. The model runs to ``to`` + 0.5 ms exactly as the CLI
/// runs it, so the file equals the CLI's bytes. Raises ``ValueError`` for a bad window, model or
/// path (a window of more than 2 × 10⁵ keyframes included), ``OSError`` when the file cannot be
/// written. ``scale`` sizes the robot in the file (1: its real size in glTF's metres, 4 cm
/// across; 25: about a metre), as ``--scale``. ``loop=True`` cuts the window to the whole coil
/// cycles, up to ``to``, whose loop has the smallest seam and keys both ends at exactly their
/// times, as ``--loop`` (the seam left is a warning's text and the file's
/// ``asset.extras.spinwing.loop``); a chirp or table drive has no period to loop over
/// (``ValueError``).
#[pyfunction]
#[pyo3(signature = (robot, out, model = "reduced", from_ = 1.9, to = 1.912, slowmo = 100.0, scale = 1.0, r#loop = false),
    text_signature = "(robot, out, model='reduced', from_=1.9, to=1.912, slowmo=100.0, scale=1.0, loop=False)")]
#[allow(clippy::too_many_arguments)]
pub fn export(
    py: Python<'_>,
    robot: &PyRobot,
    out: PathBuf,
    model: &str,
    from_: f64,
    to: f64,
    slowmo: f64,
    scale: f64,
    r#loop: bool,
) -> PyResult<PathBuf> {
    let model = model_of(model)?;
    let spec = ExportSpec {
        from_s: from_,
        to_s: to,
        slowmo,
        scale,
        looped: r#loop,
        args: &PYTHON_ARGS,
    };
    let base = robot.robot.clone();
    let (result, said) = interrupt::run(py, move |stop| {
        let report = PyReport::new(stop);
        let result = run_export(&Runner::new(&report), &base, model, &spec, &out);
        (result, report.said())
    })?;
    say(py, said)?;
    let e = result.map_err(|e| command_error(&e))?;
    // The CLI prints the loop's seams; Python says them as a note.
    if let Some(c) = e.looped {
        errors::warn_note(py, c.summary())?;
    }
    Ok(e.path)
}
