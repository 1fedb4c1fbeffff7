//! `video`: a window of a run as an image sequence or video ([`crate::video::VideoJob`]), the
//! model run just long enough for it.

use super::{CommandError, Runner};
use crate::params::{check_run_length, run_flags};
use crate::robot::Robot;
use crate::video::{VideoJob, Written};

/// Makes the video `job` asks for of `robot`: the frames' instants checked, the output's folder
/// made, `robot` run to the window's end (its `simulation.duration_s` replaced) and rendered
/// frame by frame into the encoder. The run's warnings come back in [`Written::warnings`] for
/// the caller to show; a note on the contact ratchet's window goes to the report.
pub fn video(runner: &Runner<'_>, robot: &Robot, job: &VideoJob) -> Result<Written, CommandError> {
    let times = job.frame_times(robot)?;
    crate::output::ensure_parent(&job.out)?;
    let from = run_flags(
        job.args.to,
        job.to_s,
        job.args.exposure_us,
        job.exposure_ms * 1000.0,
    );
    check_run_length(&from, job.duration_s()).map_err(CommandError::Input)?;
    let run_robot =
        robot.with_overrides(&[format!("simulation.duration_s={}", job.duration_s())])?;
    run_robot.check(job.model)?;
    if let Some(t) = &job.record {
        t.check(0).map_err(crate::video::VideoJobError::from)?;
    }
    let report = runner.report();
    if let Some(note) = times
        .first()
        .and_then(|t| run_robot.contact_window_note(job.model, t / 1000.0))
    {
        report.note(&note);
    }
    let model = job.model.to_string();
    let mut simulated = false;
    let written = job.render(
        &run_robot,
        &times,
        &mut |f| report.progress(&model, (f * 1000.0) as u64, 1000),
        &mut |done, total| {
            if !simulated {
                report.finished(&model);
                simulated = true;
            }
            report.progress("render", done as u64, total as u64);
            !report.stop_requested()
        },
    )?;
    report.finished(&model);
    report.finished("render");
    Ok(written)
}
