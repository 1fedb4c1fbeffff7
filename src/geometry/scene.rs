//! The whole robot as one vertex list: every part of Table III placed, dimensioned from the robot
//! file, tagged with its part, material and how it deforms.
//!
//! World frame: +z is the spin axis pointing *down* (from the wings towards the base), so a
//! positive rotation about +z is anticlockwise seen from below — the wings' drive sense (§II) and
//! the sign of every angle in [`crate::trace::Sample`]. Heights `h` below are measured upwards
//! from the bottom of the support base: a point at height h has z = −h.

use std::f32::consts::{PI, TAU};
use std::ops::Range;

use glam::{Mat4, Vec2, Vec3};

use super::part::{Material, Part};
use super::shape::Shape;
use crate::params::RobotFile;

/// One vertex as the GPU reads it (48 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// Rest position in the world frame (all bodies at angle 0), mm.
    pub position: [f32; 3],
    /// Rest normal.
    pub normal: [f32; 3],
    /// [`Part`] index.
    pub part: u32,
    /// [`Material`] index.
    pub material: u32,
    /// Deformation: `[s, kapton, root_angle, 0]`. `s` ∈ [0, 1] blends the angle of the part's
    /// start body (0) to its end body (1) — a twisted spring; `kapton` = 1 marks a ratchet beam
    /// that bends so its tip rides on the ring's teeth, `s` then running root → tip and
    /// `root_angle` (rad) being where the beam's root sits on the shaft.
    pub deform: [f32; 4],
}

/// The zig-zag of the ring and the Kapton beams that ride on it (shared with the shader).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatchetProfile {
    /// Radius of the tooth hills, mm.
    pub r_hill: f32,
    /// Radius of the tooth valleys, mm.
    pub r_valley: f32,
    /// Number of teeth.
    pub teeth: f32,
    /// Share of a pitch taken by the steep face.
    pub steep: f32,
    /// Shaft radius, where the beams' roots sit, mm.
    pub r_shaft: f32,
    /// Length of a beam, mm.
    pub beam_length: f32,
    /// Lean of a beam from the radial direction, rad (tip ahead in +θ).
    pub lean: f32,
    /// Gap left between a beam's tip and the teeth, mm.
    pub clearance: f32,
}

impl RatchetProfile {
    /// Computes the ring's inner radius at angle `phi` (ring frame, rad): hill → valley over the
    /// steep face, then a gentle slope back to the next hill. The ring turning anticlockwise
    /// relative to the shaft drives a beam tip into a steep face (locks); turning clockwise slides
    /// the tips up the slopes (free), as in §II-E.
    #[must_use]
    pub fn radius_at(&self, phi: f32) -> f32 {
        let u = (phi * self.teeth / TAU).rem_euclid(1.0);
        if u < self.steep {
            self.r_hill + (self.r_valley - self.r_hill) * (u / self.steep)
        } else {
            self.r_valley + (self.r_hill - self.r_valley) * ((u - self.steep) / (1.0 - self.steep))
        }
    }
}

/// Heights (mm, upwards from the base's bottom) and radii the cameras aim at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// Top of the support base.
    pub base_top: f32,
    /// Bottom of the ratchet ring (top of the titanium spring's upper plate).
    pub ring_bottom: f32,
    /// Height of the coil and magnet centres (mid-ring).
    pub coil_center: f32,
    /// Top of the inner shaft (bottom of the steel spring).
    pub shaft_top: f32,
    /// Bottom of the wing hub (top of the steel spring).
    pub hub_bottom: f32,
    /// Height of the wings' mid-plane.
    pub wing_center: f32,
    /// Radius of the coil's arc, mm (§II-B: r).
    pub coil_radius: f32,
    /// Outer radius of the ratchet ring, mm.
    pub ring_radius: f32,
    /// Wing length R, mm.
    pub wing_length: f32,
}

