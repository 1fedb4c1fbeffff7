//! The 2-D annotations drawn into a frame after readback: background, part labels, the spin-sense
//! arrow, the height scale's labels and the wake's arrow, HUD, caption and timeline (CPU only, on
//! the post-processing thread).

use glam::Vec3;
use image::RgbaImage;

use super::camera::{explode_offset, project_to_pixel};
use super::canvas;
use super::error::RenderError;
use super::frame::Frame;
use super::readback::Readback;
use super::renderer::Renderer;
use crate::geometry::Part;

/// The tip force drawn at full length and in full red, mN (drawing scale, chosen: the paper's
/// design carries ≈ 5 mN a tip on average, peaks reach ≈ 20–40 mN).
pub const TIP_FORCE_FULL_SCALE_MN: f32 = 20.0;
/// Tip forces below this are not drawn, mN (chosen: a resting contact's noise).
const TIP_FORCE_MIN_MN: f32 = 0.05;

/// The plane of the Kapton beams' tips as a frame shows it: the camera's projection and the
/// shaft's turn, for what the overlays draw at the tips.
struct BeamPlane {
    clip_from_world: glam::Mat4,
    w: f32,
    h: f32,
    /// The tips' height on the spin axis (robot frame), mm.
    z: f32,
    turn: glam::Vec2,
}

impl BeamPlane {
    /// Where beam `i`'s tip centre lies with its link turned `deflection`, in the robot frame's
    /// x–y, mm.
    fn tip(
        &self,
        k: &crate::geometry::part_geometry::BeamGeometry,
        i: u32,
        deflection: f64,
    ) -> glam::Vec2 {
        self.turn.rotate(k.tip(i, deflection).as_vec2())
    }

    /// The pixel of a point `p` (x–y, mm) in the tips' plane, if it is in front of the camera.
    fn pixel(&self, p: glam::Vec2) -> Option<(f32, f32)> {
        project_to_pixel(&self.clip_from_world, p.extend(self.z), self.w, self.h)
    }
}

impl Renderer {
    /// The camera's projection of points given in the robot's frame (the free body's pose, then
    /// the frame's camera): what every overlay on a part projects through.
    fn clip_from_robot(&self, frame: &Frame) -> glam::Mat4 {
        let t = &self.targets;
        let aspect = t.width as f32 / t.height as f32;
        frame.camera().clip_from_world(aspect) * frame.world_from_robot()
    }

    /// The beams' tip plane in `frame`.
    fn beam_plane(&self, frame: &Frame) -> BeamPlane {
        let t = &self.targets;
        let (w, h) = (t.width as f32, t.height as f32);
        BeamPlane {
            clip_from_world: self.clip_from_robot(frame),
            w,
            h,
            z: -(self.geometry.beams.center as f32),
            turn: glam::Vec2::from_angle(super::uniforms::body_angles(&frame.sample)[2]),
        }
    }

    /// Puts the background under the robot and draws the 2-D overlays (CPU only).
    pub(super) fn post_process(&self, r: Readback) -> Result<RgbaImage, RenderError> {
        let t = &self.targets;
        let mut pixels = r.pixels;
        self.background.composite(&mut pixels, t.width as usize);
        let mut img = RgbaImage::from_raw(t.width, t.height, pixels)
            .ok_or_else(|| RenderError::Readback("image buffer size mismatch".into()))?;
        self.draw_2d(&mut img, &r.frame);
        Ok(img)
    }

