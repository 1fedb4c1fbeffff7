//! Drawing a [`Figure`] with plotters: the title, the caption, and each panel's axes, marks
//! and legend.

use super::{wrap_caption, Figure, Panel, PlotError};
use plotters::prelude::*;

fn range_of(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in &panel.series {
        for &(x, y) in &s.points {
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            if let Some((a, b)) = panel.x_range {
                if x < a || x > b {
                    continue;
                }
            }
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    let xr = panel
        .x_range
        .unwrap_or((x0, if x1 > x0 { x1 } else { x0 + 1.0 }));
    let yr = panel.y_range.unwrap_or_else(|| {
        let pad = if y1 > y0 {
            0.06 * (y1 - y0)
        } else {
            y0.abs().max(1.0) * 0.1
        };
        (y0 - pad, y1 + pad)
    });
    (xr, yr)
}

/// The chart type of a panel: f64 by f64.
type PanelChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// One panel in `area`: its axes, its marks and, where any is labelled, the legend.
fn draw_panel<DB: DrawingBackend>(
    panel: &Panel,
    area: &DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let ((x0, x1), (y0, y1)) = range_of(panel);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 16).into_font())
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(62)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style(("sans-serif", 12).into_font())
        .axis_desc_style(("sans-serif", 13).into_font())
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    draw_marks(&mut chart, panel, (x0, x1))?;
    if panel
        .series
        .iter()
        .chain(&panel.scatter)
        .chain(&panel.hollow)
        .any(|s| !s.label.is_empty())
        || panel.highlight.is_some()
    {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font(("sans-serif", 12).into_font())
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    Ok(())
}

/// A panel's lines (with their markers), hollow and filled points and highlight, each labelled
/// for the legend; points outside [x0, x1] or not finite left out.
fn draw_marks<DB: DrawingBackend>(
    chart: &mut PanelChart<'_, DB>,
    panel: &Panel,
    (x0, x1): (f64, f64),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for s in &panel.series {
        let color = s.color;
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|&(x, y)| x >= x0 && x <= x1 && y.is_finite())
            .collect();
        // Thick polylines through dense zig-zags (ripple envelopes) grow miter spikes: draw
        // dense series one pixel wide.
        let width = if pts.len() > 1500 { 1 } else { 2 };
        if s.markers {
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
        }
        let drawn = chart.draw_series(LineSeries::new(pts, color.stroke_width(width)))?;
        if !s.label.is_empty() {
            drawn.label(&s.label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
        }
    }
    for s in &panel.hollow {
        let color = s.color;
        let drawn = chart.draw_series(
            s.points
                .iter()
                .filter(|p| p.0 >= x0 && p.0 <= x1 && p.1.is_finite())
                .map(|&p| Circle::new(p, 5, color.stroke_width(2))),
        )?;
        if !s.label.is_empty() {
            drawn
                .label(&s.label)
                .legend(move |(x, y)| Circle::new((x + 9, y), 5, color.stroke_width(2)));
        }
    }
    for s in &panel.scatter {
        let color = s.color;
        let drawn = chart.draw_series(
            s.points
                .iter()
                .filter(|p| p.0 >= x0 && p.0 <= x1 && p.1.is_finite())
                .map(|&p| Circle::new(p, 4, color.filled())),
        )?;
        if !s.label.is_empty() {
            drawn
                .label(&s.label)
                .legend(move |(x, y)| Circle::new((x + 9, y), 4, color.filled()));
        }
    }
    if let Some(h) = &panel.highlight {
        let c = RGBColor(0, 0, 0);
        chart
            .draw_series([
                Circle::new(h.at, 9, c.stroke_width(3)),
                Circle::new(h.at, 3, c.filled()),
            ])?
            .label(&h.label)
            .legend(move |(x, y)| Circle::new((x + 9, y), 6, c.stroke_width(2)));
    }
    Ok(())
}

pub(super) fn draw<DB: DrawingBackend>(
    fig: &Figure,
    root: DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| PlotError::draw(&fig.title, e);
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(&fig.title, ("sans-serif", 22).into_font())
        .map_err(err)?;
    let mut root = root;
    for line in wrap_caption(&fig.caption, fig.width) {
        root = root
            .titled(
                &line,
                ("sans-serif", 13).into_font().color(&RGBColor(90, 90, 90)),
            )
            .map_err(err)?;
    }
    let areas = root.split_evenly((fig.rows, fig.cols));
    for (panel, area) in fig.panels.iter().zip(areas) {
        draw_panel(panel, &area).map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}
