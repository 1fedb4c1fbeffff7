//! Plots of a sweep: the wing speed against a swept key (the resonance curve when the drive
//! frequency is swept), lift against power with lines of constant g/W, and heatmaps of two-key
//! grids; each marks the sample points, the points that fail `--where` and the `--best` one.
//!
//! The heatmap of a two-key grid is in `heatmap`.

mod heatmap;

pub use self::heatmap::{heatmap_png, Heatmap};

use std::path::PathBuf;

use super::{colors, distinct_colors, Figure, Highlight, Panel, PlotError, Series};
use crate::output::FileSet;
use crate::study::select::{row_value, Selection};
use crate::study::sweep::{Row, Vary};
use crate::units::STANDARD_GRAVITY_M_PER_S2;
use plotters::prelude::*;

/// A perceptually ordered colour map (viridis, 5 stops, linearly interpolated), u ∈ [0, 1].
pub(super) fn viridis(u: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = u.clamp(0.0, 1.0) * 4.0;
    let i = (x.floor() as usize).min(3);
    let t = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let l = |p: f64, q: f64| (p + (q - p) * t) as u8;
    RGBColor(l(a.0, b.0), l(a.1, b.1), l(a.2, b.2))
}

/// An axis label for a swept key that says what it is (the drive's frequency is 2·f_coil).
#[must_use]
pub fn axis_label(key: &str) -> String {
    match key {
        "drive.frequency_hz" => {
            "drive.frequency_hz: the square wave's frequency, 2·f_coil (Hz)".into()
        }
        "field_fit.coil_frequency_hz" => {
            "field_fit.coil_frequency_hz: the coil's prescribed frequency f_coil (Hz)".into()
        }
        k => k.into(),
    }
}

/// One line of a sweep's curve: the points of one combination of the other keys, each with
/// whether it meets the constraints.
#[derive(Debug, Clone, Default)]
pub struct CurveLine {
    /// Legend text (the other keys' values).
    pub label: String,
    /// (x, y, passes) per sample.
    pub points: Vec<(f64, f64, bool)>,
}

