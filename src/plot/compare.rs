//! The overlay plot of `spinwing compare`: θ_coil, f_wing, θ_con and the ratchet state of two
//! traces against time, over the whole run and over its last coil cycles.

use crate::trace::{Sample, Trace};
use crate::units::rev_per_s_from_rad_per_ms;
use plotters::prelude::*;

/// Size and zoom of the overlay plot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OverlayStyle {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Coil cycles shown in the zoomed (right-hand) column.
    pub zoom_cycles: f64,
}

impl Default for OverlayStyle {
    fn default() -> Self {
        Self {
            width: 1600,
            height: 1200,
            zoom_cycles: 3.0,
        }
    }
}

use crate::units::DEG_PER_RAD as DEG;

/// One plotted channel: title, y-axis label, value, and how the whole-run column condenses it
/// per coil cycle (at 250 Hz a raw 2 s trace is a solid band).
struct Channel {
    title: &'static str,
    unit: &'static str,
    get: fn(&Sample) -> f64,
    per_cycle: PerCycle,
}

/// How a channel is condensed per coil cycle in the whole-run column.
#[derive(Clone, Copy, PartialEq, Eq)]
enum PerCycle {
    /// Its largest and smallest value (an oscillation's envelope).
    Envelope,
    /// Its mean over the cycle's samples (a speed's cycle mean).
    Mean,
    /// The share of the cycle's time the ratchet was engaged, from the cumulative engaged time:
    /// the same definition as the `engaged_fraction` metric (a mean of the sampled 0/1 state
    /// would alias with the rigid model's sub-sample chatter).
    EngagedShare,
}

const CHANNELS: [Channel; 4] = [
    Channel {
        title: "coil angle θ_coil",
        unit: "deg",
        get: |s| s.theta_coil * DEG,
        per_cycle: PerCycle::Envelope,
    },
    Channel {
        title: "wing speed f_wing",
        unit: "rev/s",
        get: |s| rev_per_s_from_rad_per_ms(s.omega_wing),
        per_cycle: PerCycle::Mean,
    },
    Channel {
        title: "steel spring θ_con",
        unit: "deg",
        get: |s| s.theta_con * DEG,
        per_cycle: PerCycle::Envelope,
    },
    Channel {
        title: "ratchet engaged",
        unit: "0/1",
        get: |s| s.engaged,
        per_cycle: PerCycle::EngagedShare,
    },
];

/// Colours of the traces, in order (reduced first).
/// One colour per run (matplotlib's tab10: blue, red, then green for a mechanism's third run).
const COLOURS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
];

/// The overlay's one-line caption: what produced the runs (robot, overrides, each model and its
/// step, version), a long list of overrides cut to fit `width` px (the files say them all).
fn overlay_caption(traces: &[&Trace], width: u32) -> Option<String> {
    let first = traces.first()?;
    let models: Vec<String> = traces
        .iter()
        .map(|t| format!("{} ({})", t.provenance.model, t.provenance.step))
        .collect();
    let p = &first.provenance;
    let mut caption = format!(
        "robot {}{}; {}; {} s; spinwing {}",
        p.robot_origin,
        p.overrides
            .iter()
            .map(|o| format!(" --set {o}"))
            .collect::<String>(),
        models.join(" against "),
        crate::params::fmt_value(p.duration_s),
        p.spinwing_version
    );
    let max_chars = (width as usize / 7).max(20);
    if caption.chars().count() > max_chars {
        caption = caption.chars().take(max_chars - 1).collect::<String>() + "…";
    }
    Some(caption)
}

