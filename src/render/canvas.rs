//! 2-D overlays drawn into a rendered image on the CPU: the HUD, captions, part labels and the
//! timeline strip of the ratchet's engaged channel (text by `ab_glyph` with the embedded DejaVu Sans).

use ab_glyph::{Font, PxScale, ScaleFont};
use image::RgbaImage;

use crate::trace::Sample;

use crate::font::dejavu_sans as font;

/// Blends `c` (straight alpha, 0–1 coverage multiplied in) over the pixel at (x, y), if inside.
fn blend(img: &mut RgbaImage, x: i32, y: i32, c: [u8; 4], coverage: f32) {
    if x < 0 || y < 0 || x >= img.width() as i32 || y >= img.height() as i32 {
        return;
    }
    let a = (f32::from(c[3]) / 255.0 * coverage).clamp(0.0, 1.0);
    let p = img.get_pixel_mut(x as u32, y as u32);
    for (dst, &src) in p.0.iter_mut().zip(&c).take(3) {
        *dst = (f32::from(*dst) * (1.0 - a) + f32::from(src) * a).round() as u8;
    }
    p.0[3] = 255;
}

/// Width in pixels of `text` at height `px`.
#[must_use]
pub fn text_width(text: &str, px: f32) -> f32 {
    let f = font();
    let sf = f.as_scaled(PxScale::from(px));
    let mut w = 0.0;
    let mut prev = None;
    for ch in text.chars() {
        let id = sf.glyph_id(ch);
        if let Some(p) = prev {
            w += sf.kern(p, id);
        }
        w += sf.h_advance(id);
        prev = Some(id);
    }
    w
}

/// Draws `text` with its top-left corner at (x, y), `px` pixels tall.
pub fn draw_text(img: &mut RgbaImage, x: f32, y: f32, px: f32, color: [u8; 4], text: &str) {
    let f = font();
    let sf = f.as_scaled(PxScale::from(px));
    let mut caret = ab_glyph::point(x, y + sf.ascent());
    let mut prev = None;
    for ch in text.chars() {
        let id = sf.glyph_id(ch);
        if let Some(p) = prev {
            caret.x += sf.kern(p, id);
        }
        let glyph = id.with_scale_and_position(PxScale::from(px), caret);
        caret.x += sf.h_advance(id);
        prev = Some(id);
        if let Some(outline) = f.outline_glyph(glyph) {
            let b = outline.px_bounds();
            outline.draw(|gx, gy, cov| {
                blend(
                    img,
                    b.min.x as i32 + gx as i32,
                    b.min.y as i32 + gy as i32,
                    color,
                    cov,
                );
            });
        }
    }
}

/// Fills a rectangle with a translucent colour.
pub fn fill_rect(img: &mut RgbaImage, x: i32, y: i32, w: i32, h: i32, color: [u8; 4]) {
    for yy in y.max(0)..(y + h).min(img.height() as i32) {
        for xx in x.max(0)..(x + w).min(img.width() as i32) {
            blend(img, xx, yy, color, 1.0);
        }
    }
}

/// Draws an anti-aliased-free line one pixel wide (DDA), clipped to the image.
pub fn draw_line(img: &mut RgbaImage, a: (f32, f32), b: (f32, f32), color: [u8; 4]) {
    let steps = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil().max(1.0) as i32;
    for i in 0..=steps {
        let u = i as f32 / steps as f32;
        let x = a.0 + (b.0 - a.0) * u;
        let y = a.1 + (b.1 - a.1) * u;
        blend(img, x.round() as i32, y.round() as i32, color, 1.0);
    }
}

/// Draws text on a dark translucent panel; returns the panel's height.
pub fn text_panel(img: &mut RgbaImage, x: f32, y: f32, px: f32, lines: &[String]) -> f32 {
    let w = lines.iter().map(|l| text_width(l, px)).fold(0.0, f32::max);
    let line_h = px * 1.25;
    let h = line_h * lines.len() as f32 + px * 0.5;
    fill_rect(
        img,
        x as i32,
        y as i32,
        (w + px) as i32,
        h as i32,
        [0, 0, 0, 150],
    );
    for (i, l) in lines.iter().enumerate() {
        draw_text(
            img,
            x + px * 0.5,
            y + px * 0.25 + i as f32 * line_h,
            px,
            [255, 255, 255, 255],
            l,
        );
    }
    h
}

/// One line of `color` text on a dark panel at (`x`, `y`).
pub fn text_panel_colored(
    img: &mut RgbaImage,
    x: f32,
    y: f32,
    px: f32,
    color: [u8; 4],
    line: &str,
) {
    let w = text_width(line, px);
    fill_rect(
        img,
        x as i32,
        y as i32,
        (w + px) as i32,
        (px * 1.5) as i32,
        [0, 0, 0, 170],
    );
    draw_text(img, x + px * 0.5, y + px * 0.25, px, color, line);
}

