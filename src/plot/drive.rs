//! The drive: the supply V_s(t) beside the coil current i(t), over the whole run and over its
//! last three coil cycles (the waveform's shape, a chirp's or a ramp's envelope).

use super::{colors, envelope, Figure, Panel, Series};
use crate::trace::Trace;

/// Builds the drive figure of `trace`.
#[must_use]
pub fn drive_figure(trace: &Trace) -> Figure {
    let s = &trace.samples;
    let t_end = trace.end_time() / 1000.0;
    let zoom = (t_end - 3.0 * trace.coil_period_ms() / 1000.0).max(0.0);
    type Row<'a> = (&'a str, &'a str, Vec<(f64, f64)>, plotters::style::RGBColor);
    let rows: [Row; 2] = [
        (
            "V_s",
            "V_s (V)",
            s.iter().map(|x| (x.t / 1000.0, x.v_s)).collect(),
            colors::BLUE,
        ),
        (
            "i",
            "i (mA)",
            s.iter().map(|x| (x.t / 1000.0, x.current)).collect(),
            colors::RED,
        ),
    ];
    let mut panels = Vec::new();
    for (name, unit, pts, color) in rows {
        let zoomed: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0 >= zoom).collect();
        for (title, points, x_range) in [
            (format!("{name}, whole run"), envelope(&pts, 1200), None),
            (
                format!("{name}, last 3 coil cycles"),
                zoomed,
                Some((zoom, t_end)),
            ),
        ] {
            panels.push(Panel {
                title,
                x_label: "t (s)".into(),
                y_label: unit.into(),
                series: vec![Series {
                    label: String::new(),
                    color,
                    points,
                    markers: false,
                }],
                x_range,
                ..Panel::default()
            });
        }
    }
    Figure {
        title: format!(
            "The drive: supply V_s and coil current i ({} model, {})",
            trace.model, trace.provenance.robot_name
        ),
        caption: trace.provenance.summary(),
        rows: 2,
        cols: 2,
        panels,
        width: 1400,
        height: 700,
    }
}

/// Builds the closed loop's figure: f_wing against its target, the voltage the loop set, and
/// the coil's swing, each against time (one point per update of the loop).
#[must_use]
pub fn control_figure(run: &crate::sim::control::ControlRun) -> Figure {
    let r = &run.rows;
    let pts = |f: &dyn Fn(&crate::sim::control::ControlRow) -> f64| -> Vec<(f64, f64)> {
        r.iter().map(|x| (x.t_s, f(x))).collect()
    };
    let s = &run.summary;
    let settle = s.settle_s.map_or("never within 2 %".into(), |t| {
        format!("within 2 % from {t:.3} s")
    });
    Figure {
        title: format!(
            "Holding f_wing at {} rev/s: a PI loop on the drive voltage ({} model, {})",
            crate::params::fmt_value(s.target_rev_s),
            run.trace.model,
            run.trace.provenance.robot_name
        ),
        caption: format!(
            "{settle}; final {:.2} rev/s at {:.3} V; overshoot {:.2} rev/s; {:.0} % of updates at \
             a voltage limit. {}",
            s.final_f_wing_rev_s,
            s.final_voltage_v,
            s.overshoot_rev_s,
            100.0 * s.saturated_fraction,
            run.trace.provenance.summary()
        ),
        rows: 3,
        cols: 1,
        panels: vec![
            panel(
                "f_wing (mean over each period of the loop) and its target",
                "f_wing (rev/s)",
                vec![
                    line("f_wing", colors::RED, pts(&|x| x.f_wing_rev_s)),
                    line("target", colors::GREEN, pts(&|x| x.target_rev_s)),
                ],
            ),
            panel(
                "drive voltage V_max the loop set",
                "V (V)",
                vec![line("", colors::BLUE, pts(&|x| x.voltage_v))],
            ),
            panel(
                "the coil's swing, |θ_coil| max over each period",
                "|θ_coil| (°)",
                vec![line("", colors::BLUE, pts(&|x| x.theta_coil_abs_max_deg))],
            ),
        ],
        width: 1200,
        height: 1000,
    }
}

