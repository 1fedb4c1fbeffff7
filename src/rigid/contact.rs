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

use super::settings::RigidError;
use crate::geometry::PartGeometry;
use crate::params::{fmt_value, RobotFile};
use glam::{DQuat, DVec2, DVec3};
use rapier3d_f64::prelude::*;
use std::f64::consts::{PI, TAU};

/// Fastest tip speed relative to the ring the guards assume, mm/ms: a link snapping off a hill
/// reaches ≈ 13 mm/ms, its normal approach to the next face stays below ≈ 10 mm/ms (measured in
/// the contact spike).
pub const MAX_TIP_SPEED_MM_PER_MS: f64 = 10.0;
/// Smallest contact natural frequency, 1/ms, at which f_wing has converged (spike: 100 → −11 %;
/// 300, 1000 and 3000 within 0.05 % of each other).
pub const MIN_CONTACT_FREQUENCY_PER_MS: f64 = 300.0;
/// PGS sweeps (substeps × PGS iterations) needed per 10 µs (spike: 2 let the tips' valley wedges
/// give way, 641 tunnelling events in 0.5 s; 3 hold at 300/ms contacts but not at 100/ms; 4 hold).
pub const MIN_SWEEPS_PER_10_US: f64 = 4.0;
/// Largest ω_beam·dt: the beam springs are integrated explicitly, stable below 2, accurate below
/// ≈ 0.6 (spike: 20 µs steps tunnelled).
pub const MAX_BEAM_OMEGA_DT: f64 = 0.6;
/// Largest substep for a shaft heavier than [`HEAVY_SHAFT_MG_MM2`], µs (spike: the Table III
/// shaft, 6.86 mg·mm², jams at 10 µs × 4 substeps; 2.5 µs × 4 and 5 µs × 8 agree to 1e-4).
pub const HEAVY_SHAFT_MAX_SUBSTEP_US: f64 = 0.625;
/// A shaft above this inertia, mg·mm², needs the fine substeps of [`HEAVY_SHAFT_MAX_SUBSTEP_US`].
pub const HEAVY_SHAFT_MG_MM2: f64 = 1.0;

/// Collision-group bit of the ring's colliders.
const RING_GROUP: u32 = 1 << 30;
/// Collision-group bit of the tips.
const TIP_GROUP: u32 = 1 << 31;
/// Tag in the ring colliders' user data ("SPINWING").
const TAG: u128 = 0x5350_494e_5749_4e47;

/// The numbers of the mechanism derived from the robot file and the part geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mechanism {
    /// Pseudo-rigid-body spring of each beam, K = γ·K_Θ·E·I/L, µN·m/rad.
    pub k_beam: f64,
    /// Link length γL, mm.
    pub link_length_mm: f64,
    /// Link mass (the beam's Kapton over γL), mg.
    pub link_mass_mg: f64,
    /// Link inertia about its pivot, mg·mm².
    pub link_pivot_inertia: f64,
    /// Beam natural frequency on a fixed shaft, Hz.
    pub beam_frequency_hz: f64,
    /// Euler buckling load of the real cantilever, π²EI/(4L²), mN: the PRBM link is axially rigid
    /// and cannot buckle, so tip forces above this are a limit of the model.
    pub buckling_load_mn: f64,
    /// Tip contact area estimate for a contact-pressure figure: the beam's end face
    /// (thickness × height), mm².
    pub tip_area_mm2: f64,
}