/// The HUD's lines for one sample: t, f_wing, θ_coil, θ_con and the ratchet mode.
#[must_use]
pub fn hud_lines(s: &Sample) -> Vec<String> {
    vec![
        format!("t = {:.3} ms", s.t),
        format!(
            "f_wing = {:.2} rev/s",
            crate::units::rev_per_s_from_rad_per_ms(s.omega_wing)
        ),
        format!("θ_coil = {:+.1}°", s.theta_coil.to_degrees()),
        format!("θ_con = {:.1}°", s.theta_con.to_degrees()),
        format!("mode: {}", if s.engaged > 0.5 { "ENGAGED" } else { "free" }),
    ]
}

/// The free body's HUD lines (the `flight` view and any view of a free run): height, climb,
/// the base's yaw rate and the lift over the weight.
#[must_use]
pub fn flight_hud_lines(f: &crate::trace::FlightSample) -> Vec<String> {
    let ratio = if f.weight_mn > 0.0 {
        f.lift_mn / f.weight_mn
    } else {
        0.0
    };
    // On the table the base sits within nanometres of its top, either side: no "-0.0".
    let shown = |v: f64, digits: i32| {
        if v.abs() < 0.5 * 10f64.powi(-digits) {
            0.0
        } else {
            v
        }
    };
    vec![
        format!("height = {:.1} mm", shown(f.height_mm, 1)),
        format!("climb = {:+.3} m/s", shown(f.climb_m_per_s, 3)),
        format!("yaw rate = {:+.2} rev/s", shown(f.yaw_rate_rev_s, 2)),
        format!("lift/weight = {ratio:.3}"),
    ]
}

/// A strip along the bottom of the image: the ratchet's engaged channel over a time window, the
/// coil angle over it, and a cursor at the frame's time.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Timeline {
    /// (t ms, engaged 0/1, θ_coil rad) over the window, time increasing.
    pub samples: Vec<(f64, f64, f64)>,
    /// The cursor's time, ms.
    pub cursor: f64,
    /// The ratchet's events in the window to mark (slips, tunnelling, backswings, overlaps).
    pub marks: Vec<crate::trace::events::RatchetEvent>,
}

/// The colour a ratchet event is marked in (strips, timelines, the beam it happened on).
#[must_use]
pub fn event_color(kind: crate::trace::events::EventKind) -> [u8; 4] {
    use crate::trace::events::EventKind as K;
    match kind {
        K::Slip => [255, 140, 0, 255],
        K::Tunnel => [235, 0, 235, 255],
        K::Backswing => [150, 90, 255, 255],
        K::Overlap => [255, 230, 0, 255],
        K::Catch => [40, 220, 70, 255],
        K::Release => [200, 60, 40, 255],
    }
}

/// A circle of radius `r` pixels about `c`, `width` pixels thick.
pub fn draw_circle(img: &mut RgbaImage, c: (f32, f32), r: f32, width: f32, color: [u8; 4]) {
    let n = 32;
    for k in 0..n {
        let a0 = k as f32 / n as f32 * std::f32::consts::TAU;
        let a1 = (k + 1) as f32 / n as f32 * std::f32::consts::TAU;
        let mut o = -0.5 * width;
        while o <= 0.5 * width {
            let (r0, r1) = (r + o, r + o);
            draw_line(
                img,
                (c.0 + r0 * a0.cos(), c.1 + r0 * a0.sin()),
                (c.0 + r1 * a1.cos(), c.1 + r1 * a1.sin()),
                color,
            );
            o += 1.0;
        }
    }
}

impl Timeline {
    /// Takes the window `[t0, t1]` (ms) of a trace's samples.
    #[must_use]
    pub fn from_trace(trace: &crate::trace::Trace, t0: f64, t1: f64, cursor: f64) -> Self {
        Self {
            samples: trace
                .samples
                .iter()
                .filter(|s| s.t >= t0 && s.t <= t1)
                .map(|s| (s.t, s.engaged, s.theta_coil))
                .collect(),
            cursor,
            marks: trace
                .contact
                .as_ref()
                .map_or_else(Vec::new, |c| c.events.marks(t0, t1)),
        }
    }

