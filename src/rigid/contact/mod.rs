//! The ratchet of §II-E as a mechanism resolved by rapier contacts (`ratchet.kind = "contact"`).
//!
//! **Ring** (on the coil rotor): the inner sawtooth of the one part geometry
//! ([`crate::geometry::RatchetProfile`]): straight steep and gentle faces between hills and
//! valleys, each face one cuboid slab whose inner face is the drawn face, `contact.ring_backing_mm`
//! deep, all slabs of a kind (steep, gentle) gathered in one compound collider (ball–cuboid
//! contacts are closed-form, and two compounds keep the broad phase small: the contact spike's
//! cheapest safe layout, DESIGN §7).
//!
//! **Beams** (on the inner shaft): each of `ratchet.beams` Kapton cantilevers as a
//! pseudo-rigid-body model (Howell 2001, §5.2): a rigid link of length γL on a revolute pin at
//! (1 − γ)L from the root, a torsion spring K = γ·K_Θ·E·I/L with I = h·t³/12, the link carrying
//! its real mass and inertia, and a ball of `contact.tip_radius_mm` at its tip, the only
//! collider. Root, lean, length and the tip's rest in the valley corner come from
//! [`crate::geometry::part_geometry::BeamGeometry`]. Only tips and teeth collide (collision groups).
//!
//! Per step (called by the rigid model's loop): [`ContactRatchet::apply_beam_springs`] applies
//! −K·δ to each link and +K·δ to the shaft, evaluated at the predicted deflection
//! δ + (N−1)/(2N)·dt·δ̇ (rapier holds a user torque over the N substeps of a step; evaluated
//! there a linear spring's one-step map is area-preserving, DESIGN §7);
//! [`ContactRatchet::begin_step`] records the poses and the shaft assembly's angular momentum;
//! rapier steps; [`ContactRatchet::measure`] reads deflections, contact forces and torques,
//! overlaps, the work the ring's contact forces did, what the contacts dissipated, and the
//! tunnelling counter.
//!
//! Units: mm, mg, ms, rad (mN, µN·m, µJ). Spin axis +z; the ring drives the shaft when it turns
//! +θ relative to it.
//!
//! The mechanism's numbers and the refused settings are in `mechanism.rs`.

mod events;
mod measure;
mod mechanism;
#[cfg(test)]
mod quasi_static_tests;

pub use self::events::EventDetector;
pub use self::mechanism::{
    check_settings, integration_parameters, Mechanism, HEAVY_SHAFT_MAX_SUBSTEP_US,
    HEAVY_SHAFT_MG_MM2, MAX_BEAM_OMEGA_DT, MAX_TIP_SPEED_MM_PER_MS, MIN_CONTACT_FREQUENCY_PER_MS,
    MIN_SWEEPS_PER_10_US,
};

use super::error::RigidError;
use crate::geometry::PartGeometry;
use crate::params::{fmt_value, RobotFile};
use glam::{DQuat, DVec2, DVec3};
use rapier3d_f64::prelude::*;
use std::f64::consts::{PI, TAU};

/// Collision-group bit of the ring's colliders.
const RING_GROUP: u32 = 1 << 30;
/// Collision-group bit of the tips.
const TIP_GROUP: u32 = 1 << 31;
/// Tag in the ring colliders' user data ("SPINWING").
const TAG: u128 = 0x5350_494e_5749_4e47;

/// The state of one beam after a step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BeamState {
    /// Deflection of the link from its rest angle, rad (> 0 turns it in +θ about its pivot).
    pub deflection_rad: f64,
    /// Tip's normal contact force, summed over its contacts, mN.
    pub normal_force_mn: f64,
    /// Magnitude of the resultant contact force on the tip (normal + friction), mN: unlike the
    /// normal-force sum it does not depend on how the solver splits a tip's squeeze between the
    /// two faces of its valley.
    pub force_mn: f64,
    /// The tip touched the ring during the step (a contact carried impulse).
    pub in_contact: bool,
    /// Torque of the ring's contact forces on this tip about the spin axis, µN·m (> 0 drives).
    pub tip_torque_unm: f64,
    /// Overlap of the tip ball with the ring's teeth after the step, mm (0 when clear).
    pub overlap_mm: f64,
    /// Contact point on the tip (world frame), mm, where it touched.
    pub contact_point: [f64; 3],
    /// Direction of the resultant force on the tip (world frame, unit; 0 when free).
    pub force_direction: [f64; 3],
    /// Hill index the tip has settled behind (the tunnelling counter's; it falls by one each
    /// time the tip goes back over a crest).
    pub seat: i64,
}