/// The robot ready to draw.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Every triangle corner (three per triangle, no index buffer).
    pub vertices: Vec<Vertex>,
    /// The vertices of each part, by [`Part`] index.
    pub part_ranges: Vec<Range<u32>>,
    /// A label per part, naming its dimensions.
    pub labels: Vec<String>,
    /// The ratchet's teeth and beams.
    pub ratchet: RatchetProfile,
    /// Where things are.
    pub layout: Layout,
}

/// Gap between parts that turn against each other, mm (drawing only).
const GAP: f32 = 0.05;
/// Normals of faces closer than this angle are smoothed together.
const CREASE_DEG: f32 = 40.0;

/// Accumulates parts.
struct Builder {
    vertices: Vec<Vertex>,
    ranges: Vec<Range<u32>>,
    current: Option<(Part, u32)>,
}

impl Builder {
    fn begin(&mut self, part: Part) {
        assert!(self.current.is_none(), "parts are built one at a time");
        assert_eq!(
            self.ranges.len(),
            part as usize,
            "parts are built in index order"
        );
        self.current = Some((part, self.vertices.len() as u32));
    }

    fn end(&mut self) {
        let (_, start) = self.current.take().expect("end after begin");
        self.ranges.push(start..self.vertices.len() as u32);
    }

    /// Adds a shape to the current part; `deform` gives each vertex's deformation from its
    /// world position.
    fn add(&mut self, shape: &Shape, material: Material, deform: impl Fn(Vec3) -> [f32; 4]) {
        let (part, _) = self.current.expect("add inside a part");
        let normals = shape.corner_normals(CREASE_DEG);
        for (t, ns) in shape.triangles.iter().zip(normals) {
            for (k, &v) in t.iter().enumerate() {
                let p = shape.positions[v as usize];
                self.vertices.push(Vertex {
                    position: p.to_array(),
                    normal: ns[k].to_array(),
                    part: part as u32,
                    material: material as u32,
                    deform: deform(p),
                });
            }
        }
    }

    fn rigid(&mut self, shape: &Shape, material: Material) {
        self.add(shape, material, |_| [0.0; 4]);
    }
}

/// World position of a point at radius `r`, angle `a` about the spin axis, height `h`.
fn at(r: f32, a: f32, h: f32) -> Vec3 {
    Vec3::new(r * a.cos(), r * a.sin(), -h)
}

/// A transform that places a shape built along +z with its axis along the tangent of the arc of
/// radius `r` at angle `a`, centred at height `h` (the coil and magnet orientation, §II-B).
fn tangent_frame(r: f32, a: f32, h: f32) -> Mat4 {
    Mat4::from_translation(at(r, a, h))
        * Mat4::from_rotation_z(a)
        * Mat4::from_rotation_x(-PI / 2.0)
}

/// Twist weight for a spring whose beams run from height `h0` (weight 0) to `h1` (weight 1).
fn twist(h0: f32, h1: f32) -> impl Fn(Vec3) -> [f32; 4] {
    move |p: Vec3| [((-p.z - h0) / (h1 - h0)).clamp(0.0, 1.0), 0.0, 0.0, 0.0]
}

/// A radial plate (a torsion-spring beam): `radial` wide, `tangential` thick, from height h0 to
/// h1, centred at radius `r`, angle `a`.
fn radial_beam(r: f32, a: f32, radial: f32, tangential: f32, h0: f32, h1: f32) -> Shape {
    Shape::bar(
        [r - radial / 2.0, r + radial / 2.0],
        [-tangential / 2.0, tangential / 2.0],
        [-h1, -h0],
        12,
    )
    .transformed(Mat4::from_rotation_z(a))
}

/// A plate with a central hole, from height h0 to h1.
fn disc(r_hole: f32, r_out: f32, h0: f32, h1: f32) -> Shape {
    Shape::tube(r_hole, r_out, h1 - h0, 48).transformed(Mat4::from_translation(Vec3::new(
        0.0,
        0.0,
        -(h0 + h1) / 2.0,
    )))
}

