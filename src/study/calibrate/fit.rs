//! The fit itself: the problem in normalised coordinates, the grid scan, bounded
//! Levenberg–Marquardt and the standard errors.

use super::{FitParam, Target, CLOSE_ENOUGH};
use crate::robot::Robot;
use crate::study::{metric_value, Runner};
use rayon::prelude::*;

pub(super) struct Problem<'a> {
    pub(super) base: &'a Robot,
    pub(super) params: &'a [FitParam],
    pub(super) targets: &'a [Target],
    pub(super) runner: &'a Runner<'a>,
}

impl Problem<'_> {
    pub(super) fn x_of(&self, u: &[f64]) -> Vec<f64> {
        self.params
            .iter()
            .zip(u)
            .map(|(p, &u)| p.lo + u.clamp(0.0, 1.0) * (p.hi - p.lo))
            .collect()
    }

    /// Relative residuals at normalised point `u` (a failed or invalid run counts as far off).
    pub(super) fn residuals(&self, u: &[f64]) -> Vec<f64> {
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

/// The initial scan: `grid` points per parameter (fewer where the grid would pass ~400 runs),
/// in parallel; returns the best point's cost and normalised coordinates, and the runs made.
pub(super) fn grid_scan(
    prob: &Problem<'_>,
    grid: usize,
    tick: &(dyn Fn() + Sync),
) -> (f64, Vec<f64>, usize) {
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
pub(super) struct Fit {
    pub(super) u: Vec<f64>,
    pub(super) r: Vec<f64>,
    pub(super) c: f64,
}

/// Where Levenberg–Marquardt ended: the point, the last Jacobian, the runs it made.
pub(super) struct Refined {
    pub(super) at: Fit,
    pub(super) jac: Vec<Vec<f64>>,
    pub(super) evaluations: usize,
}

/// Levenberg–Marquardt from `start` in normalised coordinates (forward differences, the step
/// clamped to the bounds), until every target is within [`CLOSE_ENOUGH`], no step improves, or
/// no target moves with any parameter.
pub(super) fn refine(prob: &Problem<'_>, start: Fit, tick: &(dyn Fn() + Sync)) -> Refined {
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
pub(super) fn standard_errors(
    jac: &[Vec<f64>],
    c: f64,
    dof: i64,
    params: &[FitParam],
) -> Vec<Option<f64>> {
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
