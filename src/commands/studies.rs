//! `ratchet` (the contact ratchet's redesign cases, §II-E), `lockin` (why it locks: catch locks
//! across voltages and tooth counts) and `scale` (the robot scaled in mass, §IV): each study's
//! runs, its report and its files.

use super::{CommandError, Runner};
use crate::output::{check_dir, FileSet};
use crate::robot::Robot;
use crate::study::{flight, lockin, ratchet};
use crate::trace::{Metrics, ModelKind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A study's outcomes, its report (the .md's text) and the files written.
#[derive(Debug, Clone)]
pub struct Study<T> {
    /// One outcome per case or point.
    pub outcomes: Vec<T>,
    /// The report, STEM.md's text.
    pub markdown: String,
    /// STEM.md, STEM.csv, STEM.png and STEM.svg, when an output folder was given.
    pub written: Vec<PathBuf>,
}

/// Counts a study's finished runs into the report's stage `what`.
fn ticker<'r>(runner: &'r Runner<'_>, what: &'r str, total: usize) -> impl Fn() + Sync + 'r {
    let done = AtomicU64::new(0);
    move || {
        let n = done.fetch_add(1, Ordering::Relaxed) + 1;
        runner.report().progress(what, n, total as u64);
    }
}

/// Writes a study's report, its CSV and its figure into `dir` as STEM.md, STEM.csv and
/// STEM.png/.svg.
fn write_study(
    dir: &Path,
    stem: &str,
    md: &str,
    csv: &str,
    fig: &crate::plot::Figure,
) -> Result<Vec<PathBuf>, CommandError> {
    let mut set = FileSet::begin(dir)?;
    set.write_bytes(&format!("{stem}.md"), md.as_bytes())?;
    set.write_bytes(&format!("{stem}.csv"), csv.as_bytes())?;
    fig.write_into(&mut set, stem)?;
    Ok(set.commit()?)
}

/// Runs the ratchet study's cases ([`ratchet::cases`]) on `base` with the rigid model, in
/// parallel, and writes ratchet.md/.csv/.png/.svg into `out` when given.
pub fn ratchet_study(
    runner: &Runner<'_>,
    base: &Robot,
    out: Option<&Path>,
) -> Result<Study<ratchet::Outcome>, CommandError> {
    super::check_run(base, ModelKind::Rigid, out)?;
    let cases = ratchet::cases();
    let outcomes = ratchet::run(base, &cases, &ticker(runner, "ratchet cases", cases.len()))?;
    runner.report().finished("ratchet cases");
    let prov = base.provenance(ModelKind::Rigid);
    let markdown = ratchet::markdown(&outcomes, &prov.summary());
    let written = match out {
        Some(dir) => write_study(
            dir,
            "ratchet",
            &markdown,
            &ratchet::csv_text(&outcomes, &prov.comment_lines()),
            &crate::plot::ratchet::figure(&outcomes, &prov.summary()),
        )?,
        None => Vec::new(),
    };
    Ok(Study {
        outcomes,
        markdown,
        written,
    })
}

/// Runs the lock-in study's points (each voltage with the ideal clutch and with the contact
/// ratchet at each tooth count) on `base` and writes lockin.md/.csv/.png/.svg into `out` when
/// given. `voltages` and `teeth` are checked by the caller (their messages name its flags).
pub fn lockin_study(
    runner: &Runner<'_>,
    base: &Robot,
    voltages: &[f64],
    teeth: &[u32],
    out: Option<&Path>,
) -> Result<Study<lockin::Outcome>, CommandError> {
    super::check_run(base, ModelKind::Rigid, out)?;
    let points = lockin::points(voltages, teeth, base.file.ratchet.ring_teeth);
    let outcomes = lockin::run(
        base,
        &points,
        &ticker(runner, "lock-in points", points.len()),
    )?;
    runner.report().finished("lock-in points");
    let prov = base.provenance(ModelKind::Rigid).summary();
    let markdown = lockin::markdown(&outcomes, &prov);
    let written = match out {
        Some(dir) => write_study(
            dir,
            "lockin",
            &markdown,
            &lockin::csv_text(&outcomes, &prov),
            &crate::plot::lockin::figure(&outcomes, &prov),
        )?,
        None => Vec::new(),
    };
    Ok(Study {
        outcomes,
        markdown,
        written,
    })
}

/// Runs the flight study (§V's untethered robot, [`flight`]) on `base`: each of its robots at
/// each of `voltages` (checked by the caller, whose flag its messages name), clamped and free,
/// and writes flight.md/.csv/.png/.svg into `out` when given.
pub fn flight_study(
    runner: &Runner<'_>,
    base: &Robot,
    voltages: &[f64],
    out: Option<&Path>,
) -> Result<Study<flight::Outcome>, CommandError> {
    if let Some(dir) = out {
        crate::output::check_dir(dir)?;
    }
    let cases = flight::StudyFile::embedded().map_err(CommandError::Input)?;
    let variants = flight::variants(base, &cases);
    flight::check_variants(base, &variants).map_err(CommandError::Input)?;
    let base_v = base.file.drive.voltage_v;
    let points = flight::points(&variants, voltages, base_v);
    let outcomes = flight::run(
        base,
        &points,
        &cases,
        &ticker(runner, "flight points", points.len()),
    )?;
    runner.report().finished("flight points");
    let budget = flight::WingBudget::of(base, cases.lighter_wing.mass_saved_mg);
    let prov = base.provenance(ModelKind::Rigid).summary();
    let markdown = flight::markdown(&outcomes, &cases, &budget, base_v, &prov);
    let written = match out {
        Some(dir) => write_study(
            dir,
            "flight",
            &markdown,
            &flight::csv_text(&outcomes, &prov),
            &crate::plot::flight::figure(&outcomes, base_v, &prov),
        )?,
        None => Vec::new(),
    };
    Ok(Study {
        outcomes,
        markdown,
        written,
    })
}

/// The robot scaled in mass beside the original.
#[derive(Debug, Clone)]
pub struct Scaled {
    /// The scaled robot (to simulate, render or sweep like any other).
    pub robot: Robot,
    /// The original's metrics (reduced model).
    pub original: Metrics,
    /// The scaled robot's metrics.
    pub scaled: Metrics,
    /// scale.md's text: both side by side and §IV's claim.
    pub markdown: String,
    /// scale.md and scaled-robot.toml, when an output folder was given.
    pub written: Vec<PathBuf>,
}

/// Runs the reduced model on `base` and on `scaled` (from
/// [`crate::study::scale::scale_robot`], which the caller calls so that its errors name the
/// caller's flags) and writes scale.md and scaled-robot.toml into `out` when given.
pub fn scale(
    base: &Robot,
    scaled: Robot,
    mass_factor: f64,
    voltage_exponent: f64,
    out: Option<&Path>,
) -> Result<Scaled, CommandError> {
    if let Some(dir) = out {
        check_dir(dir)?;
    }
    let (original, metrics, markdown) =
        crate::study::scale::compare(base, &scaled, mass_factor, voltage_exponent)?;
    let mut written = Vec::new();
    if let Some(dir) = out {
        let mut set = FileSet::begin(dir)?;
        set.write_bytes("scale.md", markdown.as_bytes())?;
        set.write_bytes("scaled-robot.toml", scaled.to_toml()?.as_bytes())?;
        written = set.commit()?;
    }
    Ok(Scaled {
        robot: scaled,
        original,
        scaled: metrics,
        markdown,
        written,
    })
}
