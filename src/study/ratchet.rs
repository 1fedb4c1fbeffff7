//! The studies of the ratchet that the paper invites (§II-E), run on the contact ratchet:
//!
//! - **Redesign**: the ratchet of the paper's reference (a 2 mm shaft with 6 beams) wore out from
//!   the contact pressure at the beam tips; the paper's has a 2.8 mm shaft and 10 beams. Same
//!   drive: the tips' mean and peak forces and contact pressures of both.
//! - **Teeth**: 10 beams on 20 teeth all catch together (20 catch positions a turn); 21 or 25
//!   teeth stagger them (210, 50 positions). Backswing, f_wing and the ratchet's loss.
//! - **Cost**: the ratchet's own loss beside the paper's 6 mW of other losses, and f_wing with the
//!   contact ratchet against the ideal clutch's.
//!
//! Every case is a set of robot-file overrides on the caller's robot (the shipped calibrated one
//! by default), run from rest with the rigid model; they run in parallel.

use crate::robot::{Robot, SimError};
use crate::trace::Metrics;
use rayon::prelude::*;

/// One run of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Short name (a table row, a file name).
    pub name: &'static str,
    /// What it is.
    pub label: &'static str,
    /// Overrides on the base robot.
    pub overrides: Vec<String>,
}

/// The cases, in report order: the ideal clutch, the paper's contact ratchet (20 teeth), the
/// staggered tooth counts, the reference's 2 mm / 6-beam ratchet.
#[must_use]
pub fn cases() -> Vec<Case> {
    let contact = |more: &[&str]| {
        let mut o = vec!["ratchet.kind=contact".to_string()];
        o.extend(more.iter().map(|s| s.to_string()));
        o
    };
    vec![
        Case {
            name: "ideal",
            label: "ideal clutch (Eq. 13), rigid model",
            overrides: vec!["ratchet.kind=ideal".into()],
        },
        Case {
            name: "paper",
            label: "contact: 2.8 mm shaft, 10 beams, 20 teeth (the paper's, §II-E)",
            overrides: contact(&[]),
        },
        Case {
            name: "teeth-21",
            label: "contact: 21 teeth (the beams catch one at a time)",
            overrides: contact(&["ratchet.ring_teeth=21"]),
        },
        Case {
            name: "teeth-25",
            label: "contact: 25 teeth (in fives)",
            overrides: contact(&["ratchet.ring_teeth=25"]),
        },
        Case {
            // The reference's ratchet, with the paper's radial proportions: hills 0.2 mm outside
            // the shaft, valleys 0.2 mm deeper, two teeth a beam so all catch together as in the
            // paper's.
            name: "reference",
            label: "contact: 2 mm shaft, 6 beams, 12 teeth (the reference's, §II-E)",
            overrides: contact(&[
                "ratchet.shaft_diameter_mm=2.0",
                "ratchet.beams=6",
                "ratchet.ring_teeth=12",
                "ratchet.ring_tooth_tip_diameter_mm=2.4",
                "ratchet.ring_tooth_root_diameter_mm=2.8",
                // Its shorter beams ring at 9.8 kHz: the step the guards allow.
                "contact.step_us=8",
            ]),
        },
    ]
}

/// A case and what its run gave.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The case.
    pub case: Case,
    /// Its metrics, or why it failed.
    pub result: Result<Metrics, String>,
}

/// Runs every case on `base` in parallel with the rigid model, calling `tick` after each.
pub fn run(
    base: &Robot,
    cases: &[Case],
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Outcome>, SimError> {
    let robots = super::rigid_robots(base, cases.iter().map(|c| c.overrides.as_slice()))?;
    Ok(cases
        .par_iter()
        .zip(robots.par_iter())
        .map(|(case, robot)| {
            let result = super::rigid_metrics(robot);
            tick();
            Outcome {
                case: case.clone(),
                result,
            }
        })
        .collect())
}

fn find<'a>(outcomes: &'a [Outcome], name: &str) -> Option<&'a Metrics> {
    outcomes
        .iter()
        .find(|o| o.case.name == name)
        .and_then(|o| o.result.as_ref().ok())
}

