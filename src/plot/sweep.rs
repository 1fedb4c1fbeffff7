//! Plots of a sweep: resonance curve, lift against power with g/W iso-lines, and a heatmap.

use super::{colors, register_font, Figure, Panel, PlotError, Series};
use crate::units::STANDARD_GRAVITY_M_PER_S2;
use plotters::prelude::*;

const PALETTE: [RGBColor; 10] = [
    colors::BLUE,
    colors::ORANGE,
    colors::GREEN,
    colors::RED,
    colors::PURPLE,
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    colors::GREY,
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// A perceptually ordered colour map (viridis, 5 stops, linearly interpolated), u ∈ [0, 1].
fn viridis(u: f64) -> RGBColor {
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

/// f_wing (y) against one swept parameter (x), one line per value of the other parameters.
#[must_use]
pub fn curve(
    title: &str,
    x_label: &str,
    y_label: &str,
    lines: Vec<(String, Vec<(f64, f64)>)>,
) -> Figure {
    Figure {
        title: title.into(),
        rows: 1,
        cols: 1,
        panels: vec![Panel {
            title: String::new(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: lines
                .into_iter()
                .enumerate()
                .map(|(i, (label, points))| Series {
                    label,
                    color: PALETTE[i % PALETTE.len()],
                    points,
                })
                .collect(),
            ..Panel::default()
        }],
        width: 1000,
        height: 650,
    }
}

/// Lift (mN) against P_net (mW) for every point, with iso-lines of constant lift-to-power (g/W).
#[must_use]
pub fn lift_vs_power(points: &[(f64, f64)]) -> Figure {
    let pmax = points.iter().map(|p| p.0).fold(1.0, f64::max) * 1.1;
    let series: Vec<Series> = [1.0, 1.5, 2.0, 2.5, 3.0]
        .iter()
        .enumerate()
        .map(|(i, &gw)| Series {
            label: format!("{gw} g/W"),
            color: viridis(0.15 + 0.18 * i as f64),
            // lift[mN] = g/W · P[W] · 9.80665 mN/g
            points: vec![
                (0.0, 0.0),
                (pmax, gw * pmax / 1000.0 * STANDARD_GRAVITY_M_PER_S2),
            ],
        })
        .collect();
    let lmax = points.iter().map(|p| p.1).fold(0.1, f64::max) * 1.15;
    Figure {
        title: "Lift against electrical power, with lines of constant lift-to-power".into(),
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
                points: points.to_vec(),
            }],
        }],
        width: 1000,
        height: 650,
    }
}

/// Renders a heatmap of `values[iy][ix]` over the two swept axes to PNG bytes.
pub fn heatmap_png(
    title: &str,
    xs: &[f64],
    ys: &[f64],
    x_label: &str,
    y_label: &str,
    values: &[Vec<Option<f64>>],
) -> Result<Vec<u8>, PlotError> {
    register_font();
    let (w, h) = (1000u32, 750u32);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let err = |e: DrawingAreaErrorKind<_>| PlotError::draw(title, e);
        root.fill(&WHITE).map_err(err)?;
        let (root, bar) = root.split_horizontally(w - 130);
        let vmin = values
            .iter()
            .flatten()
            .flatten()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let vmax = values
            .iter()
            .flatten()
            .flatten()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let span = if vmax > vmin { vmax - vmin } else { 1.0 };
        let color = |v: f64| viridis((v - vmin) / span);
        let nx = xs.len().max(1);
        let ny = ys.len().max(1);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20).into_font())
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5..nx as f64 - 0.5, -0.5..ny as f64 - 0.5)
            .map_err(err)?;
        // Cells are centred on whole numbers: label only those ticks, with the swept value.
        let fmt = |v: &[f64], i: f64| {
            if (i - i.round()).abs() > 1e-6 || i < -0.1 {
                return String::new();
            }
            v.get(i.round() as usize)
                .map(|x| format!("{x}"))
                .unwrap_or_default()
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_labels(nx + 1)
            .y_labels(ny + 1)
            .x_label_formatter(&|x| fmt(xs, *x))
            .y_label_formatter(&|y| fmt(ys, *y))
            .label_style(("sans-serif", 12).into_font())
            .draw()
            .map_err(err)?;
        for (iy, row) in values.iter().enumerate() {
            for (ix, v) in row.iter().enumerate() {
                let c = v.map(color).unwrap_or(RGBColor(200, 200, 200));
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [
                            (ix as f64 - 0.5, iy as f64 - 0.5),
                            (ix as f64 + 0.5, iy as f64 + 0.5),
                        ],
                        c.filled(),
                    )))
                    .map_err(err)?;
                if let Some(v) = v {
                    if nx <= 12 && ny <= 12 {
                        chart
                            .draw_series(std::iter::once(Text::new(
                                format!("{v:.3}"),
                                (ix as f64 - 0.2, iy as f64 + 0.05),
                                ("sans-serif", 12)
                                    .into_font()
                                    .color(if (v - vmin) / span > 0.6 {
                                        &BLACK
                                    } else {
                                        &WHITE
                                    }),
                            )))
                            .map_err(err)?;
                    }
                }
            }
        }
        // Colour bar.
        let bh = h as i32 - 160;
        for k in 0..bh {
            let v = vmin + span * (1.0 - k as f64 / bh as f64);
            bar.draw(&Rectangle::new(
                [(30, 80 + k), (60, 81 + k)],
                color(v).filled(),
            ))
            .map_err(err)?;
        }
        bar.draw(&Text::new(
            format!("{vmax:.3}"),
            (30, 60),
            ("sans-serif", 13).into_font(),
        ))
        .map_err(err)?;
        bar.draw(&Text::new(
            format!("{vmin:.3}"),
            (30, 85 + bh),
            ("sans-serif", 13).into_font(),
        ))
        .map_err(err)?;
        root.present().map_err(err)?;
    }
    super::png_of_rgb(w, h, buf)
}
