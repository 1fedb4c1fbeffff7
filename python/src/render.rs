//! `spinwing.render` (one still, as `spinwing render`) and `spinwing.save_png`.

use crate::errors::{self, Int};
use crate::interrupt;
use crate::report::{command_error, say, PyReport};
use crate::robot::{model_of, PyRobot};
use crate::trace::PyTrace;
use numpy::{PyArray1, PyArray3, PyArrayMethods, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use spinwing::commands::render::{draw, render as still, StillSpec};
use spinwing::commands::snapshots::locate_moment;
use spinwing::commands::Runner;
use spinwing::render::{Backend, CameraPreset, RenderOptions};
use spinwing::trace::moment::Moment;
use std::path::PathBuf;

/// A camera preset by its CLI name.
pub fn camera_of(name: &str) -> PyResult<CameraPreset> {
    CameraPreset::ALL
        .into_iter()
        .find(|c| c.name() == name)
        .ok_or_else(|| {
            errors::bad(format!(
                "camera `{name}`: expected one of {}",
                CameraPreset::ALL.map(CameraPreset::name).join(", ")
            ))
        })
}

/// A backend by its CLI name.
pub fn backend_of(name: &str) -> PyResult<Backend> {
    name.parse::<Backend>()
        .map_err(|e| errors::bad(format!("backend: {e}")))
}

/// Checks an image size as the CLI does; any Python int is taken, so a negative or enormous one
/// is refused here, naming it.
pub fn check_size(width: Int, height: Int) -> PyResult<(u32, u32)> {
    match (width.within(16..=8192), height.within(16..=8192)) {
        (Some(w), Some(h)) => Ok((w as u32, h as u32)),
        _ => Err(errors::bad(format!(
            "width {width} height {height}: each must be 16 to 8192 pixels"
        ))),
    }
}

/// Encodes RGBA pixels with the encoder every spinwing PNG goes through, and writes them.
fn write_png(path: &std::path::Path, img: &image::RgbaImage) -> PyResult<()> {
    let bytes = spinwing::output::png::encode_rgba(img).map_err(|source| {
        errors::output(&spinwing::output::OutputError::Encode {
            what: path.display().to_string(),
            source,
        })
    })?;
    spinwing::output::write_bytes(path, &bytes).map_err(|e| errors::output(&e))
}

/// Checks that `out` names a writable `.png` file.
fn check_png_path(out: &std::path::Path) -> PyResult<()> {
    spinwing::output::check_file(out).map_err(|e| errors::output(&e))?;
    if out.extension().and_then(|e| e.to_str()) != Some("png") {
        return Err(errors::bad(format!(
            "out {}: expected a .png file",
            out.display()
        )));
    }
    Ok(())
}

/// `render`'s default instant, s (the calibrated robot's steady state).
const DEFAULT_AT_S: f64 = 1.9;

/// Renders one still of the robot at ``at`` seconds from a camera preset, as
/// ``spinwing render`` does, and returns it as an ``(height, width, 4)`` uint8 RGBA array.
///
/// Without ``trace`` the model is run up to ``at`` + 1 ms exactly as the CLI runs it, so the image
/// (and the PNG ``out`` writes) equals ``spinwing render --at AT …``'s bytes; with a trace, that
/// trace's sample at ``at`` is drawn (the timeline of ``overlay`` shows the trace around it).
/// Raises ``RuntimeError`` when there is no graphics adapter (the message names the packages to
/// install), ``ValueError`` for a bad camera, size, time, exposure or backend. ``exposure_us``
/// (µs of simulated time centred on ``at``, as ``--exposure-us``) averages the poses the
/// shutter sees into a motion blur: 1000 shows the wings as a blurred sector.
///
/// ``at`` may also name what happens, as ``--at`` does: ``"engaged"``, ``"free"``, ``"catch"``,
/// or the contact ratchet's ``"slip"``, ``"tunnel"``, ``"backswing"``, ``"overlap"``, with
/// ``":N"`` for the Nth at steady state (``"catch:3"``); the whole run (``trace``, or the model
/// run for the robot's duration) is searched, and a moment it lacks raises ``ValueError``
/// saying what it has. The run's warnings are said as :class:`SpinwingWarning`.
#[pyfunction]
#[pyo3(signature = (robot, trace = None, at = None, camera = "hero", width = Int(Some(1280)),
    height = Int(Some(720)), overlay = false, model = "reduced", backend = "auto", out = None, exposure_us = 0.0),
    text_signature = "(robot, trace=None, at=1.9, camera='hero', width=1280, height=720, overlay=False, model='reduced', backend='auto', out=None, exposure_us=0.0)")]