/// `y_label` against one swept key, one line per combination of the others; samples marked,
/// samples failing the constraints hollow, the best point highlighted.
#[must_use]
pub fn curve(
    title: &str,
    caption: &str,
    x_label: &str,
    y_label: &str,
    lines: &[CurveLine],
    best: Option<Highlight>,
) -> Figure {
    let colours = distinct_colors(lines.len());
    let hollow: Vec<Series> = lines
        .iter()
        .zip(&colours)
        .filter_map(|(l, &color)| {
            let failing: Vec<(f64, f64)> = l
                .points
                .iter()
                .filter(|p| !p.2)
                .map(|p| (p.0, p.1))
                .collect();
            (!failing.is_empty()).then(|| Series {
                label: String::new(),
                color,
                points: failing,
                markers: false,
            })
        })
        .collect();
    let mut hollow = hollow;
    if !hollow.is_empty() {
        // One legend entry for all of them, in a neutral colour.
        hollow.push(Series {
            label: "fails --where".into(),
            color: colors::GREY,
            points: Vec::new(),
            markers: false,
        });
    }
    Figure {
        title: title.into(),
        caption: caption.into(),
        rows: 1,
        cols: 1,
        panels: vec![Panel {
            title: String::new(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: lines
                .iter()
                .zip(colours)
                .map(|(l, color)| Series {
                    label: l.label.clone(),
                    color,
                    points: l.points.iter().map(|p| (p.0, p.1)).collect(),
                    markers: true,
                })
                .collect(),
            hollow,
            highlight: best,
            ..Panel::default()
        }],
        width: 1000,
        height: 650,
    }
}

/// The line of lift-to-power `g_per_w` (lift in mN against P_net in mW) clipped to the plot
/// [0, p_max] × [0, lift_max]: from the origin to where it leaves the plot.
#[must_use]
pub fn iso_line(g_per_w: f64, p_max: f64, lift_max: f64) -> [(f64, f64); 2] {
    // lift[mN] = g/W · P[W] · 9.80665 mN/g
    let slope = g_per_w / 1000.0 * STANDARD_GRAVITY_M_PER_S2;
    let at_pmax = slope * p_max;
    if at_pmax <= lift_max {
        [(0.0, 0.0), (p_max, at_pmax)]
    } else {
        [(0.0, 0.0), (lift_max / slope, lift_max)]
    }
}

/// Lift (mN) against P_net (mW) for every point that ran, with lines of constant lift-to-power
/// (g/W) each drawn at its slope; points failing the constraints hollow, the best highlighted.
#[must_use]
pub fn lift_vs_power(
    caption: &str,
    points: &[(f64, f64, bool)],
    best: Option<Highlight>,
) -> Figure {
    let pmax = points.iter().map(|p| p.0).fold(1.0, f64::max) * 1.1;
    let lmax = points.iter().map(|p| p.1).fold(0.1, f64::max) * 1.15;
    let series: Vec<Series> = [1.0, 1.5, 2.0, 2.5, 3.0]
        .iter()
        .enumerate()
        .map(|(i, &gw)| Series {
            label: format!("{gw} g/W"),
            color: viridis(0.15 + 0.18 * i as f64),
            points: iso_line(gw, pmax, lmax).to_vec(),
            markers: false,
        })
        .collect();
    let split = |pass: bool| -> Vec<(f64, f64)> {
        points
            .iter()
            .filter(|p| p.2 == pass)
            .map(|p| (p.0, p.1))
            .collect()
    };
    let failing = split(false);
    Figure {
        title: "Lift against electrical power, with lines of constant lift-to-power".into(),
        caption: caption.into(),
        rows: 1,
        cols: 1,
        panels: vec![Panel {
            title: String::new(),
            x_label: "P_net (mW)".into(),
            y_label: "lift (mN)".into(),
            series,
            x_range: Some((0.0, pmax)),
            y_range: Some((0.0, lmax)),
            scatter: vec![Series {
                label: "sweep points".into(),
                color: colors::RED,
                points: split(true),
                markers: false,
            }],
            hollow: if failing.is_empty() {
                Vec::new()
            } else {
                vec![Series {
                    label: "fails --where".into(),
                    color: colors::GREY,
                    points: failing,
                    markers: false,
                }]
            },
            highlight: best,
        }],
        width: 1000,
        height: 650,
    }
}

/// A swept value as a number, if it is one.
fn num(s: &str) -> Option<f64> {
    s.parse::<f64>().ok()
}

/// `--best: key=value, …` for a row.
fn best_label(r: &Row) -> String {
    format!(
        "--best: {}",
        r.point
            .values
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The wing-speed curves against swept key `xi`, one line per combination of the other keys,
/// and the best point.
fn curve_lines(rows: &[Row], sel: &Selection, xi: usize) -> (Vec<CurveLine>, Option<Highlight>) {
    let mut lines: Vec<CurveLine> = Vec::new();
    let mut best_pt = None;
    for (k, r) in rows.iter().enumerate() {
        let (Some(x), Some(f)) = (num(&r.point.values[xi].1), row_value(r, "f_wing_rev_s")) else {
            continue;
        };
        let label: Vec<String> = r
            .point
            .values
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != xi)
            .map(|(_, (k, v))| format!("{k}={v}"))
            .collect();
        let label = label.join(", ");
        let p = (x, f, sel.passes[k]);
        match lines.iter_mut().find(|l| l.label == label) {
            Some(l) => l.points.push(p),
            None => lines.push(CurveLine {
                label,
                points: vec![p],
            }),
        }
        if sel.best == Some(k) {
            best_pt = Some(Highlight {
                at: (x, f),
                label: best_label(r),
            });
        }
    }
    (lines, best_pt)
}

/// The heatmaps of f_wing and lift-to-power over a two-key grid of numbers (none when a key's
/// values are not all numbers).
fn write_heatmaps(
    out: &mut FileSet,
    caption: &str,
    varies: &[Vary],
    rows: &[Row],
    sel: &Selection,
) -> Result<Vec<PathBuf>, PlotError> {
    let mut written = Vec::new();
    let xs: Vec<f64> = varies[1].values.iter().filter_map(|v| num(v)).collect();
    let ys: Vec<f64> = varies[0].values.iter().filter_map(|v| num(v)).collect();
    if xs.len() == varies[1].values.len() && ys.len() == varies[0].values.len() {
        let nx = xs.len();
        let at = |iy: usize, ix: usize| iy * nx + ix;
        for (metric, stem, title) in [
            ("f_wing_rev_s", "heatmap-f-wing", "f_wing (rev/s)"),
            (
                "lift_to_power_g_per_w",
                "heatmap-lift-to-power",
                "lift-to-power (g/W)",
            ),
        ] {
            let (xl, yl) = (axis_label(&varies[1].key), axis_label(&varies[0].key));
            let map = Heatmap {
                title,
                caption,
                xs: &xs,
                ys: &ys,
                x_label: &xl,
                y_label: &yl,
                values: (0..ys.len())
                    .map(|iy| {
                        (0..nx)
                            .map(|ix| row_value(&rows[at(iy, ix)], metric))
                            .collect()
                    })
                    .collect(),
                passes: (0..ys.len())
                    .map(|iy| (0..nx).map(|ix| sel.passes[at(iy, ix)]).collect())
                    .collect(),
                best: sel.best.map(|b| (b % nx, b / nx)),
            };
            written.push(out.write_bytes(&format!("{stem}.png"), &heatmap_png(&map)?)?);
        }
    }
    Ok(written)
}

/// Writes every plot of a sweep into the set of files `out`; returns the files written.
/// `caption` says what produced the sweep.
pub fn write_plots(
    out: &mut FileSet,
    caption: &str,
    varies: &[Vary],
    rows: &[Row],
    sel: &Selection,
) -> Result<Vec<PathBuf>, PlotError> {
    let mut written = Vec::new();
    // Lines: x = the drive frequency if swept, else the first key; one line per other combination.
    let xi = varies
        .iter()
        .position(|v| v.key == "drive.frequency_hz")
        .unwrap_or(0);
    let (lines, best_pt) = curve_lines(rows, sel, xi);
    let key = &varies[xi].key;
    let (stem, title) = if key == "drive.frequency_hz" {
        (
            "resonance",
            "Resonance curve: wing speed against the drive frequency".to_string(),
        )
    } else {
        ("f-wing", format!("Wing speed against {key}"))
    };
    written.extend(
        curve(
            &title,
            caption,
            &axis_label(key),
            "f_wing (rev/s)",
            &lines,
            best_pt,
        )
        .write_into(out, stem)?,
    );
    let mut pts = Vec::new();
    let mut best_lp = None;
    for (k, r) in rows.iter().enumerate() {
        if let (Some(p), Some(l)) = (row_value(r, "p_net_mw"), row_value(r, "lift_mn")) {
            pts.push((p, l, sel.passes[k]));
            if sel.best == Some(k) {
                best_lp = Some(Highlight {
                    at: (p, l),
                    label: best_label(r),
                });
            }
        }
    }
    written.extend(lift_vs_power(caption, &pts, best_lp).write_into(out, "lift-vs-power")?);
    if varies.len() == 2 {
        written.extend(write_heatmaps(out, caption, varies, rows, sel)?);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso_lines_keep_their_slope_inside_the_plot() {
        for gw in [1.0, 2.0, 3.0] {
            let [a, b] = iso_line(gw, 100.0, 0.5);
            let slope = (b.1 - a.1) / (b.0 - a.0);
            assert!((slope - gw * 9.806_65e-3).abs() < 1e-12);
            assert!(b.0 <= 100.0 + 1e-12 && b.1 <= 0.5 + 1e-12);
        }
    }
}