    /// Draws labels, HUD, caption and timeline.
    fn draw_2d(&self, img: &mut RgbaImage, frame: &Frame) {
        let (w, h) = (img.width() as f32, img.height() as f32);
        let px = (h / 36.0).clamp(9.0, 22.0);
        if frame.view.labels {
            let items = self.label_anchors(frame);
            canvas::draw_labels(img, &items, px * 0.9);
        }
        if frame.view.spin_arrow {
            self.draw_spin_arrow(img, frame, px);
        }
        if frame.overlay.engagement {
            self.draw_tip_forces(img, frame, px);
            self.draw_event_marks(img, frame, px);
        }
        if frame.view.height_scale {
            self.draw_scale_labels(img, frame, px);
        }
        if frame.view.wake {
            self.draw_wake(img, frame, px);
        }
        // The HUD: the overlay's, with the free body's lines under it; a view that follows the
        // body shows those (and the time) without the overlay.
        let flight = frame.body.map(|b| canvas::flight_hud_lines(&b.flight));
        let lines = match (frame.overlay.hud, flight) {
            (true, f) => Some([canvas::hud_lines(&frame.sample), f.unwrap_or_default()].concat()),
            (false, Some(f)) if frame.view.follow => {
                Some([vec![format!("t = {:.1} ms", frame.sample.t)], f].concat())
            }
            _ => None,
        };
        if let Some(lines) = lines {
            canvas::text_panel(img, px * 0.5, px * 0.5, px, &lines);
        }
        if let Some(c) = &frame.overlay.caption {
            let cw = canvas::text_width(c, px) + px;
            canvas::text_panel(
                img,
                w - cw - px * 0.5,
                px * 0.5,
                px,
                std::slice::from_ref(c),
            );
        }
        let strip = (h * 0.12).clamp(24.0, 90.0);
        if frame.overlay.spring {
            let above = if frame.overlay.timeline.is_some() {
                strip
            } else {
                0.0
            };
            self.draw_spring_legend(img, px, h - above);
        }
        if let Some(tl) = &frame.overlay.timeline {
            tl.draw(img, strip as u32);
        }
    }

    /// The key to the steel spring's colouring: a bar from relaxed to its rotation limit, at the
    /// bottom right above `bottom` (pixels).
    fn draw_spring_legend(&self, img: &mut RgbaImage, px: f32, bottom: f32) {
        let w = img.width() as f32;
        let title = "steel spring colour: θ_con";
        // At least as wide as its title, so the key is never cut at a narrow view's edge (the
        // debug video's half-width view cut it to "θ_c").
        let title_w = canvas::text_width(title, px * 0.8);
        let bar_w = (w * 0.22).clamp(120.0, 320.0).max(title_w);
        let bar_h = px * 0.7;
        let x0 = (w - bar_w - px).max(px * 0.5);
        let y0 = bottom - px * 3.2;
        canvas::fill_rect(
            img,
            (x0 - px * 0.5) as i32,
            (y0 - px * 1.6) as i32,
            (bar_w + px) as i32,
            (px * 3.3) as i32,
            [0, 0, 0, 150],
        );
        canvas::draw_text(
            img,
            x0,
            y0 - px * 1.4,
            px * 0.8,
            [255, 255, 255, 255],
            title,
        );
        let n = bar_w as i32;
        for i in 0..n {
            let c = canvas::deflection_color(i as f32 / (n - 1).max(1) as f32);
            let srgb = c.map(|v| (v.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0) as u8);
            canvas::fill_rect(
                img,
                x0 as i32 + i,
                y0 as i32,
                1,
                bar_h as i32,
                [srgb[0], srgb[1], srgb[2], 255],
            );
        }
        let small = px * 0.7;
        canvas::draw_text(img, x0, y0 + bar_h + 2.0, small, [255, 255, 255, 255], "0°");
        let limit = format!("{:.0}° (limit)", self.max_steel_deg);
        let lw = canvas::text_width(&limit, small);
        canvas::draw_text(
            img,
            x0 + bar_w - lw,
            y0 + bar_h + 2.0,
            small,
            [255, 255, 255, 255],
            &limit,
        );
    }

