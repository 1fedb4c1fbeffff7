//! The one description of the robot's parts: every part's dimensions and placement, in one frame,
//! computed once from the robot file. The rigid bodies' mass properties (and, with the contact
//! ratchet, their colliders) and the meshes are both built from it, so what is simulated is what
//! is drawn.
//!
//! # The frame
//! One frame for everything, the robot at rest (every body at angle 0): the spin axis is +z and
//! points **down** the robot, from the wings towards the support base. A positive rotation about
//! +z is therefore anticlockwise seen from below — the wings' drive sense (§II) and the sign of
//! every angle in [`crate::trace::Sample`]. Gravity, for a robot standing on its base, is +z.
//! Parts are stacked along the axis by their *height* h above the bottom face of the support
//! base (mm); a point at height h has z = −h ([`PartGeometry::point`] is the one conversion). The
//! coil sits at angle 0 on the +x axis, in the magnet's field at its neutral position (§II-B: y = 0).

mod layout;

use self::layout::{seated_profile, steel_spring, stop_geometry, titanium_spring, Heights};
use std::f64::consts::PI;

use glam::{DVec2, DVec3};

pub use super::dimensions::{
    ArmGeometry, BaseGeometry, BeamGeometry, CoilGeometry, HubGeometry, JointGeometry,
    RingGeometry, ShaftGeometry, Span, SpringGeometry, StopGeometry, WingGeometry,
};
pub use super::ratchet_profile::RatchetProfile;
use crate::params::RobotFile;

/// Gap between parts that turn against each other, mm (chosen: 0.05, so the drawing shows them
/// apart; the shaft sits this far above the ring's lower face).
pub const GAP_MM: f64 = 0.05;

/// Every part's dimensions and placement (see the module's frame).
#[derive(Debug, Clone, PartialEq)]
pub struct PartGeometry {
    /// Support base, magnet and holder.
    pub base: BaseGeometry,
    /// Rods and tubes of the revolute joints.
    pub joints: JointGeometry,
    /// Titanium spring between the base and the coil rotor (Table I).
    pub titanium: SpringGeometry,
    /// Coil and dead coil.
    pub coil: CoilGeometry,
    /// Arms from the ring to the coils.
    pub arms: ArmGeometry,
    /// The ratchet's ring.
    pub ring: RingGeometry,
    /// The ratchet's inner shaft.
    pub shaft: ShaftGeometry,
    /// The Kapton beams.
    pub beams: BeamGeometry,
    /// Steel spring between the shaft and the wing hub (Table II).
    pub steel: SpringGeometry,
    /// The wing hub.
    pub hub: HubGeometry,
    /// The wings.
    pub wings: WingGeometry,
}

