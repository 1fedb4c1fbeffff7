//! The whole robot as one vertex list, built from the [`PartGeometry`]: every part of Table III
//! placed and tagged with its part, material and how it deforms (springs twist, Kapton beams
//! bend). One file per group of parts; this one holds the vertex format and the builder.

mod fixed;
mod rotor;
mod shaft;
mod springs;
mod wings;

use std::ops::Range;

use glam::{Mat4, Vec3};

use super::part::{Material, Part};
use super::part_geometry::PartGeometry;
use super::shape::Shape;

/// One vertex as the GPU reads it (48 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// Rest position in the robot frame (all bodies at angle 0), mm.
    pub position: [f32; 3],
    /// Rest normal.
    pub normal: [f32; 3],
    /// [`Part`] index.
    pub part: u32,
    /// [`Material`] index.
    pub material: u32,
    /// Deformation: `[s, kapton, root_angle, u]`. `s` ∈ [0, 1] blends the angle of the part's
    /// start body (0) to its end body (1) — a twisted spring; `kapton` = 1 marks a ratchet beam,
    /// which bends about its pseudo-rigid-body pivot by its deflection in the frame: then `s` is
    /// the beam's index (its part rides on one body, so the blend is moot), `root_angle` (rad)
    /// where its root sits on the shaft and `u` ∈ [0, 1] how far along it the vertex lies.
    pub deform: [f32; 4],
}

/// The robot ready to draw.
#[derive(Debug, Clone)]
pub struct RobotMesh {
    /// Every triangle corner (three per triangle, no index buffer).
    pub vertices: Vec<Vertex>,
    /// The vertices of each part, by [`Part`] index.
    pub part_ranges: Vec<Range<u32>>,
    /// A label per part, naming its dimensions.
    pub labels: Vec<String>,
}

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
    /// position.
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

/// Millimetres as the GPU's f32.
fn mm(x: f64) -> f32 {
    x as f32
}

/// A point at radius `r`, angle `a`, height `h` ([`PartGeometry::point`] in f32).
fn at(r: f32, a: f32, h: f32) -> Vec3 {
    PartGeometry::point(f64::from(r), f64::from(a), f64::from(h)).as_vec3()
}

/// The z of height `h` ([`PartGeometry::z`] in f32).
fn z(h: f32) -> f32 {
    PartGeometry::z(f64::from(h)) as f32
}

/// A transform that places a shape built along +z with its axis along the tangent of the arc of
/// radius `r` at angle `a`, centred at height `h` (the coil and magnet orientation, §II-B).
fn tangent_frame(r: f32, a: f32, h: f32) -> Mat4 {
    Mat4::from_translation(at(r, a, h))
        * Mat4::from_rotation_z(a)
        * Mat4::from_rotation_x(-std::f32::consts::PI / 2.0)
}

/// A solid cylinder on the spin axis between heights `h0` and `h1`.
fn axial_cylinder(radius: f32, h0: f32, h1: f32, segments: u32) -> Shape {
    Shape::cylinder(radius, h1 - h0, segments).transformed(Mat4::from_translation(Vec3::new(
        0.0,
        0.0,
        z((h0 + h1) / 2.0),
    )))
}

/// A plate with a central hole between heights `h0` and `h1`.
fn disc(r_hole: f32, r_out: f32, h0: f32, h1: f32) -> Shape {
    Shape::tube(r_hole, r_out, h1 - h0, 48).transformed(Mat4::from_translation(Vec3::new(
        0.0,
        0.0,
        z((h0 + h1) / 2.0),
    )))
}

impl RobotMesh {
    /// Builds every part of the robot from its geometry.
    #[must_use]
    pub fn build(g: &PartGeometry) -> Self {
        let mut b = Builder {
            vertices: Vec::new(),
            ranges: Vec::new(),
            current: None,
        };
        fixed::support_base(&mut b, g);
        fixed::magnet_holder(&mut b, g);
        fixed::magnet(&mut b, g);
        fixed::lower_rod(&mut b, g);
        springs::spring(
            &mut b,
            Part::TitaniumSpring,
            &g.titanium,
            Material::Titanium,
        );
        rotor::coils(&mut b, g);
        rotor::arms(&mut b, g);
        rotor::ring(&mut b, g);
        shaft::tube(&mut b, Part::LowerTube, g, g.joints.lower_tube);
        shaft::shaft(&mut b, g);
        shaft::beams(&mut b, g);
        shaft::tube(&mut b, Part::UpperTube, g, g.joints.upper_tube);
        springs::spring(&mut b, Part::SteelSpring, &g.steel, Material::Steel);
        springs::glue(&mut b, &g.steel);
        wings::upper_rod(&mut b, g);
        wings::hub(&mut b, g);
        wings::wings(&mut b, g);
        fixed::stop_posts(&mut b, g);
        Self {
            vertices: b.vertices,
            part_ranges: b.ranges,
            labels: labels(g),
        }
    }

