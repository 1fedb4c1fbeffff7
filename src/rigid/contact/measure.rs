//! What a contact step did: [`ContactRatchet::measure`] reads the beams' deflections, the tips'
//! contact forces and torques, overlaps, the ring's contact work, what the contacts dissipated and
//! the tunnelling counter, right after rapier's step.

use super::{
    kinetic_energy, orthonormal_vector, wrap, BeamState, ContactRatchet, Measurement, TAG,
};
use glam::{DVec2, DVec3};
use rapier3d_f64::prelude::*;

impl ContactRatchet {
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
            let beam = &mut self.beams[bi];
            new_events += advance_seat(beam, p2, &p);
            st.seat = beam.seat;
            let frame = StepFrame {
                rotor_pose,
                inv_dt,
                pre: have_pre.then(|| (self.poses_pre[0], self.poses_pre[bi + 1])),
            };
            let (resultant, point_sum, weight) =
                tip_contacts(world, &b, link, &frame, &mut st, &mut m);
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

/// Moves `beam`'s tip angle on by where its tip is now (`p2`, ring frame) and its seat past
/// every hill it has settled behind; returns the hills it went back over (tunnelling).
fn advance_seat(beam: &mut super::Beam, p2: DVec2, p: &crate::geometry::RatchetProfile) -> u32 {
    let pitch = p.pitch();
    let mut new_events = 0;
    let w = p2.y.atan2(p2.x);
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
    new_events
}

/// The step's frame for a tip's contacts: the ring's pose, 1/dt, and the ring's and the tip's
/// poses before the step (for the work and dissipation), when recorded.
struct StepFrame {
    rotor_pose: Pose,
    inv_dt: f64,
    pre: Option<(Pose, Pose)>,
}

/// Sums the contact impulses on beam `b`'s tip from the ring's faces into its state `st` (force,
/// torque, contact) and the step's ring work and friction dissipation into `m`; returns the
/// resultant force, the force-weighted sum of contact points and the weight.
fn tip_contacts(
    world: &PhysicsWorld,
    b: &super::Beam,
    link: &RigidBody,
    frame: &StepFrame,
    st: &mut BeamState,
    m: &mut Measurement,
) -> (DVec3, DVec3, f64) {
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
                let fn_vec = dir1 * (lam * frame.inv_dt * sign);
                let ft_vec = (t1 * ti[0] + t2 * ti[1]) * (frame.inv_dt * sign);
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
                st.normal_force_mn += lam * frame.inv_dt;
                st.tip_torque_unm += at.x * force.y - at.y * force.x;
                if let Some((ring_pre, tip_pre)) = frame.pre {
                    // Displacements over the step of the material points of tip and
                    // ring now at `at`.
                    let dx_tip =
                        at - tip_pre.transform_point(link.position().inverse_transform_point(at));
                    let dx_ring =
                        at - ring_pre.transform_point(frame.rotor_pose.inverse_transform_point(at));
                    m.friction_dissipation_uj -= ft_vec.dot(dx_tip - dx_ring);
                    // The ring receives −force: the work it does on the tips is
                    // force · dx_ring.
                    m.ring_work_uj += force.dot(dx_ring);
                }
            }
        }
    }
    (resultant, point_sum, weight)
}
