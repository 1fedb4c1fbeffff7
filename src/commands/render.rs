//! `render`: one still of the robot at an instant — a time, or what happens at steady state
//! (`catch:3`, `slip`, `engaged`, …) — from a camera preset, optionally through an exposure and
//! with the debug overlays.

use super::snapshots::{locate_moment, png_bytes};
use super::{CommandError, Runner};
use crate::params::{run_flags, ArgNames, MAX_DURATION_S};
use crate::render::{CameraPreset, Frame, Overlay, RenderOptions, Renderer};
use crate::robot::Robot;
use crate::trace::moment::Moment;
use crate::trace::{ModelKind, Trace};
use image::RgbaImage;
use std::path::Path;

/// How a still is drawn.
#[derive(Debug, Clone, Copy)]
pub struct StillSpec {
    /// Image size and graphics backend.
    pub render: RenderOptions,
    /// The camera preset.
    pub camera: CameraPreset,
    /// Exposure, ms of simulated time (0: a sharp instant).
    pub exposure_ms: f64,
    /// The debug overlays: ratchet tint, steel spring coloured by θ_con, HUD, timeline.
    pub overlay: bool,
    /// How the caller's front end names the arguments (for messages).
    pub args: &'static ArgNames,
}

/// A rendered still and the run it shows.
#[derive(Debug, Clone)]
pub struct Still {
    /// The image.
    pub image: RgbaImage,
    /// The instant shown, ms.
    pub t_ms: f64,
    /// The graphics adapter that drew it.
    pub adapter: String,
    /// The robot as run (its run length set for the instant).
    pub robot: Robot,
    /// The run.
    pub trace: Trace,
}

/// Draws `trace` of `robot` at `t_ms` as `spec` asks; returns the image and the adapter's name.
pub fn draw(
    robot: &Robot,
    trace: &Trace,
    t_ms: f64,
    spec: &StillSpec,
) -> Result<(RgbaImage, String), CommandError> {
    let mut renderer = Renderer::new(robot, &spec.render)?;
    let overlay = if spec.overlay {
        Overlay::still(trace, t_ms)
    } else {
        Overlay::default()
    };
    let frame = Frame {
        subframes: renderer.shutter().poses(trace, t_ms, spec.exposure_ms),
        ..Frame::of_trace(trace, t_ms, spec.camera.view(renderer.geometry()), overlay)
    };
    Ok((renderer.render(&frame)?, renderer.adapter_name()))
}

/// `robot` with the run length a still at `moment` needs: a time, 1 ms past it and the
/// exposure's second half (so the samples are interior); a named moment, its own
/// `simulation.duration_s` (the moment is found at steady state).
pub fn run_robot(robot: &Robot, moment: Moment, spec: &StillSpec) -> Result<Robot, CommandError> {
    let n = spec.args;
    if let Moment::Seconds(at) = moment {
        // The run goes 1 ms past the instant (so the sample is interior): bounded by that.
        let max_at = MAX_DURATION_S - 0.002;
        if !(at.is_finite() && (0.0..=max_at).contains(&at)) {
            return Err(CommandError::Input(format!(
                "{} {}: expected seconds from 0 to {max_at}",
                n.at,
                crate::params::fmt_value(at)
            )));
        }
    }
    Ok(match moment {
        Moment::Seconds(at) => {
            let seconds = at.max(0.001) + 0.001 + 0.5e-3 * spec.exposure_ms;
            let from = run_flags(n.at, at, n.exposure_us, spec.exposure_ms * 1000.0);
            crate::params::check_run_length(&from, seconds).map_err(CommandError::Input)?;
            robot.with_overrides(&[format!("simulation.duration_s={seconds}")])?
        }
        Moment::Named { .. } => robot.clone(),
    })
}

/// Runs `model` on `robot` up to `moment` (a time: 1 ms past it and the exposure's second half;
/// a named moment: the robot's whole `simulation.duration_s`, the moment found at steady state),
/// draws it and, when `out` is given, writes it there as PNG. The run's warnings (and where the
/// drawn beams' tips sit) go to the report.
pub fn render(
    runner: &Runner<'_>,
    robot: &Robot,
    model: ModelKind,
    moment: Moment,
    spec: &StillSpec,
    out: Option<&Path>,
) -> Result<Still, CommandError> {
    let n = spec.args;
    // The instant first, then the output, then the run.
    let run_robot = run_robot(robot, moment, spec)?;
    if let Some(p) = out {
        crate::output::check_file(p)?;
        if p.extension().and_then(|e| e.to_str()) != Some("png") {
            return Err(CommandError::Input(format!(
                "{} {}: expected a .png file",
                n.out,
                p.display()
            )));
        }
    }
    run_robot.check(model)?;
    let note_at = match moment {
        Moment::Seconds(at) => at,
        Moment::Named { .. } => run_robot.file.simulation.duration_s,
    };
    if let Some(note) = run_robot.contact_window_note(model, note_at) {
        runner.report().note(&note);
    }
    let trace = runner.simulate(&run_robot, model)?;
    let t_ms = locate_moment(n.at, &run_robot, &trace, moment)?;
    runner.warn_all(&run_robot.run_warnings(&trace));
    runner.warn_all(run_robot.drawn_tips_warning(&trace, &[t_ms]).as_slice());
    let (image, adapter) = draw(&run_robot, &trace, t_ms, spec)?;
    if let Some(p) = out {
        crate::output::ensure_parent(p)?;
        crate::output::write_bytes(p, &png_bytes(p, &image)?)?;
    }
    Ok(Still {
        image,
        t_ms,
        adapter,
        robot: run_robot,
        trace,
    })
}
