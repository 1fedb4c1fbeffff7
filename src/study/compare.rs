//! The reduced and the rigid-body model on one robot, metric by metric: the table of
//! `spinwing compare` (compare.csv, compare.md) and of Python's `spinwing.compare`.

use crate::trace::Metrics;
use std::io::Write;

/// One compared metric: name (with unit) and its value in each model.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Metric name with its unit.
    pub metric: &'static str,
    /// Reduced model's value.
    pub reduced: f64,
    /// Rigid model's value.
    pub rigid: f64,
    /// Whether a relative difference means anything: not for quantities that are ~0 by nature
    /// (the ledger's residual), circular (a phase) or a count of the window.
    pub relative_meaningful: bool,
}

impl Row {
    /// rigid − reduced.
    #[must_use]
    pub fn difference(&self) -> f64 {
        self.rigid - self.reduced
    }

    /// (rigid − reduced) / |reduced|, or NaN where that means nothing (see
    /// [`Row::relative_meaningful`]) or the reduced value is 0.
    #[must_use]
    pub fn relative(&self) -> f64 {
        if !self.relative_meaningful || self.reduced == 0.0 {
            f64::NAN
        } else {
            self.difference() / self.reduced.abs()
        }
    }
}

/// Reads one metric.
type MetricOf = fn(&Metrics) -> f64;

/// The metrics both models are compared on.
#[must_use]
pub fn rows(a: &Metrics, b: &Metrics) -> Vec<Row> {
    let get: [(&'static str, MetricOf); 21] = [
        ("f_wing_rev_s", |m| m.f_wing_rev_s),
        ("f_wing_min_rev_s", |m| m.f_wing_min_rev_s),
        ("f_wing_max_rev_s", |m| m.f_wing_max_rev_s),
        ("ripple_pct", |m| m.ripple_pct),
        ("engaged_fraction", |m| m.engaged_fraction),
        ("engagements_per_cycle", |m| m.engagements_per_cycle),
        ("coil_frequency_hz", |m| m.coil_frequency_hz),
        ("coil_phase_deg", |m| m.coil_phase_deg),
        ("theta_coil_max_deg", |m| m.theta_coil_max_deg),
        ("theta_coil_min_deg", |m| m.theta_coil_min_deg),
        ("theta_con_max_deg", |m| m.theta_con_max_deg),
        ("p_mech_mw", |m| m.p_mech_mw),
        ("p_heat_mw", |m| m.p_heat_mw),
        ("p_net_mw", |m| m.p_net_mw),
        ("p_aero_mw", |m| m.p_aero_mw),
        ("p_loss_mw", |m| m.p_loss_mw),
        ("lift_mn", |m| m.lift_mn),
        ("lift_to_power_g_per_w", |m| m.lift_to_power_g_per_w),
        ("t95_s", |m| m.t95_s.unwrap_or(f64::NAN)),
        ("ledger_residual_relative", |m| m.ledger.residual_relative),
        ("window_cycles", |m| f64::from(m.window_cycles)),
    ];
    get.iter()
        .map(|&(metric, f)| Row {
            metric,
            reduced: f(a),
            rigid: f(b),
            relative_meaningful: !matches!(
                metric,
                "ledger_residual_relative" | "coil_phase_deg" | "window_cycles"
            ),
        })
        .collect()
}

/// Formats the rows as a Markdown table, under what produced them.
#[must_use]
pub fn markdown(reduced: &Metrics, rigid: &Metrics, rows: &[Row]) -> String {
    let mut s = format!(
        "# reduced vs rigid: {}\n\n- reduced: {}\n- rigid: {}\n",
        reduced.provenance.robot_name,
        reduced.provenance.summary(),
        rigid.provenance.summary()
    );
    for (model, m) in [("reduced", reduced), ("rigid", rigid)] {
        for w in &m.warnings {
            s += &format!("- **WARNING ({model})**: {w}\n");
        }
    }
    s += "\n| metric | reduced | rigid | difference | relative |\n|---|---:|---:|---:|---:|\n";
    for r in rows {
        s += &format!(
            "| {} | {:.6} | {:.6} | {:+.6} | {} |\n",
            r.metric,
            r.reduced,
            r.rigid,
            r.difference(),
            fmt_relative(r.relative())
        );
    }
    s +=
        "\nNotes: the rigid model's shaft has inertia (`rigid.shaft_inertia_mg_mm2`), the reduced \
          model's none; the two agree as it falls. Between main engagements such a shaft rings on \
          the steel spring and its backswings touch the ring briefly (chatter): \
          `engaged_fraction` counts those steps too, and `engagements_per_cycle` counts the \
          catches. The ledger residual is already relative to the electrical energy drawn over \
          the window, a phase is circular and the window a count: their rows give the absolute \
          difference only.\n";
    s
}

fn fmt_relative(x: f64) -> String {
    if x.is_finite() {
        format!("{:+.4} %", 100.0 * x)
    } else {
        "—".into()
    }
}

/// Writes compare.csv: both runs' provenance as comment lines, then a row per metric
/// (`metric,reduced,rigid,difference,relative`; the relative difference empty where it means
/// nothing).
pub fn write_csv(
    reduced: &Metrics,
    rigid: &Metrics,
    rows: &[Row],
    mut w: impl Write,
) -> std::io::Result<()> {
    write!(w, "{}", reduced.provenance.comment_lines())?;
    writeln!(w, "# rigid model: {}", rigid.provenance.summary())?;
    writeln!(w, "metric,reduced,rigid,difference,relative")?;
    for r in rows {
        let rel = r.relative();
        writeln!(
            w,
            "{},{},{},{},{}",
            r.metric,
            r.reduced,
            r.rigid,
            r.difference(),
            if rel.is_finite() {
                rel.to_string()
            } else {
                String::new()
            }
        )?;
    }
    Ok(())
}
