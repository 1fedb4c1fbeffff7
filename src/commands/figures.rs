//! `plot` (the paper's Fig. 5 and Fig. 3, and the drive) and `paper` (every number in the
//! paper's text beside spinwing's).

use super::{CommandError, Runner};
use crate::output::{check_dir, FileSet};
use crate::paper::Row;
use crate::robot::Robot;
use crate::trace::{Metrics, ModelKind, Trace};
use std::path::{Path, PathBuf};

/// The figures `plot` draws for one run, each as a file stem: fig5-dynamics (θ_coil, f_wing,
/// θ_con over the run and its last 3 coil cycles), fig3-back-emf (back-emf and current over a
/// quarter cycle of the prescribed kinematics) and drive (V_s beside the coil current).
pub const PLOT_STEMS: [&str; 3] = ["fig5-dynamics", "fig3-back-emf", "drive"];

/// Runs `model` on `robot` and writes each of [`PLOT_STEMS`] as .png and .svg into `out`;
/// returns the run and the files written.
pub fn plot(
    runner: &Runner<'_>,
    robot: &Robot,
    model: ModelKind,
    out: &Path,
) -> Result<(Trace, Vec<PathBuf>), CommandError> {
    robot.check(model)?;
    check_dir(out)?;
    let trace = runner.simulate(robot, model)?;
    let mut set = FileSet::begin(out)?;
    crate::plot::fig5_dynamics(&trace).write_into(&mut set, PLOT_STEMS[0])?;
    crate::plot::fig3_back_emf(robot).write_into(&mut set, PLOT_STEMS[1])?;
    crate::plot::drive_figure(&trace).write_into(&mut set, PLOT_STEMS[2])?;
    Ok((trace, set.commit()?))
}

/// The robots of the paper's table, loaded with the same overrides.
#[derive(Debug, Clone)]
pub struct PaperRobots {
    /// The calibrated robot (its reduced model gives most rows).
    pub calibrated: Robot,
    /// The robot as printed.
    pub printed: Robot,
    /// The mechanism (the contact ratchet in the rigid model), for its rows; `None` leaves them
    /// out (its run from rest is about a minute of work).
    pub mechanism: Option<Robot>,
}

impl PaperRobots {
    /// The calibrated, printed and (when `mechanism`) mechanism presets with `set` applied to
    /// each.
    pub fn load(set: &[String], mechanism: bool) -> Result<Self, crate::robot::RobotError> {
        Ok(Self {
            calibrated: Robot::load("calibrated", set)?,
            printed: Robot::load("printed", set)?,
            mechanism: if mechanism {
                Some(Robot::load("mechanism", set)?)
            } else {
                None
            },
        })
    }
}

/// The paper's table and where it went.
#[derive(Debug, Clone)]
pub struct PaperTable {
    /// Every row, in the paper's order (paper.json's list).
    pub rows: Vec<Row>,
    /// The calibrated robot's metrics (their provenance heads the table).
    pub calibrated: Metrics,
    /// The table as the command line prints it.
    pub text: String,
    /// paper.md and paper.json, when an output folder was given.
    pub written: Vec<PathBuf>,
}

/// Builds the paper's table from the reduced model on the calibrated, printed and doubled
/// robots (and the rigid model on the mechanism) and, when `out` is given, writes paper.md and
/// paper.json there.
pub fn paper(
    runner: &Runner<'_>,
    robots: &PaperRobots,
    out: Option<&Path>,
) -> Result<PaperTable, CommandError> {
    if let Some(dir) = out {
        check_dir(dir)?;
    }
    let cal = &robots.calibrated;
    let scaled = crate::study::scale::scale_robot(cal, 2.0, 0.0)?;
    let (mut rows, mc) = crate::paper::run(cal, &robots.printed, &scaled, &|r| {
        runner.simulate(r, ModelKind::Reduced)
    })?;
    if let Some(mech) = &robots.mechanism {
        let mm = mech.metrics(&runner.simulate(mech, ModelKind::Rigid)?)?;
        rows.extend(crate::paper::mechanism_rows(
            &mc,
            &mm,
            mech.file.structure.max_coil_angle_deg,
        ));
    }
    let mut written = Vec::new();
    if let Some(dir) = out {
        let header = format!(
            "# The paper's numbers beside spinwing's\n\n{} (`spinwing paper`). Verdicts: match = \
             spinwing's model or law within the paper's rounding or 2 %; close = within 10 %; \
             DIFFERS = more; fitted = the model was fitted to this number; arithmetic = the \
             paper's own arithmetic redone, not a model result; paper inconsistent = the \
             paper's own numbers disagree.\n\n",
            mc.provenance.summary()
        );
        let mut set = FileSet::begin(dir)?;
        set.write_bytes(
            "paper.md",
            format!("{header}{}", crate::paper::markdown(&rows)).as_bytes(),
        )?;
        set.write_json("paper.json", &rows)?;
        written = set.commit()?;
    }
    Ok(PaperTable {
        text: crate::paper::text(&rows),
        rows,
        calibrated: mc,
        written,
    })
}

impl PaperTable {
    /// What the command line prints: the table, then the files written.
    #[must_use]
    pub fn printed(&self) -> String {
        let mut s = self.text.clone();
        if let [md, json] = self.written.as_slice() {
            s += &format!("wrote {} and {}\n", md.display(), json.display());
        }
        s
    }
}
