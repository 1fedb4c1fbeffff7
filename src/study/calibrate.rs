//! Least-squares calibration of robot-file parameters to target metrics (bounded
//! Levenberg–Marquardt after a coarse grid scan, since the wing speed responds to k_coil and the
//! drive frequency through a narrow resonance and is flat — zero — away from it).

use super::{metric_names, metric_value, Runner};
use crate::robot::{Robot, RobotError, SimError};
use rayon::prelude::*;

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

struct Problem<'a> {
    base: &'a Robot,
    params: &'a [FitParam],
    targets: &'a [Target],
    runner: &'a Runner<'a>,
}

impl Problem<'_> {
    fn x_of(&self, u: &[f64]) -> Vec<f64> {
        self.params
            .iter()
            .zip(u)
            .map(|(p, &u)| p.lo + u.clamp(0.0, 1.0) * (p.hi - p.lo))
            .collect()
    }

    /// Relative residuals at normalised point `u` (a failed or invalid run counts as far off).
    fn residuals(&self, u: &[f64]) -> Vec<f64> {
        let x = self.x_of(u);
        let sets: Vec<String> = self
            .params
            .iter()
            .zip(&x)
            .map(|(p, v)| format!("{}={v}", p.key))
            .collect();
        let metrics = self
            .base
            .with_overrides(&sets)
            .ok()
            .and_then(|r| (self.runner)(&r).ok().and_then(|t| r.metrics(&t).ok()));
        self.targets
            .iter()
            .map(|t| {
                let scale = if t.value != 0.0 { t.value.abs() } else { 1.0 };
                match metrics.as_ref().and_then(|m| metric_value(m, &t.metric)) {
                    Some(v) if v.is_finite() => (v - t.value) / scale,
                    _ => 10.0,
                }
            })
            .collect()
    }
}

/// JᵀJ of a Jacobian stored by rows.
fn normal_matrix(jac: &[Vec<f64>], n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|a| {
            (0..n)
                .map(|b| jac.iter().map(|row| row[a] * row[b]).sum())
                .collect()
        })
        .collect()
}

fn cost(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|x| x * x).sum::<f64>()
}

