//! The stage the robot stands on in some views: a table plane (it receives the key light's
//! shadow and fades into the background; drawn by the shader's full-screen table pass, not as
//! geometry) and a US quarter dollar beside the robot for scale (the paper's Fig. 1); and the
//! index marks on the ring and the shaft that show their relative turn; and, in the `flight` view,
//! a height scale standing on the table beside the free body. Drawn only: nothing here is
//! simulated or collides.

use glam::{Mat4, Vec2, Vec3};

use crate::geometry::{Material, PartGeometry, Shape, Vertex};

/// The part slot of the coin (the robot uses slots 0–17).
pub(super) const COIN_PART: u32 = 23;
/// The part slot of the height scale (the `flight` view's ruler standing on the table).
pub(super) const SCALE_PART: u32 = 22;
/// The height scale: how tall, mm, the spacing of its ticks, mm, and which ticks are longer and
/// labelled (chosen: 2 m holds 2 s of the held robot's climb, ≈ 1.7 m; a 5 mm tick is a few
/// pixels in the `flight` view, 64 mm tall at the robot).
pub const SCALE_HEIGHT_MM: f32 = 2000.0;
/// Spacing of the height scale's ticks, mm.
pub const SCALE_TICK_MM: f32 = 5.0;
/// Every this many ticks is labelled (10 mm).
pub const SCALE_LABEL_EVERY: u32 = 2;
/// The scale's square section, mm, and how far it stands outside the wing tips, mm (chosen:
/// clear of the wings' disc, near enough to read the robot's height against it).
const SCALE_SECTION_MM: f32 = 0.8;
const SCALE_GAP_MM: f32 = 6.0;
/// The part slot of the ring's index mark (rides on the coil rotor with the ring).
pub(super) const RING_MARK_PART: u32 = 20;
/// The part slot of the shaft's index mark (rides on the shaft).
pub(super) const SHAFT_MARK_PART: u32 = 21;
/// Width of an index mark, mm, and how far it stands off the face it marks (chosen: visible
/// in the close-ups, a hair in the whole-robot views).
const MARK_WIDTH_MM: f32 = 0.22;
const MARK_RAISE_MM: f32 = 0.02;
/// The table's plane: z of the base's bottom face, mm.
pub(super) const TABLE_Z_MM: f32 = 0.0;
/// The table's material slot (after the robot's eight, [`crate::geometry::Material::COUNT`]).
pub(super) const TABLE_MATERIAL: u32 = 8;
/// The coin's material slot.
pub(super) const COIN_MATERIAL: u32 = 9;

/// US quarter dollar diameter, mm (US Mint coin specifications: 0.955 in = 24.26 mm).
pub const QUARTER_DIAMETER_MM: f32 = 24.26;
/// US quarter dollar thickness, mm (US Mint: 0.069 in = 1.75 mm).
pub const QUARTER_THICKNESS_MM: f32 = 1.75;
/// Reeds on a quarter's edge (US Mint: 119).
const QUARTER_REEDS: usize = 119;
/// Depth of a reed, mm (chosen: visible in a close view, small beside the rim).
const REED_DEPTH_MM: f32 = 0.06;
/// Width of the raised rim on each face, mm, and how far the field lies below it (chosen).
const RIM_WIDTH_MM: f32 = 0.9;
const FIELD_DEPTH_MM: f32 = 0.12;

/// Where the coin lies: its centre on the table, mm from the spin axis, and at which azimuth.
#[must_use]
pub fn coin_center(g: &PartGeometry) -> Vec3 {
    // Beside the wing tips with a few millimetres to spare, towards the `scale` camera.
    let r = g.wings.tip_radius as f32 + 0.5 * QUARTER_DIAMETER_MM + 4.0;
    let a = (-100f32).to_radians();
    Vec3::new(
        r * a.cos(),
        r * a.sin(),
        TABLE_Z_MM - 0.5 * QUARTER_THICKNESS_MM,
    )
}

/// Builds the stage's vertices: the coin, and the index marks that make the ring's and the
/// shaft's turns visible (a pale radial bar across both faces of the ring at one of its hills; a
/// black one on both faces of the shaft along beam 0): 20 identical teeth alone hide a 39° swing.
pub(super) fn build(g: &PartGeometry) -> Vec<Vertex> {
    let mut out = Vec::new();
    let r = &g.ring;
    let mark = |r0: f32, r1: f32, a: f32, h_low: f32, h_high: f32| -> Shape {
        let bar = |h: f32, outward: f32| {
            Shape::bar(
                [r0, r1],
                [-0.5 * MARK_WIDTH_MM, 0.5 * MARK_WIDTH_MM],
                [
                    PartGeometry::z(f64::from(h)) as f32 - outward * MARK_RAISE_MM,
                    PartGeometry::z(f64::from(h)) as f32 - outward * 0.5 * MARK_RAISE_MM,
                ],
                1,
            )
        };
        let mut s = bar(h_high, 1.0);
        append(&mut s, bar(h_low, -1.0));
        s.transformed(Mat4::from_rotation_z(a))
    };
    let ring_mark = mark(
        r.profile.r_valley as f32 + 0.05,
        r.outer_radius as f32 - 0.02,
        r.profile.phase as f32,
        r.span.low as f32,
        r.span.high as f32,
    );
    push(&mut out, &ring_mark, RING_MARK_PART, Material::Glue as u32);
    let s = &g.shaft;
    let shaft_mark = mark(
        0.25 * s.radius as f32,
        0.9 * s.radius as f32,
        g.beams.root_angle(0) as f32,
        s.span.low as f32,
        s.span.high as f32,
    );
    push(
        &mut out,
        &shaft_mark,
        SHAFT_MARK_PART,
        Material::CarbonFibre as u32,
    );
    let coin = quarter().transformed(Mat4::from_translation(coin_center(g)));
    push(&mut out, &coin, COIN_PART, COIN_MATERIAL);
    let (pole, ticks) = height_scale(g);
    push(&mut out, &pole, SCALE_PART, Material::Aluminium as u32);
    push(&mut out, &ticks, SCALE_PART, Material::CarbonFibre as u32);
    out
}

