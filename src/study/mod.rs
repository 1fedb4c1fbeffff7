//! Design studies: parameter sweeps ([`sweep`]), least-squares calibration to measurements
//! ([`calibrate`]), geometric scaling of the robot ([`scale`]) and the two models side by side
//! ([`compare`]).

pub mod calibrate;
pub mod compare;
pub mod contact_check;
pub mod flight;
pub mod lockin;
pub mod ratchet;
pub mod resonance;
pub mod scale;
pub mod select;
pub mod sweep;

use crate::robot::{Robot, SimError};
use crate::trace::{Metrics, Sample, Trace};

/// Runs one model on one robot (the CLI passes the reduced or the rigid model).
pub type Runner<'a> = dyn Fn(&Robot) -> Result<Trace, SimError> + Sync + 'a;

/// The robots of a study's cases (`base` with each case's overrides), all checked for the rigid
/// model before any run, so a bad override fails before any work.
pub(crate) fn rigid_robots<'a>(
    base: &Robot,
    overrides: impl Iterator<Item = &'a [String]>,
) -> Result<Vec<Robot>, SimError> {
    let robots: Vec<Robot> = overrides
        .map(|o| base.with_overrides(o))
        .collect::<Result<_, _>>()?;
    for r in &robots {
        r.check(crate::trace::ModelKind::Rigid)?;
    }
    Ok(robots)
}

/// One rigid run of a study's case: its metrics, or why it failed (a study reports a failed case
/// and goes on).
pub(crate) fn rigid_metrics(robot: &Robot) -> Result<Metrics, String> {
    robot
        .simulate(crate::trace::ModelKind::Rigid, &mut |_| {})
        .and_then(|t| robot.metrics(&t))
        .map_err(|e| e.to_string())
}

/// Flattens metrics into `(column, value)` pairs: nested fields as `ledger.e_in_uj`, values as
/// JSON text (numbers in their shortest round-trip form, `null` for none), lists (the warnings)
/// as their items joined by `; `. Columns are in alphabetical order, the same for every run. The
/// provenance is left out: a table of runs states it once (the sweep CSV's header comment).
#[must_use]
pub fn flatten_metrics(m: &Metrics) -> Vec<(String, String)> {
    fn walk(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
        match v {
            serde_json::Value::Object(map) => {
                for (k, v) in map
                    .iter()
                    .filter(|(k, _)| !(prefix.is_empty() && *k == "provenance"))
                {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v, out);
                }
            }
            serde_json::Value::Null => out.push((prefix.to_string(), String::new())),
            serde_json::Value::Array(items) => out.push((
                prefix.to_string(),
                items
                    .iter()
                    .map(|i| i.as_str().map_or_else(|| i.to_string(), str::to_string))
                    .collect::<Vec<_>>()
                    .join("; "),
            )),
            other => out.push((prefix.to_string(), other.to_string())),
        }
    }
    let mut out = Vec::new();
    walk(
        "",
        &serde_json::to_value(m).unwrap_or(serde_json::Value::Null),
        &mut out,
    );
    out
}

/// Reads a metric by its flattened column name (e.g. `f_wing_rev_s`, `ledger.residual_uj`).
#[must_use]
pub fn metric_value(m: &Metrics, name: &str) -> Option<f64> {
    flatten_metrics(m)
        .into_iter()
        .find(|(k, _)| k == name)
        .and_then(|(_, v)| match v.as_str() {
            "true" => Some(1.0),
            "false" => Some(0.0),
            s => s.parse().ok(),
        })
}

/// The names of all metrics, for error messages.
#[must_use]
pub fn metric_names() -> Vec<String> {
    // The columns depend only on the `Metrics` type: take them from a trivial two-sample trace
    // rather than running a model.
    let samples = vec![
        Sample::default(),
        Sample {
            t: 1.0,
            ..Sample::default()
        },
    ];
    let trace = Trace {
        model: crate::trace::ModelKind::Reduced,
        provenance: Default::default(),
        drive_frequency_hz: 500.0,
        samples,
        contact: None,
        flight: None,
    };
    flatten_metrics(&trace.metrics(1, 30.0))
        .into_iter()
        .map(|(k, _)| k)
        .collect()
}

/// Reads the current value of a robot-file key as text (for reports).
#[must_use]
pub fn metric_value_of_key(robot: &Robot, key: &str) -> Option<String> {
    let v = toml::Value::try_from(&robot.file).ok()?;
    let mut node = &v;
    for part in key.split('.') {
        node = node.get(part)?;
    }
    Some(node.to_string())
}
