//! The two torsion springs (Tables I and II), one builder: radial beams between two end plates,
//! twisted from the body below (weight 0) to the body above (weight 1); and the glue over the
//! steel spring's grounded beams (§II-F).

use glam::{Mat4, Vec3};

use super::{disc, mm, Builder};
use crate::geometry::part::{Material, Part};
use crate::geometry::part_geometry::SpringGeometry;
use crate::geometry::shape::Shape;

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

/// One spring as `part`, in `material`.
pub(super) fn spring(b: &mut Builder, part: Part, s: &SpringGeometry, material: Material) {
    b.begin(part);
    let (h0, h1) = (mm(s.beams_span.low), mm(s.beams_span.high));
    let tw = twist(h0, h1);
    let hole = mm(s.hole_radius);
    b.add(
        &disc(
            hole,
            mm(s.lower_plate_radius),
            mm(s.lower_plate.low),
            mm(s.lower_plate.high),
        ),
        material,
        &tw,
    );
    for i in 0..s.beams {
        let beam = radial_beam(
            mm(s.beam_radius),
            mm(s.beam_angle(i)),
            mm(s.beam_width),
            mm(s.beam_thickness),
            h0,
            h1,
        );
        b.add(&beam, material, &tw);
    }
    b.add(
        &disc(
            hole,
            mm(s.upper_plate_radius),
            mm(s.upper_plate.low),
            mm(s.upper_plate.high),
        ),
        material,
        &tw,
    );
    b.end();
}

/// Glue over the glued beams, drawn as its own part (it twists with the spring).
pub(super) fn glue(b: &mut Builder, s: &SpringGeometry) {
    b.begin(Part::SteelGlue);
    let (h0, h1) = (mm(s.beams_span.low), mm(s.beams_span.high));
    let tw = twist(h0, h1);
    for i in (0..s.beams).filter(|&i| s.glued[i as usize]) {
        let blob = radial_beam(
            mm(s.beam_radius),
            mm(s.beam_angle(i)),
            mm(s.beam_width) + 0.08,
            mm(s.beam_thickness) + 0.14,
            h0,
            h1,
        );
        b.add(&blob, Material::Glue, &tw);
    }
    b.end();
}