/// What [`ContactRatchet::measure`] returns for one step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Measurement {
    /// Per beam.
    pub beams: Vec<BeamState>,
    /// Σ tip torques, µN·m.
    pub tip_torque_sum_unm: f64,
    /// Torque the ring delivered to the shaft assembly (shaft + links), from the assembly's
    /// angular momentum change over the step less the user torques on it, µN·m.
    pub transmitted_torque_unm: f64,
    /// Beams whose tip torque exceeds `contact.load_threshold_unm`.
    pub loaded_beams: u32,
    /// Largest tip overlap, mm.
    pub max_overlap_mm: f64,
    /// Tunnelling events in this step (a tip passing a steep face the locking way).
    pub new_tunnelling_events: u32,
    /// Σ ½Kδ² of the beam springs after the step, µJ.
    pub spring_energy_uj: f64,
    /// Kinetic energy of the links after the step, µJ.
    pub link_kinetic_uj: f64,
    /// Work the ring's contact forces did on the tips during the step, measured at the ring
    /// (Σ F·Δx_ring), µJ: the energy the ring gave up through the contacts.
    pub ring_work_uj: f64,
    /// Energy the friction at the tips dissipated during the step (−F_t·Δx_rel), µJ.
    pub friction_dissipation_uj: f64,
}

#[derive(Debug, Clone, Copy)]
struct Beam {
    body: RigidBodyHandle,
    tip: ColliderHandle,
    /// Rest angle of the link relative to the shaft frame, rad.
    rest: f64,
    /// Tip position in the link frame.
    tip_local: DVec3,
    /// Unwrapped tip angle in the ring frame, rad; and its last wrapped value.
    psi: f64,
    psi_wrapped: f64,
    /// Hill index the tip last settled behind (see the tunnelling counter).
    seat: i64,
}

/// The mechanism built into a rapier world.
#[derive(Debug, Clone)]
pub struct ContactRatchet {
    mechanism: Mechanism,
    load_threshold_unm: f64,
    tip_radius_mm: f64,
    profile: crate::geometry::RatchetProfile,
    rotor: RigidBodyHandle,
    shaft: RigidBodyHandle,
    beams: Vec<Beam>,
    l_pre: Option<f64>,
    /// Poses at `begin_step`: rotor, then links.
    poses_pre: Vec<Pose>,
    tunnelling: u64,
    meas: Measurement,
}

/// Spin angle of a rotation about z, rad, in (−π, π].
fn spin_angle(q: DQuat) -> f64 {
    2.0 * q.z.atan2(q.w)
}

/// Wraps to (−π, π].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > PI {
        w - TAU
    } else {
        w
    }
}

/// Angular momentum of a body about the world z axis (through the origin), mg·mm²/ms.
fn angular_momentum_z(rb: &RigidBody) -> f64 {
    let mp = rb.mass_properties().local_mprops;
    let rot = *rb.rotation() * mp.principal_inertia_local_frame;
    let w_local = rot.inverse() * rb.angvel();
    let l_spin = rot * (mp.principal_inertia() * w_local);
    let c = rb.center_of_mass();
    let v = rb.linvel();
    l_spin.z + mp.mass() * (c.x * v.y - c.y * v.x)
}

/// Kinetic energy of a body, µJ.
fn kinetic_energy(rb: &RigidBody) -> f64 {
    let mp = rb.mass_properties().local_mprops;
    let rot = *rb.rotation() * mp.principal_inertia_local_frame;
    let w_local = rot.inverse() * rb.angvel();
    let v = rb.linvel();
    0.5 * mp.mass() * v.length_squared() + 0.5 * (mp.principal_inertia() * w_local).dot(w_local)
}

/// rapier's deterministic contact tangent (Pixar's branchless basis), as its solver builds it.
fn orthonormal_vector(v: DVec3) -> DVec3 {
    let sign = 1.0_f64.copysign(v.z);
    let a = -1.0 / (sign + v.z);
    let b = v.x * v.y * a;
    DVec3::new(b, sign + v.y * v.y * a, -v.y)
}