impl Mechanism {
    /// Derives the mechanism and checks that it fits the ring (tip ball in the valley corner,
    /// trailing tips), each failure naming its key.
    pub fn new(f: &RobotFile, g: &PartGeometry) -> Result<Self, RigidError> {
        let c = &f.contact;
        let invalid = |key: &str, value: f64, reason: String| RigidError::Invalid {
            key: key.into(),
            value: fmt_value(value),
            reason,
        };
        let p = g.ring.profile;
        let b = &g.beams;
        if b.lean >= 0.0 {
            return Err(invalid(
                "ratchet.beam_lean_deg",
                f.ratchet.beam_lean_deg,
                "the contact ratchet needs trailing tips (< 0): a tip ahead of its root is pulled \
                 off the steep face (22° from radial) and cannot lock without μ ≳ 3 (DESIGN §7, \
                 contact spike: every tip slipped every stroke); use −55"
                    .into(),
            ));
        }
        let depth = p.r_valley - p.r_hill;
        if c.tip_radius_mm > 0.25 * depth {
            return Err(invalid(
                "contact.tip_radius_mm",
                c.tip_radius_mm,
                format!(
                    "at most a quarter of the tooth depth ({} mm, ratchet.ring_tooth_root − \
                     tip diameters / 2), or the tip ball cannot reach the valley corner",
                    fmt_value(depth)
                ),
            ));
        }
        let d = c.tip_radius_mm + c.tip_clearance_mm;
        match p.seat(d) {
            Some((r, a)) if r > p.r_hill + d && a > 0.0 && a < p.pitch() => {}
            _ => {
                return Err(invalid(
                    "contact.tip_radius_mm",
                    c.tip_radius_mm,
                    "with contact.tip_clearance_mm the tip ball does not fit in the valley corner"
                        .into(),
                ))
            }
        }
        let link = b.link_length();
        if link <= 2.0 * c.tip_radius_mm {
            return Err(invalid(
                "contact.prbm_gamma",
                c.prbm_gamma,
                format!(
                    "the link (γ × beam length {} mm) is shorter than the tip ball",
                    fmt_value(b.length)
                ),
            ));
        }
        let e = c.youngs_modulus_gpa * 1e6; // GPa → mN/mm²
        let second_moment = b.height * b.thickness.powi(3) / 12.0;
        let ei = e * second_moment;
        let k_beam = c.prbm_gamma * c.prbm_k_theta * ei / b.length;
        let link_mass = c.density_mg_per_mm3 * link * b.thickness * b.height;
        let i_pivot = link_mass * (link * link + b.thickness * b.thickness) / 3.0;
        Ok(Self {
            k_beam,
            link_length_mm: link,
            link_mass_mg: link_mass,
            link_pivot_inertia: i_pivot,
            beam_frequency_hz: (k_beam / i_pivot).sqrt() / TAU * 1000.0,
            buckling_load_mn: PI * PI * ei / (4.0 * b.length * b.length),
            tip_area_mm2: b.thickness * b.height,
        })
    }
}

/// rapier's integration parameters for a contact run, from `[contact]`.
#[must_use]
pub fn integration_parameters(f: &RobotFile) -> IntegrationParameters {
    let c = &f.contact;
    let mut ip = IntegrationParameters {
        dt: c.step_us / 1000.0,
        length_unit: 1.0,
        num_solver_iterations: c.substeps as usize,
        num_internal_pgs_iterations: c.pgs_iterations as usize,
        num_internal_stabilization_iterations: c.stabilization_iterations as usize,
        contact_recycling: c.contact_recycling,
        normalized_prediction_distance: c.prediction_distance_mm,
        normalized_allowed_linear_error: 0.001,
        normalized_max_corrective_velocity: 3.0,
        max_ccd_substeps: 0,
        friction_model: FrictionModel::Coulomb,
        ..IntegrationParameters::default()
    };
    ip.contact_softness =
        SpringCoefficients::new(c.contact_frequency_per_ms, c.contact_damping_ratio);
    ip.static_contact_softness = ip.contact_softness;
    ip
}

