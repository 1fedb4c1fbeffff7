//! The catch-lock study's figure ([`crate::study::lockin`]): f_wing, the coil's swing, the
//! engaged fraction, the catches and the shaft's backswing per cycle and the stop's hits against
//! the drive voltage, one line per ratchet and tooth count, with each tooth count's lock speeds
//! f_n = n·p·f_coil/360° drawn across.

use super::{colors, Figure, Panel, Series};
use crate::params::RatchetKind as Kind;
use crate::study::lockin::Outcome;
use crate::trace::Metrics;

/// A panel against the drive voltage.
fn panel(title: &str, y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: "drive voltage (V)".into(),
        y_label: y_label.into(),
        series,
        ..Panel::default()
    }
}

/// Each tooth count's lock speeds nearest its points' speeds (the whole numbers of pitches either
/// side of each spinning point) as thin grey lines across the voltages [v0, v1].
fn lock_lines(outcomes: &[Outcome], (v0, v1): (f64, f64)) -> Vec<Series> {
    let mut out = Vec::new();
    // Each tooth count's locks nearest its points' speeds (the whole numbers of pitches either
    // side of each spinning point): thin grey lines across the voltages.
    let mut seen = Vec::new();
    for o in outcomes {
        if o.point.kind == Kind::Ideal || o.lock_1_rev_s <= 0.0 || seen.contains(&o.point.teeth) {
            continue;
        }
        seen.push(o.point.teeth);
        let f_1 = o.lock_1_rev_s;
        let mut ns: Vec<u32> = outcomes
            .iter()
            .filter(|x| x.point.teeth == o.point.teeth && x.point.kind != Kind::Ideal)
            .filter_map(|x| x.result.as_ref().ok())
            .filter(|m| m.f_wing_rev_s > 1.0)
            .flat_map(|m| {
                let n = m.f_wing_rev_s / f_1;
                [n.floor().max(1.0) as u32, n.ceil().max(1.0) as u32]
            })
            .collect();
        ns.sort_unstable();
        ns.dedup();
        for (k, n) in ns.into_iter().enumerate() {
            let f = f64::from(n) * f_1;
            out.push(Series {
                label: if k == 0 {
                    format!(
                        "locks n·{:.0}°·f_coil ({} teeth)",
                        o.pitch_deg, o.point.teeth
                    )
                } else {
                    String::new()
                },
                color: colors::GREY,
                points: vec![(v0, f), (v1, f)],
                markers: false,
            });
        }
    }
    out
}

/// Six panels against the drive voltage.
#[must_use]
pub fn figure(outcomes: &[Outcome], caption: &str) -> Figure {
    // The series: (kind, teeth) in the order they first appear.
    let mut keys: Vec<(Kind, u32)> = Vec::new();
    for o in outcomes {
        let k = (o.point.kind, o.point.teeth);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let label = |(kind, teeth): (Kind, u32)| match kind {
        Kind::Ideal => "ideal clutch".to_string(),
        k => format!("{}, {teeth} teeth", k.name()),
    };
    let color = |i: usize| colors::PALETTE[i % colors::PALETTE.len()];
    let series = |f: &dyn Fn(&Metrics) -> f64| -> Vec<Series> {
        keys.iter()
            .enumerate()
            .map(|(i, &k)| {
                let mut points: Vec<(f64, f64)> = outcomes
                    .iter()
                    .filter(|o| (o.point.kind, o.point.teeth) == k)
                    .filter_map(|o| o.result.as_ref().ok().map(|m| (o.point.voltage_v, f(m))))
                    .collect();
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                Series {
                    label: label(k),
                    color: color(i),
                    points,
                    markers: true,
                }
            })
            .collect()
    };
    let volts: Vec<f64> = outcomes.iter().map(|o| o.point.voltage_v).collect();
    let (v0, v1) = volts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let speeds: Vec<f64> = outcomes
        .iter()
        .filter_map(|o| o.result.as_ref().ok().map(|m| m.f_wing_rev_s))
        .filter(|f| *f > 1.0)
        .collect();
    let (f0, f1) = speeds
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let mut f_series = series(&|m| m.f_wing_rev_s);
    f_series.extend(lock_lines(outcomes, (v0, v1)));
    // The range holds every point drawn, the stalled ones and the locks too.
    let (f0, f1) = f_series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold((f0, f1), |(a, b), v| (a.min(v), b.max(v)));
    let pad = 0.05 * (f1 - f0).max(1.0);
    Figure {
        title: "Catch locks: the ratchets against the drive voltage".into(),
        caption: caption.into(),
        rows: 3,
        cols: 2,
        panels: vec![
            Panel {
                title: "f_wing, with the lock speeds".into(),
                x_label: "drive voltage (V)".into(),
                y_label: "f_wing (rev/s)".into(),
                series: f_series,
                y_range: (f0.is_finite() && f1 >= f0).then_some((f0 - pad, f1 + pad)),
                ..Panel::default()
            },
            panel(
                "the coil's swing (max |θ_coil|; the stop at 30°)",
                "max |θ_coil| (°)",
                series(&|m| m.theta_coil_max_deg.max(-m.theta_coil_min_deg)),
            ),
            panel(
                "engaged fraction of a cycle",
                "engaged",
                series(&|m| m.engaged_fraction),
            ),
            panel(
                "catches (engagements) per coil cycle",
                "catches per cycle",
                series(&|m| m.engagements_per_cycle),
            ),
            panel(
                "the shaft's backswing per coil cycle",
                "backswing (°)",
                series(&|m| m.backswing_deg_per_cycle),
            ),
            panel(
                "the coil's hits on its stop",
                "hits per second",
                series(&|m| m.stop_hits_per_s),
            ),
        ],
        width: 1200,
        height: 1180,
    }
}
