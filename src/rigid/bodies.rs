//! Mass properties of the three moving bodies, from the parts' shapes and placements in the one
//! [`PartGeometry`] (parry3d) and Table III's masses.
//!
//! Each part is a parry primitive placed where the geometry puts it (hollow cylinders for the
//! coils and the ring, a solid cylinder for the shaft, thin cuboids for the wing plates) with the
//! density that gives it its Table III mass. The parts of a body are summed with the
//! parallel-axis theorem, then the body's whole inertia tensor is scaled by one factor so its
//! spin-axis inertia equals the reduced model's (`Laws::i_coil` for the rotor, `Laws::i_wing` for
//! the wings): the two models then share their inertias exactly and differ only in what the
//! rigid-body formulation adds (a shaft with inertia, a ratchet as a constraint, joints). The
//! unscaled shape inertias are kept for reports.
//!
//! Masses not in a moving body: the titanium and steel springs (8 and 7 mg) are massless springs,
//! as in Eq. (10)–(11); the magnet and the support base belong to the fixed base. The coil arms
//! carry no mass of their own in Table III.

use crate::geometry::PartGeometry;
use crate::laws::Laws;
use crate::params::RobotFile;
use glam::{DMat3, DQuat, DVec3};
use parry3d_f64::mass_properties::MassProperties;
use parry3d_f64::math::Pose;
use std::f64::consts::{FRAC_PI_2, PI};

/// The mass properties of the moving bodies, in each body's frame (the robot frame at rest: the
/// origin on the spin axis at the base's bottom face, see [`crate::geometry::part_geometry`]).
#[derive(Debug, Clone)]
pub struct BodyInertias {
    /// Coil rotor: coil, dead coil and ratchet ring, scaled to `Laws::i_coil`.
    pub rotor: MassProperties,
    /// Ratchet inner shaft (from `rigid.shaft_inertia_mg_mm2`, or its shape if negative).
    pub shaft: MassProperties,
    /// Wing assembly, scaled to `Laws::i_wing`.
    pub wings: MassProperties,
    /// Spin-axis inertia of the rotor's parts before scaling, mg·mm².
    pub rotor_shape_izz: f64,
    /// Spin-axis inertia of the wing plates before scaling, mg·mm².
    pub wings_shape_izz: f64,
    /// Spin-axis inertias in use (rotor, shaft, wings), mg·mm².
    pub izz: [f64; 3],
}

/// A solid cylinder along the part's own y axis, with mass `mass`.
fn cylinder(mass: f64, height: f64, radius: f64) -> MassProperties {
    let volume = PI * radius * radius * height;
    MassProperties::from_cylinder(mass / volume, 0.5 * height, radius)
}

/// A hollow cylinder (annulus) along the part's own y axis, with mass `mass`.
fn tube(mass: f64, height: f64, inner_radius: f64, outer_radius: f64) -> MassProperties {
    let volume = PI * (outer_radius * outer_radius - inner_radius * inner_radius) * height;
    let rho = mass / volume;
    MassProperties::from_cylinder(rho, 0.5 * height, outer_radius)
        - MassProperties::from_cylinder(rho, 0.5 * height, inner_radius)
}

/// The spin-axis (z) inertia about the axis (the COM lies on it by symmetry).
fn izz_about_axis(mp: &MassProperties) -> f64 {
    let i = mp.reconstruct_inertia_matrix();
    let c = mp.local_com;
    i.z_axis.z + mp.mass() * (c.x * c.x + c.y * c.y)
}

/// Scales the whole inertia tensor (not the mass) so the spin-axis inertia becomes `target`.
fn scaled_to(mp: &MassProperties, target: f64) -> MassProperties {
    let s = target / izz_about_axis(mp);
    MassProperties::with_principal_inertia_frame(
        mp.local_com,
        mp.mass(),
        mp.principal_inertia() * s,
        mp.principal_inertia_local_frame,
    )
}

