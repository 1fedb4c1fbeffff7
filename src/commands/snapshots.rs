//! `snapshots`: the paper's stills of one run — hero, bottom, side, scale, blurred, exploded, the
//! ratchet close-ups engaged and free, the steel spring — and a strip of frames across one coil
//! cycle with its contact sheet ([`crate::render::snapshots`] plans them).

use super::{CommandError, Runner};
use crate::output::{check_dir, FileSet, OutputError};
use crate::params::ArgNames;
use crate::render::snapshots::{contact_sheet, last_cycle_start, plan, SnapshotPlan, STRIP_FRAMES};
use crate::render::{RenderOptions, Renderer};
use crate::robot::Robot;
use crate::trace::moment::Moment;
use crate::trace::{ModelKind, Trace};
use image::RgbaImage;
use std::path::{Path, PathBuf};

/// What a snapshot set shows and how.
#[derive(Debug, Clone)]
pub struct SnapshotOptions {
    /// Image size and graphics backend.
    pub render: RenderOptions,
    /// Exposure of every still, ms (0: a sharp instant).
    pub exposure_ms: f64,
    /// Frames in the strip across one coil cycle ([`STRIP_FRAMES`]).
    pub frames: usize,
    /// The cycle the strip and the ratchet stills show: the one centred on this moment; `None`,
    /// the run's last whole cycle.
    pub at: Option<Moment>,
    /// How the caller's front end names the arguments (for messages).
    pub args: &'static ArgNames,
}

/// The stills written.
#[derive(Debug, Clone)]
pub struct SnapshotSet {
    /// Every file, in order, the contact sheet (cycle-sheet.png) last.
    pub written: Vec<PathBuf>,
    /// The shown cycle's start, ms.
    pub cycle_start_ms: f64,
    /// The coil period, ms.
    pub period_ms: f64,
    /// The graphics adapter that drew them.
    pub adapter: String,
}

impl SnapshotSet {
    /// What the command line prints: how many stills went into `out`, the cycle they show and
    /// the adapter.
    #[must_use]
    pub fn text(&self, out: &Path) -> String {
        let sheet = self.written.last().cloned().unwrap_or_default();
        format!(
            "wrote {} images and {} into {} (cycle from t = {:.3} ms, period {:.3} ms; {})\n",
            self.written.len().saturating_sub(1),
            sheet.display(),
            out.display(),
            self.cycle_start_ms,
            self.period_ms,
            self.adapter
        )
    }
}

/// The instant (ms) `moment` names in `trace` — a named one at the robot's steady state — or
/// bad input naming the argument `at`.
pub fn locate_moment(
    at: &str,
    robot: &Robot,
    trace: &Trace,
    moment: Moment,
) -> Result<f64, CommandError> {
    let window_from = match moment {
        Moment::Seconds(_) => 0.0,
        Moment::Named { .. } => robot.metrics(trace)?.window_start_s * 1000.0,
    };
    crate::trace::moment::locate(trace, moment, window_from)
        .map_err(|e| CommandError::Input(format!("{at} {e}")))
}

/// Runs `model` on `robot` over its `simulation.duration_s` and renders the snapshot set into
/// `out`. The sizes, frame count and folder are checked before the run; the run's warnings and
/// a note on the contact ratchet's window go to the report.
pub fn snapshots(
    runner: &Runner<'_>,
    robot: &Robot,
    model: ModelKind,
    o: &SnapshotOptions,
    out: &Path,
) -> Result<SnapshotSet, CommandError> {
    let (lo, hi) = STRIP_FRAMES;
    if !(lo..=hi).contains(&o.frames) {
        return Err(CommandError::Input(format!(
            "{} {}: expected {lo} to {hi}",
            o.args.frames, o.frames
        )));
    }
    robot.check(model)?;
    check_dir(out)?;
    let report = runner.report();
    let last_cycle_s = robot.file.simulation.duration_s - 2.0 / robot.file.drive.frequency_hz;
    if let Some(note) = robot.contact_window_note(model, last_cycle_s) {
        report.note(&note);
    }
    let trace = runner.simulate(robot, model)?;
    runner.warn_all(&robot.run_warnings(&trace));
    let mut renderer = Renderer::new(robot, &o.render)?;
    let shutter = renderer.shutter();
    let p = trace.coil_period_ms();
    let t0 = match o.at {
        None => last_cycle_start(&trace),
        Some(m) => {
            let t = locate_moment(o.args.at, robot, &trace, m)?;
            if !(0.0..=trace.end_time()).contains(&t) {
                return Err(CommandError::Input(format!(
                    "{} {m}: the run covers 0 to {} s (simulation.duration_s)",
                    o.args.at,
                    trace.end_time() / 1000.0
                )));
            }
            (t - 0.5 * p).clamp(0.0, (trace.end_time() - p).max(0.0))
        }
    };
    let SnapshotPlan {
        jobs,
        strip_labels,
        first_strip,
        ..
    } = plan(
        &trace,
        &robot.geometry,
        &shutter,
        o.exposure_ms,
        o.frames,
        t0,
    );
    let names: Vec<String> = jobs.iter().map(|j| j.0.clone()).collect();
    let times: Vec<f64> = jobs.iter().map(|j| j.1.sample.t).collect();
    runner.warn_all(robot.drawn_tips_warning(&trace, &times).as_slice());
    let mut strip: Vec<RgbaImage> = Vec::new();
    let mut set = FileSet::begin(out)?;
    let total = jobs.len() as u64;
    renderer.render_stream(jobs.into_iter().map(|j| j.1), |i, img| {
        let bytes = png_bytes(&set.final_path(&names[i]), &img)?;
        set.write_bytes(&names[i], &bytes)?;
        if i >= first_strip {
            strip.push(img);
        }
        report.progress("snapshots", i as u64 + 1, total);
        Ok(())
    })?;
    report.finished("snapshots");
    let sheet = contact_sheet(&strip, &strip_labels, 4);
    let sheet_bytes = png_bytes(&set.final_path("cycle-sheet.png"), &sheet)?;
    set.write_bytes("cycle-sheet.png", &sheet_bytes)?;
    let written = set.commit()?;
    Ok(SnapshotSet {
        written,
        cycle_start_ms: t0,
        period_ms: p,
        adapter: renderer.adapter_name(),
    })
}

/// Encodes an image as PNG, naming the file if that fails.
pub(crate) fn png_bytes(path: &Path, img: &RgbaImage) -> Result<Vec<u8>, OutputError> {
    crate::output::png::encode_rgba(img).map_err(|source| OutputError::Encode {
        what: path.display().to_string(),
        source,
    })
}
