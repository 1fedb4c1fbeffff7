//! The heatmap of one metric over a two-key sweep grid, with its colour bar, the `--where`
//! boundary and the best cell.

use super::super::{register_font, PlotError};
use super::viridis;
use plotters::prelude::*;

/// A heatmap of one metric over a two-key grid.
#[derive(Debug, Clone)]
pub struct Heatmap<'a> {
    /// Title.
    pub title: &'a str,
    /// What produced it.
    pub caption: &'a str,
    /// The second key's values (columns).
    pub xs: &'a [f64],
    /// The first key's values (rows).
    pub ys: &'a [f64],
    /// Column axis label.
    pub x_label: &'a str,
    /// Row axis label.
    pub y_label: &'a str,
    /// `values[iy][ix]`, `None` where the point failed to run.
    pub values: Vec<Vec<Option<f64>>>,
    /// `passes[iy][ix]`: the point meets the constraints (the boundary is drawn between cells
    /// that do and cells that do not).
    pub passes: Vec<Vec<bool>>,
    /// The best cell (ix, iy), outlined.
    pub best: Option<(usize, usize)>,
}

/// Ticks for a colour bar over [lo, hi]: about five round values inside it.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 || !span.is_finite() {
        return vec![lo];
    }
    let raw = span / 4.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() * step;
    (0..)
        .map(|k| first + f64::from(k) * step)
        .take_while(|v| *v <= hi + 1e-9 * span)
        .collect()
}

/// The segments between cells that pass the constraints and cells that do not (cells centred
/// on whole numbers), row by row.
fn boundary(passes: &[Vec<bool>], nx: usize, ny: usize) -> Vec<Vec<(f64, f64)>> {
    let pass = |ix: usize, iy: usize| passes.get(iy).and_then(|r| r.get(ix)).copied();
    let mut out = Vec::new();
    for iy in 0..ny {
        for ix in 0..nx {
            let here = pass(ix, iy);
            if ix + 1 < nx && here != pass(ix + 1, iy) {
                let x = ix as f64 + 0.5;
                out.push(vec![(x, iy as f64 - 0.5), (x, iy as f64 + 0.5)]);
            }
            if iy + 1 < ny && here != pass(ix, iy + 1) {
                let y = iy as f64 + 0.5;
                out.push(vec![(ix as f64 - 0.5, y), (ix as f64 + 0.5, y)]);
            }
        }
    }
    out
}

/// The colour bar over [vmin, vmin + span] with labelled round ticks, in a panel of an image
/// `h` px high.
fn colour_bar<DB: DrawingBackend>(
    bar: &DrawingArea<DB, plotters::coord::Shift>,
    h: u32,
    vmin: f64,
    span: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (top, bh) = (70, h as i32 - 180);
    for k in 0..bh {
        let v = vmin + span * (1.0 - f64::from(k) / f64::from(bh));
        bar.draw(&Rectangle::new(
            [(20, top + k), (50, top + k + 1)],
            viridis((v - vmin) / span).filled(),
        ))?;
    }
    for t in ticks(vmin, vmin + span) {
        let y = top + ((1.0 - (t - vmin) / span) * f64::from(bh)).round() as i32;
        bar.draw(&PathElement::new(
            vec![(50, y), (58, y)],
            BLACK.stroke_width(1),
        ))?;
        bar.draw(&Text::new(
            format!("{t}"),
            (62, y - 7),
            ("sans-serif", 13).into_font(),
        ))?;
    }
    Ok(())
}

/// Renders a heatmap to PNG bytes.
pub fn heatmap_png(m: &Heatmap<'_>) -> Result<Vec<u8>, PlotError> {
    register_font();
    let (w, h) = (1000u32, 780u32);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let err = |e: DrawingAreaErrorKind<_>| PlotError::draw(m.title, e);
        root.fill(&WHITE).map_err(err)?;
        let mut root = root;
        for line in super::super::wrap_caption(m.caption, w) {
            root = root
                .titled(
                    &line,
                    ("sans-serif", 13).into_font().color(&RGBColor(90, 90, 90)),
                )
                .map_err(err)?;
        }
        let (root, bar) = root.split_horizontally(w - 150);
        let all = || m.values.iter().flatten().flatten().copied();
        let vmin = all().fold(f64::INFINITY, f64::min);
        let vmax = all().fold(f64::NEG_INFINITY, f64::max);
        let span = if vmax > vmin { vmax - vmin } else { 1.0 };
        let color = |v: f64| viridis((v - vmin) / span);
        let nx = m.xs.len().max(1);
        let ny = m.ys.len().max(1);
        let mut chart = ChartBuilder::on(&root)
            .caption(m.title, ("sans-serif", 20).into_font())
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
            .x_desc(m.x_label)
            .y_desc(m.y_label)
            .x_labels(nx + 1)
            .y_labels(ny + 1)
            .x_label_formatter(&|x| fmt(m.xs, *x))
            .y_label_formatter(&|y| fmt(m.ys, *y))
            .label_style(("sans-serif", 12).into_font())
            .draw()
            .map_err(err)?;
        for (iy, row) in m.values.iter().enumerate() {
            for (ix, v) in row.iter().enumerate() {
                let c = v.map(color).unwrap_or(RGBColor(200, 200, 200));
                let (x, y) = (ix as f64, iy as f64);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                        c.filled(),
                    )))
                    .map_err(err)?;
                let ink = |v: f64| {
                    if (v - vmin) / span > 0.6 {
                        BLACK
                    } else {
                        WHITE
                    }
                };
                match v {
                    Some(v) if nx <= 12 && ny <= 12 => {
                        chart
                            .draw_series(std::iter::once(Text::new(
                                format!("{v:.3}"),
                                (x - 0.2, y + 0.05),
                                ("sans-serif", 12).into_font().color(&ink(*v)),
                            )))
                            .map_err(err)?;
                    }
                    // Too many cells for numbers: a dot marks each sample.
                    Some(v) => {
                        chart
                            .draw_series(std::iter::once(Circle::new((x, y), 2, ink(*v).filled())))
                            .map_err(err)?;
                    }
                    None => {}
                }
            }
        }
        // The constraints' boundary: a thick white line between a passing and a failing cell.
        let edge = WHITE.stroke_width(4);
        for segment in boundary(&m.passes, nx, ny) {
            chart
                .draw_series(std::iter::once(PathElement::new(segment, edge)))
                .map_err(err)?;
        }
        if let Some((bx, by)) = m.best {
            let (x, y) = (bx as f64, by as f64);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.45, y - 0.45), (x + 0.45, y + 0.45)],
                    RGBColor(230, 20, 20).stroke_width(4),
                )))
                .map_err(err)?;
        }
        colour_bar(&bar, h, vmin, span).map_err(err)?;
        root.present().map_err(err)?;
    }
    super::super::png_of_rgb(w, h, buf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_bar_ticks_are_round_and_inside() {
        let t = ticks(1.83, 2.61);
        assert!(t.len() >= 3 && t.len() <= 9, "{t:?}");
        assert!(t.iter().all(|v| *v >= 1.83 && *v <= 2.61));
    }
}
