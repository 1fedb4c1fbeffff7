//! The coil rotor: coil and dead coil on their arc, the two arms, the ratchet ring.

use glam::{Mat4, Vec2};

use super::{mm, tangent_frame, z, Builder};
use crate::geometry::part::{Material, Part};
use crate::geometry::part_geometry::PartGeometry;
use crate::geometry::shape::Shape;

/// Copper rings on the arc of radius r, axis along the arc (§II-B, §II-C).
pub(super) fn coils(b: &mut Builder, g: &PartGeometry) {
    let c = &g.coil;
    let shape = Shape::tube(mm(c.inner_radius), mm(c.outer_radius), mm(c.length), 48);
    for (part, angle) in [(Part::Coil, c.angles[0]), (Part::DeadCoil, c.angles[1])] {
        b.begin(part);
        b.rigid(
            &shape
                .clone()
                .transformed(tangent_frame(mm(c.arc_radius), mm(angle), mm(c.center))),
            Material::Copper,
        );
        b.end();
    }
}

/// Two rigid rectangular beams from the ring out into the coils' windings (§II-E).
pub(super) fn arms(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::Arms);
    let a = &g.arms;
    let (w, t) = (mm(a.width) / 2.0, mm(a.thickness) / 2.0);
    let zc = z(mm(a.center));
    for angle in g.coil.angles {
        let arm = Shape::bar([mm(a.r_inner), mm(a.r_outer)], [-w, w], [zc - t, zc + t], 1)
            .transformed(Mat4::from_rotation_z(mm(angle)));
        b.rigid(&arm, Material::CarbonFibre);
    }
    b.end();
}

/// The ring with its zig-zag teeth on the inner circumference (§II-E, Fig. 4).
pub(super) fn ring(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::Ring);
    let p = g.ring.profile;
    let steep = p.steep;
    // Four points per tooth on its straight faces: hill, valley (after the steep face), and two
    // along the slope (so the outer rim has 4 points a tooth too).
    let us = [
        0.0,
        steep,
        steep + (1.0 - steep) / 3.0,
        steep + 2.0 * (1.0 - steep) / 3.0,
    ];
    let ring_r = mm(g.ring.outer_radius);
    let mut inner = Vec::new();
    let mut outer = Vec::new();
    for k in 0..p.teeth {
        for u in us {
            let a = p.phase + (f64::from(k) + u) * p.pitch();
            // Just past the corner, so the hill's radius is the steep face's, not the slope's.
            let ri = mm(p.radius_at(a + 1e-9));
            let a = a as f32;
            inner.push(Vec2::new(ri * a.cos(), ri * a.sin()));
            outer.push(Vec2::new(ring_r * a.cos(), ring_r * a.sin()));
        }
    }
    let s = g.ring.span;
    b.rigid(
        &Shape::extrude_annulus(&inner, &outer, z(mm(s.high)), z(mm(s.low))),
        Material::CarbonFibre,
    );
    b.end();
}
