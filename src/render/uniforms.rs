//! The scene's uniform block (`Globals` in `shaders/scene.wgsl`): the camera, the bodies' angles,
//! the ratchet's profile, lights, materials and the per-part tints and visibility of one frame.

use glam::{Mat4, Vec3, Vec4};

use super::background::Background;
use super::camera::explode_offset;
use super::canvas;
use super::device::SHADOW_MAP_SIZE;
use super::frame::{Frame, ENGAGED_TINT, FREE_TINT, STOP_TINT};
use super::stage;
use crate::geometry::{Body, Material, Part};
use crate::trace::Sample;

/// The scene uniform block; layout matches `Globals` in `shaders/scene.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(super) struct Globals {
    clip_from_world: [[f32; 4]; 4],
    eye: [f32; 4],
    angles: [f32; 4],
    ratchet: [f32; 4],
    beam: [f32; 4],
    key_light: [f32; 4],
    fill_light: [f32; 4],
    rim_light: [f32; 4],
    sky: [f32; 4],
    ground: [f32; 4],
    light_from_world: [[f32; 4]; 4],
    shadow: [f32; 4],
    backdrop_top: [f32; 4],
    backdrop_bottom: [f32; 4],
    world_from_clip: [[f32; 4]; 4],
    table: [f32; 4],
    beam_pose: [f32; 4],
    beam_deflection: [[f32; 4]; MAX_BEAMS / 4],
    materials: [[f32; 4]; 2 * MAX_MATERIALS],
    parts: [[f32; 4]; 2 * MAX_PARTS],
}

/// Size of the shader's part table (≥ [`Part::COUNT`]).
pub(super) const MAX_PARTS: usize = 24;
const _: () = assert!(Part::COUNT <= stage::RING_MARK_PART as usize);
/// The most ratchet beams the shader poses (the robot file allows up to 100).
pub(super) const MAX_BEAMS: usize = 100;

/// Size of the shader's material table: the robot's and the stage's.
pub(super) const MAX_MATERIALS: usize = Material::COUNT + 2;

/// Radii (mm from the spin axis) over which the table fades into the background.
pub(super) const TABLE_FADE_MM: (f32, f32) = (28.0, 80.0);

/// A robot material's look: linear base colour, metallic and roughness (the renderer's and the
/// glTF export's).
#[must_use]
pub fn material_pbr(m: Material) -> ([f32; 3], f32, f32) {
    match m {
        Material::Aluminium => ([0.74, 0.75, 0.77], 1.0, 0.5),
        Material::Copper => ([0.93, 0.50, 0.28], 1.0, 0.35),
        Material::Titanium => ([0.50, 0.47, 0.43], 1.0, 0.45),
        Material::Steel => ([0.62, 0.64, 0.67], 1.0, 0.28),
        Material::Kapton => ([0.80, 0.38, 0.03], 0.0, 0.30),
        Material::NickelNdFeB => ([0.72, 0.72, 0.70], 1.0, 0.22),
        Material::CarbonFibre => ([0.035, 0.035, 0.04], 0.0, 0.35),
        Material::Glue => ([0.95, 0.92, 0.70], 0.0, 0.55),
    }
}

/// The linear base colour, metallic and roughness of each material.
fn material_table() -> [[f32; 4]; 2 * MAX_MATERIALS] {
    let mut t = [[0.0; 4]; 2 * MAX_MATERIALS];
    let mut slot = |i: usize, color: [f32; 3], metallic: f32, roughness: f32| {
        t[2 * i] = [color[0], color[1], color[2], 1.0];
        t[2 * i + 1] = [metallic, roughness, 0.0, 0.0];
    };
    // The stage: a matte warm-brown table top and the quarter's cupronickel cladding.
    slot(
        stage::TABLE_MATERIAL as usize,
        [0.15, 0.115, 0.085],
        0.0,
        0.8,
    );
    slot(stage::COIN_MATERIAL as usize, [0.88, 0.86, 0.83], 1.0, 0.3);
    for m in Material::ALL {
        let (color, metallic, roughness) = material_pbr(m);
        slot(m as usize, color, metallic, roughness);
    }
    t
}

