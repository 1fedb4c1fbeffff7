//! The right half of the ratchet debug video: strip charts of θ_con, engaged, θ_coil and f_wing
//! over the video's window with a moving cursor. The curves are drawn once; each frame copies
//! them and adds the cursor and the current values.

use crate::render::canvas::{draw_line, draw_text, fill_rect};
use crate::trace::{Sample, Trace};
use crate::units::rev_per_s_from_rad_per_ms;
use image::RgbaImage;

type Channel = (&'static str, fn(&Sample) -> f64, [u8; 4]);

use crate::units::DEG_PER_RAD as DEG;
const CHANNELS: [Channel; 4] = [
    ("θ_con (°)", |s| s.theta_con * DEG, [40, 160, 40, 255]),
    ("engaged", |s| s.engaged, [200, 60, 40, 255]),
    ("θ_coil (°)", |s| s.theta_coil * DEG, [31, 119, 180, 255]),
    (
        "f_wing (rev/s)",
        |s| rev_per_s_from_rad_per_ms(s.omega_wing),
        [214, 39, 40, 255],
    ),
];

/// Pre-drawn strip charts of a window of a trace.
pub struct DebugPanel {
    base: RgbaImage,
    t0: f64,
    t1: f64,
    left: f32,
    right: f32,
    strips: Vec<(f32, f32)>,
}

impl DebugPanel {
    /// Draws the charts of `trace` over [t0, t1] (ms) into a `width`×`height` panel.
    #[must_use]
    pub fn new(trace: &Trace, t0: f64, t1: f64, width: u32, height: u32) -> Self {
        let mut base = RgbaImage::from_pixel(width, height, image::Rgba([250, 250, 250, 255]));
        let (left, right) = (70.0_f32, width as f32 - 14.0);
        let top = 30.0_f32;
        let gap = 12.0_f32;
        let strip_h = (height as f32 - top - 34.0 - 3.0 * gap) / 4.0;
        draw_text(
            &mut base,
            left,
            6.0,
            16.0,
            [20, 20, 20, 255],
            &format!("t = {:.3} … {:.3} s", t0 / 1000.0, t1 / 1000.0),
        );
        let samples: Vec<&Sample> = trace
            .samples
            .iter()
            .filter(|s| s.t >= t0 && s.t <= t1)
            .collect();
        let mut strips = Vec::new();
        for (k, (name, get, color)) in CHANNELS.iter().enumerate() {
            let y0 = top + k as f32 * (strip_h + gap);
            let y1 = y0 + strip_h;
            fill_rect(
                &mut base,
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
                draw_line(&mut base, a, b, [180, 180, 180, 255]);
            }
            let (mut lo, mut hi) = samples
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), s| {
                    (l.min(get(s)), h.max(get(s)))
                });
            if hi.is_nan() || lo.is_nan() || hi <= lo {
                lo -= 1.0;
                hi += 1.0;
            }
            let pad = 0.08 * (hi - lo);
            let (lo, hi) = (lo - pad, hi + pad);
            let x_of = |t: f64| left + ((t - t0) / (t1 - t0)) as f32 * (right - left);
            let y_of = |v: f64| y1 - ((v - lo) / (hi - lo)) as f32 * (y1 - y0);
            // Time ticks: faint lines across the strip (labelled under the last strip).
            for t in time_ticks(t0, t1) {
                let x = x_of(t);
                draw_line(
                    &mut base,
                    (x, y0 + 1.0),
                    (x, y1 - 1.0),
                    [225, 225, 225, 255],
                );
            }
            for w in samples.windows(2) {
                draw_line(
                    &mut base,
                    (x_of(w[0].t), y_of(get(w[0]))),
                    (x_of(w[1].t), y_of(get(w[1]))),
                    *color,
                );
            }
            draw_text(
                &mut base,
                left + 6.0,
                y0 + 3.0,
                14.0,
                [30, 30, 30, 255],
                name,
            );
            // The strip's y-limits, inside it at the left edge.
            draw_text(
                &mut base,
                left + 4.0,
                y0 + 18.0,
                12.0,
                [90, 90, 90, 255],
                &format!("{hi:.1}"),
            );
            draw_text(
                &mut base,
                left + 4.0,
                y1 - 15.0,
                12.0,
                [90, 90, 90, 255],
                &format!("{lo:.1}"),
            );
            strips.push((y0, y1));
        }
        // Time tick labels along the bottom, ms from the window's start.
        let last_strip_bottom = strips.last().map_or(top, |s: &(f32, f32)| s.1);
        let x_of = |t: f64| left + ((t - t0) / (t1 - t0)) as f32 * (right - left);
        for t in time_ticks(t0, t1) {
            let x = x_of(t);
            draw_line(
                &mut base,
                (x, last_strip_bottom),
                (x, last_strip_bottom + 4.0),
                [60, 60, 60, 255],
            );
            draw_text(
                &mut base,
                x - 10.0,
                last_strip_bottom + 5.0,
                12.0,
                [60, 60, 60, 255],
                &format!("{:.2}", t - t0),
            );
        }
        draw_text(
            &mut base,
            left,
            height as f32 - 16.0,
            13.0,
            [60, 60, 60, 255],
            &format!("ms after t = {:.4} s   (cursor: this frame)", t0 / 1000.0),
        );
        Self {
            base,
            t0,
            t1,
            left,
            right,
            strips,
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
            let (_, get, color) = CHANNELS[k];
            let v = get(s);
            let text = if k == 1 {
                if v > 0.5 {
                    "ENGAGED".to_string()
                } else {
                    "free".to_string()
                }
            } else {
                format!("{v:.2}")
            };
            draw_text(&mut img, self.right - 110.0, y0 + 3.0, 14.0, color, &text);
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
