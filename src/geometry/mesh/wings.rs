//! The wing assembly: the upper carbon-fibre rod, the hub and the wings.

use glam::{Mat4, Vec3};

use super::{axial_cylinder, mm, z, Builder};
use crate::geometry::part::{Material, Part};
use crate::geometry::part_geometry::PartGeometry;
use crate::geometry::shape::Shape;

/// Fixed in the wing hub, down into the shaft's upper tube.
pub(super) fn upper_rod(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::UpperRod);
    let j = &g.joints;
    b.rigid(
        &axial_cylinder(
            mm(j.rod_radius),
            mm(j.upper_rod.low),
            mm(j.upper_rod.high),
            16,
        ),
        Material::CarbonFibre,
    );
    b.end();
}

/// The hub.
pub(super) fn hub(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::WingHub);
    let h = &g.hub;
    b.rigid(
        &axial_cylinder(mm(h.radius), mm(h.span.low), mm(h.span.high), 48),
        Material::Aluminium,
    );
    b.end();
}

/// Aluminium plates R × R/A_r, pitched at α with the leading edge (the +θ side) raised, each
/// joined to the hub by a spar in its plane (§II-A, §II-D).
pub(super) fn wings(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::Wings);
    let w = &g.wings;
    let chord = mm(w.chord);
    let alpha = mm(w.pitch);
    let thick = mm(w.thickness);
    let hub_r = mm(g.hub.radius);
    let root = mm(w.root_radius);
    let spar = mm(w.spar_half_width);
    for k in 0..w.count {
        let a = mm(w.angle(k));
        let radial = Vec3::new(a.cos(), a.sin(), 0.0);
        let tangent = Vec3::new(-a.sin(), a.cos(), 0.0);
        // The chord rises (−z) towards the leading edge.
        let chord_dir = tangent * alpha.cos() + Vec3::NEG_Z * alpha.sin();
        let normal = radial.cross(chord_dir);
        let m = Mat4::from_cols(
            radial.extend(0.0),
            chord_dir.extend(0.0),
            normal.extend(0.0),
            Vec3::new(0.0, 0.0, z(mm(w.center))).extend(1.0),
        );
        let plate = Shape::bar(
            [root, mm(w.tip_radius)],
            [-chord / 2.0, chord / 2.0],
            [-thick / 2.0, thick / 2.0],
            1,
        );
        let spar = Shape::bar([hub_r * 0.7, root + 1.0], [-spar, spar], [-thick, thick], 1);
        b.rigid(&spar.transformed(m), Material::Aluminium);
        b.rigid(&plate.transformed(m), Material::Aluminium);
    }
    b.end();
}
