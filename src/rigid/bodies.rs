//! Mass properties of the three moving bodies, from the parts' shapes (parry3d) and Table III.
//!
//! Each part is a parry primitive (hollow cylinders for the coils and the ring, a solid cylinder
//! for the shaft, thin cuboids for the wings) with the density that gives it its Table III mass.
//! The parts of a body are summed with the parallel-axis theorem, then the body's whole inertia
//! tensor is scaled by one factor so its spin-axis inertia equals the reduced model's
//! (`Laws::i_coil` for the rotor, `Laws::i_wing` for the wings): the two models then share their
//! inertias exactly and differ only in what the rigid-body formulation adds (a shaft with inertia,
//! a ratchet as a constraint, joints). The unscaled shape inertias are kept for reports.
//!
//! Masses not in a moving body: the titanium and steel springs (8 and 7 mg) are massless springs,
//! as in Eq. (10)–(11); the magnet and the support base belong to the fixed base. The coil arms
//! carry no mass of their own in Table III.

use crate::laws::Laws;
use crate::params::RobotFile;
use glam::{DQuat, DVec3};
use parry3d_f64::mass_properties::MassProperties;
use parry3d_f64::math::Pose;
use std::f64::consts::{FRAC_PI_2, PI};

/// The mass properties of the moving bodies, in each body's frame (origin on the spin axis).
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

/// The spin-axis (z) inertia about the body origin (the COM lies on the axis by symmetry).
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
    /// Builds the mass properties from the robot file and the shared laws.
    #[must_use]
    pub fn new(f: &RobotFile, laws: &Laws) -> Self {
        let r = f.coil.arm_radius_mm;
        // The coil's axis is tangent to its arc (the magnet passes through its bore), i.e. along
        // y at (±r, 0, 0): the primitive's own axis, so no rotation.
        let coil = tube(
            f.coil.mass_mg,
            f.coil.height_mm,
            0.5 * f.coil.inner_diameter_mm,
            0.5 * f.coil.outer_diameter_mm,
        );
        let dead = tube(
            f.coil.dead_coil_mass_mg,
            f.coil.height_mm,
            0.5 * f.coil.inner_diameter_mm,
            0.5 * f.coil.outer_diameter_mm,
        );
        let upright = DQuat::from_rotation_x(FRAC_PI_2);
        let ring = tube(
            f.ratchet.ring_mass_mg,
            f.rigid.ring_height_mm,
            0.5 * f.ratchet.shaft_diameter_mm,
            0.5 * f.geometry.ring_outer_diameter_mm,
        )
        .transform_by(&Pose::from_rotation(upright));
        let rotor_parts = coil.transform_by(&Pose::from_translation(DVec3::new(r, 0.0, 0.0)))
            + dead.transform_by(&Pose::from_translation(DVec3::new(-r, 0.0, 0.0)))
            + ring;
        let rotor_shape_izz = izz_about_axis(&rotor_parts);
        let rotor = scaled_to(&rotor_parts, laws.i_coil);

        let shaft_shape = cylinder(
            f.ratchet.shaft_mass_mg,
            f.rigid.shaft_length_mm,
            0.5 * f.ratchet.shaft_diameter_mm,
        )
        .transform_by(&Pose::from_rotation(upright));
        let shaft = if f.rigid.shaft_inertia_mg_mm2 < 0.0 {
            shaft_shape
        } else {
            scaled_to(&shaft_shape, f.rigid.shaft_inertia_mg_mm2)
        };

        // Two plates R × R/A_r × sheet, from the axis out to ±R, pitched by α about their span;
        // the second is the first turned half a turn about the spin axis.
        let a = &f.aero;
        let chord = a.wing_length_mm / a.aspect_ratio;
        let plate_mass = f.flywheel.assembly_mass_mg / f64::from(a.wing_count);
        let half = DVec3::new(
            0.5 * a.wing_length_mm,
            0.5 * chord,
            0.5 * f.flywheel.sheet_thickness_mm,
        );
        let volume = 8.0 * half.x * half.y * half.z;
        let plate = MassProperties::from_cuboid(plate_mass / volume, half);
        let pitch = DQuat::from_rotation_x(a.angle_of_attack_deg.to_radians());
        let mut wing_parts = MassProperties::default();
        for k in 0..a.wing_count {
            let turn = DQuat::from_rotation_z(2.0 * PI * f64::from(k) / f64::from(a.wing_count));
            let pose = Pose::from_parts(turn * DVec3::new(half.x, 0.0, 0.0), turn * pitch);
            wing_parts += plate.transform_by(&pose);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;

    #[test]
    fn inertias_match_the_reduced_model_and_shapes() {
        let robot = Robot::load("calibrated", &[]).unwrap();
        let b = BodyInertias::new(&robot.file, &robot.laws);
        assert!((b.izz[0] - robot.laws.i_coil).abs() < 1e-9 * robot.laws.i_coil);
        assert!((b.izz[2] - robot.laws.i_wing).abs() < 1e-9 * robot.laws.i_wing);
        assert!((b.izz[1] - robot.file.rigid.shaft_inertia_mg_mm2).abs() < 1e-12);
        // The shapes: two 13 mg coils at 4 mm give 2·13·16 = 416, plus each coil's own inertia
        // about a transverse axis, m(3(r_i² + r_o²) + h²)/12 = 10.6, plus the ring's
        // ½·1·(1.4² + 2²) = 3.0: 440.1.
        assert!(
            (b.rotor_shape_izz - 440.15).abs() < 0.01,
            "{}",
            b.rotor_shape_izz
        );
        // Two 23.5 mg plates 20 mm long from the axis: (1/3)·47·400 ≈ 6267 (plus chord terms).
        assert!((b.wings_shape_izz - 47.0 * 400.0 / 3.0).abs() < 150.0);
        let shape = Robot::load("calibrated", &["rigid.shaft_inertia_mg_mm2=-1".into()]).unwrap();
        let b = BodyInertias::new(&shape.file, &shape.laws);
        // Solid cylinder: ½·7·1.4² = 6.86.
        assert!((b.izz[1] - 6.86).abs() < 1e-9);
    }
}