    /// The number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.vertices.len() / 3
    }

    /// The vertices of one part.
    #[must_use]
    pub fn part_vertices(&self, part: Part) -> &[Vertex] {
        let r = &self.part_ranges[part as usize];
        &self.vertices[r.start as usize..r.end as usize]
    }
}

/// A label per part, naming its dimensions where they matter.
fn labels(g: &PartGeometry) -> Vec<String> {
    let glued = g.steel.glued.iter().filter(|&&x| x).count();
    Part::ALL
        .iter()
        .map(|&p| match p {
            Part::Wings => format!(
                "wings {:.0} x {:.0} mm at {:.0} deg",
                g.wings.tip_radius,
                g.wings.chord,
                g.wings.pitch.to_degrees()
            ),
            Part::TitaniumSpring => format!("titanium spring, {} beams", g.titanium.beams),
            Part::SteelSpring => format!("steel spring, {} beams", g.steel.beams),
            Part::SteelGlue => format!("{glued} beams glued"),
            Part::KaptonBeams => format!("{} Kapton beams", g.beams.count),
            Part::Shaft => format!("inner shaft {} mm", 2.0 * g.shaft.radius),
            Part::Magnet => format!(
                "magnet {} x {} mm",
                2.0 * g.base.magnet_radius,
                g.base.magnet_length
            ),
            Part::LowerRod | Part::UpperRod => format!("CF rod {} mm", 2.0 * g.joints.rod_radius),
            other => other.label().to_string(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{read_robot, RobotFile};
    use glam::Vec2;

    fn mesh() -> (PartGeometry, RobotMesh) {
        let (origin, text) = read_robot("calibrated").unwrap();
        let g = PartGeometry::new(&RobotFile::from_toml(&origin, &text, &[]).unwrap());
        let m = RobotMesh::build(&g);
        (g, m)
    }

    #[test]
    fn every_part_has_triangles() {
        let (_, s) = mesh();
        assert_eq!(s.part_ranges.len(), Part::COUNT);
        for (p, r) in Part::ALL.iter().zip(&s.part_ranges) {
            assert!(r.end > r.start, "{p:?} is empty");
        }
    }

    #[test]
    fn wing_span_is_twice_r() {
        let (_, s) = mesh();
        // The first wing lies along +x at rest, the second along −x: each reaches R.
        let xs = s.part_vertices(Part::Wings).iter().map(|v| v.position[0]);
        let (lo, hi) = xs.fold((0.0f32, 0.0f32), |(lo, hi), x| (lo.min(x), hi.max(x)));
        assert!(
            (hi - 20.0).abs() < 1e-3 && (lo + 20.0).abs() < 1e-3,
            "wing tips {lo} {hi}"
        );
    }

    #[test]
    fn the_coil_clears_the_base_and_surrounds_the_magnet() {
        let (g, s) = mesh();
        let radius = |v: &Vertex| Vec2::new(v.position[0], v.position[1]).length();
        let coil_min_r = s
            .part_vertices(Part::Coil)
            .iter()
            .map(radius)
            .fold(f32::MAX, f32::min);
        let base_max_r = s
            .part_vertices(Part::SupportBase)
            .iter()
            .map(radius)
            .fold(0.0, f32::max);
        assert!(
            coil_min_r > base_max_r,
            "coil {coil_min_r} vs base {base_max_r}"
        );
        let centre = PartGeometry::point(g.coil.arc_radius, 0.0, g.coil.center).as_vec3();
        for v in s.part_vertices(Part::Magnet) {
            let d = Vec3::from(v.position) - centre;
            let radial = Vec2::new(d.x, d.z).length();
            assert!(radial < 0.95, "magnet outside the coil bore: {radial}");
        }
    }

    #[test]
    fn the_drawn_beams_end_where_the_geometry_puts_their_tips() {
        let (g, s) = mesh();
        let far = s
            .part_vertices(Part::KaptonBeams)
            .iter()
            .map(|v| Vec2::new(v.position[0], v.position[1]).length())
            .fold(0.0, f32::max);
        let tip = g.beam_tip(0).truncate().length() as f32;
        // The beam's corners reach past its centre line by at most half its thickness.
        assert!(
            (far - tip).abs() < g.beams.thickness as f32,
            "{far} vs {tip}"
        );
    }
}
