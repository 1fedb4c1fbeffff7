//! The paper's figures: Fig. 5 (the MATLAB simulation) and Fig. 3 (back-emf and current).

use super::{colors, envelope, Figure, Panel, Series};
use crate::robot::Robot;
use crate::trace::Trace;
use crate::units::rev_per_s_from_rad_per_ms;

/// Builds Fig. 5: θ_coil, f_wing and θ_con against time over the whole run (left) and over the
/// last three coil cycles (right).
#[must_use]
pub fn fig5_dynamics(trace: &Trace) -> Figure {
    let deg = crate::units::DEG_PER_RAD;
    let s = &trace.samples;
    let t_end = trace.end_time() / 1000.0;
    let zoom = (t_end - 3.0 * trace.coil_period_ms() / 1000.0).max(0.0);
    let chan = |f: &dyn Fn(&crate::trace::Sample) -> f64| -> Vec<(f64, f64)> {
        s.iter().map(|x| (x.t / 1000.0, f(x))).collect()
    };
    type Row<'a> = (&'a str, &'a str, Vec<(f64, f64)>, plotters::style::RGBColor);
    let rows: [Row; 3] = [
        (
            "θ_coil",
            "θ_coil (°)",
            chan(&|x| x.theta_coil * deg),
            colors::BLUE,
        ),
        (
            "f_wing",
            "f_wing (rev/s)",
            chan(&|x| rev_per_s_from_rad_per_ms(x.omega_wing)),
            colors::RED,
        ),
        (
            "θ_con",
            "θ_con (°)",
            chan(&|x| x.theta_con * deg),
            colors::GREEN,
        ),
    ];
    let mut panels = Vec::new();
    for (name, unit, pts, color) in rows {
        let zoomed: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0 >= zoom).collect();
        panels.push(Panel {
            title: format!("{name}, whole run"),
            x_label: "t (s)".into(),
            y_label: unit.into(),
            series: vec![Series {
                label: String::new(),
                color,
                points: envelope(&pts, 1200),
                markers: false,
            }],
            ..Panel::default()
        });
        panels.push(Panel {
            title: format!("{name}, last 3 coil cycles"),
            x_label: "t (s)".into(),
            y_label: unit.into(),
            series: vec![Series {
                label: String::new(),
                color,
                points: zoomed,
                markers: false,
            }],
            x_range: Some((zoom, t_end)),
            ..Panel::default()
        });
    }
    Figure {
        title: format!(
            "Fig. 5 — full system dynamics ({} model, {})",
            trace.model, trace.provenance.robot_name
        ),
        caption: trace.provenance.summary(),
        rows: 3,
        cols: 2,
        panels,
        width: 1400,
        height: 1000,
    }
}

/// Builds Fig. 3: back-emf (a) and coil current (b) over a quarter cycle of the prescribed
/// kinematics of §II-B (y = y_max·sin 2πft, ±V square wave), with the calibrated B(y).
#[must_use]
pub fn fig3_back_emf(robot: &Robot) -> Figure {
    let act = &robot.laws.actuator;
    let fit = &robot.file.field_fit;
    let f = fit.coil_frequency_hz / 1000.0;
    let w = 2.0 * std::f64::consts::PI * f;
    let quarter = 0.25 / f;
    let n = 400;
    let mut emf = Vec::with_capacity(n + 1);
    let mut cur = Vec::with_capacity(n + 1);
    for i in 0..=n {
        let t = quarter * i as f64 / n as f64;
        let y = fit.y_max_mm * (w * t).sin();
        let omega = fit.y_max_mm * w * (w * t).cos() / act.arm_radius;
        let e = act.electrical_with_coupling(act.coupling.eval(y), omega, fit.voltage_v);
        emf.push((t, e.v_emf));
        cur.push((t, e.current));
    }
    let p = &robot.laws.prescribed;
    Figure {
        title: format!(
            "Fig. 3 — y = {} mm·sin(2π·{} Hz·t), ±{} V: P_mech {:.2} mW, P_heat {:.1} mW, P_net {:.1} mW",
            fit.y_max_mm, fit.coil_frequency_hz, fit.voltage_v, p.p_mech, p.p_heat, p.p_net
        ),
        caption: robot.provenance(crate::trace::ModelKind::Reduced).robot_summary(),
        rows: 2,
        cols: 1,
        panels: vec![
            Panel {
                title: "(a) back-emf".into(),
                x_label: "t (ms)".into(),
                y_label: "V_emf (V)".into(),
                series: vec![Series { label: String::new(), color: colors::BLUE, points: emf, markers: false }],
                ..Panel::default()
            },
            Panel {
                title: "(b) coil current".into(),
                x_label: "t (ms)".into(),
                y_label: "I_coil (mA)".into(),
                series: vec![Series { label: String::new(), color: colors::ORANGE, points: cur, markers: false }],
                ..Panel::default()
            },
        ],
        width: 1000,
        height: 800,
    }
}
