//! The right half of the ratchet debug video: strip charts over the video's window with a moving
//! cursor — θ_con, engaged, θ_coil, the ring's angle relative to the shaft (slip and backswing),
//! the torque the ratchet transmits, f_wing, and with the contact ratchet each beam's tip force.
//! The curves are drawn once; each frame copies them and adds the cursor and the current values.

use crate::render::canvas::{
    deflection_color, draw_line, draw_text, event_color, fill_rect, text_width,
};
use crate::trace::events::EventKind;
use crate::trace::{Sample, Trace};
use crate::units::rev_per_s_from_rad_per_ms;
use image::RgbaImage;

type Channel = (&'static str, fn(&Sample) -> f64, [u8; 4]);

use crate::units::DEG_PER_RAD as DEG;
const CHANNELS: [Channel; 6] = [
    ("θ_con (°)", |s| s.theta_con * DEG, [40, 160, 40, 255]),
    ("engaged", |s| s.engaged, [200, 60, 40, 255]),
    ("θ_coil (°)", |s| s.theta_coil * DEG, [31, 119, 180, 255]),
    (
        "ring − shaft, Δ (°)",
        |s| (s.theta_coil - s.theta_shaft) * DEG,
        [148, 103, 189, 255],
    ),
    ("ratchet τ (µN·m)", |s| s.ratchet_torque, [140, 86, 75, 255]),
    (
        "f_wing (rev/s)",
        |s| rev_per_s_from_rad_per_ms(s.omega_wing),
        [214, 39, 40, 255],
    ),
];

/// Index of the engaged strip (its value reads ENGAGED / free).
const ENGAGED: usize = 1;
/// Index of the ring − shaft strip (drawn and read from the window's start).
const RELATIVE: usize = 3;

/// A curve: (time ms, value) points and its colour.
type Curve = (Vec<(f64, f64)>, [u8; 4]);

/// One strip: its name and curves (points in ms and the strip's unit, each with its colour).
struct Strip {
    name: String,
    curves: Vec<Curve>,
}

/// The colour of beam `i` of `n` (blue → red around the shaft).
fn beam_color(i: usize, n: usize) -> [u8; 4] {
    let c = deflection_color(i as f32 / (n.max(2) - 1) as f32);
    [
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
        255,
    ]
}

/// The strips of `trace` over [t0, t1] (ms).
fn strips(trace: &Trace, t0: f64, t1: f64) -> (Vec<Strip>, Vec<(f64, f64)>) {
    let inside = |s: &&Sample| s.t >= t0 && s.t <= t1;
    let mut out: Vec<Strip> = CHANNELS
        .iter()
        .map(|(name, get, color)| Strip {
            name: (*name).to_string(),
            curves: vec![(
                trace
                    .samples
                    .iter()
                    .filter(inside)
                    .map(|s| (s.t, get(s)))
                    .collect(),
                *color,
            )],
        })
        .collect();
    // The ring's angle relative to the shaft grows by the shaft's every turn: the strip shows
    // its change over the window (slip forward, backswing back), and so does the cursor's value.
    let rel = &mut out[RELATIVE].curves[0].0;
    if let Some(&(_, first)) = rel.first() {
        rel.iter_mut().for_each(|p| p.1 -= first);
    }
    // The contact ratchet's beams: one curve per beam, and the largest tip force at each sample
    // (the cursor's value).
    let mut peak = Vec::new();
    if let Some(c) = &trace.contact {
        let n = c.beams;
        let idx: Vec<usize> = (0..trace.samples.len().min(c.samples.len()))
            .filter(|&i| inside(&&trace.samples[i]))
            .collect();
        let curves = (0..n)
            .map(|b| {
                let pts = idx
                    .iter()
                    .map(|&i| (trace.samples[i].t, c.beams_of(i)[b].force_mn()))
                    .collect();
                (pts, beam_color(b, n))
            })
            .collect();
        peak = idx
            .iter()
            .map(|&i| {
                let f = c
                    .beams_of(i)
                    .iter()
                    .map(|b| b.force_mn())
                    .fold(0.0, f64::max);
                (trace.samples[i].t, f)
            })
            .collect();
        out.push(Strip {
            name: format!("tip force, each of the {n} beams (mN)"),
            curves,
        });
    }
    (out, peak)
}

/// Pre-drawn strip charts of a window of a trace.
pub struct DebugPanel {
    base: RgbaImage,
    t0: f64,
    t1: f64,
    left: f32,
    right: f32,
    strips: Vec<(f32, f32)>,
    /// The largest tip force at each sample of the window (ms, mN): the beams strip's value.
    peak_force: Vec<(f64, f64)>,
    /// The ring − shaft angle at the window's first sample, °.
    relative_start: f64,
}

/// The panel's time axis: the charts' left and right edges, px, over [t0, t1], ms.
#[derive(Debug, Clone, Copy)]
struct Axes {
    left: f32,
    right: f32,
    t0: f64,
    t1: f64,
}

impl Axes {
    /// The x of time `t`, px.
    fn x_of(&self, t: f64) -> f32 {
        self.left + ((t - self.t0) / (self.t1 - self.t0)) as f32 * (self.right - self.left)
    }
}

/// One strip between heights `y0` and `y1`: its frame, time ticks, curves (scaled to their
/// range, padded 8 %), name and y-limits.
fn draw_strip(base: &mut RgbaImage, axes: &Axes, strip: &Strip, (y0, y1): (f32, f32)) {
    let (left, right) = (axes.left, axes.right);
    let strip_h = y1 - y0;
    fill_rect(
        base,
        left as i32,
        y0 as i32,
        (right - left) as i32,
        strip_h as i32,
        [255, 255, 255, 255],
    );
    for (a, b) in [
        ((left, y0), (right, y0)),
        ((left, y1), (right, y1)),
        ((left, y0), (left, y1)),
        ((right, y0), (right, y1)),
    ] {
        draw_line(base, a, b, [180, 180, 180, 255]);
    }
    let (mut lo, mut hi) = strip
        .curves
        .iter()
        .flat_map(|(pts, _)| pts.iter().map(|p| p.1))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if !(hi.is_finite() && lo.is_finite() && hi > lo) {
        let mid = if lo.is_finite() { lo } else { 0.0 };
        (lo, hi) = (mid - 1.0, mid + 1.0);
    }
    let pad = 0.08 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let y_of = |v: f64| y1 - ((v - lo) / (hi - lo)) as f32 * (y1 - y0);
    // Time ticks: faint lines across the strip (labelled under the last strip).
    for t in time_ticks(axes.t0, axes.t1) {
        let x = axes.x_of(t);
        draw_line(base, (x, y0 + 1.0), (x, y1 - 1.0), [225, 225, 225, 255]);
    }
    for (pts, color) in &strip.curves {
        for w in pts.windows(2) {
            draw_line(
                base,
                (axes.x_of(w[0].0), y_of(w[0].1)),
                (axes.x_of(w[1].0), y_of(w[1].1)),
                *color,
            );
        }
    }
    draw_text(
        base,
        left + 6.0,
        y0 + 3.0,
        14.0,
        [30, 30, 30, 255],
        &strip.name,
    );
    // The strip's y-limits, inside it at the left edge (the lower one where it fits).
    draw_text(
        base,
        left + 4.0,
        y0 + 18.0,
        12.0,
        [90, 90, 90, 255],
        &format!("{hi:.1}"),
    );
    if strip_h >= 46.0 {
        draw_text(
            base,
            left + 4.0,
            y1 - 15.0,
            12.0,
            [90, 90, 90, 255],
            &format!("{lo:.1}"),
        );
    }
}

/// The ratchet's events as markers across every strip at their moment (catches in the beams
/// strip, the last, as short ticks in the beam's colour), with a key under the strips.
fn draw_events(
    base: &mut RgbaImage,
    axes: &Axes,
    c: &crate::trace::ContactChannels,
    strips: &[(f32, f32)],
    height: u32,
) {
    let beam_strip = strips.last().copied();
    for e in c
        .events
        .events
        .iter()
        .filter(|e| e.t_ms >= axes.t0 && e.t_ms <= axes.t1)
    {
        let x = axes.x_of(e.t_ms);
        match (e.kind, e.beam, beam_strip) {
            (EventKind::Catch, Some(b), Some((_, y1))) => draw_line(
                base,
                (x, y1 - 7.0),
                (x, y1 - 1.0),
                beam_color(b as usize, c.beams),
            ),
            (kind, _, _) if kind.is_marked() => {
                for &(y0, y1) in strips {
                    draw_line(base, (x, y0 + 1.0), (x, y1 - 1.0), event_color(kind));
                }
            }
            _ => {}
        }
    }
    let mut x = axes.left;
    let y = height as f32 - 32.0;
    draw_text(base, x, y, 12.0, [60, 60, 60, 255], "events:");
    x += text_width("events: ", 12.0);
    for kind in EventKind::ALL.into_iter().filter(|k| k.is_marked()) {
        let n = c.events.of_kind(kind, axes.t0, axes.t1).count();
        let label = format!("{} {n}", kind.name());
        fill_rect(base, x as i32, y as i32 + 3, 10, 10, event_color(kind));
        draw_text(base, x + 13.0, y, 12.0, [60, 60, 60, 255], &label);
        x += 13.0 + text_width(&label, 12.0) + 12.0;
    }
    draw_text(
        base,
        x,
        y,
        12.0,
        [60, 60, 60, 255],
        "(catches: ticks in the beams strip)",
    );
}

/// The time ticks' labels along the bottom (ms from the window's start) and the axis caption.
fn draw_time_axis(base: &mut RgbaImage, axes: &Axes, last_strip_bottom: f32, height: u32) {
    // Time tick labels along the bottom, ms from the window's start.
    for t in time_ticks(axes.t0, axes.t1) {
        let x = axes.x_of(t);
        draw_line(
            base,
            (x, last_strip_bottom),
            (x, last_strip_bottom + 4.0),
            [60, 60, 60, 255],
        );
        draw_text(
            base,
            x - 10.0,
            last_strip_bottom + 5.0,
            12.0,
            [60, 60, 60, 255],
            &format!("{:.2}", t - axes.t0),
        );
    }
    draw_text(
        base,
        axes.left,
        height as f32 - 16.0,
        13.0,
        [60, 60, 60, 255],
        &format!(
            "ms after t = {:.4} s   (cursor: this frame)",
            axes.t0 / 1000.0
        ),
    );
}

impl DebugPanel {
    /// Draws the charts of `trace` over [t0, t1] (ms) into a `width`×`height` panel.
    #[must_use]
    pub fn new(trace: &Trace, t0: f64, t1: f64, width: u32, height: u32) -> Self {
        let mut base = RgbaImage::from_pixel(width, height, image::Rgba([250, 250, 250, 255]));
        let (left, right) = (70.0_f32, width as f32 - 14.0);
        let top = 30.0_f32;
        let gap = 8.0_f32;
        let (charts, peak_force) = strips(trace, t0, t1);
        let relative_start = trace
            .samples
            .iter()
            .find(|s| s.t >= t0)
            .map_or(0.0, |s| (CHANNELS[RELATIVE].1)(s));
        let n = charts.len() as f32;
        // Below the strips: the time labels, the events' key (contact runs) and the axis line.
        let bottom = if trace.contact.is_some() { 50.0 } else { 34.0 };
        let strip_h = (height as f32 - top - bottom - (n - 1.0) * gap) / n;
        draw_text(
            &mut base,
            left,
            6.0,
            16.0,
            [20, 20, 20, 255],
            &format!("t = {:.3} … {:.3} s", t0 / 1000.0, t1 / 1000.0),
        );
        let axes = Axes {
            left,
            right,
            t0,
            t1,
        };
        let mut strips = Vec::new();
        for (k, strip) in charts.iter().enumerate() {
            let y0 = top + k as f32 * (strip_h + gap);
            let y1 = y0 + strip_h;
            draw_strip(&mut base, &axes, strip, (y0, y1));
            strips.push((y0, y1));
        }
        let last_strip_bottom = strips.last().map_or(top, |s: &(f32, f32)| s.1);
        if let Some(c) = &trace.contact {
            draw_events(&mut base, &axes, c, &strips, height);
        }
        draw_time_axis(&mut base, &axes, last_strip_bottom, height);
        Self {
            base,
            t0,
            t1,
            left,
            right,
            strips,
            peak_force,
            relative_start,
        }
    }

    /// The panel at time `t` (ms): the charts with a cursor and the current values.
    #[must_use]
    pub fn at(&self, s: &Sample) -> RgbaImage {
        let mut img = self.base.clone();
        let x = self.left
            + ((s.t - self.t0) / (self.t1 - self.t0)).clamp(0.0, 1.0) as f32
                * (self.right - self.left);
        for (k, &(y0, y1)) in self.strips.iter().enumerate() {
            draw_line(&mut img, (x, y0), (x, y1), [20, 20, 20, 255]);
            draw_line(&mut img, (x + 1.0, y0), (x + 1.0, y1), [20, 20, 20, 255]);
            let (text, color) = match CHANNELS.get(k) {
                Some((_, get, color)) if k == ENGAGED => (
                    if get(s) > 0.5 { "ENGAGED" } else { "free" }.to_string(),
                    *color,
                ),
                Some((_, get, color)) if k == RELATIVE => {
                    (format!("{:.2}", get(s) - self.relative_start), *color)
                }
                Some((_, get, color)) => (format!("{:.2}", get(s)), *color),
                None => {
                    // The beams strip: the largest tip force at the sample nearest the cursor.
                    let i = self.peak_force.partition_point(|p| p.0 < s.t);
                    let f = self
                        .peak_force
                        .get(i)
                        .or(self.peak_force.last())
                        .map_or(0.0, |p| p.1);
                    (format!("max {f:.2}"), [30, 30, 30, 255])
                }
            };
            let x_text = self.right - 6.0 - text_width(&text, 14.0);
            draw_text(&mut img, x_text, y0 + 3.0, 14.0, color, &text);
        }
        img
    }
}

/// About five round tick times (ms) inside [t0, t1].
fn time_ticks(t0: f64, t1: f64) -> Vec<f64> {
    let span = t1 - t0;
    if span.is_nan() || span <= 0.0 {
        return Vec::new();
    }
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    (1..)
        .map(|k| t0 + f64::from(k) * step)
        .take_while(|t| *t < t1)
        .collect()
}

/// Places `left` and `right` side by side (same height).
#[must_use]
pub fn side_by_side(left: &RgbaImage, right: &RgbaImage) -> RgbaImage {
    let mut out = RgbaImage::new(
        left.width() + right.width(),
        left.height().max(right.height()),
    );
    image::imageops::replace(&mut out, left, 0, 0);
    image::imageops::replace(&mut out, right, i64::from(left.width()), 0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;
    use crate::trace::{BeamSample, ContactChannels, ContactSample, ModelKind};

    fn trace() -> Trace {
        let robot = Robot::load("calibrated", &["simulation.duration_s=0.3".into()]).unwrap();
        robot.simulate(ModelKind::Reduced, &mut |_| {}).unwrap()
    }

    #[test]
    fn the_strips_show_relative_angle_and_torque_and_beams_only_with_contacts() {
        let mut t = trace();
        let (charts, peak) = strips(&t, 280.0, 288.0);
        assert_eq!(charts.len(), CHANNELS.len());
        assert!(peak.is_empty());
        let rel = &charts[RELATIVE].curves[0].0;
        assert_eq!(
            rel[0].1, 0.0,
            "the relative angle is drawn from the window's start"
        );
        // The shaft turns on while the ring swings back and forth: the relative angle moves.
        let span = rel.iter().map(|p| p.1).fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(
            span > 1.0,
            "ring − shaft moves by {span}° in two coil cycles"
        );
        // Contact channels: beam b's tip force is b mN at every sample.
        let mut c = ContactChannels::new(3, 0.0);
        for _ in &t.samples {
            let beams: Vec<BeamSample> = (0..3)
                .map(|b| BeamSample {
                    force: [b as f32, 0.0],
                    ..BeamSample::default()
                })
                .collect();
            c.push(&beams, ContactSample::default());
        }
        t.contact = Some(c);
        let (charts, peak) = strips(&t, 280.0, 288.0);
        assert_eq!(charts.len(), CHANNELS.len() + 1);
        let beams = charts.last().unwrap();
        assert_eq!(beams.curves.len(), 3);
        assert!(beams.curves[2].0.iter().all(|p| (p.1 - 2.0).abs() < 1e-6));
        assert!(peak.iter().all(|p| (p.1 - 2.0).abs() < 1e-6));
        assert_ne!(
            beams.curves[0].1, beams.curves[2].1,
            "beams have their own colours"
        );
        let panel = DebugPanel::new(&t, 280.0, 288.0, 640, 720);
        assert_eq!(panel.strips.len(), CHANNELS.len() + 1);
        let img = panel.at(&t.at(284.0));
        assert_eq!(img.dimensions(), (640, 720));
    }
}