    /// The frame's ratchet events ([`super::Overlay::marks`]): a ring round the tip of each
    /// beam that slipped, tunnelled or sank past the guard, labelled with the event; a
    /// backswing's label at the shaft.
    fn draw_event_marks(&self, img: &mut RgbaImage, frame: &Frame, px: f32) {
        if frame.overlay.marks.is_empty() {
            return;
        }
        let plane = self.beam_plane(frame);
        let k = &self.geometry.beams;
        let mut labelled = std::collections::BTreeSet::new();
        for e in &frame.overlay.marks {
            let color = canvas::event_color(e.kind);
            let (at, text) = match e.beam {
                Some(i) if i < k.count => {
                    let deflection = frame
                        .beams
                        .as_ref()
                        .and_then(|b| b.get(i as usize))
                        .map_or(0.0, |b| f64::from(b.deflection));
                    (
                        plane.tip(k, i, deflection),
                        format!("{} (beam {i})", e.kind.name().to_uppercase()),
                    )
                }
                Some(_) => continue,
                None => (glam::Vec2::ZERO, format!("BACKSWING {:.1}°", e.back_deg)),
            };
            let Some(p) = plane.pixel(at) else {
                continue;
            };
            if e.beam.is_some() {
                canvas::draw_circle(img, p, px * 0.9, 3.0, color);
            }
            if labelled.insert((e.beam, e.kind)) {
                canvas::text_panel_colored(img, p.0 + px, p.1 - px * 1.6, px * 0.8, color, &text);
            }
        }
    }

    /// With the contact ratchet's beams: a dot at each tip in contact and an arrow along the
    /// contact force on it, its length and colour by magnitude (blue → red at
    /// [`TIP_FORCE_FULL_SCALE_MN`]), with a key at the bottom left.
    fn draw_tip_forces(&self, img: &mut RgbaImage, frame: &Frame, px: f32) {
        let Some(beams) = &frame.beams else {
            return;
        };
        let plane = self.beam_plane(frame);
        let k = &self.geometry.beams;
        let mut shown = 0;
        for (i, b) in beams.iter().enumerate().take(k.count as usize) {
            let f = b.force_mn() as f32;
            if b.contact < 0.5 || f < TIP_FORCE_MIN_MN {
                continue;
            }
            let tip = plane.tip(k, i as u32, f64::from(b.deflection));
            let Some(a) = plane.pixel(tip) else {
                continue;
            };
            // The arrow's direction on screen: project a point a little along the force.
            let dir = glam::Vec2::new(b.force[0], b.force[1]) / f;
            let Some(b2) = plane.pixel(tip + 0.05 * dir) else {
                continue;
            };
            let d = glam::Vec2::new(b2.0 - a.0, b2.1 - a.1).normalize_or_zero();
            let share = (f / TIP_FORCE_FULL_SCALE_MN).min(1.0);
            let c = canvas::deflection_color(share);
            let srgb = c.map(|v| (v.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0) as u8);
            let color = [srgb[0], srgb[1], srgb[2], 255];
            let len = px * (0.8 + 3.2 * share);
            let end = (a.0 + d.x * len, a.1 + d.y * len);
            for o in [-1.0, 0.0, 1.0] {
                let n = (-d.y * o * 0.5, d.x * o * 0.5);
                canvas::draw_line(
                    img,
                    (a.0 + n.0, a.1 + n.1),
                    (end.0 + n.0, end.1 + n.1),
                    color,
                );
            }
            let head = px * 0.45;
            for s in [-1.0_f32, 1.0] {
                let (c, sn) = (0.5_f32.cos(), 0.5_f32.sin() * s);
                let back = (-(d.x * c - d.y * sn), -(d.x * sn + d.y * c));
                canvas::draw_line(
                    img,
                    end,
                    (end.0 + back.0 * head, end.1 + back.1 * head),
                    color,
                );
            }
            let dot = (px * 0.25).max(2.0) as i32;
            canvas::fill_rect(
                img,
                a.0 as i32 - dot / 2,
                a.1 as i32 - dot / 2,
                dot,
                dot,
                [255, 255, 255, 255],
            );
            shown += 1;
        }
        if shown > 0 {
            let text = format!(
                "tip forces: {shown} in contact, arrow blue 0 → red ≥ {TIP_FORCE_FULL_SCALE_MN} mN"
            );
            let small = px * 0.75;
            // Above the timeline strip where there is one (the spring key's rule).
            let above = if frame.overlay.timeline.is_some() {
                (plane.h * 0.12).clamp(24.0, 90.0)
            } else {
                0.0
            };
            canvas::text_panel(img, px * 0.5, plane.h - above - small * 2.6, small, &[text]);
        }
    }