/// Solves a small dense system by Gaussian elimination with partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let pivot = a[c].clone();
        for r in c + 1..n {
            let f = a[r][c] / pivot[c];
            for (x, p) in a[r].iter_mut().zip(&pivot).skip(c) {
                *x -= f * p;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    Some(x)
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

/// The initial scan: `grid` points per parameter (fewer where the grid would pass ~400 runs),
/// in parallel; returns the best point's cost and normalised coordinates, and the runs made.
fn grid_scan(prob: &Problem<'_>, grid: usize, tick: &(dyn Fn() + Sync)) -> (f64, Vec<f64>, usize) {
    let n = prob.params.len();
    let per = grid
        .max(2)
        .min((400f64.powf(1.0 / n as f64)).floor().max(2.0) as usize);
    let total = per.pow(n as u32);
    let starts: Vec<Vec<f64>> = (0..total)
        .map(|mut i| {
            (0..n)
                .map(|_| {
                    let k = i % per;
                    i /= per;
                    k as f64 / (per - 1) as f64
                })
                .collect()
        })
        .collect();
    let scanned: Vec<(f64, Vec<f64>)> = starts
        .par_iter()
        .map(|u| {
            let c = cost(&prob.residuals(u));
            tick();
            (c, u.clone())
        })
        .collect();
    let runs = scanned.len();
    let (c, u) = scanned
        .into_iter()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap_or((f64::INFINITY, vec![0.5; n]));
    (c, u, runs)
}

/// A point of the fit: normalised coordinates, residuals, cost.
struct Fit {
    u: Vec<f64>,
    r: Vec<f64>,
    c: f64,
}

/// Where Levenberg–Marquardt ended: the point, the last Jacobian, the runs it made.
struct Refined {
    at: Fit,
    jac: Vec<Vec<f64>>,
    evaluations: usize,
}

/// Levenberg–Marquardt from `start` in normalised coordinates (forward differences, the step
/// clamped to the bounds), until every target is within [`CLOSE_ENOUGH`], no step improves, or
/// no target moves with any parameter.
fn refine(prob: &Problem<'_>, start: Fit, tick: &(dyn Fn() + Sync)) -> Refined {
    let n = prob.params.len();
    let Fit {
        mut u,
        mut r,
        mut c,
    } = start;
    let mut evals = 0usize;
    let mut lambda = 1e-3;
    let h = 1e-4;
    let mut jac = vec![vec![0.0; n]; r.len()];
    for _ in 0..40 {
        // Close enough: every target within a tenth of the default --tolerance (a run of a
        // contact ratchet costs a minute; refining a lock's plateau further buys nothing).
        if r.iter().all(|x| x.abs() < CLOSE_ENOUGH) {
            break;
        }
        // Forward-difference Jacobian in normalised coordinates (backward at the upper bound).
        let cols: Vec<Vec<f64>> = (0..n)
            .into_par_iter()
            .map(|j| {
                let mut up = u.clone();
                let step = if u[j] + h <= 1.0 { h } else { -h };
                up[j] += step;
                let rj = prob.residuals(&up);
                tick();
                rj.iter().zip(&r).map(|(a, b)| (a - b) / step).collect()
            })
            .collect();
        evals += n;
        for (j, col) in cols.iter().enumerate() {
            for (i, v) in col.iter().enumerate() {
                jac[i][j] = *v;
            }
        }
        // No target moves with any parameter here (a catch lock holds f_wing on a plateau, or
        // the wings are at rest): no direction to step in.
        if jac.iter().flatten().all(|v| *v == 0.0) {
            break;
        }
        let jtj = normal_matrix(&jac, n);
        let jtr: Vec<f64> = (0..n)
            .map(|a| jac.iter().zip(&r).map(|(row, ri)| row[a] * ri).sum())
            .collect();
        let mut improved = false;
        for _ in 0..12 {
            let mut m = jtj.clone();
            for (a, row) in m.iter_mut().enumerate() {
                row[a] += lambda * jtj[a][a].max(1e-12);
            }
            let Some(d) = solve(m, jtr.iter().map(|x| -x).collect()) else {
                break;
            };
            let trial: Vec<f64> = u
                .iter()
                .zip(&d)
                .map(|(a, b)| (a + b).clamp(0.0, 1.0))
                .collect();
            let rt = prob.residuals(&trial);
            evals += 1;
            tick();
            let ct = cost(&rt);
            if ct < c {
                let rel = (c - ct) / c.max(1e-300);
                u = trial;
                r = rt;
                c = ct;
                lambda = (lambda / 3.0).max(1e-9);
                improved = rel > 1e-10;
                break;
            }
            lambda *= 4.0;
        }
        if !improved || c < 1e-20 {
            break;
        }
    }
    Refined {
        at: Fit { u, r, c },
        jac,
        evaluations: evals,
    }
}

/// Standard errors of the fitted values from (JᵀJ)⁻¹ scaled by the residual variance, when
/// over-determined (`dof` > 0); in the parameters' own units.
fn standard_errors(jac: &[Vec<f64>], c: f64, dof: i64, params: &[FitParam]) -> Vec<Option<f64>> {
    let n = params.len();
    let mut errs = vec![None; n];
    if dof > 0 {
        let jtj = normal_matrix(jac, n);
        let s2 = 2.0 * c / dof as f64;
        for (j, e) in errs.iter_mut().enumerate() {
            let mut unit = vec![0.0; n];
            unit[j] = 1.0;
            if let Some(col) = solve(jtj.clone(), unit) {
                if col[j] >= 0.0 {
                    *e = Some((s2 * col[j]).sqrt() * (params[j].hi - params[j].lo));
                }
            }
        }
    }
    errs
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
