//! `resonance` (§III's stepped-sine search: the drive frequency stepped across a band, each
//! point from rest) and `control` (a PI loop on the drive voltage holding f_wing at
//! `control.target_f_wing_rev_s`).

use super::{run_files::write_run, CommandError, Runner};
use crate::output::FileSet;
use crate::robot::Robot;
use crate::sim::control::ControlRun;
use crate::study::resonance::{self, Resonance};
use crate::trace::{Metrics, ModelKind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A band of drive frequencies, Hz (2·f_coil): `from_hz` to `to_hz` in steps of `step_hz`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// The lowest drive frequency, Hz.
    pub from_hz: f64,
    /// The highest drive frequency, Hz.
    pub to_hz: f64,
    /// The step, Hz.
    pub step_hz: f64,
}

impl Default for Band {
    /// §III's search around the robot's 505 Hz drive: 480 to 530 Hz in 1 Hz steps.
    fn default() -> Self {
        Self {
            from_hz: 480.0,
            to_hz: 530.0,
            step_hz: 1.0,
        }
    }
}

/// What the search found and wrote.
#[derive(Debug, Clone)]
pub struct ResonanceSearch {
    /// Every point and the peaks.
    pub found: Resonance,
    /// resonance.csv, .png and .svg, when an output folder was given.
    pub written: Vec<PathBuf>,
}

/// Runs `model` on `robot` from rest at every drive frequency of `band` (in parallel) and, when
/// `out` is given, writes resonance.csv (the robot's provenance first) and its figure there.
pub fn resonance(
    runner: &Runner<'_>,
    robot: &Robot,
    model: ModelKind,
    band: Band,
    out: Option<&Path>,
) -> Result<ResonanceSearch, CommandError> {
    let freqs = resonance::frequencies(band.from_hz, band.to_hz, band.step_hz)
        .map_err(CommandError::Input)?;
    super::check_run(robot, model, out)?;
    let what = format!("{model}, {} frequencies", freqs.len());
    let done = AtomicU64::new(0);
    let report = runner.report();
    let found = resonance::run(robot, model, &freqs, &|| {
        let n = done.fetch_add(1, Ordering::Relaxed) + 1;
        report.progress(&what, n, freqs.len() as u64);
    })?;
    report.finished(&what);
    let mut written = Vec::new();
    if let Some(dir) = out {
        let prov = robot.provenance(model);
        let mut set = FileSet::begin(dir)?;
        set.write_bytes("resonance.csv", found.csv(&prov.comment_lines()).as_bytes())?;
        let caption = format!(
            "{} Hz to {} Hz in steps of {} Hz, each point from rest; {}",
            band.from_hz,
            band.to_hz,
            band.step_hz,
            prov.summary()
        );
        crate::plot::resonance_figure(&found, &caption).write_into(&mut set, "resonance")?;
        written = set.commit()?;
    }
    Ok(ResonanceSearch { found, written })
}

/// The closed loop's run and where it went.
#[derive(Debug, Clone)]
pub struct ControlOutcome {
    /// Every update, the summary and the trace.
    pub run: ControlRun,
    /// The trace's metrics (their steady window the loop's last cycles).
    pub metrics: Metrics,
    /// What the command line prints: the loop's gains and what it achieved.
    pub text: String,
    /// control.csv, control.png/.svg, trace.csv and metrics.json, when an output folder was
    /// given.
    pub written: Vec<PathBuf>,
}

/// Holds f_wing at the robot's `control.target_f_wing_rev_s` with the PI loop of
/// [`crate::sim::control`] and, when `out` is given, writes its log, figure and trace there.
/// The steady window's warnings and a loop that sat on its voltage limits go to the report.
pub fn control(
    runner: &Runner<'_>,
    robot: &Robot,
    model: ModelKind,
    out: Option<&Path>,
) -> Result<ControlOutcome, CommandError> {
    super::check_run(robot, model, out)?;
    let report = runner.report();
    let what = format!("{model}, closed loop");
    let run = crate::sim::control::hold_f_wing(robot, model, &mut |f| {
        report.progress(&what, (f * 1000.0) as u64, 1000);
    })?;
    report.finished(&what);
    let metrics = robot.metrics(&run.trace)?;
    // The steady window's warnings (the coil on its stop, a resonance off the drive, …): the
    // closed loop's last cycles are the robot at the voltage it settled at.
    runner.warn_all(&metrics.warnings);
    let mut written = Vec::new();
    if let Some(dir) = out {
        let mut set = FileSet::begin(dir)?;
        set.write("control.csv", |w| run.write_csv(w))?;
        crate::plot::control_figure(&run).write_into(&mut set, "control")?;
        write_run(&mut set, "", &run.trace, &metrics)?;
        written = set.commit()?;
    }
    let s = &run.summary;
    let k = &robot.file.control;
    let text = format!(
        "PI loop on the drive voltage: kp {} V/(rev/s), ki {} V/rev, every {} coil cycle(s), \
         V in [{}, {}] V\n  target   {} rev/s\n  settled  {}\n  final    {:.3} rev/s at {:.3} V \
         (mean of the last tenth)\n  overshoot {:.3} rev/s; {:.0} % of updates at a voltage \
         limit\n",
        k.kp_v_per_rev_s,
        k.ki_v_per_rev,
        k.period_cycles,
        k.voltage_min_v,
        k.voltage_max_v,
        k.target_f_wing_rev_s,
        s.settle_s.map_or("never within 2 %".into(), |t| format!(
            "within 2 % from {t:.3} s"
        )),
        s.final_f_wing_rev_s,
        s.final_voltage_v,
        s.overshoot_rev_s,
        100.0 * s.saturated_fraction
    );
    if s.settle_s.is_none() && s.saturated_fraction > 0.5 {
        report.warn(&format!(
            "the loop spent {:.0} % of its updates at a voltage limit and never settled: the \
             target needs a voltage outside control.voltage_min_v … control.voltage_max_v (or \
             the run is too short)",
            100.0 * s.saturated_fraction
        ));
    }
    Ok(ControlOutcome {
        run,
        metrics,
        text,
        written,
    })
}