impl BodyInertias {
    /// Builds the mass properties from the robot file's masses, the shared laws and the geometry.
    #[must_use]
    pub fn new(f: &RobotFile, laws: &Laws, g: &PartGeometry) -> Self {
        let c = &g.coil;
        // The coil's axis is tangent to its arc (the magnet passes through its bore): at angle a
        // the primitive's own y axis turned by a about the spin axis.
        let coil_at = |mass: f64, angle: f64| {
            tube(mass, c.length, c.inner_radius, c.outer_radius).transform_by(&Pose::from_parts(
                PartGeometry::point(c.arc_radius, angle, c.center),
                DQuat::from_rotation_z(angle),
            ))
        };
        // Axial parts: the primitive's y axis turned onto the spin axis, centred at height h.
        let upright = |mp: MassProperties, h: f64| {
            mp.transform_by(&Pose::from_parts(
                PartGeometry::point(0.0, 0.0, h),
                DQuat::from_rotation_x(FRAC_PI_2),
            ))
        };
        let ring = upright(
            tube(
                f.ratchet.ring_mass_mg,
                g.ring.span.length(),
                g.ring.profile.area_radius(),
                g.ring.outer_radius,
            ),
            g.ring.span.middle(),
        );
        let rotor_parts = coil_at(f.coil.mass_mg, c.angles[0])
            + coil_at(f.coil.dead_coil_mass_mg, c.angles[1])
            + ring;
        let rotor_shape_izz = izz_about_axis(&rotor_parts);
        let rotor = scaled_to(&rotor_parts, laws.i_coil);

        let shaft_shape = upright(
            cylinder(
                f.ratchet.shaft_mass_mg,
                g.shaft.span.length(),
                g.shaft.radius,
            ),
            g.shaft.span.middle(),
        );
        let shaft = if f.rigid.shaft_inertia_mg_mm2 < 0.0 {
            shaft_shape
        } else {
            scaled_to(&shaft_shape, f.rigid.shaft_inertia_mg_mm2)
        };

        // The wing plates as drawn: root to tip, pitched by α, one per wing.
        let w = &g.wings;
        let plate_mass = f.flywheel.assembly_mass_mg / f64::from(w.count);
        let half = DVec3::new(
            0.5 * (w.tip_radius - w.root_radius),
            0.5 * w.chord,
            0.5 * w.thickness,
        );
        let volume = 8.0 * half.x * half.y * half.z;
        let plate = MassProperties::from_cuboid(plate_mass / volume, half);
        let mut wing_parts = MassProperties::default();
        for k in 0..w.count {
            let a = w.angle(k);
            let radial = DVec3::new(a.cos(), a.sin(), 0.0);
            let tangent = DVec3::new(-a.sin(), a.cos(), 0.0);
            // The chord rises (−z, up the robot) towards the leading edge, as drawn.
            let chord = tangent * w.pitch.cos() + DVec3::NEG_Z * w.pitch.sin();
            let frame = DQuat::from_mat3(&DMat3::from_cols(radial, chord, radial.cross(chord)));
            let centre = PartGeometry::point(0.5 * (w.root_radius + w.tip_radius), a, w.center);
            wing_parts += plate.transform_by(&Pose::from_parts(centre, frame));
        }
        let wings_shape_izz = izz_about_axis(&wing_parts);
        let wings = scaled_to(&wing_parts, laws.i_wing);
        let izz = [
            izz_about_axis(&rotor),
            izz_about_axis(&shaft),
            izz_about_axis(&wings),
        ];
        Self {
            rotor,
            shaft,
            wings,
            rotor_shape_izz,
            wings_shape_izz,
            izz,
        }
    }
}

/// The support base as a free body (`flight.mode = "free"`): everything of Table III's total
/// that is not in a moving body — the magnet at the coil's neutral position, the hollow square
/// box (its four 50 µm walls), and the rest (the titanium and steel springs, massless springs in
/// the models, whose mass the frame carries) as a rod on the axis through the box. Its mass is
/// `structure.total_mass_mg` less the moving bodies', so the free robot weighs Table III's
/// 133 mg.
#[must_use]
pub fn free_base(f: &RobotFile, g: &PartGeometry) -> MassProperties {
    let moving = f.coil.mass_mg
        + f.coil.dead_coil_mass_mg
        + f.ratchet.ring_mass_mg
        + f.ratchet.shaft_mass_mg
        + f.flywheel.assembly_mass_mg;
    let b = &g.base;
    let c = &g.coil;
    let magnet = cylinder(f.magnet.mass_mg, b.magnet_length, b.magnet_radius).transform_by(
        &Pose::from_parts(
            PartGeometry::point(c.arc_radius, c.angles[0], c.center),
            DQuat::from_rotation_z(c.angles[0]),
        ),
    );
    let box_mass = f.structure.support_base_mass_mg;
    let (a, height) = (b.half_side, b.span.length());
    let wall = MassProperties::from_cuboid(
        0.25 * box_mass / (2.0 * a * b.wall * height),
        DVec3::new(a, 0.5 * b.wall, 0.5 * height),
    );
    let mut walls = MassProperties::default();
    for k in 0..4 {
        let angle = f64::from(k) * FRAC_PI_2;
        walls += wall.transform_by(&Pose::from_parts(
            PartGeometry::point(a, angle + FRAC_PI_2, b.span.middle()),
            DQuat::from_rotation_z(angle),
        ));
    }
    let rest = (f.structure.total_mass_mg - moving - f.magnet.mass_mg - box_mass).max(0.0);
    let springs = if rest > 0.0 {
        let rod = cylinder(rest, height, 0.5 * g.shaft.radius.max(0.05));
        rod.transform_by(&Pose::from_parts(
            PartGeometry::point(0.0, 0.0, b.span.middle()),
            DQuat::from_rotation_x(FRAC_PI_2),
        ))
    } else {
        MassProperties::default()
    };
    let base = magnet + walls + springs;
    match f.flight.base_yaw_inertia_mg_mm2 {
        j if j > 0.0 => scaled_to(&base, j),
        _ => base,
    }
}

