//! The parts fixed to the base: the hollow support box, the magnet and its holder, the lower
//! carbon-fibre rod, the coil's stop posts.

use glam::{Mat4, Vec3};

use super::{at, axial_cylinder, mm, tangent_frame, Builder};
use crate::geometry::part::{Material, Part};
use crate::geometry::part_geometry::PartGeometry;
use crate::geometry::shape::Shape;

/// A hollow square box of thin aluminium walls (§II-H).
pub(super) fn support_base(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::SupportBase);
    let s = mm(g.base.half_side);
    let w = mm(g.base.wall);
    let top = mm(g.base.span.high);
    let z = [-top, 0.0];
    for shape in [
        Shape::bar([-s, s], [-s, -s + w], z, 1),
        Shape::bar([-s, s], [s - w, s], z, 1),
        Shape::bar([-s, -s + w], [-s + w, s - w], z, 1),
        Shape::bar([s - w, s], [-s + w, s - w], z, 1),
        Shape::bar([-s, s], [-s, s], [-top, -top + w], 1),
        Shape::bar([-s, s], [-s, s], [-w, 0.0], 1),
    ] {
        b.rigid(&shape, Material::Aluminium);
    }
    b.end();
}

/// The coil's stop (§II-F): a post either side of each arm, standing on the box (none when the
/// robot has no stop).
pub(super) fn stop_posts(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::StopPosts);
    let st = &g.base.stop;
    for angle in st.post_angles().into_iter().filter(|_| st.present) {
        let c = at(mm(st.radius), mm(angle), 0.0);
        let post = axial_cylinder(mm(st.post_radius), mm(st.span.low), mm(st.span.high), 16)
            .transformed(Mat4::from_translation(Vec3::new(c.x, c.y, 0.0)));
        b.rigid(&post, Material::Aluminium);
    }
    b.end();
}

/// A rod along the coil's arc from the magnet's face to a post beyond the coil's swing, the post
/// down to the foot, the foot in to the base wall.
pub(super) fn magnet_holder(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::MagnetHolder);
    let r = mm(g.coil.arc_radius);
    let hr = mm(g.base.holder_radius);
    let a_face = -(mm(g.base.magnet_length) / 2.0) / r;
    let a_post = mm(g.base.post_angle);
    let mut path: Vec<Vec3> = (0..=24)
        .map(|i| {
            at(
                r,
                a_face + (a_post - a_face) * i as f32 / 24.0,
                mm(g.coil.center),
            )
        })
        .collect();
    let post = at(r, a_post, hr);
    path.push(post);
    let s = mm(g.base.half_side);
    let foot = post.truncate() * (s / post.x.abs().max(post.y.abs()));
    path.push(foot.extend(-hr));
    b.rigid(&Shape::swept_rod(&path, hr, 12), Material::Aluminium);
    b.end();
}

/// In the coil's bore at the coil's neutral position, axis along the arc (§II-B).
pub(super) fn magnet(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::Magnet);
    b.rigid(
        &Shape::cylinder(mm(g.base.magnet_radius), mm(g.base.magnet_length), 40)
            .transformed(tangent_frame(mm(g.coil.arc_radius), 0.0, mm(g.coil.center))),
        Material::NickelNdFeB,
    );
    b.end();
}

/// Fixed in the base, up through the titanium spring into the shaft's lower tube.
pub(super) fn lower_rod(b: &mut Builder, g: &PartGeometry) {
    b.begin(Part::LowerRod);
    let j = &g.joints;
    b.rigid(
        &axial_cylinder(
            mm(j.rod_radius),
            mm(j.lower_rod.low),
            mm(j.lower_rod.high),
            16,
        ),
        Material::CarbonFibre,
    );
    b.end();
}