    /// Draws an arc with an arrowhead at 0.6 R, from just ahead of the first wing
    /// towards +θ: on screen it turns the way the wings do.
    fn draw_spin_arrow(&self, img: &mut RgbaImage, frame: &Frame, px: f32) {
        let t = &self.targets;
        let (w, h) = (t.width as f32, t.height as f32);
        let clip_from_world = self.clip_from_robot(frame);
        let wing_center = self.geometry.wings.center as f32;
        let r = self.geometry.wings.tip_radius as f32 * 0.6;
        let a0 = super::uniforms::body_angles(&frame.sample)[3] + 0.35;
        let project = |a: f32| {
            let p = Vec3::new(r * a.cos(), r * a.sin(), -wing_center);
            project_to_pixel(&clip_from_world, p, w, h)
        };
        let color = [255, 214, 60, 255];
        let n = 48;
        let Some(pts) = (0..=n)
            .map(|i| project(a0 + 1.6 * i as f32 / n as f32))
            .collect::<Option<Vec<(f32, f32)>>>()
        else {
            // Part of the arc is behind the camera: no arrow.
            return;
        };
        for pair in pts.windows(2) {
            for d in [-1.0, 0.0, 1.0] {
                canvas::draw_line(
                    img,
                    (pair[0].0 + d, pair[0].1),
                    (pair[1].0 + d, pair[1].1),
                    color,
                );
                canvas::draw_line(
                    img,
                    (pair[0].0, pair[0].1 + d),
                    (pair[1].0, pair[1].1 + d),
                    color,
                );
            }
        }
        // Arrowhead: two strokes back from the tip, either side of the path.
        let (tip, back) = (pts[n], pts[n - 4]);
        let (dx, dy) = (tip.0 - back.0, tip.1 - back.1);
        let len = (dx * dx + dy * dy).sqrt().max(1e-3);
        let (ux, uy) = (dx / len, dy / len);
        let s = px * 1.2;
        for side in [-1.0f32, 1.0] {
            let end = (
                tip.0 - s * ux + side * 0.6 * s * uy,
                tip.1 - s * uy - side * 0.6 * s * ux,
            );
            for d in [-1.0, 0.0, 1.0] {
                canvas::draw_line(img, (tip.0 + d, tip.1), (end.0 + d, end.1), color);
            }
        }
        let mid = pts[n / 2];
        // Beside the middle of the arc, on its outer side (away from the hub).
        let Some(hub) = project_to_pixel(&clip_from_world, Vec3::new(0.0, 0.0, -wing_center), w, h)
        else {
            return;
        };
        let (ox, oy) = (mid.0 - hub.0, mid.1 - hub.1);
        let on = (ox * ox + oy * oy).sqrt().max(1e-3);
        let (lx, ly) = (mid.0 + ox / on * px * 1.2, mid.1 + oy / on * px * 1.2);
        canvas::draw_text(img, lx - px, ly - px * 0.5, px, color, "ω_wing");
    }

    /// The height scale's labels: each labelled tick in frame gets its height above the table,
    /// beside it.
    fn draw_scale_labels(&self, img: &mut RgbaImage, frame: &Frame, px: f32) {
        use super::stage::{scale_label_anchor, SCALE_HEIGHT_MM, SCALE_LABEL_EVERY, SCALE_TICK_MM};
        let t = &self.targets;
        let (w, h) = (t.width as f32, t.height as f32);
        let clip_from_world = frame.camera().clip_from_world(w / h);
        let step = SCALE_TICK_MM * SCALE_LABEL_EVERY as f32;
        let size = px * 0.75;
        let color = [235, 235, 235, 255];
        let n = (SCALE_HEIGHT_MM / step).round() as u32;
        for k in 0..=n {
            let height = k as f32 * step;
            let p = scale_label_anchor(&self.geometry, height);
            let Some((x, y)) = project_to_pixel(&clip_from_world, p, w, h) else {
                continue;
            };
            if x < 0.0 || x >= w - size || y < size || y >= h {
                continue;
            }
            canvas::draw_text(
                img,
                x,
                y - 0.5 * size,
                size,
                color,
                &format!("{height:.0} mm"),
            );
        }
    }