#[allow(clippy::too_many_arguments)]
pub fn render<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    trace: Option<&PyTrace>,
    at: Option<&Bound<'py, PyAny>>,
    camera: &str,
    width: Int,
    height: Int,
    overlay: bool,
    model: &str,
    backend: &str,
    out: Option<PathBuf>,
    exposure_us: f64,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let moment = if let Some(s) = at.map_or(Some(DEFAULT_AT_S), |a| a.extract::<f64>().ok()) {
        Moment::Seconds(s)
    } else if let Some(Ok(text)) = at.map(|a| a.extract::<String>()) {
        text.parse::<Moment>()
            .map_err(|e| errors::bad(format!("at {e}")))?
    } else {
        return Err(errors::bad(
            "at: expected seconds (a float) or a moment's name (`catch:2`, `slip`, …)".to_string(),
        ));
    };
    let (width, height) = check_size(width, height)?;
    let spec = StillSpec {
        render: RenderOptions {
            width,
            height,
            backend: backend_of(backend)?,
        },
        camera: camera_of(camera)?,
        exposure_ms: spinwing::render::exposure_ms_from_us("exposure_us", exposure_us)
            .map_err(errors::bad)?,
        overlay,
        args: &spinwing::params::PYTHON_ARGS,
    };
    let img = match trace {
        // No trace: the model runs up to the instant, as `spinwing render` runs it.
        None => {
            let model = model_of(model)?;
            let base = robot.robot.clone();
            let (result, said) = interrupt::run(py, move |stop| {
                let report = PyReport::new(stop);
                let result = still(
                    &Runner::new(&report),
                    &base,
                    model,
                    moment,
                    &spec,
                    out.as_deref(),
                );
                (result, report.said())
            })?;
            say(py, said)?;
            result.map_err(|e| command_error(&e))?.image
        }
        Some(t) => {
            let at_ms = instant_in(t, moment, &spec, exposure_us)?;
            if let Some(out) = &out {
                check_png_path(out)?;
            }
            if matches!(moment, Moment::Named { .. }) {
                errors::warn_all(py, &t.robot.run_warnings(&t.trace))?;
            }
            let (r, tr) = (t.robot.clone(), t.trace.clone());
            let (img, _) = interrupt::run(py, move |_| draw(&r, &tr, at_ms, &spec))?
                .map_err(|e| command_error(&e))?;
            if let Some(out) = &out {
                spinwing::output::ensure_parent(out).map_err(|e| errors::output(&e))?;
                write_png(out, &img)?;
            }
            img
        }
    };
    let (w, h) = (img.width() as usize, img.height() as usize);
    PyArray1::from_vec(py, img.into_raw()).reshape([h, w, 4])
}

/// The instant (ms) `moment` names in the given trace `t`: a time, checked to lie (with the
/// exposure) inside it; a named moment, found at its steady state.
fn instant_in(t: &PyTrace, moment: Moment, spec: &StillSpec, exposure_us: f64) -> PyResult<f64> {
    let fmt = spinwing::params::fmt_value;
    let at = match moment {
        Moment::Named { .. } => {
            return locate_moment("at", &t.robot, &t.trace, moment).map_err(|e| command_error(&e))
        }
        Moment::Seconds(s) => s,
    };
    let max_at = spinwing::params::MAX_DURATION_S - 0.002;
    if !(at.is_finite() && (0.0..=max_at).contains(&at)) {
        return Err(errors::bad(format!(
            "at {}: expected seconds from 0 to {max_at}",
            fmt(at)
        )));
    }
    // A pose past the trace's end would be its last one, silently: refuse it.
    let (start, end) = (
        t.trace.samples.first().map_or(0.0, |s| s.t),
        t.trace.end_time(),
    );
    let half = 0.5 * spec.exposure_ms;
    if at * 1000.0 - half < start - 1e-9 || at * 1000.0 + half > end + 1e-9 {
        let what = if spec.exposure_ms > 0.0 {
            format!("at {} with exposure_us {}", fmt(at), fmt(exposure_us))
        } else {
            format!("at {}", fmt(at))
        };
        return Err(errors::bad(format!(
            "{what}: the trace covers {} to {} s only; simulate longer, or leave out `trace` to \
             run the model up to `at`",
            fmt(start / 1000.0),
            fmt(end / 1000.0)
        )));
    }
    Ok(at * 1000.0)
}

/// Writes an ``(height, width, 4)`` uint8 RGBA array as a PNG with spinwing's encoder (the
/// bytes ``spinwing render`` writes for the same pixels); returns the path.
#[pyfunction]
pub fn save_png(image: &Bound<'_, PyAny>, path: PathBuf) -> PyResult<PathBuf> {
    // Any other array is refused naming what it is, not by PyO3's conversion.
    let Ok(image) = image.extract::<PyReadonlyArray3<'_, u8>>() else {
        let describe = |attr: &str| {
            image
                .getattr(attr)
                .and_then(|a| a.str().map(|s| s.to_string()))
                .unwrap_or_else(|_| "?".into())
        };
        return Err(errors::bad(format!(
            "image: expected a (height, width, 4) uint8 RGBA array, got {} (shape {}, dtype {})",
            image.get_type().name()?,
            describe("shape"),
            describe("dtype")
        )));
    };
    check_png_path(&path)?;
    let shape = image.shape();
    if shape[2] != 4 || shape[0] == 0 || shape[1] == 0 {
        return Err(errors::bad(format!(
            "image of shape {shape:?}: expected (height, width, 4) RGBA, at least one pixel"
        )));
    }
    let pixels = image.as_array().iter().copied().collect::<Vec<u8>>();
    let img = image::RgbaImage::from_raw(shape[1] as u32, shape[0] as u32, pixels)
        .ok_or_else(|| errors::bad("image: its size does not match its shape"))?;
    spinwing::output::ensure_parent(&path).map_err(|e| errors::output(&e))?;
    write_png(&path, &img)?;
    Ok(path)
}
