//! The reduced and the rigid-body model on one robot, metric by metric: the table of
//! `spinwing compare` (compare.csv, compare.md) and of Python's `spinwing.compare`.

use crate::trace::Metrics;
use std::io::Write;

/// One compared metric: name (with unit) and its value in each model.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Metric name with its unit.
    pub metric: &'static str,
    /// Reduced model's value; `None` where the run has none (`t95_s` of wings that never
    /// reached 95 % of their final speed).
    pub reduced: Option<f64>,
    /// Rigid model's value, `None` as for [`Row::reduced`].
    pub rigid: Option<f64>,
    /// The third run's value where there is one (a mechanism robot: the rigid model with the
    /// other mechanism, [`third_kind`]), `None` as for [`Row::reduced`].
    pub third: Option<f64>,
    /// Whether a relative difference means anything: not for quantities that are ~0 by nature
    /// (the ledger's residual), circular (a phase) or a count of the window.
    pub relative_meaningful: bool,
}

impl Row {
    /// rigid − reduced, where both have a value.
    #[must_use]
    pub fn difference(&self) -> Option<f64> {
        Some(self.rigid? - self.reduced?)
    }

    /// (rigid − reduced) / |reduced|, or `None` where that means nothing (see
    /// [`Row::relative_meaningful`]), a value is missing or the reduced value is 0.
    #[must_use]
    pub fn relative(&self) -> Option<f64> {
        self.relative_of(self.difference())
    }

    /// third − reduced, where both have a value.
    #[must_use]
    pub fn third_difference(&self) -> Option<f64> {
        Some(self.third? - self.reduced?)
    }

    /// (third − reduced) / |reduced|, as [`Row::relative`].
    #[must_use]
    pub fn third_relative(&self) -> Option<f64> {
        self.relative_of(self.third_difference())
    }

    fn relative_of(&self, difference: Option<f64>) -> Option<f64> {
        let reduced = self.reduced?;
        if !self.relative_meaningful || reduced == 0.0 {
            None
        } else {
            Some(difference? / reduced.abs())
        }
    }
}

/// The mechanism kind a third `compare` run takes, for a robot with the mechanism: the contact
/// ratchet beside a compliant robot's two runs, the compliant law beside a contact robot's
/// (whose reduced run is already the compliant law); `None` for the other ratchets.
#[must_use]
pub fn third_kind(kind: crate::params::RatchetKind) -> Option<crate::params::RatchetKind> {
    use crate::params::RatchetKind;
    match kind {
        RatchetKind::Compliant => Some(RatchetKind::Contact),
        RatchetKind::Contact => Some(RatchetKind::Compliant),
        RatchetKind::Ideal | RatchetKind::Toothed => None,
    }
}

/// Reads one metric.
type MetricOf = fn(&Metrics) -> Option<f64>;

/// The metrics both models are compared on.
#[must_use]
pub fn rows(a: &Metrics, b: &Metrics) -> Vec<Row> {
    rows3(a, b, None)
}