fn num(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.digits$}"))
}

/// The redesign table: the reference's 2 mm / 6-beam ratchet against the paper's, and how much
/// less the paper's loads a tip.
fn redesign_section(s: &mut String, outcomes: &[Outcome]) {
    use std::fmt::Write as _;
    let _ = writeln!(
        s,
        "## Redesign: the reference's 2 mm / 6-beam ratchet against the paper's 2.8 mm / 10\n"
    );
    let _ = writeln!(
        s,
        "| ratchet | f_wing (rev/s) | beams loaded | mean tip force (mN) | peak tip force (mN) | mean pressure (MPa) | peak pressure (MPa) | buckling load (mN) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for name in ["reference", "paper"] {
        let (Some(m), Some(o)) = (
            find(outcomes, name),
            outcomes.iter().find(|o| o.case.name == name),
        ) else {
            continue;
        };
        let c = &m.contact;
        let _ = writeln!(
            s,
            "| {} | {:.2} | {} | {} | {} | {} | {} | {} |",
            o.case.label,
            m.f_wing_rev_s,
            num(c.loaded_beams_mean, 1),
            num(c.mean_tip_force_mn, 2),
            num(c.peak_tip_force_mn, 1),
            num(c.mean_contact_pressure_mpa, 2),
            num(c.peak_contact_pressure_mpa, 1),
            num(c.buckling_load_mn, 2),
        );
    }
    if let (Some(r), Some(p)) = (find(outcomes, "reference"), find(outcomes, "paper")) {
        if let (Some(fr), Some(fp)) = (r.contact.mean_tip_force_mn, p.contact.mean_tip_force_mn) {
            let _ = writeln!(
                s,
                "\nThe paper's design loads a tip {:.1}× less on average than the reference's \
                 ({fp:.2} against {fr:.2} mN while driving; peaks are setting-dependent, \
                 {} against {} mN): more beams share the torque, at a larger radius.",
                fr / fp.max(1e-12),
                num(p.contact.peak_tip_force_mn, 1),
                num(r.contact.peak_tip_force_mn, 1),
            );
        }
    }
}

/// The tooth-count table: catch positions, loading, backswing, speed and loss.
fn teeth_section(s: &mut String, outcomes: &[Outcome]) {
    use std::fmt::Write as _;
    let _ = writeln!(s, "\n## Tooth count and beam phasing\n");
    let _ = writeln!(
        s,
        "| teeth | catch positions a turn | seen | beams loaded | backswing (°/cycle) | f_wing (rev/s) | ratchet loss (mW) | of which friction (mW) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for (name, teeth) in [("paper", 20), ("teeth-21", 21), ("teeth-25", 25)] {
        let Some(m) = find(outcomes, name) else {
            continue;
        };
        let c = &m.contact;
        let _ = writeln!(
            s,
            "| {teeth} | {} | {} | {} | {:.1} | {:.2} | {:.3} | {} |",
            c.catch_positions_per_turn
                .map_or("—".into(), |n| n.to_string()),
            c.catch_positions_seen.map_or("—".into(), |n| n.to_string()),
            num(c.loaded_beams_mean, 1),
            m.backswing_deg_per_cycle,
            m.f_wing_rev_s,
            m.p_ratchet_mw,
            num(c.friction_loss_mw, 3),
        );
    }
}