/// Angles of the four bodies for a sample: base, coil rotor, shaft, wings.
///
/// The wings' unwrapped angle grows by ~300 rad/s (1.8e5 rad after a 600 s run, where an f32
/// holds only 0.016 rad), so it is reduced modulo 2π in f64 before the cast, and the shaft keeps
/// its offset θ_con from the wings (reducing both separately could put a whole turn into the
/// steel spring's twist).
pub(super) fn body_angles(s: &Sample) -> [f32; 4] {
    use std::f64::consts::{PI, TAU};
    let wings = s.theta_wing.rem_euclid(TAU);
    let shaft = wings + (s.theta_shaft - s.theta_wing);
    let coil = s.theta_coil.rem_euclid(TAU);
    let coil = if coil > PI { coil - TAU } else { coil };
    [0.0, coil as f32, shaft as f32, wings as f32]
}

/// What a frame's uniforms are computed from: the renderer's fixed state.
pub(super) struct Scene<'a> {
    /// The parts' geometry (cameras, beams, the ring's profile).
    pub(super) geometry: &'a crate::geometry::PartGeometry,
    /// Image width, pixels.
    pub(super) width: u32,
    /// Image height, pixels.
    pub(super) height: u32,
    /// The steel spring's largest twist the colour scale spans, degrees.
    pub(super) max_steel_deg: f32,
    /// Every part's rest extent, by part index.
    pub(super) part_bounds: &'a [PartBounds],
}

