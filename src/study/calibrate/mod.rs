//! Least-squares calibration of robot-file parameters to target metrics (bounded
//! Levenberg–Marquardt after a coarse grid scan, since the wing speed responds to k_coil and the
//! drive frequency through a narrow resonance and is flat — zero — away from it).

mod fit;

use self::fit::{grid_scan, refine, standard_errors, Fit, Problem};
use super::{metric_names, metric_value, Runner};
use crate::robot::{Robot, RobotError, SimError};

/// Why a calibration cannot run (bad input, exit code 2).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrateError {
    /// A `--fit` is malformed.
    #[error("--fit {text}: {message}")]
    Fit {
        /// The text.
        text: String,
        /// What is wrong.
        message: String,
    },
    /// A `--target` is malformed or names no metric.
    #[error("--target {text}: {message}")]
    Target {
        /// The text.
        text: String,
        /// What is wrong.
        message: String,
    },
    /// Nothing to fit, or nothing to fit to.
    #[error("{0}")]
    Nothing(&'static str),
    /// A fitted or bounding value makes the robot invalid.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// The model failed at the fitted point.
    #[error(transparent)]
    Sim(#[from] SimError),
}

impl crate::InputError for CalibrateError {
    fn is_input_error(&self) -> bool {
        match self {
            Self::Fit { .. } | Self::Target { .. } | Self::Nothing(_) => true,
            Self::Robot(e) => e.is_input_error(),
            Self::Sim(e) => e.is_input_error(),
        }
    }
}

/// A parameter to fit, within bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct FitParam {
    /// Dotted robot-file key.
    pub key: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl FitParam {
    /// Parses `key=lo:hi`.
    pub fn parse(text: &str) -> Result<Self, CalibrateError> {
        let err = |m: &str| CalibrateError::Fit {
            text: text.into(),
            message: m.into(),
        };
        let (key, b) = text
            .split_once('=')
            .ok_or_else(|| err("expected key=lo:hi"))?;
        let (lo, hi) = b
            .split_once(':')
            .ok_or_else(|| err("expected bounds lo:hi"))?;
        let lo: f64 = lo
            .trim()
            .parse()
            .map_err(|_| err("lower bound is not a number"))?;
        let hi: f64 = hi
            .trim()
            .parse()
            .map_err(|_| err("upper bound is not a number"))?;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(err("bounds must be finite with lo < hi"));
        }
        Ok(Self {
            key: crate::params::resolve_alias(key.trim()).into(),
            lo,
            hi,
        })
    }
}

/// A measured value a metric should reach.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Metric name (a column of `metrics.json`, e.g. `f_wing_rev_s`).
    pub metric: String,
    /// Target value.
    pub value: f64,
}

impl Target {
    /// Parses `metric=value`, checking the metric exists.
    pub fn parse(text: &str) -> Result<Self, CalibrateError> {
        let err = |m: String| CalibrateError::Target {
            text: text.into(),
            message: m,
        };
        let (k, v) = text
            .split_once('=')
            .ok_or_else(|| err("expected metric=value".into()))?;
        let value: f64 = v
            .trim()
            .parse()
            .map_err(|_| err("value is not a number".into()))?;
        if !value.is_finite() {
            return Err(err("the target must be a finite number".into()));
        }
        let metric = k.trim().to_string();
        let names = metric_names();
        if !names.contains(&metric) {
            return Err(err(format!(
                "no metric `{metric}`{}; metrics are: {}",
                crate::params::suggest::did_you_mean(&metric, names.iter().map(String::as_str)),
                names.join(", ")
            )));
        }
        Ok(Self { metric, value })
    }
}

/// The outcome of a calibration.
#[derive(Debug, Clone)]
pub struct FitResult {
    /// `(key, fitted value, standard error if determined)`.
    pub params: Vec<(String, f64, Option<f64>)>,
    /// `(metric, target, achieved)`.
    pub residuals: Vec<(String, f64, f64)>,
    /// ½·Σ relative residual².
    pub cost: f64,
    /// Model runs used.
    pub evaluations: usize,
    /// The robot with the fitted values.
    pub robot: Robot,
    /// Its metrics (with their warnings).
    pub metrics: crate::trace::Metrics,
}

impl FitResult {
    /// The targets not reached within `tolerance` (relative; absolute for a zero target), each
    /// as `metric = achieved against target (±x %)`: empty when the fit may be written.
    #[must_use]
    pub fn missed(&self, tolerance: f64) -> Vec<String> {
        let fmt = crate::params::fmt_value;
        self.residuals
            .iter()
            .filter_map(|(m, t, got)| {
                let off = relative_miss(*t, *got);
                (off.is_nan() || off.abs() > tolerance)
                    .then(|| format!("{m} = {got:.5} against {} ({:+.3} %)", fmt(*t), 100.0 * off))
            })
            .collect()
    }
}