/// The shaft's pose and motion when the beams are built (each link starts with it).
struct ShaftMotion {
    pose: Pose,
    angvel: DVec3,
    linvel: DVec3,
    com: DVec3,
}

/// The ring's colliders on `rotor`: one slab per tooth face, gathered by kind (steep, gentle)
/// into two compounds with their own friction.
fn insert_ring(
    world: &mut PhysicsWorld,
    rotor: RigidBodyHandle,
    c: &crate::params::ContactParams,
    g: &PartGeometry,
) {
    let p = g.ring.profile;
    let pitch = p.pitch();
    let [hill, valley, next_hill] = p.pitch_corners();
    let span = g.ring.span;
    let (z_a, z_b) = (PartGeometry::z(span.low), PartGeometry::z(span.high));
    let z_mid = 0.5 * (z_a + z_b);
    let half_height = 0.5 * (z_a - z_b).abs();
    let backing = c.ring_backing_mm;
    let mut faces: [Vec<(Pose, SharedShape)>; 2] = [Vec::new(), Vec::new()];
    for k in 0..p.teeth {
        let turn = DVec2::from_angle(p.phase + f64::from(k) * pitch);
        for (kind, (a, b)) in [(hill, valley), (valley, next_hill)]
            .into_iter()
            .enumerate()
        {
            let (pa, pb) = (turn.rotate(a), turn.rotate(b));
            let t = (pb - pa).normalize();
            // Outward (into the ring's material) normal of the face.
            let mut n = DVec2::new(-t.y, t.x);
            if n.dot(pa) < 0.0 {
                n = -n;
            }
            let centre = 0.5 * (pa + pb) + n * (0.5 * backing);
            let pose = Pose::from_parts(
                DVec3::new(centre.x, centre.y, z_mid),
                DQuat::from_rotation_z(t.y.atan2(t.x)),
            );
            let shape = SharedShape::cuboid(0.5 * (pb - pa).length(), 0.5 * backing, half_height);
            faces[kind].push((pose, shape));
        }
    }
    let ring_groups = InteractionGroups::new(
        Group::from_bits_truncate(RING_GROUP),
        Group::from_bits_truncate(TIP_GROUP),
        InteractionTestMode::And,
    );
    // The colliders sit in the rotor's frame at rest (the robot frame): give them the
    // rotor's current turn back.
    let unturn = Pose::from_parts(DVec3::ZERO, DQuat::IDENTITY);
    for (kind, (parts, mu)) in [
        (std::mem::take(&mut faces[0]), c.friction_steep),
        (std::mem::take(&mut faces[1]), c.friction_gentle),
    ]
    .into_iter()
    .enumerate()
    {
        let collider = ColliderBuilder::new(SharedShape::compound(parts))
            .position(unturn)
            .density(0.0)
            .friction(mu)
            .friction_combine_rule(CoefficientCombineRule::Multiply)
            .restitution(c.restitution)
            .restitution_combine_rule(CoefficientCombineRule::Multiply)
            .collision_groups(ring_groups)
            .user_data((TAG << 64) | kind as u128)
            .build();
        world
            .colliders
            .insert_with_parent(collider, rotor, &mut world.bodies);
    }
}