/// What the ratchet costs against the ideal clutch.
fn cost_section(s: &mut String, outcomes: &[Outcome]) {
    use std::fmt::Write as _;
    let _ = writeln!(s, "\n## What the ratchet costs\n");
    if let (Some(i), Some(p)) = (find(outcomes, "ideal"), find(outcomes, "paper")) {
        let _ = writeln!(s, "| | ideal clutch | contact ratchet |");
        let _ = writeln!(s, "|---|---|---|");
        let _ = writeln!(
            s,
            "| f_wing (rev/s) | {:.2} | {:.2} |",
            i.f_wing_rev_s, p.f_wing_rev_s
        );
        let _ = writeln!(
            s,
            "| ratchet loss (mW) | {:.3} | {:.3} |",
            i.p_ratchet_mw, p.p_ratchet_mw
        );
        let _ = writeln!(
            s,
            "| other losses, §II-F (mW) | {:.3} | {:.3} |",
            i.p_loss_mw, p.p_loss_mw
        );
        let _ = writeln!(
            s,
            "| aerodynamic power (mW) | {:.3} | {:.3} |",
            i.p_aero_mw, p.p_aero_mw
        );
        let _ = writeln!(s, "| lift (mg) | {:.1} | {:.1} |", i.lift_mg, p.lift_mg);
        let _ = writeln!(
            s,
            "| backswing (°/cycle) | {:.1} | {:.1} |",
            i.backswing_deg_per_cycle, p.backswing_deg_per_cycle
        );
        let drop = 100.0 * (1.0 - p.f_wing_rev_s / i.f_wing_rev_s.max(1e-12));
        let _ = writeln!(
            s,
            "\nThe contact ratchet spins the wings {drop:.1} % slower than the ideal clutch of the \
             reduced model's Eq. (13): its own loss ({:.2} mW) is {:.0} % of the paper's 6 mW of \
             other losses, and its backlash and backswing cost more stroke than that: a ratchet \
             that catches every pitch locks the wings to whole pitches a coil cycle (`spinwing \
             lockin`). `--robot mechanism` is this ratchet fitted to §III's robot (README \"The \
             calibrated mechanism\").",
            p.p_ratchet_mw,
            100.0 * p.p_ratchet_mw / 6.0,
        );
    }
}

/// The report: one table per study, with what it shows in words (Markdown).
#[must_use]
pub fn markdown(outcomes: &[Outcome], provenance: &str) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The contact ratchet: redesign, tooth count and cost (§II-E)\n"
    );
    let _ = writeln!(
        s,
        "Base robot: {provenance}. Each case is the base with the overrides of `ratchet.csv`, \
         run from rest with the rigid model; metrics over its steady window.\n"
    );
    for o in outcomes {
        if let Err(e) = &o.result {
            let _ = writeln!(s, "- **{}** failed: {e}", o.case.name);
        }
    }
    redesign_section(&mut s, outcomes);
    teeth_section(&mut s, outcomes);
    cost_section(&mut s, outcomes);
    let _ = writeln!(
        s,
        "\nSetting-dependent (they move with the contact softness and the step; DESIGN §7): {}.",
        crate::trace::ContactMetrics::SETTING_DEPENDENT.join(", ")
    );
    s
}

/// ratchet.csv's text: the `comment` lines (the base robot's provenance), a header (`case`,
/// `overrides`, every metric, `status`) and one row a case, as `spinwing ratchet` writes it.
#[must_use]
pub fn csv_text(outcomes: &[Outcome], comment: &str) -> String {
    let line = super::sweep::csv_line;
    let columns: Vec<String> = outcomes
        .iter()
        .find_map(|o| o.result.as_ref().ok())
        .map(|m| {
            super::flatten_metrics(m)
                .into_iter()
                .map(|(k, _)| k)
                .collect()
        })
        .unwrap_or_default();
    let mut header = vec!["case".to_string(), "overrides".to_string()];
    header.extend(columns.iter().cloned());
    header.push("status".into());
    let mut s = format!("{comment}{}\n", line(&header));
    for o in outcomes {
        let mut cells = vec![o.case.name.to_string(), o.case.overrides.join(" ")];
        match &o.result {
            Ok(m) => {
                let flat = super::flatten_metrics(m);
                cells.extend(columns.iter().map(|c| {
                    flat.iter()
                        .find(|(k, _)| k == c)
                        .map(|(_, v)| v.clone())
                        .unwrap_or_default()
                }));
                cells.push("ok".into());
            }
            Err(e) => {
                cells.extend(columns.iter().map(|_| String::new()));
                cells.push(e.clone());
            }
        }
        s.push_str(&line(&cells));
        s.push('\n');
    }
    s
}