    /// Draws the strip, `height` pixels tall, along the bottom of `img`.
    pub fn draw(&self, img: &mut RgbaImage, height: u32) {
        let (w, h) = (img.width() as f32, img.height() as f32);
        let strip = height as f32;
        let top = h - strip;
        fill_rect(
            img,
            0,
            top as i32,
            w as i32,
            strip as i32,
            [10, 12, 16, 220],
        );
        let (Some(first), Some(last)) = (self.samples.first(), self.samples.last()) else {
            return;
        };
        let span = (last.0 - first.0).max(1e-9);
        let x_of = |t: f64| ((t - first.0) / span) as f32 * (w - 1.0);
        let band = (top + 4.0, strip * 0.45);
        for pair in self.samples.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let color = if a.1 > 0.5 {
                [40, 220, 70, 255]
            } else {
                [90, 40, 40, 255]
            };
            let (x0, x1) = (x_of(a.0), x_of(b.0));
            fill_rect(
                img,
                x0 as i32,
                band.0 as i32,
                ((x1 - x0).ceil() as i32).max(1),
                band.1 as i32,
                color,
            );
        }
        let amp = self.samples.iter().map(|s| s.2.abs()).fold(1e-9, f64::max);
        let mid = top + strip * 0.75;
        let yscale = strip * 0.2;
        for pair in self.samples.windows(2) {
            let ya = mid - (pair[0].2 / amp) as f32 * yscale;
            let yb = mid - (pair[1].2 / amp) as f32 * yscale;
            draw_line(
                img,
                (x_of(pair[0].0), ya),
                (x_of(pair[1].0), yb),
                [230, 230, 230, 255],
            );
        }
        let px = (strip * 0.3).clamp(9.0, 16.0);
        draw_text(img, 4.0, band.0, px, [255, 255, 255, 255], "engaged");
        draw_text(img, 4.0, mid - px * 0.6, px, [200, 200, 200, 255], "θ_coil");
        for e in &self.marks {
            let x = x_of(e.t_ms);
            let c = event_color(e.kind);
            draw_line(img, (x, top), (x, h - 1.0), c);
            draw_line(img, (x + 1.0, top), (x + 1.0, h - 1.0), c);
        }
        let cx = x_of(self.cursor);
        draw_line(img, (cx, top), (cx, h - 1.0), [255, 210, 40, 255]);
        draw_line(
            img,
            (cx + 1.0, top),
            (cx + 1.0, h - 1.0),
            [255, 210, 40, 255],
        );
    }
}

/// A colour for a spring deflection as a share of its limit (0 → blue, 0.5 → green-yellow,
/// 1 → red), linear RGB for the shader's tint.
#[must_use]
pub fn deflection_color(share: f32) -> [f32; 3] {
    let u = share.clamp(0.0, 1.0);
    let stops = [
        [0.02, 0.10, 0.60],
        [0.05, 0.70, 0.30],
        [0.95, 0.85, 0.05],
        [0.90, 0.08, 0.03],
    ];
    let x = u * 3.0;
    let i = (x.floor() as usize).min(2);
    let f = x - i as f32;
    let (a, b) = (stops[i], stops[i + 1]);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
    ]
}

/// Places labels at the right of `anchors` (x, y pixels), spaced so they never overlap, with a
/// leader line from each label to its anchor.
pub fn draw_labels(img: &mut RgbaImage, items: &[(String, (f32, f32))], px: f32) {
    let mut sorted: Vec<&(String, (f32, f32))> = items.iter().collect();
    sorted.sort_by(|a, b| a.1 .1.total_cmp(&b.1 .1));
    let w = img.width() as f32;
    let column = w * 0.70;
    let line_h = px * 1.35;
    // Each label as near its anchor as the one above allows, then, where the stack runs off the
    // bottom, pushed back up from there (a compact robot leaves the labels a short column).
    let mut ys: Vec<f32> = Vec::with_capacity(sorted.len());
    let mut next_y = px * 0.5;
    for (_, (_, ay)) in &sorted {
        let y = (ay - px * 0.6).max(next_y);
        next_y = y + line_h;
        ys.push(y);
    }
    let mut limit = img.height() as f32 - line_h;
    for y in ys.iter_mut().rev() {
        *y = y.min(limit);
        limit = *y - line_h;
    }
    let color = [255, 255, 255, 255];
    for ((text, (ax, ay)), y) in sorted.into_iter().zip(ys) {
        let tx = column.max(*ax + 20.0).min(w - text_width(text, px) - 4.0);
        draw_line(
            img,
            (*ax, *ay),
            (tx - 4.0, y + px * 0.6),
            [255, 230, 150, 255],
        );
        fill_rect(
            img,
            tx as i32 - 2,
            y as i32 - 1,
            text_width(text, px) as i32 + 6,
            (px * 1.25) as i32,
            [0, 0, 0, 140],
        );
        draw_text(img, tx, y, px, color, text);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    #[test]
    fn text_leaves_ink() {
        let mut img = RgbaImage::from_pixel(120, 30, Rgba([0, 0, 0, 255]));
        draw_text(&mut img, 2.0, 2.0, 16.0, [255, 255, 255, 255], "θ_con = 3°");
        let lit = img.pixels().filter(|p| p.0[0] > 128).count();
        assert!(lit > 40, "only {lit} lit pixels");
        assert!(text_width("θ_con", 16.0) > 20.0);
    }

    #[test]
    fn deflection_colors_run_blue_to_red() {
        let lo = deflection_color(0.0);
        let hi = deflection_color(1.0);
        assert!(lo[2] > lo[0] && hi[0] > hi[2]);
    }
}