/// What `spinwing hover` computed and wrote.
#[derive(Debug, Clone)]
pub struct HoverOutcome {
    /// Every update, the summary and the trace.
    pub run: crate::sim::hover::HoverRun,
    /// The trace's metrics (with their `flight` block).
    pub metrics: Metrics,
    /// What the command line prints: the loops' gains and what they achieved.
    pub text: String,
    /// hover.csv, hover.png/.svg, trace.csv, flight.csv and metrics.json, when an output folder
    /// was given.
    pub written: Vec<PathBuf>,
}

/// Holds the free robot (`robot` with `flight.mode = "free"`, rigid model) at
/// `hover.target_height_mm` with the cascade of [`crate::sim::hover`] and, when `out` is given,
/// writes hover.csv, its figure, trace.csv, flight.csv and metrics.json there.
pub fn hover(
    runner: &Runner<'_>,
    robot: &Robot,
    out: Option<&Path>,
) -> Result<HoverOutcome, CommandError> {
    let model = ModelKind::Rigid;
    super::check_run(robot, model, out)?;
    let report = runner.report();
    let what = "rigid, free body, height hold".to_string();
    let run = crate::sim::hover::hold_height(robot, &mut |f| {
        report.progress(&what, (f * 1000.0) as u64, 1000);
    })?;
    report.finished(&what);
    let metrics = robot.metrics(&run.trace)?;
    runner.warn_all(&metrics.warnings);
    let mut written = Vec::new();
    if let Some(dir) = out {
        let mut set = FileSet::begin(dir)?;
        set.write("hover.csv", |w| run.write_csv(w))?;
        crate::plot::hover_figure(&run).write_into(&mut set, "hover")?;
        write_run(&mut set, "", &run.trace, &metrics)?;
        written = set.commit()?;
    }
    let s = &run.summary;
    let k = &robot.file.hover;
    let opt = |t: Option<f64>, none: &str| t.map_or(none.to_string(), |t| format!("{t:.3} s"));
    let text = format!(
        "height hold (one rotor, the drive voltage its only input): target {} mm, \
         climb {} mm/s, ω_n 2π·{} Hz, ζ {}, integral {}; wing loop kp {} V/(rev/s), ki {} V/rev; every {} coil \
         cycle(s); V in [{}, {}] V\n  feed-forward  f_h {:.2} rev/s (lift = weight in free \
         air)\n  rotor lag     τ {:.3} s near hover (ω_n·τ = {:.2})\n  liftoff       {}\n  \
         held          {}\n  final         {:.2} mm (rms error {:.2} mm) at {:.2} rev/s, {:.3} V \
         (mean of the last tenth)\n  overshoot     {:.2} mm; {:.0} % of updates at a voltage \
         limit\n  yaw           {:.3} rev/s at the end (one rotor cannot hold it)\n",
        k.target_height_mm,
        k.climb_rate_mm_per_s,
        k.natural_frequency_hz,
        k.damping_ratio,
        if k.integral_time_s > 0.0 {
            format!("T_i {} s", k.integral_time_s)
        } else {
            "off".to_string()
        },
        k.kp_v_per_rev_s,
        k.ki_v_per_rev,
        k.period_cycles,
        k.voltage_min_v,
        k.voltage_max_v,
        s.hover_f_wing_rev_s,
        s.rotor_time_constant_s,
        s.omega_n_tau,
        opt(s.liftoff_s, "never"),
        s.settle_s.map_or(
            format!("never within {} mm", k.band_mm),
            |t| format!("within {} mm from {t:.3} s", k.band_mm)
        ),
        s.final_height_mm,
        s.final_error_rms_mm,
        s.final_f_wing_rev_s,
        s.final_voltage_v,
        s.overshoot_mm,
        100.0 * s.saturated_fraction,
        s.final_yaw_rate_rev_s,
    );
    let text = crate::units::tidy_negative_zeros(&text);
    if s.liftoff_s.is_none() {
        report.warn(&format!(
            "the body never left the table: at hover.voltage_max_v = {} V the wings reached \
             {:.2} rev/s of the {:.2} they must turn to carry its weight (a base that turns with \
             the coil's reaction starves the wings: flight.base_yaw_inertia_mg_mm2)",
            k.voltage_max_v, s.final_f_wing_rev_s, s.hover_f_wing_rev_s
        ));
    } else if s.settle_s.is_none() {
        report.warn(&format!(
            "the height was never held within hover.band_mm = {} mm of {} mm (final {:.2} mm, \
             {:.0} % of updates at a voltage limit): ω_n·τ = {:.2} — above ≈ 3 the loop asks the \
             wings to slow faster than their drag can (the ratchet only pushes: lower \
             hover.natural_frequency_hz); a low ω_n lets a small lift error move the height \
             far (raise it, or set hover.integral_time_s); or the run is too short",
            k.band_mm,
            k.target_height_mm,
            s.final_height_mm,
            100.0 * s.saturated_fraction,
            s.omega_n_tau
        ));
    }
    Ok(HoverOutcome {
        run,
        metrics,
        text,
        written,
    })
}