/// The range of channel `ch` over every trace: per coil cycle over the whole run (`whole`), or
/// sample by sample over [t0, t1]; [0, 1] where nothing is finite.
fn value_range(
    traces: &[&Trace],
    ch: &Channel,
    whole: bool,
    (t0, t1): (f64, f64),
    period: f64,
) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for tr in traces {
        if whole {
            for (_, v) in per_cycle(tr, ch, period).into_iter().flatten() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        } else {
            for s in tr.samples.iter().filter(|s| s.t >= t0 && s.t <= t1) {
                let v = (ch.get)(s);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !lo.is_finite() || !hi.is_finite() {
        (0.0, 1.0)
    } else {
        (lo, hi)
    }
}

/// A panel's title: what the whole-run column shows of each coil cycle, or the zoom's span.
fn panel_caption(ch: &Channel, whole: bool, zoom_cycles: f64) -> String {
    if whole {
        match ch.per_cycle {
            PerCycle::Envelope => format!(
                "{} ({}), whole run: max and min of each coil cycle",
                ch.title, ch.unit
            ),
            PerCycle::Mean => format!(
                "{} ({}), whole run: mean of each coil cycle",
                ch.title, ch.unit
            ),
            PerCycle::EngagedShare => {
                "ratchet engaged: share of each coil cycle's time (engaged_fraction)".into()
            }
        }
    } else if ch.per_cycle == PerCycle::EngagedShare {
        format!("ratchet state at each sample (0/1), last {zoom_cycles} coil cycles")
    } else {
        format!("{} ({}), last {zoom_cycles} coil cycles", ch.title, ch.unit)
    }
}

/// A trace's lines in a panel: per coil cycle over the whole run, or its samples in [t0, t1];
/// times scaled by `scale`.
fn panel_lines(
    tr: &Trace,
    ch: &Channel,
    whole: bool,
    (t0, t1): (f64, f64),
    period: f64,
    scale: f64,
) -> Vec<Vec<(f64, f64)>> {
    if whole {
        per_cycle(tr, ch, period)
            .into_iter()
            .map(|l| l.into_iter().map(|(t, v)| (t * scale, v)).collect())
            .collect()
    } else {
        vec![tr
            .samples
            .iter()
            .filter(|s| s.t >= t0 && s.t <= t1)
            .map(|s| (s.t * scale, (ch.get)(s)))
            .collect()]
    }
}

/// Renders the overlay of `traces` (labelled by their model) as PNG bytes.
pub fn compare_overlay_png(
    traces: &[&Trace],
    style: &OverlayStyle,
) -> Result<Vec<u8>, super::PlotError> {
    super::register_font();
    let (w, h) = (style.width, style.height);
    let mut rgb = vec![255u8; (w as usize) * (h as usize) * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let t_end = traces.iter().map(|t| t.end_time()).fold(0.0, f64::max);
        let period = traces.first().map_or(4.0, |t| t.coil_period_ms());
        let zoom0 = (t_end - style.zoom_cycles * period).max(0.0);
        // The caption: what produced the runs (robot, overrides, each model and its step,
        // version), as every plot's.
        let (band, body) = root.split_vertically(30);
        if let Some(caption) = overlay_caption(traces, w) {
            band.draw(&Text::new(
                caption,
                (10, 8),
                ("sans-serif", 15).into_font().color(&RGBColor(80, 80, 80)),
            ))
            .map_err(plot_err)?;
        }
        let panels = body.split_evenly((CHANNELS.len(), 2));
        for (k, area) in panels.iter().enumerate() {
            let ch = &CHANNELS[k / 2];
            // Left column: the whole run; right column: the zoom.
            let whole = k.is_multiple_of(2);
            let (t0, t1) = if whole { (0.0, t_end) } else { (zoom0, t_end) };
            // Times in s for the whole run, in ms for the zoom.
            let scale = if whole { 1e-3 } else { 1.0 };
            let (lo, hi) = value_range(traces, ch, whole, (t0, t1), period);
            let pad = 0.05 * (hi - lo).max(1e-9);
            let caption = panel_caption(ch, whole, style.zoom_cycles);
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 18))
                .margin(8)
                .x_label_area_size(32)
                .y_label_area_size(56)
                .build_cartesian_2d(t0 * scale..t1 * scale, (lo - pad)..(hi + pad))
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .x_desc(if whole { "t (s)" } else { "t (ms)" })
                .y_desc(ch.unit)
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(plot_err)?;
            for (i, tr) in traces.iter().enumerate() {
                let colour = COLOURS[i % COLOURS.len()];
                // The first trace drawn wider, so that it shows where the second covers it.
                let stroke = colour.stroke_width(if i == 0 { 3 } else { 1 });
                let lines = panel_lines(tr, ch, whole, (t0, t1), period, scale);
                let mut drawn = None;
                for line in lines {
                    drawn = Some(
                        chart
                            .draw_series(LineSeries::new(line, stroke))
                            .map_err(plot_err)?,
                    );
                }
                let Some(drawn) = drawn else { continue };
                // Two runs of one model (a mechanism robot's third run) go by their ratchets.
                let label = if traces.iter().filter(|t| t.model == tr.model).count() > 1 {
                    tr.provenance.model.clone()
                } else {
                    tr.model.to_string()
                };
                drawn.label(label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .draw()
                .map_err(plot_err)?;
        }
        root.present().map_err(plot_err)?;
    }
    super::png_of_rgb(w, h, rgb)
}

/// The share of each whole coil cycle's time that the ratchet was engaged, at each cycle's middle
/// (ms): what the compare plot's whole-run engaged panel draws, the per-cycle form of the
/// `engaged_fraction` metric.
#[must_use]
pub fn engaged_share_per_cycle(tr: &Trace) -> Vec<(f64, f64)> {
    let period = tr.coil_period_ms();
    per_cycle(tr, &CHANNELS[3], period)
        .into_iter()
        .next()
        .unwrap_or_default()
}

/// The channel condensed per coil cycle, at each cycle's middle (ms): one line (mean) or two
/// (max, min).
fn per_cycle(tr: &Trace, ch: &Channel, period: f64) -> Vec<Vec<(f64, f64)>> {
    let mut max = Vec::new();
    let mut min = Vec::new();
    let mut mean = Vec::new();
    let mut k = 0usize;
    let s = &tr.samples;
    let mut i = 0;
    while i < s.len() {
        let end = (k + 1) as f64 * period;
        let (mut hi, mut lo, mut sum, mut n) = (f64::NEG_INFINITY, f64::INFINITY, 0.0, 0usize);
        while i < s.len() && s[i].t < end {
            let v = (ch.get)(&s[i]);
            hi = hi.max(v);
            lo = lo.min(v);
            sum += v;
            n += 1;
            i += 1;
        }
        // Whole cycles only: a last partial cycle's extremes would be a spurious jump.
        if n > 0 && end <= tr.end_time() + 1e-9 {
            let mid = (k as f64 + 0.5) * period;
            max.push((mid, hi));
            min.push((mid, lo));
            mean.push((mid, sum / n as f64));
        }
        k += 1;
    }
    match ch.per_cycle {
        PerCycle::Envelope => vec![max, min],
        PerCycle::Mean => vec![mean],
        PerCycle::EngagedShare => vec![mean
            .iter()
            .map(|&(mid, _)| {
                let (a, b) = (tr.at(mid - 0.5 * period), tr.at(mid + 0.5 * period));
                (mid, (b.t_engaged - a.t_engaged) / period)
            })
            .collect()],
    }
}

fn plot_err<E: std::fmt::Debug>(e: E) -> super::PlotError {
    super::PlotError::draw("the overlay plot", e)
}
