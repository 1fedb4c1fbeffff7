//! `spinwing.video`: a simulation as a video or image sequence, as `spinwing video` makes it.

use crate::errors::{self, Int};
use crate::interrupt;
use crate::render::{backend_of, camera_of, check_size};
use crate::robot::{model_of, run_override, PyRobot};
use pyo3::prelude::*;
use spinwing::render::RenderOptions;
use spinwing::video::{Format, VideoJob, VideoJobError};
use std::path::PathBuf;

/// A video format by its CLI name.
fn format_of(name: &str) -> PyResult<Format> {
    match name {
        "auto" => Ok(Format::Auto),
        "mp4" => Ok(Format::Mp4),
        "gif" => Ok(Format::Gif),
        "png" => Ok(Format::Png),
        other => Err(errors::bad(format!(
            "format `{other}`: expected auto, mp4, gif or png"
        ))),
    }
}

/// A video error as a Python exception: bad flags `ValueError`, no adapter or ffmpeg failing
/// `RuntimeError`, an unwritable output `OSError`.
fn video_error(e: &VideoJobError) -> PyErr {
    use spinwing::InputError;
    let text = errors::error_text(e);
    match e {
        VideoJobError::Sim(s) => errors::sim(s),
        VideoJobError::Render(r) => errors::render(r),
        VideoJobError::Video(spinwing::video::VideoError::Output(o)) => errors::output(o),
        // Its library text names the CLI's `--format`: say it in this function's words.
        VideoJobError::Video(spinwing::video::VideoError::FfmpegMissing) => {
            pyo3::exceptions::PyRuntimeError::new_err(
                "format=\"mp4\" needs the `ffmpeg` program: apt-get install -y ffmpeg (or use \
                 format=\"gif\")",
            )
        }
        _ if e.is_input_error() => errors::bad(text),
        _ => pyo3::exceptions::PyRuntimeError::new_err(text),
    }
}

/// Renders a simulation as a video, as ``spinwing video`` does, and returns the path written
/// (the format's extension set, as the CLI sets it; a folder of ``frame_00000.png``… for
/// ``format="png"``).
///
/// Slow motion by default (``fps`` frames a second of video, simulated time slowed ``slowmo``
/// times); ``strobe`` (degrees) takes one frame per coil cycle at that phase instead; ``debug``
/// puts the ratchet close-up beside live plots. ``from_`` and ``to`` are the CLI's ``--from`` and
/// ``--to`` (seconds). ``exposure_us`` (µs of simulated time, as ``--exposure-us``) blurs each
/// frame over the poses its shutter sees; it must not exceed the time between frames and
/// cannot go with ``debug``. MP4 needs the ``ffmpeg`` program; ``"auto"`` falls back to GIF
/// without it. ``record`` (a ``.rrd`` path, as ``--record``) also writes the window's run as a
/// Rerun recording.
#[pyfunction]
#[pyo3(signature = (robot, out, model = "reduced", camera = "hero", from_ = 1.9, to = 1.912,
    fps = 30.0, slowmo = 200.0, strobe = None, debug = false, overlay = false, format = "auto",
    width = Int(Some(1280)), height = Int(Some(720)), backend = "auto", exposure_us = 0.0, record = None),
    text_signature = "(robot, out, model='reduced', camera='hero', from_=1.9, to=1.912, fps=30.0, slowmo=200.0, strobe=None, debug=False, overlay=False, format='auto', width=1280, height=720, backend='auto', exposure_us=0.0, record=None)")]
#[allow(clippy::too_many_arguments)]
pub fn video(
    py: Python<'_>,
    robot: &PyRobot,
    out: PathBuf,
    model: &str,
    camera: &str,
    from_: f64,
    to: f64,
    fps: f64,
    slowmo: f64,
    strobe: Option<f64>,
    debug: bool,
    overlay: bool,
    format: &str,
    width: Int,
    height: Int,
    backend: &str,
    exposure_us: f64,
    record: Option<PathBuf>,
) -> PyResult<PathBuf> {
    let (width, height) = check_size(width, height)?;
    let exposure_ms =
        spinwing::render::exposure_ms_from_us("exposure_us", exposure_us).map_err(errors::bad)?;
    let job = VideoJob {
        model: model_of(model)?,
        camera: camera_of(camera)?,
        from_s: from_,
        to_s: to,
        fps,
        slowmo,
        strobe_deg: strobe,
        debug,
        overlay,
        exposure_ms,
        format: format_of(format)?,
        options: RenderOptions {
            width,
            height,
            backend: backend_of(backend)?,
        },
        out: out.clone(),
        args: &spinwing::params::PYTHON_ARGS,
        record: record.map(|path| spinwing::record::RecordTo { path, every: None }),
    };
    let times = job.frame_times(&robot.robot).map_err(|e| video_error(&e))?;
    spinwing::output::ensure_parent(&out).map_err(|e| errors::output(&e))?;
    let from = spinwing::params::run_flags("to", to, "exposure_us", exposure_us);
    let run_robot = robot.with_extra(&[run_override(&from, job.duration_s())?])?;
    run_robot.check(job.model).map_err(|e| errors::sim(&e))?;
    // The CLI prints this note on stderr; Python says it as a warning.
    if let Some(note) = times
        .first()
        .and_then(|t| run_robot.contact_window_note(job.model, t / 1000.0))
    {
        errors::warn_note(py, note)?;
    }
    let written = interrupt::run(py, move |stop| {
        job.render(&run_robot, &times, &mut |_| stop.check(), &mut |_, _| {
            !stop.requested()
        })
    })?
    .map_err(|e| video_error(&e))?;
    errors::warn_all(py, &written.warnings)?;
    Ok(written.path)
}
