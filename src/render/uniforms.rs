//! The scene's uniform block (`Globals` in `shaders/scene.wgsl`): the camera, the bodies' angles,
//! the ratchet's profile, lights, materials and the per-part tints and visibility of one frame.

use glam::{Vec3, Vec4};

use super::camera::explode_offset;
use super::canvas;
use super::frame::{Frame, ENGAGED_TINT, FREE_TINT};
use super::renderer::Renderer;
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
    beam_count: [f32; 4],
    beam_deflection: [[f32; 4]; MAX_BEAMS / 4],
    key_light: [f32; 4],
    fill_light: [f32; 4],
    rim_light: [f32; 4],
    sky: [f32; 4],
    ground: [f32; 4],
    materials: [[f32; 4]; 2 * Material::COUNT],
    parts: [[f32; 4]; 2 * MAX_PARTS],
}

/// Size of the shader's beam-deflection table (four to a slot; ≥ the largest `ratchet.beams`
/// the robot file accepts).
pub(super) const MAX_BEAMS: usize = 100;
const _: () = assert!(MAX_BEAMS.is_multiple_of(4));

/// Size of the shader's part table (≥ [`Part::COUNT`]).
pub(super) const MAX_PARTS: usize = 24;
const _: () = assert!(Part::COUNT <= MAX_PARTS);

/// The linear base colour, metallic and roughness of each material.
fn material_table() -> [[f32; 4]; 2 * Material::COUNT] {
    let mut t = [[0.0; 4]; 2 * Material::COUNT];
    let mut set = |m: Material, color: [f32; 3], metallic: f32, roughness: f32| {
        t[2 * m as usize] = [color[0], color[1], color[2], 1.0];
        t[2 * m as usize + 1] = [metallic, roughness, 0.0, 0.0];
    };
    set(Material::Aluminium, [0.74, 0.75, 0.77], 1.0, 0.5);
    set(Material::Copper, [0.93, 0.50, 0.28], 1.0, 0.35);
    set(Material::Titanium, [0.50, 0.47, 0.43], 1.0, 0.45);
    set(Material::Steel, [0.62, 0.64, 0.67], 1.0, 0.28);
    set(Material::Kapton, [0.80, 0.38, 0.03], 0.0, 0.30);
    set(Material::NickelNdFeB, [0.72, 0.72, 0.70], 1.0, 0.22);
    set(Material::CarbonFibre, [0.035, 0.035, 0.04], 0.0, 0.35);
    set(Material::Glue, [0.95, 0.92, 0.70], 0.0, 0.55);
    t
}

impl Renderer {
    /// Angles of the four bodies for a sample: base, coil rotor, shaft, wings.
    ///
    /// The wings' unwrapped angle grows by ~300 rad/s (1.8e5 rad after a 600 s run, where an
    /// f32 holds only 0.016 rad), so it is reduced modulo 2π in f64 before the cast, and the
    /// shaft keeps its offset θ_con from the wings (reducing both separately could put a whole
    /// turn into the steel spring's twist).
    pub(super) fn body_angles(s: &Sample) -> [f32; 4] {
        use std::f64::consts::{PI, TAU};
        let wings = s.theta_wing.rem_euclid(TAU);
        let shaft = wings + (s.theta_shaft - s.theta_wing);
        let coil = s.theta_coil.rem_euclid(TAU);
        let coil = if coil > PI { coil - TAU } else { coil };
        [0.0, coil as f32, shaft as f32, wings as f32]
    }

    pub(super) fn globals_for(&self, frame: &Frame) -> Globals {
        let t = &self.targets;
        let cam = &frame.view.camera;
        let aspect = t.width as f32 / t.height as f32;
        let (right, up, back) = cam.basis();
        let light = |d: Vec3, w: f32| d.normalize().extend(w).to_array();
        let p = &self.geometry.ring.profile;
        let k = &self.geometry.beams;
        let mut parts = [[0.0; 4]; 2 * MAX_PARTS];
        let s = &frame.sample;
        let engaged = s.engaged > 0.5;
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
            if o.spring && part == Part::SteelSpring {
                let share = (s.theta_con.to_degrees() as f32 / self.max_steel_deg.max(1e-3)).abs();
                let c = canvas::deflection_color(share);
                tint = [c[0], c[1], c[2], 0.9];
            }
            let offset = if frame.view.explode {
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
        Globals {
            clip_from_world: cam.clip_from_world(aspect).to_cols_array_2d(),
            eye: cam.eye.extend(1.0).to_array(),
            angles: Self::body_angles(s),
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
                (1.0 - k.prbm_gamma) as f32,
            ],
            beam_count: [k.count.min(MAX_BEAMS as u32) as f32, 0.0, 0.0, 0.0],
            beam_deflection: self.beam_table(frame),
            key_light: light(-0.55 * right + 0.75 * up + 0.6 * back, 2.2),
            fill_light: light(0.85 * right + 0.05 * up + 0.5 * back, 0.9),
            rim_light: light(0.2 * right + 0.6 * up - 0.9 * back, 1.6),
            sky: Vec4::new(0.55, 0.60, 0.70, 1.0).to_array(),
            ground: Vec4::new(0.22, 0.21, 0.20, 1.0).to_array(),
            materials: material_table(),
            parts,
        }
    }
}

impl Renderer {
    /// Each beam's deflection for `frame`, four to a slot: the frame's simulated poses where it
    /// has one per beam, else each beam pressed just clear of the teeth at the sample's ring–shaft
    /// angle (at rest where no bend clears them).
    fn beam_table(&self, frame: &Frame) -> [[f32; 4]; MAX_BEAMS / 4] {
        let g = &self.geometry;
        let n = (g.beams.count as usize).min(MAX_BEAMS);
        let s = &frame.sample;
        let mut t = [[0.0; 4]; MAX_BEAMS / 4];
        for i in 0..n {
            t[i / 4][i % 4] = match &frame.beams {
                Some(b) if b.len() == g.beams.count as usize => b[i].deflection,
                _ => g
                    .clear_deflection(i as u32, s.theta_coil - s.theta_shaft)
                    .unwrap_or(0.0) as f32,
            };
        }
        t
    }
}

fn body_index(b: Body) -> f32 {
    b as u32 as f32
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
        let rust: [(&str, usize, Option<usize>); 14] = [
            (
                "clip_from_world",
                offset_of!(Globals, clip_from_world),
                None,
            ),
            ("eye", offset_of!(Globals, eye), None),
            ("angles", offset_of!(Globals, angles), None),
            ("ratchet", offset_of!(Globals, ratchet), None),
            ("beam", offset_of!(Globals, beam), None),
            ("beam_count", offset_of!(Globals, beam_count), None),
            (
                "beam_deflection",
                offset_of!(Globals, beam_deflection),
                Some(MAX_BEAMS / 4),
            ),
            ("key_light", offset_of!(Globals, key_light), None),
            ("fill_light", offset_of!(Globals, fill_light), None),
            ("rim_light", offset_of!(Globals, rim_light), None),
            ("sky", offset_of!(Globals, sky), None),
            ("ground", offset_of!(Globals, ground), None),
            // Each WGSL Material / Part is two vec4s: the Rust side stores them as pairs.
            (
                "materials",
                offset_of!(Globals, materials),
                Some(Material::COUNT),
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
}