/// The beams on `shaft`: each a link body pinned at its pivot with a tip ball, bent from its
/// rest direction just clear of the teeth at `ring_minus_shaft`, moving with the shaft.
fn insert_beams(
    world: &mut PhysicsWorld,
    shaft: RigidBodyHandle,
    f: &RobotFile,
    g: &PartGeometry,
    mechanism: &Mechanism,
    ring_minus_shaft: f64,
    m: &ShaftMotion,
) -> Result<Vec<Beam>, RigidError> {
    let c = &f.contact;
    let tip_groups = InteractionGroups::new(
        Group::from_bits_truncate(TIP_GROUP),
        Group::from_bits_truncate(RING_GROUP),
        InteractionTestMode::And,
    );
    let b = &g.beams;
    let l = mechanism.link_length_mm;
    let p = g.ring.profile;
    let pitch = p.pitch();
    let (shaft_pose, shaft_w, shaft_v, shaft_com) = (m.pose, m.angvel, m.linvel, m.com);
    let half = DVec3::new(0.5 * l, 0.5 * b.thickness, 0.5 * b.height);
    let link_mp = MassProperties::from_cuboid(c.density_mg_per_mm3, half);
    let z_beams = PartGeometry::z(b.center);
    let mut beams = Vec::with_capacity(b.count as usize);
    for i in 0..b.count {
        let delta = g
            .clear_deflection(i, ring_minus_shaft)
            .ok_or_else(|| RigidError::Invalid {
                key: "ratchet.beam_lean_deg".into(),
                value: fmt_value(f.ratchet.beam_lean_deg),
                reason: format!("beam {i} cannot bend clear of the ring's teeth"),
            })?;
        let rest = b.rest_direction(i);
        let pivot = b.pivot(i);
        let ang = rest + delta;
        let com_shaft = pivot + DVec2::from_angle(ang) * (0.5 * l);
        let com_world = shaft_pose.transform_point(DVec3::new(com_shaft.x, com_shaft.y, z_beams));
        let rot_world = shaft_pose.rotation * DQuat::from_rotation_z(ang);
        let v = shaft_v + shaft_w.cross(com_world - shaft_com);
        let rb = RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(com_world, rot_world))
            .additional_mass_properties(link_mp)
            .linvel(v)
            .angvel(shaft_w)
            .can_sleep(false)
            .build();
        let h = world.bodies.insert(rb);
        let tip_local = DVec3::new(0.5 * l, 0.0, 0.0);
        let tip = ColliderBuilder::ball(c.tip_radius_mm)
            .translation(tip_local)
            .density(0.0)
            .friction(1.0)
            .restitution(1.0)
            .collision_groups(tip_groups)
            .build();
        let tip = world
            .colliders
            .insert_with_parent(tip, h, &mut world.bodies);
        let joint = RevoluteJointBuilder::new(DVec3::Z)
            .local_anchor1(DVec3::new(pivot.x, pivot.y, z_beams))
            .local_anchor2(DVec3::new(-0.5 * l, 0.0, 0.0))
            .contacts_enabled(false)
            .build();
        world.impulse_joints.insert(shaft, h, joint, true);
        // Where the tip is among the teeth (ring frame), for the tunnelling counter.
        let tip_ring = DVec2::from_angle(-ring_minus_shaft).rotate(b.tip(i, delta));
        let psi = tip_ring.y.atan2(tip_ring.x);
        let x = (psi - p.phase) / pitch;
        beams.push(Beam {
            body: h,
            tip,
            rest,
            tip_local,
            psi,
            psi_wrapped: psi,
            seat: x.floor() as i64,
        });
    }
    Ok(beams)
}

impl ContactRatchet {
    /// Builds the ring's colliders on `rotor` and the beams (bodies, pins, tip balls) on `shaft`,
    /// both bodies spinning about z through the origin. Tips off a valley (the ring turned from
    /// the shaft by other than whole catch pitches) are bent towards the axis just clear of the
    /// slope they are on. Links start with the shaft's motion.
    pub fn build(
        world: &mut PhysicsWorld,
        rotor: RigidBodyHandle,
        shaft: RigidBodyHandle,
        f: &RobotFile,
        g: &PartGeometry,
        mechanism: Mechanism,
    ) -> Result<Self, RigidError> {
        let c = &f.contact;
        let missing = || RigidError::Invalid {
            key: "ratchet.kind".into(),
            value: "contact".into(),
            reason: "the rotor or shaft body is missing from the scene".into(),
        };
        let rotor_rb = world.bodies.get(rotor).ok_or_else(missing)?;
        let shaft_rb = world.bodies.get(shaft).ok_or_else(missing)?;
        let ring_angle = spin_angle(rotor_rb.position().rotation);
        let shaft_pose = *shaft_rb.position();
        let shaft_angle = spin_angle(shaft_pose.rotation);
        let (shaft_w, shaft_v, shaft_com) = (
            shaft_rb.angvel(),
            shaft_rb.linvel(),
            shaft_rb.center_of_mass(),
        );
        let p = g.ring.profile;
        insert_ring(world, rotor, c, g);
        let ring_minus_shaft = wrap(ring_angle - shaft_angle);
        let moving = ShaftMotion {
            pose: shaft_pose,
            angvel: shaft_w,
            linvel: shaft_v,
            com: shaft_com,
        };
        let beams = insert_beams(world, shaft, f, g, &mechanism, ring_minus_shaft, &moving)?;
        Ok(Self {
            mechanism,
            load_threshold_unm: c.load_threshold_unm,
            tip_radius_mm: c.tip_radius_mm,
            profile: p,
            rotor,
            shaft,
            beams,
            l_pre: None,
            poses_pre: Vec::new(),
            tunnelling: 0,
            meas: Measurement::default(),
        })
    }