/// Refuses the settings known to break the contact ratchet (DESIGN §7, the contact spike), each
/// with its key and the fix; `i_shaft` is the shaft's spin inertia, mg·mm².
pub fn check_settings(f: &RobotFile, m: &Mechanism, i_shaft: f64) -> Result<(), RigidError> {
    let c = &f.contact;
    let invalid = |key: &str, value: f64, reason: String| RigidError::Invalid {
        key: key.into(),
        value: fmt_value(value),
        reason,
    };
    let dt = c.step_us / 1000.0;
    if c.contact_frequency_per_ms < MIN_CONTACT_FREQUENCY_PER_MS {
        return Err(invalid(
            "contact.contact_frequency_per_ms",
            c.contact_frequency_per_ms,
            format!(
                "at least {MIN_CONTACT_FREQUENCY_PER_MS}: softer contacts sink the tips 10–30 µm \
                 into the teeth and cut f_wing (100 → −11 %; rapier's default 30 lets them tunnel)"
            ),
        ));
    }
    let need = MAX_TIP_SPEED_MM_PER_MS * dt;
    if c.prediction_distance_mm < need {
        return Err(invalid(
            "contact.prediction_distance_mm",
            c.prediction_distance_mm,
            format!(
                "at least {} mm at contact.step_us = {}: a tip snapping off a hill travels \
                 {MAX_TIP_SPEED_MM_PER_MS} mm/ms × the step, and a contact it has not predicted \
                 is one it tunnels through",
                fmt_value(need),
                fmt_value(c.step_us)
            ),
        ));
    }
    let sweeps = f64::from(c.substeps * c.pgs_iterations);
    let need_sweeps = (MIN_SWEEPS_PER_10_US * c.step_us / 10.0).ceil().max(1.0);
    if sweeps < need_sweeps {
        return Err(invalid(
            "contact.substeps",
            f64::from(c.substeps),
            format!(
                "contact.substeps × contact.pgs_iterations = {sweeps} < {need_sweeps}: the solver \
                 needs {MIN_SWEEPS_PER_10_US} sweeps per 10 µs or the tips' wedges in the valleys \
                 give way under load (tunnelling); raise contact.substeps"
            ),
        ));
    }
    let w = TAU * m.beam_frequency_hz / 1000.0;
    if w * dt > MAX_BEAM_OMEGA_DT {
        return Err(invalid(
            "contact.step_us",
            c.step_us,
            format!(
                "ω_beam·dt = {:.2} > {MAX_BEAM_OMEGA_DT}: the {:.1} kHz beam mode needs a step of \
                 at most {:.2} µs",
                w * dt,
                m.beam_frequency_hz / 1000.0,
                MAX_BEAM_OMEGA_DT / w * 1000.0
            ),
        ));
    }
    let substep_us = c.step_us / f64::from(c.substeps);
    if i_shaft > HEAVY_SHAFT_MG_MM2 && substep_us > HEAVY_SHAFT_MAX_SUBSTEP_US {
        return Err(invalid(
            "contact.substeps",
            f64::from(c.substeps),
            format!(
                "a shaft of {} mg·mm² (rigid.shaft_inertia_mg_mm2) needs substeps of at most \
                 {HEAVY_SHAFT_MAX_SUBSTEP_US} µs (contact.step_us / contact.substeps = {} µs): \
                 at coarser ones the tips jam (the spike's Table III shaft ran at 0.2 rev/s); \
                 e.g. contact.step_us = 5 with contact.substeps = 8",
                fmt_value(i_shaft),
                fmt_value(substep_us)
            ),
        ));
    }
    Ok(())
}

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
        let pitch = p.pitch();
        let [hill, valley, next_hill] = p.pitch_corners();

        // --- ring: one slab per face, gathered by kind into two compounds ---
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
                let shape =
                    SharedShape::cuboid(0.5 * (pb - pa).length(), 0.5 * backing, half_height);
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

        // --- beams ---
        let tip_groups = InteractionGroups::new(
            Group::from_bits_truncate(TIP_GROUP),
            Group::from_bits_truncate(RING_GROUP),
            InteractionTestMode::And,
        );
        let b = &g.beams;
        let l = mechanism.link_length_mm;
        let half = DVec3::new(0.5 * l, 0.5 * b.thickness, 0.5 * b.height);
        let link_mp = MassProperties::from_cuboid(c.density_mg_per_mm3, half);
        let z_beams = PartGeometry::z(b.center);
        let ring_minus_shaft = wrap(ring_angle - shaft_angle);
        let mut beams = Vec::with_capacity(b.count as usize);
        for i in 0..b.count {
            let delta =
                g.clear_deflection(i, ring_minus_shaft)
                    .ok_or_else(|| RigidError::Invalid {
                        key: "ratchet.beam_lean_deg".into(),
                        value: fmt_value(f.ratchet.beam_lean_deg),
                        reason: format!("beam {i} cannot bend clear of the ring's teeth"),
                    })?;
            let rest = b.rest_direction(i);
            let pivot = b.pivot(i);
            let ang = rest + delta;
            let com_shaft = pivot + DVec2::from_angle(ang) * (0.5 * l);
            let com_world =
                shaft_pose.transform_point(DVec3::new(com_shaft.x, com_shaft.y, z_beams));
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

    /// Reads the step's results; call right after the step.
    pub fn measure(&mut self, world: &PhysicsWorld) -> &Measurement {
        let dt = world.integration_parameters.dt;
        let inv_dt = 1.0 / dt;
        let Some(rotor) = world.bodies.get(self.rotor) else {
            return &self.meas;
        };
        let rotor_pose = *rotor.position();
        let k = self.mechanism.k_beam;
        let p = self.profile;
        let pitch = p.pitch();
        let mut m = Measurement {
            beams: Vec::with_capacity(self.beams.len()),
            ..Measurement::default()
        };
        let mut new_events = 0u32;
        let have_pre = self.poses_pre.len() == self.beams.len() + 1;
        for bi in 0..self.beams.len() {
            let b = self.beams[bi];
            let mut st = BeamState {
                deflection_rad: self.deflection(world, &b),
                ..BeamState::default()
            };
            m.spring_energy_uj += 0.5 * k * st.deflection_rad * st.deflection_rad;
            let Some(link) = world.bodies.get(b.body) else {
                m.beams.push(st);
                continue;
            };
            m.link_kinetic_uj += kinetic_energy(link);
            let tip_world = link.position().transform_point(b.tip_local);
            let tr = rotor_pose.inverse_transform_point(tip_world);
            let p2 = DVec2::new(tr.x, tr.y);
            st.overlap_mm = (self.tip_radius_mm - p.signed_distance(p2)).max(0.0);
            // Tunnelling counter: the tip settles behind hill `seat + 1` once it is halfway down
            // that hill's steep face; it tunnels when it goes back over hill `seat` (the crest
            // of the face it locks on) by more than half a steep face.
            let w = p2.y.atan2(p2.x);
            let beam = &mut self.beams[bi];
            beam.psi += wrap(w - beam.psi_wrapped);
            beam.psi_wrapped = w;
            let x = (beam.psi - p.phase) / pitch;
            while x >= (beam.seat + 1) as f64 + 0.5 * p.steep {
                beam.seat += 1;
            }
            while x < beam.seat as f64 - 0.5 * p.steep {
                beam.seat -= 1;
                new_events += 1;
            }
            let mut resultant = DVec3::ZERO;
            let mut point_sum = DVec3::ZERO;
            let mut weight = 0.0;
            for pair in world.narrow_phase.contact_pairs_with(b.tip) {
                let tip_is_1 = pair.collider1 == b.tip;
                let other = if tip_is_1 {
                    pair.collider2
                } else {
                    pair.collider1
                };
                if world
                    .colliders
                    .get(other)
                    .is_none_or(|oc| oc.user_data >> 64 != TAG)
                {
                    continue;
                }
                let sign = if tip_is_1 { 1.0 } else { -1.0 };
                let (Some(c1), Some(c2)) = (
                    world.colliders.get(pair.collider1),
                    world.colliders.get(pair.collider2),
                ) else {
                    continue;
                };
                for man in pair.solver_manifolds() {
                    // Impulse on body 1: λ·dir1 + T0·t1 + T1·t2 with dir1 = −normal; body 2
                    // gets the opposite.
                    let dir1 = -man.data.normal;
                    let t1 = orthonormal_vector(dir1);
                    let t2 = dir1.cross(t1);
                    for pt in &man.points {
                        let lam = pt.data.impulse;
                        let ti = pt.data.tangent_impulse;
                        if lam == 0.0 && ti[0] == 0.0 && ti[1] == 0.0 {
                            continue;
                        }
                        let fn_vec = dir1 * (lam * inv_dt * sign);
                        let ft_vec = (t1 * ti[0] + t2 * ti[1]) * (inv_dt * sign);
                        let force = fn_vec + ft_vec;
                        resultant += force;
                        let at = if tip_is_1 {
                            c1.position().transform_point(pt.local_p1)
                        } else {
                            c2.position().transform_point(pt.local_p2)
                        };
                        point_sum += at * force.length();
                        weight += force.length();
                        st.in_contact |= lam > 0.0;
                        st.normal_force_mn += lam * inv_dt;
                        st.tip_torque_unm += at.x * force.y - at.y * force.x;
                        if have_pre {
                            // Displacements over the step of the material points of tip and
                            // ring now at `at`.
                            let tip_pre = self.poses_pre[bi + 1];
                            let ring_pre = self.poses_pre[0];
                            let dx_tip = at
                                - tip_pre
                                    .transform_point(link.position().inverse_transform_point(at));
                            let dx_ring = at
                                - ring_pre.transform_point(rotor_pose.inverse_transform_point(at));
                            m.friction_dissipation_uj -= ft_vec.dot(dx_tip - dx_ring);
                            // The ring receives −force: the work it does on the tips is
                            // force · dx_ring.
                            m.ring_work_uj += force.dot(dx_ring);
                        }
                    }
                }
            }
            st.force_mn = resultant.length();
            if weight > 0.0 {
                let at = point_sum / weight;
                st.contact_point = [at.x, at.y, at.z];
                let d = resultant / st.force_mn.max(1e-300);
                st.force_direction = [d.x, d.y, d.z];
            }
            if st.tip_torque_unm > self.load_threshold_unm {
                m.loaded_beams += 1;
            }
            m.tip_torque_sum_unm += st.tip_torque_unm;
            m.max_overlap_mm = m.max_overlap_mm.max(st.overlap_mm);
            m.beams.push(st);
        }
        self.tunnelling += u64::from(new_events);
        m.new_tunnelling_events = new_events;
        self.poses_pre.clear();
        m.transmitted_torque_unm = match self.l_pre.take() {
            Some(l0) => (self.assembly_momentum(world) - l0) * inv_dt,
            None => f64::NAN,
        };
        self.meas = m;
        &self.meas
    }
}