/// The yaw (z) inertia of `mp` about the spin axis, mg·mm².
#[must_use]
pub fn yaw_inertia(mp: &MassProperties) -> f64 {
    izz_about_axis(mp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::read_robot;

    /// The calibrated robot's file, laws and geometry (built here, below [`crate::robot`]).
    fn parts(overrides: &[String]) -> (RobotFile, Laws, PartGeometry) {
        let (origin, text) = read_robot("calibrated").unwrap();
        let f = RobotFile::from_toml(&origin, &text, overrides).unwrap();
        let l = Laws::new(&f).unwrap();
        let g = PartGeometry::new(&f);
        (f, l, g)
    }

    #[test]
    fn inertias_match_the_reduced_model_and_shapes() {
        let (file, laws, geometry) = parts(&[]);
        let b = BodyInertias::new(&file, &laws, &geometry);
        assert!((b.izz[0] - laws.i_coil).abs() < 1e-9 * laws.i_coil);
        assert!((b.izz[2] - laws.i_wing).abs() < 1e-9 * laws.i_wing);
        assert!((b.izz[1] - file.rigid.shaft_inertia_mg_mm2).abs() < 1e-12);
        // The shapes, by hand: two 13 mg coils at 4 mm give 2·13·16 = 416, plus each coil's own
        // inertia about a transverse axis, m(3(r_i² + r_o²) + h²)/12 = 10.58, plus the ring's
        // ½·m·(r_a² + r_o²) with r_a² the toothed opening's mean r², its area over π: 20 pitches
        // of two triangles between the axis and the straight faces, ½·1.6·1.8·(sin 2.7° +
        // sin 15.3°) each pitch, so r_a² = 2.8508 and ½·1·(2.8508 + 4) = 3.4254; in all 440.592.
        assert!(
            (b.rotor_shape_izz - 440.592).abs() < 0.005,
            "{}",
            b.rotor_shape_izz
        );
        // Two 23.5 mg plates from r₀ = 2.6 to r₁ = 20 mm: m(r₀² + r₀r₁ + r₁²)/3 each, plus the
        // pitched chord's m·(c·cos α)²/12 (c = 5 mm, α = 30°): 7187.3 + 73.4.
        let (r0, r1, c) = (2.6_f64, 20.0_f64, 5.0 * 30f64.to_radians().cos());
        let plates = 47.0 * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0 + 47.0 * c * c / 12.0;
        assert!(
            (b.wings_shape_izz - plates).abs() < 1e-6 * plates,
            "{} vs {plates}",
            b.wings_shape_izz
        );
        let (file, laws, geometry) = parts(&["rigid.shaft_inertia_mg_mm2=-1".into()]);
        let b = BodyInertias::new(&file, &laws, &geometry);
        // Solid cylinder: ½·7·1.4² = 6.86.
        assert!((b.izz[1] - 6.86).abs() < 1e-9);
    }

    /// The free base weighs Table III's total less the moving bodies (133 − 81 = 52 mg); its
    /// yaw inertia is the magnet's 24·4² = 384 mg·mm² about the axis, its own ½·m·r² + m·h²/12
    /// across its 1 mm length, the box's four walls m·a²·4/3 = 39, and a little for the rod.
    #[test]
    fn the_free_base_carries_the_rest_of_table_iii() {
        let (file, _, geometry) = parts(&[]);
        let base = free_base(&file, &geometry);
        assert!((base.mass() - 52.0).abs() < 1e-9, "{}", base.mass());
        let izz = yaw_inertia(&base);
        assert!(izz > 384.0 + 39.0 && izz < 440.0, "{izz}");
    }
}
