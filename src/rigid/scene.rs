//! The rapier scene of the robot: a fixed support base, the three moving bodies on revolute
//! joints about the spin axis, and the ratchet's limit joint between ring and shaft.

use super::bodies::BodyInertias;
use super::ratchet::RatchetLimit;
use super::settings::RigidSettings;
use super::{ROTOR, SHAFT};
use crate::units::STANDARD_GRAVITY_MM_PER_MS2;
use glam::DVec3;
use rapier3d_f64::prelude::*;

/// The rapier scene of the robot, before any step: a fixed support base, the three moving bodies
/// on revolute joints about z, and the ratchet's limit joint between ring and shaft.
pub struct RapierScene {
    /// The world, with the integration parameters the model needs.
    pub world: PhysicsWorld,
    /// Rotor (coil, dead coil and ring), ratchet shaft, wing assembly.
    pub bodies: [RigidBodyHandle; 3],
    /// The ring→shaft limit joint (absent when `RigidSettings::ratchet` is off).
    pub ratchet: Option<ImpulseJointHandle>,
    /// The support base: fixed, or (`flight.mode = "free"`) a dynamic body.
    pub base: RigidBodyHandle,
    /// The free base's joint to the table (absent when clamped): rise and yaw free, drift and
    /// tilt held, the table a limit the base cannot pass below.
    pub table: Option<ImpulseJointHandle>,
}

/// The support base as a free body: its mass properties and the arena's height above the
/// table, mm.
#[derive(Debug, Clone, Copy)]
pub struct FreeBase {
    /// Mass properties in the robot frame.
    pub mass: MassProperties,
    /// How high the base may rise, mm.
    pub arena_mm: f64,
}

impl RapierScene {
    /// Builds the scene with the rotor at `set.initial_coil_angle` and the ratchet in contact.
    /// With `free`, the base is a dynamic body standing on a table (see [`Self::table`]).
    #[must_use]
    pub fn new(
        inertias: &BodyInertias,
        set: &RigidSettings,
        ratchet: &RatchetLimit,
        free: Option<FreeBase>,
    ) -> Self {
        let mut world = PhysicsWorld::new();
        // The robot frame's +z points down the robot.
        world.gravity = DVec3::new(0.0, 0.0, STANDARD_GRAVITY_MM_PER_MS2);
        let ip = &mut world.integration_parameters;
        ip.dt = set.dt_ms;
        // Symplectic Euler: the only setting in which user-torque springs conserve energy
        // (DESIGN §7).
        ip.num_solver_iterations = 1;
        ip.length_unit = 1.0;
        // No colliders, so nothing for CCD to do; 0 also skips its per-body fast-motion checks.
        ip.max_ccd_substeps = 0;

        let (base, table) = match free {
            None => (world.bodies.insert(RigidBodyBuilder::fixed().build()), None),
            Some(free) => {
                let table = world.bodies.insert(RigidBodyBuilder::fixed().build());
                let base = world.bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .additional_mass_properties(free.mass)
                        .can_sleep(false)
                        .build(),
                );
                // Rise (−z, up the robot) and yaw free; +z (into the table) stops at 0.
                let joint = GenericJointBuilder::new(
                    JointAxesMask::LIN_X
                        | JointAxesMask::LIN_Y
                        | JointAxesMask::ANG_X
                        | JointAxesMask::ANG_Y,
                )
                .limits(JointAxis::LinZ, [-free.arena_mm, 0.0])
                .build();
                let j = world.impulse_joints.insert(table, base, joint, true);
                (base, Some(j))
            }
        };
        let dynamic = |mp: MassProperties, angle: f64| {
            RigidBodyBuilder::dynamic()
                .rotation(DVec3::new(0.0, 0.0, angle))
                .additional_mass_properties(mp)
                .can_sleep(false)
                .build()
        };
        let bodies = [
            world
                .bodies
                .insert(dynamic(inertias.rotor, set.initial_coil_angle)),
            world.bodies.insert(dynamic(inertias.shaft, 0.0)),
            world.bodies.insert(dynamic(inertias.wings, 0.0)),
        ];
        for &b in &bodies {
            let joint = RevoluteJointBuilder::new(DVec3::Z).build();
            world.impulse_joints.insert(base, b, joint, true);
        }
        // Ring (on the rotor) → shaft: only the spin axis is constrained, by the moving limit;
        // the base revolutes hold the rest, so the loop has no redundant rows.
        let ratchet = set.ratchet.then(|| {
            let joint = GenericJointBuilder::new(JointAxesMask::empty())
                .local_axis1(DVec3::Z)
                .local_axis2(DVec3::Z)
                .limits(JointAxis::AngX, ratchet.joint_limits())
                .build();
            world
                .impulse_joints
                .insert(bodies[ROTOR], bodies[SHAFT], joint, true)
        });
        Self {
            world,
            bodies,
            ratchet,
            base,
            table,
        }
    }
}
