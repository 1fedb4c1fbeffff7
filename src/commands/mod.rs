//! Each command of the command line as one library call: it checks what it is given, runs the
//! models, writes its folder as one set of files (nothing half-written, [`crate::output`]) and
//! returns typed results — the paths it wrote, the numbers it found and the text the command
//! line prints. The command line (`src/cli/`) only parses flags, calls these and prints; the
//! Python module calls the same functions, so a result from either front end is the other's,
//! byte for byte.
//!
//! Progress, notes and warnings go through a [`Report`] the caller supplies (progress bars and
//! stderr in the command line, Ctrl-C checks and `warnings.warn` in Python, nothing in
//! [`Quiet`]); the runs go through a [`Runner`], which keeps the last contact-ratchet run so
//! that the demo's paper table, snapshots and records of the mechanism simulate it once.

pub mod calibrate;
pub mod compare;
pub mod demo;
pub mod drive;
pub mod export;
pub mod figures;
pub mod render;
pub mod run_files;
pub mod snapshots;
pub mod studies;
pub mod sweep;
pub mod video;

pub use run_files::{metrics_table, write_run};

use crate::params::{RatchetKind, RobotFile};
use crate::robot::{Robot, SimError};
use crate::trace::{ModelKind, Trace};
use std::sync::Mutex;

/// Where a command's progress, notes and warnings go. Every method has a default that drops
/// what it is told, so a front end implements only what it shows.
pub trait Report: Sync {
    /// The stage `what` is `done` of `total` steps along (called often; cheap).
    fn progress(&self, _what: &str, _done: u64, _total: u64) {}
    /// Work goes on (called often from inside a run, on any thread): a chance to stop it (Python's
    /// Ctrl-C unwinds from here).
    fn poll(&self) {}
    /// The stage `what` has ended (its bar can go).
    fn finished(&self, _what: &str) {}
    /// A line about the work as it happens (`[demo] plotting …`, a note about the run's window).
    fn note(&self, _line: &str) {}
    /// A command's result as the command line prints it on stdout (a table, the files written).
    fn print(&self, _text: &str) {}
    /// A warning about the robot or its run (without the `WARNING: ` the command line adds).
    fn warn(&self, _line: &str) {}
    /// Whether the caller asked the work to stop (a Python Ctrl-C): a video then closes its file
    /// with the frames made so far and returns [`crate::video::VideoJobError::Stopped`].
    fn stop_requested(&self) -> bool {
        false
    }
}

/// A [`Report`] that shows nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl Report for Quiet {}

/// Runs models for the commands, reporting their progress, and keeps the last contact-ratchet
/// run: it costs about a minute, and the demo's paper table, snapshots and contact records all
/// ask for the same one (same parameters and model: the same bits, the runs being
/// deterministic), its provenance the asker's.
pub struct Runner<'a> {
    report: &'a dyn Report,
    last_contact: Mutex<Option<(RobotFile, Trace)>>,
}

impl<'a> Runner<'a> {
    /// A runner that reports to `report`.
    #[must_use]
    pub fn new(report: &'a dyn Report) -> Self {
        Self {
            report,
            last_contact: Mutex::new(None),
        }
    }

    /// Where this runner reports.
    #[must_use]
    pub fn report(&self) -> &'a dyn Report {
        self.report
    }

    /// Runs `model` on `robot`, its progress reported as the stage named after the model.
    pub fn simulate(&self, robot: &Robot, model: ModelKind) -> Result<Trace, SimError> {
        let contact = model == ModelKind::Rigid && robot.file.ratchet.kind == RatchetKind::Contact;
        if contact {
            if let Ok(last) = self.last_contact.lock() {
                if let Some((_, trace)) = last.as_ref().filter(|(f, _)| *f == robot.file) {
                    let mut t = trace.clone();
                    t.provenance = robot.provenance(model);
                    return Ok(t);
                }
            }
        }
        let what = model.to_string();
        let trace = robot.simulate(model, &mut |f| {
            self.report.progress(&what, (f * 1000.0) as u64, 1000);
        });
        self.report.finished(&what);
        if let (true, Ok(t)) = (contact, &trace) {
            if let Ok(mut last) = self.last_contact.lock() {
                *last = Some((robot.file.clone(), t.clone()));
            }
        }
        trace
    }

    /// Reports each of `warnings`.
    pub fn warn_all(&self, warnings: &[String]) {
        for w in warnings {
            self.report.warn(w);
        }
    }
}

/// The checks every command makes before its work: `robot`'s settings for `model`, then the
/// output folder when one is given (bad input fails fast, before any run).
pub(crate) fn check_run(
    robot: &Robot,
    model: ModelKind,
    out: Option<&std::path::Path>,
) -> Result<(), CommandError> {
    robot.check(model)?;
    if let Some(dir) = out {
        crate::output::check_dir(dir)?;
    }
    Ok(())
}

/// `wrote PATH` lines, one per file.
#[must_use]
pub fn wrote(paths: &[std::path::PathBuf]) -> String {
    paths
        .iter()
        .map(|p| format!("wrote {}\n", p.display()))
        .collect()
}

/// Why a command did not finish.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CommandError {
    /// An argument of the call is out of its range (the message names it as the caller's front
    /// end spells it).
    #[error("{0}")]
    Input(String),
    /// The robot file or an override of it.
    #[error(transparent)]
    Robot(#[from] crate::robot::RobotError),
    /// A model would not run, or stopped.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A closed loop's stepping failed.
    #[error(transparent)]
    Step(#[from] crate::sim::StepError),
    /// A sweep's specification or one of its points.
    #[error(transparent)]
    Sweep(#[from] crate::study::sweep::SweepError),
    /// Writing the outputs.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    /// Drawing a figure.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// Rendering (no adapter, a bad size, a frame that failed).
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    /// Writing a glTF export.
    #[error(transparent)]
    Export(#[from] crate::export::ExportError),
    /// Making a video.
    #[error(transparent)]
    Video(#[from] crate::video::VideoJobError),
    /// A calibration missed a target by more than its tolerance: nothing written; the report
    /// says what it reached.
    #[error("{message}")]
    NotReached {
        /// What was missed, and what to change.
        message: String,
        /// The fit's report, as a reached fit prints it.
        report: String,
    },
    /// A calibration's specification or its model runs.
    #[error(transparent)]
    Calibrate(#[from] crate::study::calibrate::CalibrateError),
    /// A file the command lists was not made (a bug, not the input).
    #[error("the command did not produce {}", .0.display())]
    Missing(std::path::PathBuf),
}

impl crate::InputError for CommandError {
    fn is_input_error(&self) -> bool {
        match self {
            Self::Input(_) => true,
            Self::Robot(e) => e.is_input_error(),
            Self::Sim(e) => e.is_input_error(),
            Self::Step(e) => e.is_input_error(),
            Self::Sweep(e) => e.is_input_error(),
            Self::Output(e) => e.is_input_error(),
            Self::Plot(e) => e.is_input_error(),
            Self::Render(e) => e.is_input_error(),
            Self::Video(e) => e.is_input_error(),
            Self::Export(e) => e.is_input_error(),
            Self::NotReached { .. } => true,
            Self::Calibrate(e) => e.is_input_error(),
            Self::Missing(_) => false,
        }
    }
}
