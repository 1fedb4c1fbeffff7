//! `export`: a window of a run as an animated glTF 2.0 binary (.glb) — the robot's parts as
//! meshes, their motion as keyframes, optionally cut to a seamless loop of whole coil cycles.

use super::{CommandError, Runner};
use crate::export::{
    check_keyframes, check_scale, check_window, choose_loop, coil_period_ms, write_glb, GltfWindow,
    LoopChoice, NODES,
};
use crate::params::{check_run_length, fmt_value, ArgNames};
use crate::robot::Robot;
use crate::trace::ModelKind;
use std::path::{Path, PathBuf};

/// A seam past which the command line suggests a longer window, degrees (chosen: 5°, about a
/// frame's turn of the wings at 100× slow motion and 30 fps).
pub const LOOP_HINT_DEG: f64 = 5.0;

/// What to export.
#[derive(Debug, Clone, Copy)]
pub struct ExportSpec {
    /// The window's start, s of simulated time.
    pub from_s: f64,
    /// Its end, s.
    pub to_s: f64,
    /// Slow-motion factor of the animation.
    pub slowmo: f64,
    /// The robot node's scale (1: real size in metres).
    pub scale: f64,
    /// Cut the window to whole coil cycles that meet themselves.
    pub looped: bool,
    /// How the caller's front end names the arguments (for messages).
    pub args: &'static ArgNames,
}

/// The file written.
#[derive(Debug, Clone)]
pub struct Exported {
    /// The .glb.
    pub path: PathBuf,
    /// Its size, bytes.
    pub bytes: usize,
    /// Animated nodes (the parts and the beams).
    pub nodes: usize,
    /// The window as exported (a loop's end moved to its last whole cycle).
    pub window: GltfWindow,
    /// The loop chosen, when asked.
    pub looped: Option<LoopChoice>,
    /// The robot's span across the wing tips in the file, cm (glTF's units are metres).
    pub span_cm: f64,
}

/// Runs `model` on `robot` to just past `spec.to_s` and writes the window as a .glb at `out`.
/// Every argument and the robot's run are checked before the run; the run's warnings and a note
/// on the contact ratchet's window go to the report.
pub fn export(
    runner: &Runner<'_>,
    robot: &Robot,
    model: ModelKind,
    spec: &ExportSpec,
    out: &Path,
) -> Result<Exported, CommandError> {
    let n = spec.args;
    let mut window =
        check_window(n, spec.from_s, spec.to_s, spec.slowmo).map_err(CommandError::Input)?;
    window.scale = check_scale(n.scale, spec.scale).map_err(CommandError::Input)?;
    if out.extension().and_then(|e| e.to_str()) != Some("glb") {
        return Err(CommandError::Input(format!(
            "{} {}: expected a .glb file",
            n.out,
            out.display()
        )));
    }
    crate::output::check_file(out)?;
    let seconds = spec.to_s + crate::export::window::RUN_PAST_END_S;
    check_run_length(&format!("{} {}", n.to, fmt_value(spec.to_s)), seconds)
        .map_err(CommandError::Input)?;
    let run_robot = robot.with_overrides(&[format!("simulation.duration_s={seconds}")])?;
    // Bounded before the run: the window's samples are the animation's keyframes.
    check_keyframes(
        n,
        spec.from_s,
        spec.to_s,
        run_robot.file.simulation.output_rate_hz,
    )
    .map_err(CommandError::Input)?;
    run_robot.check(model)?;
    let report = runner.report();
    if let Some(note) = run_robot.contact_window_note(model, spec.from_s) {
        report.note(&note);
    }
    // A loop needs a drive with a period: refused before the run.
    let period = if spec.looped {
        Some(coil_period_ms(n, &run_robot.laws.actuator.drive).map_err(CommandError::Input)?)
    } else {
        None
    };
    let trace = runner.simulate(&run_robot, model)?;
    runner.warn_all(&run_robot.run_warnings(&trace));
    let looped = match period {
        Some(p) => Some(
            choose_loop(n, &run_robot.geometry, &trace, p, &mut window)
                .map_err(CommandError::Input)?,
        ),
        None => None,
    };
    let bytes = write_glb(&run_robot.geometry, &trace, &window)?;
    crate::output::ensure_parent(out)?;
    crate::output::write_bytes(out, &bytes)?;
    Ok(Exported {
        path: out.to_path_buf(),
        bytes: bytes.len(),
        nodes: NODES.len() + run_robot.geometry.beams.count as usize,
        window,
        looped,
        span_cm: 2.0 * run_robot.geometry.wings.tip_radius * 0.1 * window.scale,
    })
}