impl PartGeometry {
    /// Lays out every part from a checked robot file, bottom to top.
    #[must_use]
    pub fn new(f: &RobotFile) -> Self {
        let g = &f.geometry;
        let r = &f.ratchet;
        let tube_outer = 0.5 * g.kapton_tube_outer_diameter_mm;
        let hole = tube_outer + GAP_MM;

        let h = Heights::of(f);
        let (base_span, ring_span, shaft_span, hub_span) = (h.base, h.ring, h.shaft, h.hub);
        let ring_middle = ring_span.middle();

        let ring_radius = 0.5 * r.ring_outer_diameter_mm;
        let shaft_radius = 0.5 * r.shaft_diameter_mm;
        let titanium = titanium_spring(f, &h, ring_radius, hole);
        let steel = steel_spring(f, &h, hole);

        let (profile, lean, beam_length) = seated_profile(f, shaft_radius);
        let (tip_radius, clearance) = (f.contact.tip_radius_mm, f.contact.tip_clearance_mm);

        // The arms reach from inside the ring's rim into the coils' windings.
        let arm_inner = ring_radius - 0.1;
        let arm_outer = f.coil.arm_radius_mm - 0.5 * f.coil.outer_diameter_mm + 0.1;
        let a = &f.aero;
        let hub_radius = 0.5 * g.wing_hub_diameter_mm;
        let rod_radius = 0.5 * g.cf_rod_diameter_mm;
        let tube_length = g.kapton_tube_length_mm;
        Self {
            base: BaseGeometry {
                half_side: 0.5 * g.base_side_mm,
                wall: g.base_wall_thickness_mm,
                span: base_span,
                magnet_radius: 0.5 * f.magnet.diameter_mm,
                magnet_length: f.magnet.height_mm,
                post_angle: g.magnet_post_angle_deg.to_radians(),
                holder_radius: 0.5 * g.magnet_holder_diameter_mm,
                stop: stop_geometry(f, arm_inner, arm_outer, base_span.high, ring_middle),
            },
            joints: JointGeometry {
                rod_radius,
                lower_rod: Span {
                    low: g.base_wall_thickness_mm,
                    high: shaft_span.low + 0.2,
                },
                upper_rod: Span {
                    low: shaft_span.high - 0.1,
                    high: hub_span.middle(),
                },
                tube_inner_radius: 0.5 * g.kapton_tube_inner_diameter_mm,
                tube_outer_radius: tube_outer,
                lower_tube: Span::from_low(shaft_span.low + 0.2 - tube_length, tube_length),
                upper_tube: Span::from_low(shaft_span.high - 0.2, tube_length),
            },
            titanium,
            coil: CoilGeometry {
                arc_radius: f.coil.arm_radius_mm,
                inner_radius: 0.5 * f.coil.inner_diameter_mm,
                outer_radius: 0.5 * f.coil.outer_diameter_mm,
                length: f.coil.height_mm,
                center: ring_middle,
                angles: [0.0, PI],
            },
            arms: ArmGeometry {
                r_inner: arm_inner,
                r_outer: arm_outer,
                width: g.arm_width_mm,
                thickness: g.arm_thickness_mm,
                center: ring_middle,
            },
            ring: RingGeometry {
                span: ring_span,
                outer_radius: ring_radius,
                profile,
            },
            shaft: ShaftGeometry {
                radius: shaft_radius,
                span: shaft_span,
            },
            beams: BeamGeometry {
                count: r.beams,
                root_radius: shaft_radius,
                lean,
                length: beam_length,
                thickness: r.beam_thickness_mm,
                height: r.beam_height_mm,
                center: ring_middle,
                tip_radius,
                clearance,
                prbm_gamma: f.contact.prbm_gamma,
                slot_depth: 0.05,
            },
            steel,
            hub: HubGeometry {
                radius: hub_radius,
                span: hub_span,
            },
            wings: WingGeometry {
                count: a.wing_count,
                root_radius: g.wing_root_radius_mm.max(hub_radius),
                tip_radius: a.wing_length_mm,
                chord: a.wing_length_mm / a.aspect_ratio,
                thickness: f.flywheel.sheet_thickness_mm,
                pitch: a.angle_of_attack_deg.to_radians(),
                center: hub_span.middle(),
                spar_half_width: 0.3,
            },
        }
    }

    /// The point at radius `r`, angle `angle` about the spin axis and height `h` (mm, rad): the
    /// one place a height becomes a z.
    #[must_use]
    pub fn point(r: f64, angle: f64, h: f64) -> DVec3 {
        DVec3::new(r * angle.cos(), r * angle.sin(), -h)
    }

    /// The z of height `h`.
    #[must_use]
    pub fn z(h: f64) -> f64 {
        -h
    }

    /// How many times a turn some beam meets a valley: the catch positions of a toothed ratchet,
    /// lcm(beams, teeth). With B beams every 2π/B and T teeth every 2π/T, a beam sits at a
    /// valley wherever the ring–shaft angle is (j/T − i/B)·2π, i.e. at multiples of
    /// 2π·gcd(B, T)/(B·T) = 2π/lcm(B, T): 10 beams on 20 teeth catch together, every 18°; on 21
    /// teeth one at a time, every 1.7°.
    #[must_use]
    pub fn catches_per_turn(&self) -> u32 {
        let (b, t) = (self.beams.count, self.ring.profile.teeth);
        b / gcd(b, t) * t
    }

    /// The tip of beam `i` at rest, in the shaft's frame, mm.
    #[must_use]
    pub fn beam_tip(&self, i: u32) -> DVec3 {
        let t = self.beams.tip(i, 0.0);
        DVec3::new(t.x, t.y, Self::z(self.beams.center))
    }

