//! Chosen points of a sweep run again with full contacts: `spinwing sweep --contact-check N`.
//!
//! A sweep of the mechanism runs on the compliant-pawl law (`ratchet.kind = "compliant"`, or
//! the reduced model of a contact robot: milliseconds a point); the contact ratchet costs tens
//! of seconds a point. This re-runs the points a user cares about (the best N by `--best`
//! among those meeting `--where`, or the first N meeting it) with the rigid model and the
//! contact ratchet, and sets each beside the law's numbers with the difference.

use super::select::{row_value, Goal, Selection};
use super::sweep::Row;
use crate::robot::{Robot, SimError};
use crate::trace::{Metrics, ModelKind};

/// Reads one compared metric.
pub type MetricOf = fn(&Metrics) -> f64;

/// The metrics the check compares: column and what it prints.
pub const CHECKED: [(&str, MetricOf); 6] = [
    ("f_wing_rev_s", |m| m.f_wing_rev_s),
    ("theta_coil_max_deg", |m| m.theta_coil_max_deg),
    ("theta_coil_min_deg", |m| m.theta_coil_min_deg),
    ("engaged_fraction", |m| m.engaged_fraction),
    ("lift_mg", |m| m.lift_mg),
    ("p_net_mw", |m| m.p_net_mw),
];

/// One point run with the law and with the contacts.
#[derive(Debug, Clone)]
pub struct Checked {
    /// The point's index in the grid.
    pub index: usize,
    /// Its overrides.
    pub overrides: Vec<String>,
    /// The sweep's run of it, again (its model and ratchet).
    pub law: Metrics,
    /// The rigid model with `ratchet.kind = "contact"`.
    pub contact: Metrics,
}

/// The rows to check: the passing, finished rows ranked by `goal` (best first), or in grid
/// order without one; at most `n`.
#[must_use]
pub fn pick(rows: &[Row], sel: &Selection, goal: Option<&Goal>, n: usize) -> Vec<usize> {
    let mut ok: Vec<usize> = (0..rows.len())
        .filter(|&i| rows[i].status == "ok" && sel.passes.get(i).copied().unwrap_or(true))
        .collect();
    if let Some(g) = goal {
        let key = |i: usize| row_value(&rows[i], g.metric()).unwrap_or(f64::NAN);
        ok.retain(|&i| key(i).is_finite());
        ok.sort_by(|&a, &b| {
            let (x, y) = (key(a), key(b));
            match g {
                Goal::Max(_) => y.total_cmp(&x),
                Goal::Min(_) => x.total_cmp(&y),
            }
        });
    }
    ok.truncate(n);
    ok
}

/// Runs each picked point of the sweep on `base` again with `model` (the sweep's) and with the
/// contact ratchet in the rigid model, calling `tick` after each.
pub fn run(
    base: &Robot,
    model: ModelKind,
    rows: &[Row],
    picked: &[usize],
    tick: &mut dyn FnMut(),
) -> Result<Vec<Checked>, SimError> {
    let mut out = Vec::with_capacity(picked.len());
    for &i in picked {
        let overrides = rows[i].point.overrides();
        let robot = base.with_overrides(&overrides)?;
        let law = robot.metrics(&robot.simulate(model, &mut |_| {})?)?;
        let contact_robot = robot.with_overrides(&["ratchet.kind=contact".to_string()])?;
        contact_robot.check(ModelKind::Rigid)?;
        let contact =
            contact_robot.metrics(&contact_robot.simulate(ModelKind::Rigid, &mut |_| {})?)?;
        out.push(Checked {
            index: rows[i].point.index,
            overrides,
            law,
            contact,
        });
        tick();
    }
    Ok(out)
}

/// The check as CSV under `comment` (the sweep's provenance as `#` lines): a row per point, each
/// metric's law and contact values and their difference (contact − law).
#[must_use]
pub fn csv(comment: &str, checked: &[Checked]) -> String {
    let mut s = format!("{comment}index,point");
    for (name, _) in CHECKED {
        s += &format!(",{name}_law,{name}_contact,{name}_difference");
    }
    s += "\n";
    for c in checked {
        s += &format!("{},\"{}\"", c.index, c.overrides.join(" "));
        for (_, get) in CHECKED {
            let (a, b) = (get(&c.law), get(&c.contact));
            s += &format!(
                ",{},{},{}",
                crate::params::fmt_value(a),
                crate::params::fmt_value(b),
                crate::params::fmt_value(b - a)
            );
        }
        s += "\n";
    }
    s
}

/// The check as the table `sweep` prints.
#[must_use]
pub fn table(checked: &[Checked]) -> String {
    let mut s = String::from(
        "contact check (the rigid model with the contact ratchet beside the sweep's run):\n",
    );
    for c in checked {
        s += &format!("  point {} ({}):\n", c.index, c.overrides.join(" "));
        for (name, get) in CHECKED {
            let (a, b) = (get(&c.law), get(&c.contact));
            let rel = if a != 0.0 {
                format!(" ({:+.2} %)", 100.0 * (b - a) / a.abs())
            } else {
                String::new()
            };
            s += &format!("    {name:<20} {a:>10.4} → {b:>10.4}  {:+.4}{rel}\n", b - a);
        }
        for w in &c.contact.warnings {
            s += &format!("    WARNING (contact) {w}\n");
        }
    }
    s
}