/// Builds the resonance search's figure: the coil's swing and f_wing against the drive
/// frequency, the peaks marked.
#[must_use]
pub fn resonance_figure(r: &crate::study::resonance::Resonance, caption: &str) -> Figure {
    let series = |f: &dyn Fn(&crate::trace::Metrics) -> f64| -> Vec<(f64, f64)> {
        r.points
            .iter()
            .filter_map(|p| p.result.as_ref().ok().map(|m| (p.drive_hz, f(m))))
            .collect()
    };
    let marker = |p: Option<crate::study::resonance::Peak>, label: String| {
        p.map(|p| Series {
            label,
            color: colors::GREEN,
            points: vec![(p.drive_hz, p.value)],
            markers: true,
        })
    };
    let panel = |title: String, y: &str, mut s: Vec<Series>, extra: Option<Series>| {
        s.extend(extra);
        Panel {
            title,
            x_label: "drive frequency (Hz) = 2·f_coil".into(),
            y_label: y.into(),
            series: s,
            ..Panel::default()
        }
    };
    let line = |points| Series {
        label: String::new(),
        color: colors::BLUE,
        points,
        markers: true,
    };
    Figure {
        title: "Resonance search: the drive frequency stepped (§III found f_coil = 252.5 Hz)"
            .into(),
        caption: caption.into(),
        rows: 2,
        cols: 1,
        panels: vec![
            panel(
                "the coil's swing |θ_coil| max: the loaded resonance".into(),
                "|θ_coil| max (°)",
                vec![line(series(&|m| m.theta_coil_abs_max_deg))],
                marker(
                    r.coil,
                    r.coil
                        .map_or(String::new(), |p| format!("peak {:.2} Hz", p.drive_hz)),
                ),
            ),
            panel(
                "f_wing at steady state".into(),
                "f_wing (rev/s)",
                vec![Series {
                    color: colors::RED,
                    ..line(series(&|m| m.f_wing_rev_s))
                }],
                marker(
                    r.f_wing,
                    r.f_wing
                        .map_or(String::new(), |p| format!("peak {:.2} Hz", p.drive_hz)),
                ),
            ),
        ],
        width: 1100,
        height: 800,
    }
}

/// Builds the height hold's figure: height against its target, the wing speed against the one
/// the height loop asked for, the voltage, and the body's yaw rate with lift/weight, each
/// against time (one point per update of the loops).
#[must_use]
pub fn hover_figure(run: &crate::sim::hover::HoverRun) -> Figure {
    use crate::sim::hover::HoverRow;
    let r = &run.rows;
    let pts = |f: &dyn Fn(&HoverRow) -> f64| -> Vec<(f64, f64)> {
        r.iter().map(|x| (x.t_s, f(x))).collect()
    };
    let s = &run.summary;
    let held = s.settle_s.map_or("never held in its band".into(), |t| {
        format!("held from {t:.2} s")
    });
    let liftoff = s.liftoff_s.map_or("never leaves the table".into(), |t| {
        format!("liftoff {t:.3} s")
    });
    Figure {
        title: format!(
            "Holding the free robot at {} mm: height → wing speed → drive voltage ({})",
            crate::params::fmt_value(s.target_height_mm),
            run.trace.provenance.robot_name
        ),
        caption: format!(
            "{liftoff}; {held}; final {:.2} mm (rms {:.2} mm) at {:.3} V; f_h {:.2} rev/s, \
             rotor lag τ {:.3} s, ω_n·τ {:.2}; yaw {:.3} rev/s (one rotor cannot hold it). {}",
            s.final_height_mm,
            s.final_error_rms_mm,
            s.final_voltage_v,
            s.hover_f_wing_rev_s,
            s.rotor_time_constant_s,
            s.omega_n_tau,
            s.final_yaw_rate_rev_s,
            run.trace.provenance.summary()
        ),
        rows: 2,
        cols: 2,
        panels: vec![
            panel(
                "height above the table, the reference climbing to the target",
                "height (mm)",
                vec![
                    line("height", colors::RED, pts(&|x| x.height_mm)),
                    line("target", colors::GREEN, pts(&|x| x.target_mm)),
                    line("reference", colors::BLUE, pts(&|x| x.reference_mm)),
                ],
            ),
            panel(
                "f_wing (mean over each period) and the f* the height loop asked",
                "f_wing (rev/s)",
                vec![
                    line("f_wing", colors::RED, pts(&|x| x.f_wing_rev_s)),
                    line("f*", colors::GREEN, pts(&|x| x.f_cmd_rev_s)),
                ],
            ),
            panel(
                "drive voltage V_max the loop set",
                "V (V)",
                vec![line("", colors::BLUE, pts(&|x| x.voltage_v))],
            ),
            panel(
                "lift / weight, and the body's yaw rate (rev/s)",
                "",
                vec![
                    line("lift/weight", colors::RED, pts(&|x| x.lift_to_weight)),
                    line("yaw rate (rev/s)", colors::BLUE, pts(&|x| x.yaw_rate_rev_s)),
                ],
            ),
        ],
        width: 1400,
        height: 900,
    }
}

/// A line of a loop's figure (no markers: one point per update).
fn line(label: &str, color: plotters::style::RGBColor, points: Vec<(f64, f64)>) -> Series {
    Series {
        label: label.into(),
        color,
        points,
        markers: false,
    }
}

/// A panel of a loop's figure, against time in seconds.
fn panel(title: &str, y: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: "t (s)".into(),
        y_label: y.into(),
        series,
        ..Panel::default()
    }
}
