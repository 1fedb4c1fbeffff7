//! The ratchet studies' figure ([`crate::study::ratchet`]): the tip force each beam carries in
//! the two designs of §II-E, and what the tooth count does to f_wing, backswing and the loss.

use super::{colors, Figure, Highlight, Panel, Series};
use crate::study::ratchet::Outcome;
use crate::trace::Metrics;

fn metrics<'a>(outcomes: &'a [Outcome], name: &str) -> Option<&'a Metrics> {
    outcomes
        .iter()
        .find(|o| o.case.name == name)
        .and_then(|o| o.result.as_ref().ok())
}

/// Four panels: mean tip force by beam (reference and paper), and f_wing, backswing and ratchet
/// loss against the tooth count (the ideal clutch's f_wing marked).
#[must_use]
pub fn figure(outcomes: &[Outcome], caption: &str) -> Figure {
    let per_beam = |name: &str, label: &str, color| {
        metrics(outcomes, name)
            .and_then(|m| m.contact.mean_tip_force_per_beam_mn.clone())
            .map(|v| Series {
                label: label.into(),
                color,
                points: v.iter().enumerate().map(|(i, f)| (i as f64, *f)).collect(),
                markers: true,
            })
    };
    let by_teeth = |f: &dyn Fn(&Metrics) -> f64| -> Vec<(f64, f64)> {
        [("paper", 20.0), ("teeth-21", 21.0), ("teeth-25", 25.0)]
            .iter()
            .filter_map(|(n, t)| metrics(outcomes, n).map(|m| (*t, f(m))))
            .collect()
    };
    let line = |label: &str, color, points: Vec<(f64, f64)>| Series {
        label: label.into(),
        color,
        points,
        markers: true,
    };
    let ideal = metrics(outcomes, "ideal").map(|m| m.f_wing_rev_s);
    let f_wing = by_teeth(&|m| m.f_wing_rev_s);
    // The range holds the contact ratchet's points and the ideal clutch's mark.
    let (lo, hi) = f_wing
        .iter()
        .map(|p| p.1)
        .chain(ideal)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    let f_range = (lo.is_finite() && hi > lo).then(|| {
        let pad = 0.08 * (hi - lo);
        (lo - pad, hi + pad)
    });
    Figure {
        title: "The contact ratchet (§II-E): tip loads, tooth count, cost".into(),
        caption: caption.into(),
        rows: 2,
        cols: 2,
        panels: vec![
            Panel {
                title: "mean tip force while driving, by beam".into(),
                x_label: "beam".into(),
                y_label: "force (mN)".into(),
                series: [
                    per_beam("reference", "2 mm shaft, 6 beams (reference)", colors::RED),
                    per_beam("paper", "2.8 mm shaft, 10 beams (paper)", colors::BLUE),
                ]
                .into_iter()
                .flatten()
                .collect(),
                ..Panel::default()
            },
            Panel {
                title: "f_wing against tooth count (10 beams)".into(),
                x_label: "ring teeth".into(),
                y_label: "f_wing (rev/s)".into(),
                series: vec![line("contact ratchet", colors::BLUE, f_wing)],
                y_range: f_range,
                highlight: ideal.map(|f| Highlight {
                    at: (20.0, f),
                    label: format!("ideal clutch {f:.1}"),
                }),
                ..Panel::default()
            },
            Panel {
                title: "shaft backswing per coil cycle".into(),
                x_label: "ring teeth".into(),
                y_label: "backswing (°)".into(),
                series: vec![line(
                    "contact ratchet",
                    colors::ORANGE,
                    by_teeth(&|m| m.backswing_deg_per_cycle),
                )],
                ..Panel::default()
            },
            Panel {
                title: "the ratchet's loss".into(),
                x_label: "ring teeth".into(),
                y_label: "power (mW)".into(),
                series: vec![
                    line("all", colors::GREEN, by_teeth(&|m| m.p_ratchet_mw)),
                    line(
                        "friction",
                        colors::PURPLE,
                        by_teeth(&|m| m.contact.friction_loss_mw.unwrap_or(0.0)),
                    ),
                ],
                ..Panel::default()
            },
        ],
        width: 1100,
        height: 760,
    }
}
