//! The snapshot set of `spinwing snapshots` (and Python's `spinwing.snapshots`): which stills
//! at which instants — the hero and overview stills with the wings broadside, the ratchet
//! engaged and free, the steel spring, one coil cycle in frames (cf. Fig. 7) — and the contact
//! sheet of that cycle. Choosing is here, so every front end shows the same instants; the
//! front end renders the frames and writes the files.

use super::{CameraPreset, Frame, Overlay, Shutter, Timeline};
use crate::geometry::PartGeometry;
use crate::trace::events::MARK_MS;
use crate::trace::{Sample, Trace};
use image::RgbaImage;

/// The exposure of the snapshots' motion-blurred hero still, ms (1/1000 s, a fast camera
/// shutter: the wings sweep 17° at 47 rev/s).
pub const HERO_EXPOSURE_MS: f64 = 1.0;

/// The fewest and most frames of the cycle strip.
pub const STRIP_FRAMES: (usize, usize) = (2, 24);

/// The stills to render: each file's name and its frame, in order; the cycle strip's frames
/// last (from `first_strip` on), with their labels for the contact sheet.
pub struct SnapshotPlan {
    /// The cycle's start, ms.
    pub t0: f64,
    /// The coil period, ms.
    pub period: f64,
    /// (file name, frame), in render order.
    pub jobs: Vec<(String, Frame)>,
    /// The labels of the strip's frames, for [`contact_sheet`].
    pub strip_labels: Vec<String>,
    /// The first job of the strip.
    pub first_strip: usize,
}

/// The start of the last whole coil cycle of a trace: the last upward zero crossing of θ_coil at
/// least one period before the end (ms).
#[must_use]
pub fn last_cycle_start(trace: &Trace) -> f64 {
    let p = trace.coil_period_ms();
    let end = trace.end_time() - p;
    let s = &trace.samples;
    (1..s.len())
        .rev()
        .find(|&i| s[i].t <= end && s[i - 1].theta_coil < 0.0 && s[i].theta_coil >= 0.0)
        .map_or((end).max(0.0), |i| s[i].t)
}

/// Times (ms) in `[t0, t0 + p)` in the middle of the longest engaged and longest free spans.
pub fn mid_engaged_and_free(trace: &Trace, t0: f64, p: f64) -> (f64, f64) {
    let window: Vec<&Sample> = trace
        .samples
        .iter()
        .filter(|s| s.t >= t0 && s.t < t0 + p)
        .collect();
    let mut best = [(0.0, t0), (0.0, t0 + p / 2.0)];
    let mut i = 0;
    while i < window.len() {
        let state = window[i].engaged > 0.5;
        let mut j = i;
        while j + 1 < window.len() && (window[j + 1].engaged > 0.5) == state {
            j += 1;
        }
        let len = window[j].t - window[i].t;
        let k = usize::from(!state);
        if len >= best[k].0 {
            best[k] = (len, (window[i].t + window[j].t) / 2.0);
        }
        i = j + 1;
    }
    (best[0].1, best[1].1)
}

/// The time (ms) in `[t0, t1]` at which the wings' angle is closest to `angle` modulo π (two
/// wings look the same every half turn): lets a still show the wings broadside to the camera.
pub fn time_with_wing_angle(trace: &Trace, t0: f64, t1: f64, angle: f64) -> f64 {
    use std::f64::consts::PI;
    trace
        .samples
        .iter()
        .filter(|s| s.t >= t0 && s.t <= t1)
        .min_by(|a, b| {
            let d = |s: &Sample| {
                let x = (s.theta_wing - angle).rem_euclid(PI);
                x.min(PI - x)
            };
            d(a).total_cmp(&d(b))
        })
        .map_or(t1, |s| s.t)
}