impl Scene<'_> {
    /// The uniforms of `frame`.
    pub(super) fn globals_for(&self, frame: &Frame) -> Globals {
        let cam = &frame.camera();
        let aspect = self.width as f32 / self.height as f32;
        let (right, up, back) = cam.basis();
        let light = |d: Vec3, w: f32| d.normalize().extend(w).to_array();
        let p = &self.geometry.ring.profile;
        let k = &self.geometry.beams;
        let mut parts = [[0.0; 4]; 2 * MAX_PARTS];
        let s = &frame.sample;
        let engaged = s.engaged > 0.5;
        // The free body raises every robot part off the table (up is −z).
        let lift = frame.body.map_or(0.0, |b| -b.height_mm as f32);
        for part in Part::ALL {
            let (b0, b1) = part.bodies();
            let mut tint = [0.0; 4];
            let o = &frame.overlay;
            if o.engagement && matches!(part, Part::Ring | Part::KaptonBeams) {
                let c = if engaged { ENGAGED_TINT } else { FREE_TINT };
                // The beams keep some amber so they stand out against the ring.
                let a = if part == Part::Ring { 0.85 } else { 0.45 };
                tint = [c[0], c[1], c[2], a];
            }
            if o.engagement
                && matches!(part, Part::SupportBase | Part::StopPosts)
                && s.stop_torque != 0.0
            {
                // The arm on its stop (§II-F): the base it knocks lights up.
                tint = [STOP_TINT[0], STOP_TINT[1], STOP_TINT[2], 0.9];
            }
            if o.spring && part == Part::SteelSpring {
                let share = (s.theta_con.to_degrees() as f32 / self.max_steel_deg.max(1e-3)).abs();
                let c = canvas::deflection_color(share);
                tint = [c[0], c[1], c[2], 0.9];
            }
            let offset = lift
                + if frame.view.explode {
                    -explode_offset(part)
                } else {
                    0.0
                };
            let visible = if frame.view.hidden.contains(&part) {
                0.0
            } else {
                1.0
            };
            parts[2 * part as usize] = tint;
            parts[2 * part as usize + 1] = [body_index(b0), body_index(b1), offset, visible];
        }
        let view = &frame.view;
        // The coin and the height scale stay on the table: they ride on the world.
        parts[2 * stage::COIN_PART as usize + 1] =
            [WORLD_BODY, WORLD_BODY, 0.0, f32::from(u8::from(view.coin))];
        parts[2 * stage::SCALE_PART as usize + 1] = [
            WORLD_BODY,
            WORLD_BODY,
            0.0,
            f32::from(u8::from(view.height_scale)),
        ];
        // The index marks go where (and when) the part they mark goes.
        for (slot, marked) in [
            (stage::RING_MARK_PART, Part::Ring),
            (stage::SHAFT_MARK_PART, Part::Shaft),
        ] {
            parts[2 * slot as usize + 1] = parts[2 * marked as usize + 1];
        }
        let key = (-0.55 * right + 0.75 * up + 0.6 * back).normalize();
        let clip_from_world = cam.clip_from_world(aspect);
        let (light_from_world, texel) = self.light_from_world(view, key, lift);
        Globals {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            eye: cam.eye.extend(1.0).to_array(),
            angles: world_angles(s, frame.body.map_or(0.0, |b| b.yaw)),
            ratchet: [
                p.r_hill as f32,
                p.r_valley as f32,
                p.teeth as f32,
                p.steep as f32,
            ],
            beam: [
                k.root_radius as f32,
                k.length as f32,
                k.lean as f32,
                k.clearance as f32,
            ],
            key_light: light(key, 2.2),
            fill_light: light(0.85 * right + 0.05 * up + 0.5 * back, 0.9),
            rim_light: light(0.2 * right + 0.6 * up - 0.9 * back, 1.6),
            sky: Vec4::new(0.55, 0.60, 0.70, 1.0).to_array(),
            ground: Vec4::new(0.22, 0.21, 0.20, 1.0).to_array(),
            light_from_world: light_from_world.to_cols_array_2d(),
            shadow: [texel, 1.0, TABLE_FADE_MM.0, TABLE_FADE_MM.1],
            backdrop_top: Background::TOP_LINEAR.extend(self.height as f32).to_array(),
            backdrop_bottom: Background::BOTTOM_LINEAR
                .extend(self.width as f32)
                .to_array(),
            world_from_clip: clip_from_world.inverse().to_cols_array_2d(),
            table: [stage::TABLE_Z_MM, stage::TABLE_MATERIAL as f32, 0.0, 0.0],
            beam_pose: [(1.0 - k.prbm_gamma) as f32, k.count as f32, 0.0, 0.0],
            beam_deflection: self.beam_deflections(frame),
            materials: material_table(),
            parts,
        }
    }

    /// Each Kapton beam's deflection about its pivot (rad), four to a row: the frame's own (a
    /// contact-ratchet trace's simulated poses) or, without them, the smallest bend that keeps
    /// its tip clear of the ring's teeth at the sample's ring–shaft angle
    /// ([`crate::geometry::PartGeometry::clear_deflection`]), so no beam is drawn through a tooth.
    fn beam_deflections(&self, frame: &Frame) -> [[f32; 4]; MAX_BEAMS / 4] {
        let mut out = [[0.0; 4]; MAX_BEAMS / 4];
        let s = &frame.sample;
        let ring_minus_shaft = s.theta_coil - s.theta_shaft;
        let n = (self.geometry.beams.count as usize).min(MAX_BEAMS);
        for i in 0..n {
            let d = match frame.beams.as_ref().and_then(|b| b.get(i)) {
                Some(b) => b.deflection,
                None => self
                    .geometry
                    .clear_deflection(i as u32, ring_minus_shaft)
                    .unwrap_or(0.0) as f32,
            };
            out[i / 4][i % 4] = d;
        }
        out
    }

    /// The key light's clip-from-world: an orthographic box along the light that holds every
    /// shadow caster of `view` (its bounding sphere), and the size of one shadow-map texel, mm.
    fn light_from_world(&self, view: &super::camera::View, key: Vec3, lift: f32) -> (Mat4, f32) {
        let (center, radius) = self.caster_sphere(view, lift);
        let up = if key.cross(Vec3::Z).length() < 1e-3 {
            Vec3::X
        } else {
            Vec3::Z
        };
        let eye = center + key * (2.0 * radius);
        let light_from_view = glam::camera::rh::view::look_at_mat4(eye, center, up);
        let clip = glam::camera::rh::proj::directx::orthographic(
            -radius,
            radius,
            -radius,
            radius,
            0.5 * radius,
            3.5 * radius,
        );
        (
            clip * light_from_view,
            2.0 * radius / SHADOW_MAP_SIZE as f32,
        )
    }

    /// The sphere (centre, radius, mm) around every visible part that casts a shadow in `view`:
    /// the robot's parts (each spans every angle about the axis, so their rest extent holds at any
    /// pose), lifted as the exploded view lifts them and by `lift` (the free body's height, as a
    /// z offset), and the coin. The height scale is left out (a metre tall, it would spread the
    /// shadow map's texels over it; outside the map everything is lit).
    fn caster_sphere(&self, view: &super::camera::View, lift: f32) -> (Vec3, f32) {
        let mut z = (f32::INFINITY, f32::NEG_INFINITY);
        let mut r_max = 0f32;
        for part in Part::ALL {
            if view.hidden.contains(&part) {
                continue;
            }
            let b = self.part_bounds[part as usize];
            let lift = lift
                + if view.explode {
                    -explode_offset(part)
                } else {
                    0.0
                };
            z = (z.0.min(b.z.0 + lift), z.1.max(b.z.1 + lift));
            r_max = r_max.max(b.radius);
        }
        if !z.0.is_finite() {
            return (Vec3::ZERO, 1.0);
        }
        let center = Vec3::new(0.0, 0.0, 0.5 * (z.0 + z.1));
        let mut radius = (r_max * r_max + 0.25 * (z.1 - z.0).powi(2)).sqrt();
        if view.coin {
            // The coin lies on the table, below a raised robot: the sphere reaches down to it.
            z = (z.0, z.1.max(stage::TABLE_Z_MM));
            let c = stage::coin_center(self.geometry);
            let reach = Vec3::new(c.x, c.y, 0.0).length() + 0.5 * stage::QUARTER_DIAMETER_MM;
            radius = radius.max((reach * reach + 0.25 * (z.1 - z.0).powi(2)).sqrt());
        }
        (center, radius.max(1.0))
    }
}