/// A solid cylinder on the spin axis from height h0 to h1.
fn axial_cylinder(radius: f32, h0: f32, h1: f32, segments: u32) -> Shape {
    Shape::cylinder(radius, h1 - h0, segments).transformed(Mat4::from_translation(Vec3::new(
        0.0,
        0.0,
        -(h0 + h1) / 2.0,
    )))
}

impl Scene {
    /// Builds every part of the robot from its file (dimensions from the paper's sections, the
    /// rest from `[geometry]`).
    #[must_use]
    pub fn build(f: &RobotFile) -> Self {
        let g = &f.geometry;
        let v = |x: f64| x as f32;
        let mut b = Builder {
            vertices: Vec::new(),
            ranges: Vec::new(),
            current: None,
        };

        // Heights, bottom to top.
        let plate = v(g.spring_plate_thickness_mm);
        let base_top = v(g.base_height_mm);
        let ti_len = v(f.titanium_spring.beam_length_mm);
        let ti_beams0 = base_top + plate;
        let ti_beams1 = ti_beams0 + ti_len;
        let ring_bottom = ti_beams1 + plate;
        let ring_h = v(g.ring_height_mm);
        let coil_center = ring_bottom + ring_h / 2.0;
        let shaft_bottom = ring_bottom + GAP;
        let shaft_top = shaft_bottom + v(g.shaft_height_mm);
        let st_len = v(f.steel_spring.beam_length_mm);
        let st_beams0 = shaft_top + plate;
        let st_beams1 = st_beams0 + st_len;
        let hub_bottom = st_beams1 + plate;
        let hub_h = v(g.wing_hub_height_mm);
        let wing_center = hub_bottom + hub_h / 2.0;

        let r = v(f.coil.arm_radius_mm);
        let ring_r = v(g.ring_outer_diameter_mm) / 2.0;
        let rod_r = v(g.cf_rod_diameter_mm) / 2.0;
        let tube_in = v(g.kapton_tube_inner_diameter_mm) / 2.0;
        let tube_out = v(g.kapton_tube_outer_diameter_mm) / 2.0;
        let tube_len = v(g.kapton_tube_length_mm);
        let hole = tube_out + GAP;
        let r_shaft = v(f.ratchet.shaft_diameter_mm) / 2.0;

        // Support base: a hollow square box of thin aluminium walls (§II-H).
        b.begin(Part::SupportBase);
        {
            let s = v(g.base_side_mm) / 2.0;
            let w = v(g.base_wall_thickness_mm);
            let z = [-base_top, 0.0];
            for shape in [
                Shape::bar([-s, s], [-s, -s + w], z, 1),
                Shape::bar([-s, s], [s - w, s], z, 1),
                Shape::bar([-s, -s + w], [-s + w, s - w], z, 1),
                Shape::bar([s - w, s], [-s + w, s - w], z, 1),
                Shape::bar([-s, s], [-s, s], [-base_top, -base_top + w], 1),
                Shape::bar([-s, s], [-s, s], [-w, 0.0], 1),
            ] {
                b.rigid(&shape, Material::Aluminium);
            }
        }
        b.end();

        // Magnet holder: a rod along the coil's arc from the magnet's face to a post beyond the
        // coil's swing, the post down to the foot, the foot in to the base wall.
        b.begin(Part::MagnetHolder);
        {
            let hr = v(g.magnet_holder_diameter_mm) / 2.0;
            let a_face = -(v(f.magnet.height_mm) / 2.0) / r;
            let a_post = v(g.magnet_post_angle_deg).to_radians();
            let mut path: Vec<Vec3> = (0..=24)
                .map(|i| at(r, a_face + (a_post - a_face) * i as f32 / 24.0, coil_center))
                .collect();
            let post = at(r, a_post, hr);
            path.push(post);
            let s = v(g.base_side_mm) / 2.0;
            let foot = post.truncate() * (s / post.x.abs().max(post.y.abs()));
            path.push(foot.extend(-hr));
            b.rigid(&Shape::swept_rod(&path, hr, 12), Material::Aluminium);
        }
        b.end();

        // Magnet: in the coil's bore at the coil's neutral position, axis along the arc (§II-B).
        b.begin(Part::Magnet);
        b.rigid(
            &Shape::cylinder(v(f.magnet.diameter_mm) / 2.0, v(f.magnet.height_mm), 40)
                .transformed(tangent_frame(r, 0.0, coil_center)),
            Material::NickelNdFeB,
        );
        b.end();

        // Lower CF rod: fixed in the base, up through the titanium spring into the lower tube.
        b.begin(Part::LowerRod);
        b.rigid(
            &axial_cylinder(rod_r, v(g.base_wall_thickness_mm), shaft_bottom + 0.2, 16),
            Material::CarbonFibre,
        );
        b.end();

        // Titanium spring (Table I): N radial beams between two plates; the lower plate sits on
        // the base, the upper one carries the coil rotor and is twisted by θ_coil.
        b.begin(Part::TitaniumSpring);
        {
            let ti = &f.titanium_spring;
            let tw = twist(ti_beams0, ti_beams1);
            let br = v(g.titanium_beam_radius_mm);
            let w = v(ti.beam_width_mm);
            b.add(
                &disc(hole, br + w / 2.0 + 0.1, base_top, ti_beams0),
                Material::Titanium,
                &tw,
            );
            for i in 0..ti.beams {
                let a = TAU * i as f32 / ti.beams as f32 + PI / ti.beams as f32;
                let beam = radial_beam(br, a, w, v(ti.beam_thickness_mm), ti_beams0, ti_beams1);
                b.add(&beam, Material::Titanium, &tw);
            }
            b.add(
                &disc(hole, ring_r, ti_beams1, ring_bottom),
                Material::Titanium,
                &tw,
            );
        }
        b.end();

        // Coil and dead coil: copper rings on the arc of radius r, axis along the arc (§II-B, C).
        let coil_shape = Shape::tube(
            v(f.coil.inner_diameter_mm) / 2.0,
            v(f.coil.outer_diameter_mm) / 2.0,
            v(f.coil.height_mm),
            48,
        );
        b.begin(Part::Coil);
        b.rigid(
            &coil_shape
                .clone()
                .transformed(tangent_frame(r, 0.0, coil_center)),
            Material::Copper,
        );
        b.end();
        b.begin(Part::DeadCoil);
        b.rigid(
            &coil_shape.transformed(tangent_frame(r, PI, coil_center)),
            Material::Copper,
        );
        b.end();

        // Arms: two rigid rectangular beams from the ring out into the coils' windings (§II-E).
        b.begin(Part::Arms);
        {
            let r0 = ring_r - 0.1;
            let r1 = r - v(f.coil.outer_diameter_mm) / 2.0 + 0.1;
            let (w, t) = (v(g.arm_width_mm) / 2.0, v(g.arm_thickness_mm) / 2.0);
            for a in [0.0, PI] {
                let arm = Shape::bar([r0, r1], [-w, w], [-coil_center - t, -coil_center + t], 1)
                    .transformed(Mat4::from_rotation_z(a));
                b.rigid(&arm, Material::CarbonFibre);
            }
        }
        b.end();

        // Ratchet ring: zig-zag teeth on the inner circumference (§II-E, Fig. 4).
        let ratchet = {
            let kb_lean = v(g.kapton_beam_lean_deg).to_radians();
            let r_valley = v(g.ring_tooth_root_diameter_mm) / 2.0;
            let clearance = 0.01;
            let r_tip = r_valley - clearance;
            // |R + L·d̂| = r_tip with d̂ at `lean` from radial: L² + 2RL cos λ + R² − r_tip² = 0.
            let c = kb_lean.cos();
            let beam_length = -r_shaft * c
                + (r_shaft * r_shaft * c * c - r_shaft * r_shaft + r_tip * r_tip).sqrt();
            RatchetProfile {
                r_hill: v(g.ring_tooth_tip_diameter_mm) / 2.0,
                r_valley,
                teeth: g.ring_teeth as f32,
                steep: v(g.ring_steep_fraction),
                r_shaft,
                beam_length,
                lean: kb_lean,
                clearance,
            }
        };
        b.begin(Part::Ring);
        {
            let f_st = ratchet.steep;
            let us = [
                0.0,
                f_st,
                f_st + (1.0 - f_st) / 3.0,
                f_st + 2.0 * (1.0 - f_st) / 3.0,
            ];
            let mut inner = Vec::new();
            let mut outer = Vec::new();
            for k in 0..g.ring_teeth {
                for u in us {
                    let a = (k as f32 + u) * TAU / ratchet.teeth;
                    let ri = ratchet.radius_at(a + 1e-6);
                    inner.push(Vec2::new(ri * a.cos(), ri * a.sin()));
                    outer.push(Vec2::new(ring_r * a.cos(), ring_r * a.sin()));
                }
            }
            b.rigid(
                &Shape::extrude_annulus(&inner, &outer, -(ring_bottom + ring_h), -ring_bottom),
                Material::CarbonFibre,
            );
        }
        b.end();

        let tube = |h0: f32| {
            Shape::tube(tube_in, tube_out, tube_len, 24).transformed(Mat4::from_translation(
                Vec3::new(0.0, 0.0, -(h0 + tube_len / 2.0)),
            ))
        };
        b.begin(Part::LowerTube);
        b.rigid(&tube(shaft_bottom + 0.2 - tube_len), Material::Kapton);
        b.end();

        b.begin(Part::Shaft);
        b.rigid(
            &axial_cylinder(r_shaft, shaft_bottom, shaft_top, 64),
            Material::Aluminium,
        );
        b.end();

        // Ten Kapton beams glued in slots on the shaft, leaning so the ring's anticlockwise turn
        // meets their tips head-on (§II-E).
        b.begin(Part::KaptonBeams);
        {
            let t = v(f.ratchet.beam_thickness_mm);
            let kh = v(g.kapton_beam_height_mm) / 2.0;
            let n = f.ratchet.teeth.max(1);
            for i in 0..n {
                let a = TAU * i as f32 / n as f32;
                let root = Vec2::new(r_shaft * a.cos(), r_shaft * a.sin());
                let dir = Vec2::from_angle(a + ratchet.lean);
                // Built along local +z (root → tip), thickness along local x, height along y;
                // the root starts 0.05 mm inside the shaft (the glue slot).
                let beam = Shape::bar(
                    [-t / 2.0, t / 2.0],
                    [-kh, kh],
                    [-0.05, ratchet.beam_length],
                    16,
                );
                let normal = dir.perp();
                let m = Mat4::from_cols(
                    normal.extend(0.0).extend(0.0),
                    Vec3::NEG_Z.extend(0.0),
                    dir.extend(0.0).extend(0.0),
                    root.extend(-coil_center).extend(1.0),
                );
                let len = ratchet.beam_length;
                b.add(&beam.transformed(m), Material::Kapton, |p| {
                    let s = ((p.truncate() - root).dot(dir) / len).clamp(0.0, 1.0);
                    [0.0, 1.0, a, s]
                });
            }
        }
        b.end();

        b.begin(Part::UpperTube);
        b.rigid(&tube(shaft_top - 0.2), Material::Kapton);
        b.end();

        // Steel spring (Table II): N radial beams between plates on the shaft and the hub; the
        // glued beams (§II-F) are covered in glue, drawn as their own part.
        let st = &f.steel_spring;
        let st_r = v(g.steel_beam_radius_mm);
        let st_w = v(st.beam_width_mm);
        let st_t = v(st.beam_thickness_mm);
        let glued: Vec<bool> = (0..st.beams)
            .map(|i| {
                let every = (st.beams / st.glued_beams.max(1)).max(1);
                st.glued_beams > 0 && i % every == 0 && i / every < st.glued_beams
            })
            .collect();
        b.begin(Part::SteelSpring);
        {
            let tw = twist(st_beams0, st_beams1);
            let plate_r = st_r + st_w / 2.0 + 0.1;
            b.add(
                &disc(hole, plate_r, shaft_top, st_beams0),
                Material::Steel,
                &tw,
            );
            for i in 0..st.beams {
                let a = TAU * i as f32 / st.beams as f32;
                let beam = radial_beam(st_r, a, st_w, st_t, st_beams0, st_beams1);
                b.add(&beam, Material::Steel, &tw);
            }
            b.add(
                &disc(hole, plate_r, st_beams1, hub_bottom),
                Material::Steel,
                &tw,
            );
        }
        b.end();
        b.begin(Part::SteelGlue);
        {
            let tw = twist(st_beams0, st_beams1);
            for i in (0..st.beams).filter(|&i| glued[i as usize]) {
                let a = TAU * i as f32 / st.beams as f32;
                let blob = radial_beam(st_r, a, st_w + 0.08, st_t + 0.14, st_beams0, st_beams1);
                b.add(&blob, Material::Glue, &tw);
            }
        }
        b.end();

        b.begin(Part::UpperRod);
        b.rigid(
            &axial_cylinder(rod_r, shaft_top - 0.1, wing_center, 16),
            Material::CarbonFibre,
        );
        b.end();

        b.begin(Part::WingHub);
        b.rigid(
            &axial_cylinder(
                v(g.wing_hub_diameter_mm) / 2.0,
                hub_bottom,
                hub_bottom + hub_h,
                48,
            ),
            Material::Aluminium,
        );
        b.end();

        // Wings (§II-A, §II-D): aluminium plates R × R/A_r, pitched at α with the leading edge
        // (the +θ side) raised, so spinning anticlockwise seen from below pushes air down.
        let wing_len = v(f.aero.wing_length_mm);
        b.begin(Part::Wings);
        {
            let chord = wing_len / v(f.aero.aspect_ratio);
            let alpha = v(f.aero.angle_of_attack_deg).to_radians();
            let thick = v(f.flywheel.sheet_thickness_mm);
            let hub_r = v(g.wing_hub_diameter_mm) / 2.0;
            let root = v(g.wing_root_radius_mm).max(hub_r);
            for k in 0..f.aero.wing_count.max(1) {
                let a = TAU * k as f32 / f.aero.wing_count.max(1) as f32;
                let radial = Vec3::new(a.cos(), a.sin(), 0.0);
                let tangent = Vec3::new(-a.sin(), a.cos(), 0.0);
                let chord_dir = tangent * alpha.cos() + Vec3::NEG_Z * alpha.sin();
                let normal = radial.cross(chord_dir);
                let m = Mat4::from_cols(
                    radial.extend(0.0),
                    chord_dir.extend(0.0),
                    normal.extend(0.0),
                    Vec3::new(0.0, 0.0, -wing_center).extend(1.0),
                );
                let plate = Shape::bar(
                    [root, wing_len],
                    [-chord / 2.0, chord / 2.0],
                    [-thick / 2.0, thick / 2.0],
                    1,
                );
                // The spar: a strip in the wing's plane from inside the hub onto the plate.
                let spar = Shape::bar([hub_r * 0.7, root + 1.0], [-0.3, 0.3], [-thick, thick], 1);
                b.rigid(&spar.transformed(m), Material::Aluminium);
                b.rigid(&plate.transformed(m), Material::Aluminium);
            }
        }
        b.end();

        let labels = Part::ALL
            .iter()
            .map(|&p| match p {
                Part::Wings => format!(
                    "wings {:.0} x {:.0} mm at {:.0} deg",
                    f.aero.wing_length_mm,
                    f.aero.wing_length_mm / f.aero.aspect_ratio,
                    f.aero.angle_of_attack_deg
                ),
                Part::TitaniumSpring => {
                    format!("titanium spring, {} beams", f.titanium_spring.beams)
                }
                Part::SteelSpring => format!("steel spring, {} beams", st.beams),
                Part::SteelGlue => format!("{} beams glued", st.glued_beams),
                Part::KaptonBeams => format!("{} Kapton beams", f.ratchet.teeth),
                Part::Shaft => format!("inner shaft {} mm", f.ratchet.shaft_diameter_mm),
                Part::Magnet => format!(
                    "magnet {} x {} mm",
                    f.magnet.diameter_mm, f.magnet.height_mm
                ),
                Part::LowerRod | Part::UpperRod => {
                    format!("CF rod {} mm", g.cf_rod_diameter_mm)
                }
                other => other.label().to_string(),
            })
            .collect();

        Self {
            vertices: b.vertices,
            part_ranges: b.ranges,
            labels,
            ratchet,
            layout: Layout {
                base_top,
                ring_bottom,
                coil_center,
                shaft_top,
                hub_bottom,
                wing_center,
                coil_radius: r,
                ring_radius: ring_r,
                wing_length: wing_len,
            },
        }
    }

