//! The ratchet's inner shaft: its two Kapton tubes, the shaft and the Kapton beams.

use glam::{Mat4, Vec2, Vec3};

use super::{axial_cylinder, mm, z, Builder};
use crate::geometry::part::{Material, Part};
use crate::geometry::part_geometry::{PartGeometry, Span};
use crate::geometry::shape::Shape;

/// A Kapton tube of a revolute joint (§II-E), as `part`, over `span`.
pub(super) fn tube(b: &mut Builder, part: Part, g: &PartGeometry, span: Span) {
    b.begin(part);
    let j = &g.joints;
    b.rigid(
        &Shape::tube(
            mm(j.tube_inner_radius),
            mm(j.tube_outer_radius),
            mm(span.length()),
            24,
        )
        .transformed(Mat4::from_translation(Vec3::new(
            0.0,
            0.0,
            z(mm(span.low) + mm(span.length()) / 2.0),
        ))),
        Material::Kapton,
    );
    b.end();
}

/// The shaft.
pub(super) fn shaft(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::Shaft);
    let s = &g.shaft;
    b.rigid(
        &axial_cylinder(mm(s.radius), mm(s.span.low), mm(s.span.high), 64),
        Material::Aluminium,
    );
    b.end();
}

/// The beams glued in slots on the shaft, leaning so the ring's turn in the drive sense meets
/// their tips head-on (§II-E). Each vertex carries its beam's root angle and its share of the
/// way to the tip, so the shader can bend it onto the teeth.
pub(super) fn beams(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::KaptonBeams);
    let k = &g.beams;
    let t = mm(k.thickness);
    let kh = mm(k.height) / 2.0;
    let len = mm(k.length);
    let r_root = mm(k.root_radius);
    for i in 0..k.count {
        let a = mm(k.root_angle(i));
        let root = Vec2::new(r_root * a.cos(), r_root * a.sin());
        let dir = Vec2::from_angle(a + mm(k.lean));
        // Built along local +z (root → tip), thickness along local x, height along y; the root
        // starts in the glue slot.
        let beam = Shape::bar([-t / 2.0, t / 2.0], [-kh, kh], [-mm(k.slot_depth), len], 16);
        let normal = dir.perp();
        let m = Mat4::from_cols(
            normal.extend(0.0).extend(0.0),
            Vec3::NEG_Z.extend(0.0),
            dir.extend(0.0).extend(0.0),
            root.extend(z(mm(k.center))).extend(1.0),
        );
        b.add(&beam.transformed(m), Material::Kapton, |p| {
            let s = ((p.truncate() - root).dot(dir) / len).clamp(0.0, 1.0);
            [i as f32, 1.0, a, s]
        });
    }
    b.end();
}
