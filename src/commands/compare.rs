//! `compare`: the reduced and the rigid-body model on one robot, side by side — and, for a robot
//! with the mechanism, a third run: the rigid model with the other mechanism (the contact
//! ratchet beside the compliant law, or the law beside the contacts).

use super::{run_files::write_run, CommandError, Runner};
use crate::output::FileSet;
use crate::plot::{compare_overlay_png, OverlayStyle};
use crate::robot::Robot;
use crate::study::compare::{self, Row};
use crate::trace::{Metrics, ModelKind, Trace};
use std::path::{Path, PathBuf};

/// One model's run in a comparison.
#[derive(Debug, Clone)]
pub struct ComparedRun {
    /// The robot it ran (the third run's has the other ratchet kind).
    pub robot: Robot,
    /// Its trace.
    pub trace: Trace,
    /// Its metrics.
    pub metrics: Metrics,
}

/// What `compare` found and wrote.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The reduced model's run.
    pub reduced: ComparedRun,
    /// The rigid-body model's run.
    pub rigid: ComparedRun,
    /// The rigid model with the other mechanism, for a robot with the mechanism.
    pub third: Option<ComparedRun>,
    /// Every metric side by side (compare.csv's rows).
    pub rows: Vec<Row>,
    /// compare.md's text.
    pub markdown: String,
    /// The files written, in the order written (each run's trace.csv, events.csv where it has
    /// one and metrics.json, then compare.csv, compare.md, compare.png), when an output folder
    /// was given.
    pub written: Vec<PathBuf>,
}

/// Runs both models (and the third run) on `robot` and, when `out` is given, writes
/// `out/{reduced,rigid,third}/` (trace.csv, metrics.json), compare.csv, compare.md and
/// compare.png. Every model's settings and the folder are checked before any run.
pub fn compare(
    runner: &Runner<'_>,
    robot: &Robot,
    out: Option<&Path>,
) -> Result<Comparison, CommandError> {
    super::check_run(robot, ModelKind::Rigid, out)?;
    let third_robot = match compare::third_kind(robot.file.ratchet.kind) {
        Some(kind) => {
            let r = robot.with_overrides(&[format!("ratchet.kind={}", kind.name())])?;
            r.check(ModelKind::Rigid)?;
            Some(r)
        }
        None => None,
    };
    let reduced = runner.simulate(robot, ModelKind::Reduced)?;
    let rigid = runner.simulate(robot, ModelKind::Rigid)?;
    let third = match &third_robot {
        Some(r) => Some(runner.simulate(r, ModelKind::Rigid)?),
        None => None,
    };
    let (ma, mb) = (robot.metrics(&reduced)?, robot.metrics(&rigid)?);
    let mc = match (&third_robot, &third) {
        (Some(r), Some(t)) => Some(r.metrics(t)?),
        _ => None,
    };
    let rows = compare::rows3(&ma, &mb, mc.as_ref());
    let markdown =
        crate::units::tidy_negative_zeros(&compare::markdown3(&ma, &mb, mc.as_ref(), &rows));
    let mut written = Vec::new();
    if let Some(dir) = out {
        let mut set = FileSet::begin(dir)?;
        write_run(&mut set, "reduced/", &reduced, &ma)?;
        write_run(&mut set, "rigid/", &rigid, &mb)?;
        if let (Some(t), Some(m)) = (&third, &mc) {
            write_run(&mut set, "third/", t, m)?;
        }
        set.write("compare.csv", |w| {
            compare::write_csv3(&ma, &mb, mc.as_ref(), &rows, w)
        })?;
        set.write_bytes("compare.md", markdown.as_bytes())?;
        let mut traces = vec![&reduced, &rigid];
        traces.extend(third.as_ref());
        let png = compare_overlay_png(&traces, &OverlayStyle::default())?;
        set.write_bytes("compare.png", &png)?;
        written = set.commit()?;
    }
    let run = |robot: &Robot, trace: Trace, metrics: Metrics| ComparedRun {
        robot: robot.clone(),
        trace,
        metrics,
    };
    Ok(Comparison {
        reduced: run(robot, reduced, ma),
        rigid: run(robot, rigid, mb),
        third: match (third_robot, third, mc) {
            (Some(r), Some(t), Some(m)) => Some(run(&r, t, m)),
            _ => None,
        },
        rows,
        markdown,
        written,
    })
}

impl Comparison {
    /// What the command line prints: compare.md's text and the files written into `out`.
    #[must_use]
    pub fn text(&self, out: &Path) -> String {
        let third_dir = if self.third.is_some() {
            format!(" and {}", out.join("third").display())
        } else {
            String::new()
        };
        format!(
            "{}wrote {}, {}, {}, and the traces in {} and {}{third_dir}\n",
            self.markdown,
            out.join("compare.csv").display(),
            out.join("compare.md").display(),
            out.join("compare.png").display(),
            out.join("reduced").display(),
            out.join("rigid").display()
        )
    }
}