    /// The clearance of beam `i`'s tip ball from the ring's teeth, mm (< 0: it overlaps them),
    /// with the link turned `deflection` from rest and the ring turned `ring_minus_shaft` (rad)
    /// ahead of the shaft.
    #[must_use]
    pub fn tip_clearance(&self, i: u32, deflection: f64, ring_minus_shaft: f64) -> f64 {
        let tip = DVec2::from_angle(-ring_minus_shaft).rotate(self.beams.tip(i, deflection));
        self.ring.profile.signed_distance(tip) - self.beams.tip_radius
    }

    /// How far beam `i` must bend towards the axis (rad, in the sense of
    /// [`BeamGeometry::inward`]; 0 if it need not) for its tip ball to clear the teeth by the
    /// resting clearance, the ring turned `ring_minus_shaft` ahead of the shaft: the pose of a
    /// beam pressed onto a slope. `None` if no bend up to 80° clears them.
    #[must_use]
    pub fn clear_deflection(&self, i: u32, ring_minus_shaft: f64) -> Option<f64> {
        let want = 0.5 * self.beams.clearance;
        let clear = |d: f64| self.tip_clearance(i, d, ring_minus_shaft) >= want;
        if clear(0.0) {
            return Some(0.0);
        }
        let inward = self.beams.inward();
        let step = 0.01;
        let mut hi = 0.0;
        while !clear(hi) {
            hi += inward * step;
            if hi.abs() > 1.4 {
                return None;
            }
        }
        let mut lo = hi - inward * step;
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if clear(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    }
}

/// The greatest common divisor of two counts (Euclid's; gcd(a, 0) = a).
#[must_use]
pub fn gcd(mut a: u32, mut b: u32) -> u32 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{read_robot, RobotFile};

    fn geometry() -> PartGeometry {
        let (origin, text) = read_robot("calibrated").unwrap();
        PartGeometry::new(&RobotFile::from_toml(&origin, &text, &[]).unwrap())
    }

    #[test]
    fn beam_tips_rest_in_the_valley_corners_clear_of_both_faces() {
        let g = geometry();
        let p = g.ring.profile;
        for i in 0..g.beams.count {
            let c = g.tip_clearance(i, 0.0, 0.0);
            assert!(
                (c - g.beams.clearance).abs() < 1e-9,
                "beam {i}: clearance {c}"
            );
            let r = g.beam_tip(i).truncate().length();
            assert!(r > p.r_hill && r < p.r_valley, "{r}");
            assert_eq!(g.clear_deflection(i, 0.0), Some(0.0));
        }
        assert!((p.radius_at(p.phase) - p.r_hill).abs() < 1e-12);
        assert!((p.radius_at(p.phase + p.steep * p.pitch()) - p.r_valley).abs() < 1e-9);
        // Half a pitch on, every tip is on a slope and must bend in to clear it.
        for i in 0..g.beams.count {
            let d = g.clear_deflection(i, 0.5 * p.pitch()).unwrap();
            assert!(d * g.beams.inward() > 0.0, "beam {i}: {d}");
            assert!(g.tip_clearance(i, d, 0.5 * p.pitch()) >= 0.49 * g.beams.clearance);
        }
    }

    #[test]
    fn the_profile_is_straight_faces_and_signed_distance_agrees_with_the_radius() {
        let p = geometry().ring.profile;
        let [h, v, h2] = p.pitch_corners();
        for k in 0..200 {
            let phi = p.phase + p.pitch() * (f64::from(k) + 0.5) / 200.0;
            let r = p.radius_at(phi);
            let x = DVec2::from_angle(phi - p.phase) * r;
            // On one of the two straight faces.
            let on = |a: DVec2, b: DVec2| ((x - a).perp_dot(b - a)).abs() < 1e-9;
            assert!(on(h, v) || on(v, h2), "{phi}");
            let at = DVec2::from_angle(phi);
            assert!(p.signed_distance(at * (r - 0.01)) > 0.0);
            assert!(p.signed_distance(at * (r + 0.01)) < 0.0);
            assert!(p.signed_distance(at * r).abs() < 1e-9);
        }
    }

