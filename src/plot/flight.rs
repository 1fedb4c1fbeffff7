//! The flight study's figure ([`crate::study::flight`]): the clamped lift margin and the free
//! robot's liftoff time against the drive voltage, one line per robot, and the height and the
//! body's yaw rate against time at the base robot's voltage.

use super::{colors, Figure, Panel, Series};
use crate::study::flight::Outcome;

/// The robots in the order they first appear.
fn names(outcomes: &[Outcome]) -> Vec<&'static str> {
    let mut out = Vec::new();
    for o in outcomes {
        if !out.contains(&o.point.variant.name) {
            out.push(o.point.variant.name);
        }
    }
    out
}

/// Four panels: margin and liftoff against the voltage; height and yaw rate against time.
#[must_use]
pub fn figure(outcomes: &[Outcome], base_voltage_v: f64, caption: &str) -> Figure {
    let names = names(outcomes);
    let color = |i: usize| colors::PALETTE[i % colors::PALETTE.len()];
    let against_v = |f: &dyn Fn(&Outcome) -> Option<f64>| -> Vec<Series> {
        names
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let mut points: Vec<(f64, f64)> = outcomes
                    .iter()
                    .filter(|o| o.point.variant.name == *name && o.point.variant.held)
                    .filter_map(|o| f(o).map(|y| (o.point.voltage_v, y)))
                    .collect();
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                Series {
                    label: (*name).to_string(),
                    color: color(i),
                    points,
                    markers: true,
                }
            })
            .filter(|s| !s.points.is_empty())
            .collect()
    };
    // The runs at the base voltage (the robot let go runs only there), against time.
    let against_t = |f: &dyn Fn(&crate::trace::FlightSample) -> f64| -> Vec<Series> {
        names
            .iter()
            .enumerate()
            .filter_map(|(i, name)| {
                let o = outcomes
                    .iter()
                    .filter(|o| o.point.variant.name == *name)
                    .min_by(|a, b| {
                        (a.point.voltage_v - base_voltage_v)
                            .abs()
                            .total_cmp(&(b.point.voltage_v - base_voltage_v).abs())
                    })?;
                let run = o.free.as_ref().ok()?;
                // Block means, at most 250 a line (4 ms, a coil cycle, in 1 s): the samples
                // come at the trace's rate, and a base let go turns in brief stick-slip jerks at
                // the coil's rate that a stride through the samples would alias.
                let block = (run.samples.len() / 250).max(1);
                let points = run
                    .samples
                    .chunks(block)
                    .map(|c| {
                        let n = c.len() as f64;
                        (
                            c.iter().map(|s| s.t_ms).sum::<f64>() / n / 1000.0,
                            c.iter().map(f).sum::<f64>() / n,
                        )
                    })
                    .collect();
                Some(Series {
                    label: format!("{name} ({:.2} V)", o.point.voltage_v),
                    color: color(i),
                    points,
                    markers: false,
                })
            })
            .collect()
    };
    let (v0, v1) = outcomes
        .iter()
        .map(|o| o.point.voltage_v)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let mut margin = against_v(&|o| o.margin_mg());
    if v0.is_finite() && v1.is_finite() {
        margin.push(Series {
            label: "lift = weight".into(),
            color: colors::GREY,
            points: vec![(v0, 0.0), (v1, 0.0)],
            markers: false,
        });
    }
    let v_panel = |title: &str, y_label: &str, series: Vec<Series>| Panel {
        title: title.into(),
        x_label: "drive voltage (V)".into(),
        y_label: y_label.into(),
        series,
        ..Panel::default()
    };
    let t_panel = |title: &str, y_label: &str, series: Vec<Series>| Panel {
        title: title.into(),
        x_label: "time (s)".into(),
        y_label: y_label.into(),
        series,
        ..Panel::default()
    };
    Figure {
        title: "Untethered: lift margin, liftoff and the free body".into(),
        caption: caption.into(),
        rows: 2,
        cols: 2,
        panels: vec![
            v_panel(
                "clamped lift − weight (reduced model)",
                "margin (mg)",
                margin,
            ),
            v_panel(
                "liftoff from the table (rigid, base held in yaw)",
                "liftoff (s)",
                against_v(&|o| o.flight().and_then(|f| f.liftoff_s)),
            ),
            t_panel(
                "height above the table",
                "height (mm)",
                against_t(&|s| s.height_mm),
            ),
            t_panel(
                "the body's yaw rate (block means)",
                "yaw rate (rev/s)",
                against_t(&|s| s.yaw_rate_rev_s),
            ),
        ],
        width: 1200,
        height: 860,
    }
}