/// How far `got` is from `target`, relative to it (absolute when the target is 0).
#[must_use]
pub fn relative_miss(target: f64, got: f64) -> f64 {
    if target != 0.0 {
        (got - target) / target.abs()
    } else {
        got
    }
}

/// Checks a calibration's scan and acceptance settings, the error naming the option as the
/// caller spells it (`--grid` / `grid`, `--tolerance` / `tolerance`).
pub fn check_settings(
    grid_name: &str,
    grid: usize,
    tolerance_name: &str,
    tolerance: f64,
) -> Result<(), String> {
    if grid < 2 {
        return Err(format!(
            "{grid_name} {grid}: expected at least 2 points per parameter (the scan is capped at \
             about 400 runs in all)"
        ));
    }
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(format!(
            "{tolerance_name} {}: expected a relative tolerance > 0",
            crate::params::fmt_value(tolerance)
        ));
    }
    Ok(())
}

/// Relative residual below which every target counts as reached and the search stops (a tenth
/// of `calibrate`'s default `--tolerance`, 1e-3).
pub const CLOSE_ENOUGH: f64 = 1e-4;

/// Refuses an empty fit, a key or target given twice, and a key or bound the robot file does
/// not take.
fn check_spec(base: &Robot, params: &[FitParam], targets: &[Target]) -> Result<(), CalibrateError> {
    if params.is_empty() {
        return Err(CalibrateError::Nothing("give at least one --fit key=lo:hi"));
    }
    if targets.is_empty() {
        return Err(CalibrateError::Nothing(
            "give at least one --target metric=value",
        ));
    }
    for (i, p) in params.iter().enumerate() {
        if params[..i].iter().any(|q| q.key == p.key) {
            return Err(CalibrateError::Fit {
                text: format!("{}={}:{}", p.key, p.lo, p.hi),
                message: format!("`{}` is given twice: fit each key once", p.key),
            });
        }
    }
    for (i, t) in targets.iter().enumerate() {
        if targets[..i].iter().any(|u| u.metric == t.metric) {
            return Err(CalibrateError::Target {
                text: format!("{}={}", t.metric, t.value),
                message: format!("`{}` is given twice: give each target once", t.metric),
            });
        }
    }
    // Every key must exist and accept both bounds.
    for p in params {
        for v in [p.lo, p.hi] {
            base.with_overrides(&[format!("{}={v}", p.key)])?;
        }
    }
    Ok(())
}

/// Fits `params` so the model's metrics reach `targets`; `grid` points per parameter for the
/// initial scan (capped so the scan stays under ~400 runs); `tick` is called after each run.
pub fn calibrate(
    base: &Robot,
    params: &[FitParam],
    targets: &[Target],
    runner: &Runner<'_>,
    grid: usize,
    tick: &(dyn Fn() + Sync),
) -> Result<FitResult, CalibrateError> {
    check_spec(base, params, targets)?;
    let prob = Problem {
        base,
        params,
        targets,
        runner,
    };
    let n = params.len();
    let (c, u, scanned) = grid_scan(&prob, grid, tick);
    let r = prob.residuals(&u);
    let fit = refine(&prob, Fit { u, r, c }, tick);
    let (u, c, jac) = (fit.at.u, fit.at.c, fit.jac);
    let mut evals = scanned + 1 + fit.evaluations;
    let x = prob.x_of(&u);
    let errs = standard_errors(&jac, c, targets.len() as i64 - n as i64, params);
    let sets: Vec<String> = params
        .iter()
        .zip(&x)
        .map(|(p, v)| format!("{}={v}", p.key))
        .collect();
    let robot = base.with_overrides(&sets)?;
    let m = robot.metrics(&runner(&robot)?)?;
    evals += 1;
    Ok(FitResult {
        params: params
            .iter()
            .zip(&x)
            .zip(errs)
            .map(|((p, v), e)| (p.key.clone(), *v, e))
            .collect(),
        residuals: targets
            .iter()
            .map(|t| {
                (
                    t.metric.clone(),
                    t.value,
                    metric_value(&m, &t.metric).unwrap_or(f64::NAN),
                )
            })
            .collect(),
        cost: c,
        evaluations: evals,
        robot,
        metrics: m,
    })
}