    /// The stop's posts are placed so that parry finds the arm's collider touching the first
    /// post exactly at the stop angle (clear 0.2° before it, overlapping 0.2° past it), for
    /// either arm and either sense; and clear of the ring, coil and titanium spring.
    #[test]
    fn the_arms_meet_the_stop_posts_at_the_stop_angle() {
        use glam::DQuat;
        use parry3d_f64::math::Pose;
        use parry3d_f64::query;
        use parry3d_f64::shape::{Cuboid, Cylinder};
        let g = geometry();
        let (a, st) = (&g.arms, &g.base.stop);
        assert!((st.angle - 30f64.to_radians()).abs() < 1e-12);
        let arm = Cuboid::new(DVec3::new(
            0.5 * (a.r_outer - a.r_inner),
            0.5 * a.width,
            0.5 * a.thickness,
        ));
        let post = Cylinder::new(0.5 * st.span.length(), st.post_radius);
        // Parry's cylinder stands along y: turned onto z, at its polar angle.
        let post_at = |phi: f64| {
            let c = PartGeometry::point(st.radius, phi, st.span.middle());
            Pose::from_parts(c, DQuat::from_rotation_x(0.5 * PI))
        };
        let arm_at = |arm_angle: f64, theta: f64| {
            let turn = DQuat::from_rotation_z(arm_angle + theta);
            let c = PartGeometry::point(0.5 * (a.r_inner + a.r_outer), arm_angle + theta, a.center);
            Pose::from_parts(c, turn)
        };
        let posts = st.post_angles();
        for (arm_angle, plus, minus) in [(0.0, posts[0], posts[1]), (PI, posts[2], posts[3])] {
            for (sign, phi) in [(1.0, plus), (-1.0, minus)] {
                let gap = |deg: f64| {
                    let th = sign * (st.angle + deg.to_radians());
                    query::contact(&arm_at(arm_angle, th), &arm, &post_at(phi), &post, 1.0)
                        .unwrap()
                        .map_or(f64::INFINITY, |c| c.dist)
                };
                assert!(gap(-0.2) > 1e-4, "{arm_angle} {sign}: {}", gap(-0.2));
                // 1 nm: parry's contact of a support-mapped cylinder is iterative.
                assert!(gap(0.0).abs() < 1e-6, "{arm_angle} {sign}: {}", gap(0.0));
                assert!(gap(0.2) < -1e-4, "{arm_angle} {sign}: {}", gap(0.2));
            }
        }
        // Clear of what turns inside and outside them.
        assert!(st.radius - st.post_radius > g.ring.outer_radius);
        assert!(st.radius + st.post_radius < g.coil.arc_radius - g.coil.outer_radius);
        assert!(st.span.low >= g.base.span.high);
    }

    #[test]
    fn the_stack_runs_base_ring_shaft_spring_hub_upwards() {
        let g = geometry();
        assert!(g.base.span.high <= g.titanium.lower_plate.low);
        assert!(g.titanium.upper_plate.high <= g.ring.span.low);
        assert!(g.ring.span.low < g.shaft.span.low);
        assert!(g.shaft.span.high <= g.steel.lower_plate.low);
        assert!(g.steel.upper_plate.high <= g.hub.span.low);
        assert!((g.coil.center - g.ring.span.middle()).abs() < 1e-12);
        // Upwards is −z.
        assert!(
            PartGeometry::point(1.0, 0.0, g.hub.span.high).z < PartGeometry::point(1.0, 0.0, 0.0).z
        );
    }

    #[test]
    fn catch_positions_follow_from_beams_and_teeth() {
        let mut g = geometry();
        assert_eq!(g.catches_per_turn(), 20);
        g.ring.profile.teeth = 21;
        assert_eq!(g.catches_per_turn(), 210);
        g.ring.profile.teeth = 25;
        assert_eq!(g.catches_per_turn(), 50);
        g.beams.count = 6;
        assert_eq!(g.catches_per_turn(), 150);
    }

    #[test]
    fn area_radius_is_between_hill_and_valley() {
        let p = geometry().ring.profile;
        let r = p.area_radius();
        assert!(r > p.r_hill && r < p.r_valley);
        // Numerically: the mean of r² over many points of one pitch.
        let n = 100_000;
        let mean: f64 = (0..n)
            .map(|k| p.radius_at((k as f64 + 0.5) / n as f64 * p.pitch()).powi(2))
            .sum::<f64>()
            / n as f64;
        assert!((mean.sqrt() - r).abs() < 1e-6, "{} vs {r}", mean.sqrt());
    }
}