/// Where the height scale stands: the centre of its foot on the table, mm (beside the wing tips,
/// along +x).
#[must_use]
pub fn scale_foot(g: &PartGeometry) -> Vec3 {
    Vec3::new(
        g.wings.tip_radius as f32 + SCALE_GAP_MM + 0.5 * SCALE_SECTION_MM,
        0.0,
        TABLE_Z_MM,
    )
}

/// The point beside the height scale's tick at `height_mm` above the table where its label
/// starts (outside the longest tick), mm.
#[must_use]
pub fn scale_label_anchor(g: &PartGeometry, height_mm: f32) -> Vec3 {
    scale_foot(g) + Vec3::new(0.5 * SCALE_SECTION_MM + 4.5, 0.0, -height_mm)
}

/// The height scale: a pale square pole standing on the table, and dark ticks along its outer
/// face every [`SCALE_TICK_MM`] (longer at each label, longer still every 50 mm).
fn height_scale(g: &PartGeometry) -> (Shape, Shape) {
    let c = scale_foot(g);
    let h = 0.5 * SCALE_SECTION_MM;
    let pole = Shape::bar(
        [c.x - h, c.x + h],
        [c.y - h, c.y + h],
        [TABLE_Z_MM - SCALE_HEIGHT_MM, TABLE_Z_MM],
        1,
    );
    let mut ticks = Shape::default();
    let n = (SCALE_HEIGHT_MM / SCALE_TICK_MM).round() as u32;
    for k in 1..=n {
        let z = TABLE_Z_MM - k as f32 * SCALE_TICK_MM;
        let length = if k % (10 * SCALE_LABEL_EVERY) == 0 {
            4.0
        } else if k % SCALE_LABEL_EVERY == 0 {
            2.5
        } else {
            1.2
        };
        append(
            &mut ticks,
            Shape::bar(
                [c.x + h - 0.05, c.x + h + length],
                [c.y - h - 0.05, c.y + h + 0.05],
                [z - 0.15, z + 0.15],
                1,
            ),
        );
    }
    (pole, ticks)
}

/// A quarter dollar lying flat, centred at the origin: reeded edge, raised rims, a recessed
/// field and a low relief (a plain raised disc standing in for the portrait).
fn quarter() -> Shape {
    let r = 0.5 * QUARTER_DIAMETER_MM;
    let h = 0.5 * QUARTER_THICKNESS_MM;
    let k = 4 * QUARTER_REEDS;
    let circle = |radius: f32| -> Vec<Vec2> {
        (0..k)
            .map(|i| Vec2::from_angle(std::f32::consts::TAU * i as f32 / k as f32) * radius)
            .collect()
    };
    // Reeds: every fourth pair of points sits a reed's depth in.
    let reeded: Vec<Vec2> = (0..k)
        .map(|i| {
            let depth = if i % 4 >= 2 { REED_DEPTH_MM } else { 0.0 };
            Vec2::from_angle(std::f32::consts::TAU * (i as f32 + 0.5) / k as f32) * (r - depth)
        })
        .collect();
    let mut shape = Shape::extrude_annulus(&circle(r - RIM_WIDTH_MM), &reeded, -h, h);
    let field = h - FIELD_DEPTH_MM;
    append(
        &mut shape,
        Shape::prism(&circle(r - RIM_WIDTH_MM + 0.01), -field, field, 1),
    );
    // The relief: a raised disc off-centre on the upper face (−z is up).
    let relief: Vec<Vec2> = (0..64)
        .map(|i| {
            Vec2::new(-1.2, 0.6) + Vec2::from_angle(std::f32::consts::TAU * i as f32 / 64.0) * 6.5
        })
        .collect();
    append(
        &mut shape,
        Shape::prism(&relief, -field - 0.09, -field + 0.01, 1),
    );
    shape
}

fn append(a: &mut Shape, b: Shape) {
    let base = a.positions.len() as u32;
    a.positions.extend(b.positions);
    a.triangles
        .extend(b.triangles.iter().map(|t| t.map(|i| i + base)));
}

/// Adds a shape's triangles with crease normals.
fn push(out: &mut Vec<Vertex>, shape: &Shape, part: u32, material: u32) {
    let normals = shape.corner_normals(40.0);
    for (t, ns) in shape.triangles.iter().zip(normals) {
        for (k, &v) in t.iter().enumerate() {
            out.push(Vertex {
                position: shape.positions[v as usize].to_array(),
                normal: ns[k].to_array(),
                part,
                material,
                deform: [0.0; 4],
            });
        }
    }
}