/// The metrics the two models, and a third run where there is one, are compared on.
#[must_use]
pub fn rows3(a: &Metrics, b: &Metrics, c: Option<&Metrics>) -> Vec<Row> {
    let get: [(&'static str, MetricOf); 24] = [
        ("f_wing_rev_s", |m| Some(m.f_wing_rev_s)),
        ("f_wing_min_rev_s", |m| Some(m.f_wing_min_rev_s)),
        ("f_wing_max_rev_s", |m| Some(m.f_wing_max_rev_s)),
        ("ripple_pct", |m| Some(m.ripple_pct)),
        ("engaged_fraction", |m| Some(m.engaged_fraction)),
        ("engagements_per_cycle", |m| Some(m.engagements_per_cycle)),
        ("coil_frequency_hz", |m| Some(m.coil_frequency_hz)),
        ("coil_phase_deg", |m| Some(m.coil_phase_deg)),
        ("theta_coil_max_deg", |m| Some(m.theta_coil_max_deg)),
        ("theta_coil_min_deg", |m| Some(m.theta_coil_min_deg)),
        ("theta_con_max_deg", |m| Some(m.theta_con_max_deg)),
        ("p_mech_mw", |m| Some(m.p_mech_mw)),
        ("p_heat_mw", |m| Some(m.p_heat_mw)),
        ("p_net_mw", |m| Some(m.p_net_mw)),
        ("p_aero_mw", |m| Some(m.p_aero_mw)),
        ("p_loss_mw", |m| Some(m.p_loss_mw)),
        ("lift_mn", |m| Some(m.lift_mn)),
        ("lift_to_power_g_per_w", |m| Some(m.lift_to_power_g_per_w)),
        ("p_ratchet_mw", |m| Some(m.p_ratchet_mw)),
        ("backswing_deg_per_cycle", |m| {
            Some(m.backswing_deg_per_cycle)
        }),
        ("stop_hits_per_s", |m| Some(m.stop_hits_per_s)),
        ("t95_s", |m| m.t95_s),
        ("ledger_residual_relative", |m| {
            Some(m.ledger.residual_relative)
        }),
        ("window_cycles", |m| Some(f64::from(m.window_cycles))),
    ];
    get.iter()
        .map(|&(metric, f)| Row {
            metric,
            reduced: f(a),
            rigid: f(b),
            third: c.and_then(f),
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
    markdown3(reduced, rigid, None, rows)
}

/// Formats the rows of two runs, and a third where there is one ([`rows3`]), as a Markdown
/// table under what produced them; the third's columns are its value and its difference from
/// the reduced model.
#[must_use]
pub fn markdown3(
    reduced: &Metrics,
    rigid: &Metrics,
    third: Option<&Metrics>,
    rows: &[Row],
) -> String {
    let mut s = match third {
        None => format!(
            "# reduced vs rigid: {}\n\n- reduced: {}\n- rigid: {}\n",
            reduced.provenance.robot_name,
            reduced.provenance.summary(),
            rigid.provenance.summary()
        ),
        Some(t) => format!(
            "# reduced vs rigid vs {}: {}\n\n- reduced: {}\n- rigid: {}\n- {}: {}\n",
            t.provenance.model,
            reduced.provenance.robot_name,
            reduced.provenance.summary(),
            rigid.provenance.summary(),
            t.provenance.model,
            t.provenance.summary()
        ),
    };
    let third_name = third.map(|t| t.provenance.model.clone());
    let mut runs = vec![
        ("reduced".to_string(), reduced),
        ("rigid".to_string(), rigid),
    ];
    if let (Some(t), Some(name)) = (third, &third_name) {
        runs.push((name.clone(), t));
    }
    for (model, m) in &runs {
        for w in &m.warnings {
            s += &format!("- **WARNING ({model})**: {w}\n");
        }
    }
    s += "\n| metric | reduced | rigid | difference | relative |";
    if let Some(name) = &third_name {
        s += &format!(" {name} | difference | relative |");
    }
    s += "\n|---|---:|---:|---:|---:|";
    if third.is_some() {
        s += "---:|---:|---:|";
    }
    s += "\n";
    for r in rows {
        let cell = |x: Option<f64>, sign: bool| match x {
            Some(x) if sign => format!("{x:+.6}"),
            Some(x) => format!("{x:.6}"),
            None => "—".into(),
        };
        s += &format!(
            "| {} | {} | {} | {} | {} |",
            r.metric,
            cell(r.reduced, false),
            cell(r.rigid, false),
            cell(r.difference(), true),
            fmt_relative(r.relative())
        );
        if third.is_some() {
            s += &format!(
                " {} | {} | {} |",
                cell(r.third, false),
                cell(r.third_difference(), true),
                fmt_relative(r.third_relative())
            );
        }
        s += "\n";
    }
    s += if third.is_some() {
        "\nNotes: differences are from the reduced model. The reduced model carries the ratchet's \
         shaft as a body of its own and the compliant-pawl law (README \"The compliant-pawl \
         ratchet\"); the rigid model runs the same law on rapier bodies, the contact ratchet \
         resolves every beam and tooth as rapier contacts. The contact ratchet's catch comes a \
         little later each cycle (its tips close their clearance through soft contacts) and \
         its tips bounce after it (`engagements_per_cycle`), which the quasi-static law, \
         inelastic by construction, does not: its `engaged_fraction` is the lower. The ledger \
         residual is already relative to the electrical energy drawn over the window, a phase \
         is circular and the window a count: their rows give the absolute difference only.\n"
    } else {
        "\nNotes: the rigid model's shaft has inertia (`rigid.shaft_inertia_mg_mm2`), the reduced \
          model's none; the two agree as it falls. Between main engagements such a shaft rings on \
          the steel spring and its backswings touch the ring briefly (chatter): \
          `engaged_fraction` counts those steps too, and `engagements_per_cycle` counts the \
          catches. The ledger residual is already relative to the electrical energy drawn over \
          the window, a phase is circular and the window a count: their rows give the absolute \
          difference only.\n"
    };
    s += &beside_the_paper(&runs);
    s
}

/// What §III measured (and §II-B, §II-F state) beside both models: the robot the mechanism is
/// fitted to (`--robot mechanism`).
fn beside_the_paper(runs: &[(String, &Metrics)]) -> String {
    type Get = fn(&Metrics) -> String;
    let rows: [(&str, &str, &str, Get); 9] = [
        ("f_wing", "§III", "≈ 47 rev/s", |m| {
            format!("{:.2} rev/s", m.f_wing_rev_s)
        }),
        ("θ_coil max", "§III", "≈ 26°", |m| {
            format!("{:.2}°", m.theta_coil_max_deg)
        }),
        (
            "θ_coil min / stop hits",
            "§II-F",
            "> −30° (the stop)",
            |m| {
                format!(
                    "{:.2}° / {:.0} per s",
                    m.theta_coil_min_deg, m.stop_hits_per_s
                )
            },
        ),
        ("ripple", "§II-D, §II-F", "≈ ±2 %", |m| {
            format!("±{:.2} %", m.ripple_pct)
        }),
        ("engaged", "§II-F", "≈ 50 % of a cycle", |m| {
            format!("{:.1} %", 100.0 * m.engaged_fraction)
        }),
        ("lift", "§III", "> 138 mg", |m| {
            format!("{:.1} mg", m.lift_mg)
        }),
        ("P_net", "abstract", "≈ 60 mW", |m| {
            format!("{:.2} mW", m.p_net_mw)
        }),
        ("P_mech", "§II-B", "8.8 mW", |m| {
            format!("{:.2} mW", m.p_mech_mw)
        }),
        (
            "ratchet loss / other losses",
            "§II-B",
            "part of ≈ 6 mW",
            |m| format!("{:.2} / {:.2} mW", m.p_ratchet_mw, m.p_loss_mw),
        ),
    ];
    let mut s = format!(
        "\n## Beside the paper\n\nWhat §III measured on the robot (a ±2.75 V square wave at \
         505 Hz) and what §II states, beside {} runs:\n\n| quantity | § | paper |",
        if runs.len() == 2 { "both" } else { "the" }
    );
    for (name, _) in runs {
        s += &format!(" {name} |");
    }
    s += "\n|---|---|---|";
    s += &"---:|".repeat(runs.len());
    s += "\n";
    for (what, section, paper, get) in rows {
        s += &format!("| {what} | {section} | {paper} |");
        for (_, m) in runs {
            s += &format!(" {} |", get(m));
        }
        s += "\n";
    }
    s
}

fn fmt_relative(x: Option<f64>) -> String {
    match x {
        Some(x) if x.is_finite() => format!("{:+.4} %", 100.0 * x),
        _ => "—".into(),
    }
}

/// Writes compare.csv: both runs' provenance as comment lines, then a row per metric
/// (`metric,reduced,rigid,difference,relative`; a cell is empty where its run has no value or
/// the relative difference means nothing).
pub fn write_csv(
    reduced: &Metrics,
    rigid: &Metrics,
    rows: &[Row],
    w: impl Write,
) -> std::io::Result<()> {
    write_csv3(reduced, rigid, None, rows, w)
}

/// Writes compare.csv with a third run where there is one: its columns `third`,
/// `third_difference`, `third_relative` after the others (the third's model named in a comment
/// line).
pub fn write_csv3(
    reduced: &Metrics,
    rigid: &Metrics,
    third: Option<&Metrics>,
    rows: &[Row],
    mut w: impl Write,
) -> std::io::Result<()> {
    write!(w, "{}", reduced.provenance.comment_lines())?;
    writeln!(w, "# rigid model: {}", rigid.provenance.summary())?;
    if let Some(t) = third {
        writeln!(w, "# third: {}", t.provenance.summary())?;
        writeln!(
            w,
            "metric,reduced,rigid,difference,relative,third,third_difference,third_relative"
        )?;
    } else {
        writeln!(w, "metric,reduced,rigid,difference,relative")?;
    }
    // Shortest round-trip digits, with an exponent when very small or large (never 50 zeros);
    // an empty cell where there is no value.
    let cell = |x: Option<f64>| x.map_or_else(String::new, crate::params::fmt_value);
    for r in rows {
        write!(
            w,
            "{},{},{},{},{}",
            r.metric,
            cell(r.reduced),
            cell(r.rigid),
            cell(r.difference()),
            cell(r.relative())
        )?;
        if third.is_some() {
            write!(
                w,
                ",{},{},{}",
                cell(r.third),
                cell(r.third_difference()),
                cell(r.third_relative())
            )?;
        }
        writeln!(w)?;
    }
    Ok(())
}
