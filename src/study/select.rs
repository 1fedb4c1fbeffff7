//! Reading a sweep's answer: constraints on its metrics (`--where 'lift_mg>133'`) and the best
//! point that meets them (`--best lift_to_power_g_per_w`).

use super::sweep::{Row, SweepError};

/// A comparison of a constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `<`
    Lt,
    /// `<=`
    Le,
}

/// A constraint `metric OP value` on a sweep's points.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// A metric column (`lift_mg`, `ledger.residual_uj`, …).
    pub metric: String,
    /// The comparison.
    pub op: Op,
    /// The threshold.
    pub value: f64,
}

impl Condition {
    /// Parses `metric>value`, `metric>=value`, `metric<value` or `metric<=value`, checking the
    /// metric exists.
    pub fn parse(text: &str) -> Result<Self, SweepError> {
        let err = |m: String| SweepError::Where {
            text: text.to_string(),
            message: m,
        };
        let (i, op, len) = [(">=", Op::Ge), ("<=", Op::Le), (">", Op::Gt), ("<", Op::Lt)]
            .iter()
            .find_map(|(s, op)| text.find(s).map(|i| (i, *op, s.len())))
            .ok_or_else(|| err("expected metric>value, >=, < or <= (e.g. lift_mg>133)".into()))?;
        let metric = text[..i].trim().to_string();
        check_metric(&metric).map_err(err)?;
        let raw = text[i + len..].trim();
        let value: f64 = raw
            .parse()
            .map_err(|_| err(format!("`{raw}` is not a number")))?;
        if !value.is_finite() {
            return Err(err("the threshold must be finite".into()));
        }
        Ok(Self { metric, op, value })
    }

    /// Whether `v` meets the constraint (never for NaN).
    #[must_use]
    pub fn holds(&self, v: f64) -> bool {
        match self.op {
            Op::Gt => v > self.value,
            Op::Ge => v >= self.value,
            Op::Lt => v < self.value,
            Op::Le => v <= self.value,
        }
    }
}

/// Which point is best.
#[derive(Debug, Clone, PartialEq)]
pub enum Goal {
    /// The largest value of a metric.
    Max(String),
    /// The smallest value of a metric.
    Min(String),
}

impl Goal {
    /// Parses `metric` or `max:metric` (the largest) or `min:metric` (the smallest).
    pub fn parse(text: &str) -> Result<Self, SweepError> {
        let err = |m: String| SweepError::Best {
            text: text.to_string(),
            message: m,
        };
        let (goal, metric): (fn(String) -> Self, &str) = match text.split_once(':') {
            Some(("max", m)) => (Self::Max, m),
            Some(("min", m)) => (Self::Min, m),
            Some((other, _)) => {
                return Err(err(format!("`{other}:` is not max: or min:")));
            }
            None => (Self::Max, text),
        };
        let metric = metric.trim();
        check_metric(metric).map_err(err)?;
        Ok(goal(metric.to_string()))
    }

    /// The metric.
    #[must_use]
    pub fn metric(&self) -> &str {
        match self {
            Self::Max(m) | Self::Min(m) => m,
        }
    }
}

/// Fails with the nearest metric names when `name` is not a metric column.
fn check_metric(name: &str) -> Result<(), String> {
    let names = super::metric_names();
    if names.iter().any(|n| n == name) {
        Ok(())
    } else {
        Err(format!(
            "no metric `{name}`{}; the metrics are the columns of metrics.json: {}",
            crate::params::suggest::did_you_mean(name, names.iter().map(String::as_str)),
            names.join(", ")
        ))
    }
}

/// A row's value of a metric column (booleans as 1 and 0), if it ran and has one.
#[must_use]
pub fn row_value(row: &Row, metric: &str) -> Option<f64> {
    if row.status != "ok" {
        return None;
    }
    let (_, v) = row.metrics.iter().find(|(k, _)| k == metric)?;
    match v.as_str() {
        "true" => Some(1.0),
        "false" => Some(0.0),
        s => s.parse().ok().filter(|x: &f64| x.is_finite()),
    }
}

/// Which points meet every constraint, and the best of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    /// Per row, whether it ran and meets every constraint.
    pub passes: Vec<bool>,
    /// The row (index into the rows) that meets the constraints and is best, if any.
    pub best: Option<usize>,
}

/// Selects the rows that meet `conditions` and the best of them by `goal` (the first in grid
/// order among equals).
#[must_use]
pub fn select(rows: &[Row], conditions: &[Condition], goal: Option<&Goal>) -> Selection {
    let passes: Vec<bool> = rows
        .iter()
        .map(|r| {
            r.status == "ok"
                && conditions
                    .iter()
                    .all(|c| row_value(r, &c.metric).is_some_and(|v| c.holds(v)))
        })
        .collect();
    let best = goal.and_then(|g| {
        let mut best: Option<(usize, f64)> = None;
        for (i, r) in rows.iter().enumerate() {
            let Some(v) = passes[i].then(|| row_value(r, g.metric())).flatten() else {
                continue;
            };
            let better = match (g, best) {
                (_, None) => true,
                (Goal::Max(_), Some((_, b))) => v > b,
                (Goal::Min(_), Some((_, b))) => v < b,
            };
            if better {
                best = Some((i, v));
            }
        }
        best.map(|(i, _)| i)
    });
    Selection { passes, best }
}

/// Points whose runs warned that [`point_warnings`] names (the rest it counts).
pub const NAMED_WARNING_POINTS: usize = 10;

/// A sweep's warnings as its front ends say them before the summary: `(point N: overrides):
/// …` for each warned point (its warnings as sweep.csv's `warnings` column holds them,
/// `; `-joined), at most [`NAMED_WARNING_POINTS`], then how many more warned.
#[must_use]
pub fn point_warnings(rows: &[super::sweep::Row]) -> Vec<String> {
    let warned: Vec<_> = rows
        .iter()
        .filter_map(|r| {
            r.metrics
                .iter()
                .find(|(k, v)| k == "warnings" && !v.is_empty())
                .map(|(_, v)| (r, v))
        })
        .collect();
    let mut out: Vec<String> = warned
        .iter()
        .take(NAMED_WARNING_POINTS)
        .map(|(r, w)| {
            format!(
                "(point {}: {}): {w}",
                r.point.index,
                r.point.overrides().join(" ")
            )
        })
        .collect();
    if warned.len() > NAMED_WARNING_POINTS {
        out.push(format!(
            "({} more points warn: sweep.csv's warnings column, or --where, finds them)",
            warned.len() - NAMED_WARNING_POINTS
        ));
    }
    out
}