    /// The number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.vertices.len() / 3
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;

    fn scene() -> Scene {
        let robot = Robot::load("calibrated", &[]).unwrap();
        Scene::build(&robot.file)
    }

    #[test]
    fn every_part_has_triangles() {
        let s = scene();
        assert_eq!(s.part_ranges.len(), Part::COUNT);
        for (p, r) in Part::ALL.iter().zip(&s.part_ranges) {
            assert!(r.end > r.start, "{p:?} is empty");
        }
    }

    #[test]
    fn wing_span_is_twice_r() {
        let s = scene();
        let r = s.part_ranges[Part::Wings as usize].clone();
        // The first wing lies along +x at rest, the second along −x: each reaches R.
        let xs = s.vertices[r.start as usize..r.end as usize]
            .iter()
            .map(|v| v.position[0]);
        let (lo, hi) = xs.fold((0.0f32, 0.0f32), |(lo, hi), x| (lo.min(x), hi.max(x)));
        assert!(
            (hi - 20.0).abs() < 1e-3 && (lo + 20.0).abs() < 1e-3,
            "wing tips {lo} {hi}"
        );
    }

    #[test]
    fn beams_reach_the_valleys_not_the_hills() {
        let s = scene();
        let p = s.ratchet;
        let tip = Vec2::new(p.r_shaft, 0.0) + p.beam_length * Vec2::from_angle(p.lean);
        assert!((tip.length() - (p.r_valley - p.clearance)).abs() < 1e-4);
        assert!(tip.length() > p.r_hill);
        assert!((p.radius_at(0.0) - p.r_hill).abs() < 1e-5);
        let valley = p.steep * TAU / p.teeth;
        assert!((p.radius_at(valley) - p.r_valley).abs() < 1e-4);
    }

    #[test]
    fn the_coil_clears_the_base_and_surrounds_the_magnet() {
        let s = scene();
        let range = |p: Part| s.part_ranges[p as usize].clone();
        let verts = |p: Part| s.vertices[range(p).start as usize..range(p).end as usize].to_vec();
        let coil_min_r = verts(Part::Coil)
            .iter()
            .map(|v| Vec2::new(v.position[0], v.position[1]).length())
            .fold(f32::MAX, f32::min);
        let base_max_r = verts(Part::SupportBase)
            .iter()
            .map(|v| Vec2::new(v.position[0], v.position[1]).length())
            .fold(0.0, f32::max);
        assert!(
            coil_min_r > base_max_r,
            "coil {coil_min_r} vs base {base_max_r}"
        );
        for v in verts(Part::Magnet) {
            let d = Vec3::from(v.position) - at(s.layout.coil_radius, 0.0, s.layout.coil_center);
            let radial = Vec2::new(d.x, d.z).length();
            assert!(radial < 0.95, "magnet outside the coil bore: {radial}");
        }
    }
}