/// The snapshot set of `trace` around the cycle starting at `t0` (ms; [`last_cycle_start`] by
/// default), with `frames` frames across the cycle and `exposure_ms` of motion blur on every
/// still (the blurred hero gets [`HERO_EXPOSURE_MS`]).
#[must_use]
pub fn plan(
    trace: &Trace,
    layout: &PartGeometry,
    shutter: &Shutter,
    exposure_ms: f64,
    frames: usize,
    t0: f64,
) -> SnapshotPlan {
    let p = trace.coil_period_ms();
    let (t_engaged, t_free) = mid_engaged_and_free(trace, t0, p);
    // Hero and overview stills: wings across the hero camera's line of sight (azimuth −60°).
    let t_hero = time_with_wing_angle(trace, t0 - 4.0 * p, t0 + p, 30f64.to_radians());
    let t_side = time_with_wing_angle(trace, t0 - 4.0 * p, t0 + p, 0.0);
    let timeline = |t: f64| Some(Timeline::from_trace(trace, t0 - 0.5 * p, t0 + 1.5 * p, t));
    let still = |camera: CameraPreset, t: f64, overlay: Overlay| Frame {
        subframes: shutter.poses(trace, t, exposure_ms),
        ..Frame::of_trace(trace, t, camera.view(layout), overlay)
    };
    let caption = |s: &str| Overlay {
        caption: Some(s.to_string()),
        ..Overlay::default()
    };
    // Each overview still: file, camera, instant, caption, exposure (the blurred hero's own).
    let overview = [
        (
            "hero.png",
            CameraPreset::Hero,
            t_hero,
            Some("spinwing: the paper's robot"),
            exposure_ms,
        ),
        (
            "bottom.png",
            CameraPreset::Bottom,
            t_hero,
            Some("from below: wings turn anticlockwise"),
            exposure_ms,
        ),
        ("side.png", CameraPreset::Side, t_side, None, exposure_ms),
        (
            "hero-blurred.png",
            CameraPreset::Hero,
            t_hero,
            Some("1/1000 s exposure: the wings blur"),
            HERO_EXPOSURE_MS,
        ),
        (
            "scale.png",
            CameraPreset::Scale,
            t_hero,
            Some("for scale: a US quarter dollar, 24.26 mm (cf. Fig. 1)"),
            exposure_ms,
        ),
        (
            "exploded.png",
            CameraPreset::Exploded,
            t_hero,
            Some("parts (cf. Fig. 2)"),
            exposure_ms,
        ),
    ];
    let mut jobs: Vec<(String, Frame)> = overview
        .into_iter()
        .map(|(name, camera, t, text, exposure)| {
            let overlay = text.map_or_else(Overlay::default, caption);
            let frame = Frame {
                subframes: shutter.poses(trace, t, exposure),
                ..Frame::of_trace(trace, t, camera.view(layout), overlay)
            };
            (name.to_string(), frame)
        })
        .collect();
    jobs.extend(close_ups(trace, &still, &timeline, t_engaged, t_free));

    // The strip across one cycle (cf. Fig. 7).
    let n = frames;
    let strip_labels = strip_labels(trace, t0, p, n);
    for (i, label) in strip_labels.iter().enumerate() {
        let t = t0 + p * i as f64 / n as f64;
        let overlay = Overlay {
            engagement: true,
            spring: true,
            hud: true,
            timeline: timeline(t),
            caption: Some(label.clone()),
            marks: Overlay::marks_at(trace, t - MARK_MS, t),
        };
        jobs.push((
            format!("cycle-{i:02}.png"),
            still(CameraPreset::SteelSpring, t, overlay),
        ));
    }

    let first_strip = jobs
        .iter()
        .position(|(n, _)| n.starts_with("cycle-"))
        .unwrap_or(jobs.len());
    SnapshotPlan {
        t0,
        period: p,
        jobs,
        strip_labels,
        first_strip,
    }
}

/// The ratchet close-ups engaged and free and the steel spring coloured by θ_con, with the
/// debug overlays, drawn by `still` at the cycle's mid-engaged and mid-free instants.
fn close_ups(
    trace: &Trace,
    still: &dyn Fn(CameraPreset, f64, Overlay) -> Frame,
    timeline: &dyn Fn(f64) -> Option<Timeline>,
    t_engaged: f64,
    t_free: f64,
) -> Vec<(String, Frame)> {
    let mut out = Vec::new();
    for (name, t, what) in [
        ("ratchet-engaged.png", t_engaged, "ENGAGED"),
        ("ratchet-free.png", t_free, "free"),
    ] {
        let overlay = Overlay {
            engagement: true,
            hud: true,
            caption: Some(format!("ratchet {what} (cf. Fig. 4)")),
            timeline: timeline(t),
            marks: Overlay::marks_at(trace, t - MARK_MS, t),
            ..Overlay::default()
        };
        out.push((name.into(), still(CameraPreset::Ratchet, t, overlay)));
    }
    let spring = Overlay {
        engagement: true,
        spring: true,
        hud: true,
        timeline: timeline(t_engaged),
        caption: Some("steel spring, colour = θ_con".into()),
        marks: Overlay::marks_at(trace, t_engaged - MARK_MS, t_engaged),
    };
    out.push((
        "steel-spring.png".into(),
        still(CameraPreset::SteelSpring, t_engaged, spring),
    ));
    out
}

/// The labels of the coil-cycle strip's `n` frames from `t0` over one period `p`: letter,
/// time after `t0`, the ratchet's state and θ_con.
fn strip_labels(trace: &Trace, t0: f64, p: f64, n: usize) -> Vec<String> {
    let letters = "abcdefghijklmnopqrstuvwx";
    (0..n)
        .map(|i| {
            let t = t0 + p * i as f64 / n as f64;
            let s = trace.at(t);
            format!(
                "({}) t0+{:.2} ms {} θ_con {:.0}°",
                &letters[i..=i],
                t - t0,
                if s.engaged > 0.5 { "ENGAGED" } else { "free" },
                s.theta_con.to_degrees()
            )
        })
        .collect()
}

/// Lays frames out in a grid of `columns` at half size, each under its label.
#[must_use]
pub fn contact_sheet(frames: &[RgbaImage], labels: &[String], columns: usize) -> RgbaImage {
    let Some(first) = frames.first() else {
        return RgbaImage::new(1, 1);
    };
    let (tw, th) = ((first.width() / 2).max(1), (first.height() / 2).max(1));
    let px = (th as f32 / 12.0).clamp(10.0, 20.0);
    let band = (px * 1.6) as u32;
    let cols = columns.clamp(1, frames.len()) as u32;
    let rows = (frames.len() as u32).div_ceil(cols);
    let mut sheet = RgbaImage::from_pixel(
        cols * tw,
        rows * (th + band),
        image::Rgba([20, 22, 26, 255]),
    );
    for (i, f) in frames.iter().enumerate() {
        let (c, r) = (i as u32 % cols, i as u32 / cols);
        let small = image::imageops::resize(f, tw, th, image::imageops::FilterType::Triangle);
        image::imageops::overlay(
            &mut sheet,
            &small,
            i64::from(c * tw),
            i64::from(r * (th + band) + band),
        );
        if let Some(l) = labels.get(i) {
            super::canvas::draw_text(
                &mut sheet,
                (c * tw) as f32 + px * 0.4,
                (r * (th + band)) as f32 + px * 0.25,
                px,
                [255, 255, 255, 255],
                l,
            );
        }
    }
    sheet
}