    /// An arrow along the wake: from the wings' disc down (away from the lift), a wing's length,
    /// beside the hub so the robot does not hide it; labelled "wake".
    fn draw_wake(&self, img: &mut RgbaImage, frame: &Frame, px: f32) {
        let t = &self.targets;
        let (w, h) = (t.width as f32, t.height as f32);
        let m = self.clip_from_robot(frame);
        let wing_center = self.geometry.wings.center as f32;
        let r = self.geometry.wings.tip_radius as f32;
        // Through the disc, halfway out, on the side away from the height scale; down is +z.
        let start = Vec3::new(-0.55 * r, 0.0, -wing_center);
        let end = start + Vec3::new(0.0, 0.0, 0.9 * r);
        let (Some(a), Some(b)) = (
            project_to_pixel(&m, start, w, h),
            project_to_pixel(&m, end, w, h),
        ) else {
            return;
        };
        let color = [120, 200, 255, 255];
        for d in [-1.0, 0.0, 1.0] {
            canvas::draw_line(img, (a.0 + d, a.1), (b.0 + d, b.1), color);
        }
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = (dx * dx + dy * dy).sqrt().max(1e-3);
        let (ux, uy) = (dx / len, dy / len);
        let s = px * 0.9;
        for side in [-1.0f32, 1.0] {
            let tip = (
                b.0 - s * ux + side * 0.6 * s * uy,
                b.1 - s * uy - side * 0.6 * s * ux,
            );
            for d in [-1.0, 0.0, 1.0] {
                canvas::draw_line(img, (b.0 + d, b.1), (tip.0 + d, tip.1), color);
            }
        }
        canvas::draw_text(img, b.0 - 2.6 * px, b.1 - 0.2 * px, px * 0.8, color, "wake");
    }

    /// For each visible part with a label, the rightmost on-screen point of the part, in pixels.
    fn label_anchors(&self, frame: &Frame) -> Vec<(String, (f32, f32))> {
        let t = &self.targets;
        let (w, h) = (t.width as f32, t.height as f32);
        let clip_from_world = self.clip_from_robot(frame);
        let angles = super::uniforms::body_angles(&frame.sample);
        let mut out = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for part in Part::ALL {
            if frame.view.hidden.contains(&part) {
                continue;
            }
            let label = &self.mesh.labels[part as usize];
            // One label per distinct name unless the parts are apart (e.g. the two Kapton tubes).
            if !seen.insert(label.clone()) && !frame.view.explode {
                continue;
            }
            let (b0, _) = part.bodies();
            let a = angles[b0 as usize];
            let (sa, ca) = a.sin_cos();
            let dz = if frame.view.explode {
                -explode_offset(part)
            } else {
                0.0
            };
            let mut best: Option<(f32, f32)> = None;
            for v in self.mesh.part_vertices(part) {
                let p = v.position;
                let world = Vec3::new(ca * p[0] - sa * p[1], sa * p[0] + ca * p[1], p[2] + dz);
                let Some((x, y)) = project_to_pixel(&clip_from_world, world, w, h) else {
                    continue;
                };
                if x < 0.0 || y < 0.0 || x >= w * 0.66 || y >= h {
                    continue;
                }
                if best.is_none_or(|b| x > b.0) {
                    best = Some((x, y));
                }
            }
            if let Some(b) = best {
                out.push((label.clone(), b));
            }
        }
        out
    }
}