    /// The mechanism's derived numbers.
    #[must_use]
    pub fn mechanism(&self) -> &Mechanism {
        &self.mechanism
    }

    /// Tunnelling events so far.
    #[must_use]
    pub fn tunnelling_events(&self) -> u64 {
        self.tunnelling
    }

    /// The beams' link bodies.
    #[must_use]
    pub fn link_bodies(&self) -> Vec<RigidBodyHandle> {
        self.beams.iter().map(|b| b.body).collect()
    }

    fn deflection(&self, world: &PhysicsWorld, b: &Beam) -> f64 {
        let (Some(s), Some(l)) = (world.bodies.get(self.shaft), world.bodies.get(b.body)) else {
            return f64::NAN;
        };
        let rel = s.rotation().inverse() * *l.rotation();
        wrap(spin_angle(rel) - b.rest)
    }

    fn deflection_rate(&self, world: &PhysicsWorld, b: &Beam) -> f64 {
        let (Some(s), Some(l)) = (world.bodies.get(self.shaft), world.bodies.get(b.body)) else {
            return f64::NAN;
        };
        l.angvel().z - s.angvel().z
    }

    /// Applies the beam springs −K·δ (link) and +K·δ (shaft) at the predicted deflection
    /// δ + α·dt·δ̇, α = (N−1)/(2N); resets the links' user torques first and adds to the
    /// shaft's (reset it before). Returns the springs' stored energy, µJ.
    pub fn apply_beam_springs(&self, world: &mut PhysicsWorld, alpha: f64) -> f64 {
        let k = self.mechanism.k_beam;
        let dt = world.integration_parameters.dt;
        let mut energy = 0.0;
        let mut on_shaft = 0.0;
        for b in &self.beams {
            let delta = self.deflection(world, b);
            if !delta.is_finite() {
                continue;
            }
            energy += 0.5 * k * delta * delta;
            let tau = -k * (delta + alpha * dt * self.deflection_rate(world, b));
            on_shaft -= tau;
            if let Some(rb) = world.bodies.get_mut(b.body) {
                rb.reset_torques(false);
                rb.add_torque(DVec3::Z * tau, false);
            }
        }
        if let Some(rb) = world.bodies.get_mut(self.shaft) {
            rb.add_torque(DVec3::Z * on_shaft, false);
        }
        energy
    }

    /// Angular momentum of the shaft assembly (shaft + links) about z, mg·mm²/ms.
    fn assembly_momentum(&self, world: &PhysicsWorld) -> f64 {
        let mut l = world.bodies.get(self.shaft).map_or(0.0, angular_momentum_z);
        for b in &self.beams {
            l += world.bodies.get(b.body).map_or(0.0, angular_momentum_z);
        }
        l
    }

    /// Records the poses and the shaft assembly's angular momentum (less the impulse its user
    /// torques will add): call after every torque is applied, right before the step.
    pub fn begin_step(&mut self, world: &PhysicsWorld) {
        let mut tau = world
            .bodies
            .get(self.shaft)
            .map_or(0.0, |b| b.user_torque().z);
        for b in &self.beams {
            tau += world.bodies.get(b.body).map_or(0.0, |b| b.user_torque().z);
        }
        self.l_pre = Some(self.assembly_momentum(world) + tau * world.integration_parameters.dt);
        self.poses_pre.clear();
        let pose = |h: RigidBodyHandle| {
            world
                .bodies
                .get(h)
                .map_or(Pose::identity(), |b| *b.position())
        };
        self.poses_pre.push(pose(self.rotor));
        for b in &self.beams {
            self.poses_pre.push(pose(b.body));
        }
    }
}