/// A part's extent in its rest pose: z range and largest distance from the spin axis, mm.
#[derive(Debug, Clone, Copy)]
pub(super) struct PartBounds {
    pub(super) z: (f32, f32),
    pub(super) radius: f32,
}

impl PartBounds {
    /// The bounds of every robot part of `mesh`, by part index.
    pub(super) fn of(mesh: &crate::geometry::RobotMesh) -> Vec<PartBounds> {
        Part::ALL
            .iter()
            .map(|&p| {
                let mut b = PartBounds {
                    z: (f32::INFINITY, f32::NEG_INFINITY),
                    radius: 0.0,
                };
                for v in mesh.part_vertices(p) {
                    let [x, y, z] = v.position;
                    b.z = (b.z.0.min(z), b.z.1.max(z));
                    b.radius = b.radius.max(x.hypot(y));
                }
                b
            })
            .collect()
    }
}

fn body_index(b: Body) -> f32 {
    b as u32 as f32
}

/// The body index of the world (the shader's `body_angle` gives it no turn): what stays on the
/// table when the free body rises and yaws.
const WORLD_BODY: f32 = 4.0;

/// The four bodies' angles in the world for the shader: [`body_angles`] (relative to the base)
/// turned by the free body's `yaw` (rad; 0 for the clamped robot, which leaves them unchanged).
fn world_angles(s: &Sample, yaw: f64) -> [f32; 4] {
    let a = body_angles(s);
    if yaw == 0.0 {
        return a;
    }
    let base = yaw.rem_euclid(std::f64::consts::TAU) as f32;
    [base, base + a[1], base + a[2], base + a[3]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    /// The WGSL `Globals` struct as naga lays it out: (member name, offset, array length if an
    /// array), and its size.
    fn wgsl_globals() -> (Vec<(String, u32, Option<u32>)>, u32) {
        let module =
            naga::front::wgsl::parse_str(super::super::shaders::SCENE).expect("scene.wgsl parses");
        let (_, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some("Globals"))
            .expect("scene.wgsl declares Globals");
        let naga::TypeInner::Struct { members, span } = &ty.inner else {
            panic!("Globals is not a struct");
        };
        let fields = members
            .iter()
            .map(|m| {
                let len = match module.types[m.ty].inner {
                    naga::TypeInner::Array {
                        size: naga::ArraySize::Constant(n),
                        ..
                    } => Some(n.get()),
                    _ => None,
                };
                (m.name.clone().unwrap_or_default(), m.offset, len)
            })
            .collect();
        (fields, *span)
    }

    #[test]
    fn globals_layout_matches_the_shader() {
        //! The uniform block is copied byte for byte into the shader's `Globals`: every member's
        //! offset, every array's length and the total size must agree, as naga lays the WGSL out.
        let (fields, span) = wgsl_globals();
        let rust: [(&str, usize, Option<usize>); 20] = [
            (
                "clip_from_world",
                offset_of!(Globals, clip_from_world),
                None,
            ),
            ("eye", offset_of!(Globals, eye), None),
            ("angles", offset_of!(Globals, angles), None),
            ("ratchet", offset_of!(Globals, ratchet), None),
            ("beam", offset_of!(Globals, beam), None),
            ("key_light", offset_of!(Globals, key_light), None),
            ("fill_light", offset_of!(Globals, fill_light), None),
            ("rim_light", offset_of!(Globals, rim_light), None),
            ("sky", offset_of!(Globals, sky), None),
            ("ground", offset_of!(Globals, ground), None),
            (
                "light_from_world",
                offset_of!(Globals, light_from_world),
                None,
            ),
            ("shadow", offset_of!(Globals, shadow), None),
            ("backdrop_top", offset_of!(Globals, backdrop_top), None),
            (
                "backdrop_bottom",
                offset_of!(Globals, backdrop_bottom),
                None,
            ),
            (
                "world_from_clip",
                offset_of!(Globals, world_from_clip),
                None,
            ),
            ("table", offset_of!(Globals, table), None),
            ("beam_pose", offset_of!(Globals, beam_pose), None),
            (
                "beam_deflection",
                offset_of!(Globals, beam_deflection),
                Some(MAX_BEAMS / 4),
            ),
            // Each WGSL Material / Part is two vec4s: the Rust side stores them as pairs.
            (
                "materials",
                offset_of!(Globals, materials),
                Some(MAX_MATERIALS),
            ),
            ("parts", offset_of!(Globals, parts), Some(MAX_PARTS)),
        ];
        assert_eq!(fields.len(), rust.len(), "members: {fields:?}");
        for ((name, offset, len), (r_name, r_offset, r_len)) in fields.iter().zip(rust) {
            assert_eq!(name, r_name);
            assert_eq!(*offset as usize, r_offset, "offset of {name}");
            assert_eq!(len.map(|n| n as usize), r_len, "length of {name}");
        }
        assert_eq!(span as usize, size_of::<Globals>(), "size of Globals");
    }

    #[test]
    fn a_free_body_yaw_turns_every_body_and_keeps_their_offsets() {
        // The base turns by the yaw, every other body by the yaw on top of its angle relative to
        // the base (the titanium spring blends base and coil: both must move together, with no
        // wrap between them); yaw 0 is the clamped robot's angles exactly.
        let s = Sample {
            theta_coil: -0.4,
            theta_shaft: 7.0,
            theta_wing: 6.5,
            ..Sample::default()
        };
        assert_eq!(world_angles(&s, 0.0), body_angles(&s));
        let yaw = 2.0 * std::f64::consts::TAU + 6.2;
        let a = world_angles(&s, yaw);
        let rel = body_angles(&s);
        assert!((f64::from(a[0]) - 6.2).abs() < 1e-5);
        for k in 1..4 {
            assert!(
                (a[k] - a[0] - rel[k]).abs() < 1e-5,
                "body {k}: {a:?} {rel:?}"
            );
        }
    }
}
