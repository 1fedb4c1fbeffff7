//! The compliant-pawl law against the contact ratchet it stands for: the ring turned slowly
//! against a held shaft (a tooth in 40 ms, ≈ 360 beam periods, so the beams are quasi-static),
//! each tip's contact force read from rapier's contacts and set beside the law's at the same
//! ring–shaft angle.

use super::{ContactRatchet, Mechanism};
use crate::geometry::PartGeometry;
use crate::laws::pawl::{Face, PawlLaw};
use crate::params::{read_robot, RobotFile};
use glam::DVec3;
use rapier3d_f64::prelude::*;

/// The mechanism preset's ring and beams, the ring turned back (φ falling: the tips climb the
/// gentle slopes and ride down the steep faces, the free direction) over `span` rad at `rate`
/// rad/ms from `phi0`; calls `visit(φ, beam states)` after every step.
fn sweep(
    f: &RobotFile,
    g: &PartGeometry,
    phi0: f64,
    rate: f64,
    span: f64,
    mut visit: impl FnMut(f64, &super::Measurement),
) {
    let mut world = PhysicsWorld::new();
    world.gravity = DVec3::ZERO;
    world.integration_parameters = super::integration_parameters(f);
    let dt = world.integration_parameters.dt;
    let mp = MassProperties::from_cylinder(1.0, 0.25, 2.0);
    let rotor = world.bodies.insert(
        RigidBodyBuilder::kinematic_velocity_based()
            .rotation(DVec3::new(0.0, 0.0, phi0))
            .additional_mass_properties(mp)
            .angvel(DVec3::new(0.0, 0.0, -rate))
            .build(),
    );
    let shaft = world.bodies.insert(
        RigidBodyBuilder::fixed()
            .additional_mass_properties(mp)
            .build(),
    );
    let m = Mechanism::new(f, g).unwrap();
    let mut r = ContactRatchet::build(&mut world, rotor, shaft, f, g, m).unwrap();
    let substeps = f64::from(f.contact.substeps.max(1));
    let alpha = (substeps - 1.0) / (2.0 * substeps);
    let steps = (span / rate / dt).round() as u64;
    for n in 0..steps {
        r.apply_beam_springs(&mut world, alpha);
        r.begin_step(&world);
        world.step();
        let phi = phi0 - rate * dt * (n + 1) as f64;
        visit(phi, r.measure(&world));
    }
}

#[test]
fn slowly_driven_tips_feel_the_forces_of_the_compliant_law() {
    //! Tip forces within 5 % of the law's where a tip presses on a face with at least 0.05 mN,
    //! away from a face's ends (a tip passing a hill or a valley corner rings for a few beam
    //! periods there, which the quasi-static law leaves out by construction); and the law's
    //! deflections within 2 mrad of the links'. Measured: median 1.1 %, 99 % of beam-steps
    //! within 2.2 %, the worst 5.2 %, low on a steep face where the tip is nearly wedged: there
    //! the lever of the face's push about the beam's pin is small, so the 0.2 mrad by which
    //! rapier's soft contact (300/ms) lets the tip sink turns into a few % of force. The 99th
    //! percentile is held to 5 % and the worst to 6 % for that reason.
    let (origin, text) = read_robot("mechanism").unwrap();
    let f = RobotFile::from_toml(&origin, &text, &[]).unwrap();
    let g = PartGeometry::new(&f);
    let law = PawlLaw::new(&f, &g).unwrap();
    let pitch = g.ring.profile.pitch();
    // A tooth in 40 ms, starting half a catch period in (every tip on a face or clear).
    let rate = pitch / 40.0;
    let settle = 0.05 * pitch;
    let (mut compared, mut worst_force, mut worst_deflection) = (0u32, 0.0_f64, 0.0_f64);
    let mut errors = Vec::new();
    sweep(
        &f,
        &g,
        0.5 * law.period(),
        rate,
        pitch + settle,
        |phi, m| {
            if phi > 0.5 * law.period() - settle {
                return;
            }
            for (i, b) in m.beams.iter().enumerate() {
                let Some(q) = law.beam(i as u32, phi, -1.0) else {
                    continue;
                };
                // Away from the face's ends: the same face a little either side.
                let same =
                    |d: f64| law.beam(i as u32, phi + d, -1.0).map(|s| s.face) == Some(q.face);
                if q.face == Face::None || !same(0.03 * pitch) || !same(-0.03 * pitch) {
                    continue;
                }
                let want = q.force.length();
                if want < 0.05 {
                    continue;
                }
                let err = (b.force_mn - want).abs() / want;
                errors.push(err);
                worst_force = worst_force.max(err);
                worst_deflection = worst_deflection.max((b.deflection_rad - q.deflection).abs());
                compared += 1;
            }
        },
    );
    errors.sort_by(f64::total_cmp);
    println!(
        "median {:.3} %, 99th percentile {:.3} %",
        100.0 * errors[errors.len() / 2],
        100.0 * errors[errors.len() * 99 / 100]
    );
    println!(
        "{compared} beam-steps compared: worst force error {:.2} %, worst deflection error {:.2} mrad",
        100.0 * worst_force,
        1000.0 * worst_deflection
    );
    assert!(compared > 1000, "too few comparisons: {compared}");
    assert!(
        errors[errors.len() * 99 / 100] < 0.05,
        "99th percentile force error"
    );
    assert!(worst_force < 0.06, "force error {worst_force}");
    assert!(
        worst_deflection < 2e-3,
        "deflection error {worst_deflection}"
    );
}
