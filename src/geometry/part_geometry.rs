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

use std::f64::consts::{PI, TAU};

use glam::DVec3;

use crate::params::RobotFile;

/// Gap between parts that turn against each other, mm (chosen: 0.05, so the drawing shows them
/// apart; the shaft sits this far above the ring's lower face).
pub const GAP_MM: f64 = 0.05;

/// A range of heights along the spin axis, mm above the base's bottom face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

impl Span {
    /// The span from `low` to `low + length`.
    #[must_use]
    pub fn from_low(low: f64, length: f64) -> Self {
        Self {
            low,
            high: low + length,
        }
    }

    /// Its length, mm.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.high - self.low
    }

    /// Its middle, mm.
    #[must_use]
    pub fn middle(&self) -> f64 {
        0.5 * (self.low + self.high)
    }
}

/// The zig-zag of the ring's inner circumference (§II-E, Fig. 4), in the ring's frame.
///
/// Within each pitch the radius goes from a hill (tooth tip) to a valley (root) across the steep,
/// locking face, then back up to the next hill along a gentle slope. The ring turning in the
/// drive sense relative to the shaft drives a beam tip head-on into a steep face (it locks);
/// turning against it slides the tips up the slopes (free), as §II-E describes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatchetProfile {
    /// Radius of the tooth tips (hills), mm.
    pub r_hill: f64,
    /// Radius of the tooth roots (valleys), mm.
    pub r_valley: f64,
    /// Number of teeth.
    pub teeth: u32,
    /// Share of a pitch taken by the steep face, 0–1.
    pub steep: f64,
}

impl RatchetProfile {
    /// The tooth pitch, rad.
    #[must_use]
    pub fn pitch(&self) -> f64 {
        TAU / f64::from(self.teeth)
    }

    /// Computes the ring's inner radius at ring-frame angle `phi` (rad), mm.
    #[must_use]
    pub fn radius_at(&self, phi: f64) -> f64 {
        let u = (phi / self.pitch()).rem_euclid(1.0);
        if u < self.steep {
            self.r_hill + (self.r_valley - self.r_hill) * (u / self.steep)
        } else {
            self.r_valley + (self.r_hill - self.r_valley) * ((u - self.steep) / (1.0 - self.steep))
        }
    }

    /// The radius of an annulus with the same area as the toothed ring's opening, mm: the inner
    /// radius the ring's mass properties use (√ of the mean of r² over a pitch, exact for the
    /// area).
    #[must_use]
    pub fn area_radius(&self) -> f64 {
        // r(u) is linear on each face, so the mean of r² over a face is (a² + ab + b²)/3.
        let face = (self.r_hill * self.r_hill
            + self.r_hill * self.r_valley
            + self.r_valley * self.r_valley)
            / 3.0;
        face.sqrt()
    }
}

/// A torsion spring of parallel radial beams between two end plates (Tables I and II).
#[derive(Debug, Clone, PartialEq)]
pub struct SpringGeometry {
    /// Number of beams.
    pub beams: u32,
    /// Angle of the first beam about the spin axis, rad (the others follow every 2π/beams).
    pub first_beam_angle: f64,
    /// Radius of the beams' centres, mm.
    pub beam_radius: f64,
    /// Radial width of a beam, mm.
    pub beam_width: f64,
    /// Tangential thickness of a beam, mm.
    pub beam_thickness: f64,
    /// Heights of the lower plate.
    pub lower_plate: Span,
    /// Heights of the beams: the spring twists linearly from the lower to the upper end.
    pub beams_span: Span,
    /// Heights of the upper plate.
    pub upper_plate: Span,
    /// Outer radius of the lower plate, mm.
    pub lower_plate_radius: f64,
    /// Outer radius of the upper plate, mm.
    pub upper_plate_radius: f64,
    /// Radius of the plates' central hole (the rod and tubes pass through), mm.
    pub hole_radius: f64,
    /// Which beams are glued (grounded after fabrication, §II-F), by index.
    pub glued: Vec<bool>,
}

impl SpringGeometry {
    /// The angle of beam `i` about the spin axis, rad.
    #[must_use]
    pub fn beam_angle(&self, i: u32) -> f64 {
        self.first_beam_angle + TAU * f64::from(i) / f64::from(self.beams)
    }
}

/// The coil and its dead twin (§II-B, §II-C): rings of winding on the arc of radius r, each with
/// its axis along the arc's tangent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoilGeometry {
    /// Radius r of the arc the coils move on, mm (§II-B: 4).
    pub arc_radius: f64,
    /// Winding inner radius, mm.
    pub inner_radius: f64,
    /// Winding outer radius, mm.
    pub outer_radius: f64,
    /// Winding length along the coil's axis, mm.
    pub length: f64,
    /// Height of the coils' centres, mm (the ring's middle).
    pub center: f64,
    /// Angles of the driven coil (0) and the dead coil (π), rad.
    pub angles: [f64; 2],
}

/// The two rigid arms from the ring out into the coils (§II-E).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmGeometry {
    /// Inner end, mm from the axis (inside the ring's rim).
    pub r_inner: f64,
    /// Outer end, mm from the axis (inside the coil's winding).
    pub r_outer: f64,
    /// Tangential width, mm.
    pub width: f64,
    /// Axial thickness, mm.
    pub thickness: f64,
    /// Height of their middle, mm.
    pub center: f64,
}

/// The ratchet's ring on the coil rotor (§II-E).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingGeometry {
    /// Heights of the ring.
    pub span: Span,
    /// Outer radius, mm.
    pub outer_radius: f64,
    /// The inner zig-zag.
    pub profile: RatchetProfile,
}

/// The ratchet's inner shaft (§II-E).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftGeometry {
    /// Radius, mm (§II-E: Ø2.8).
    pub radius: f64,
    /// Heights of the shaft.
    pub span: Span,
}

/// The Kapton beams glued into the shaft (§II-E): straight at rest, rooted on the shaft's rim,
/// leaning so their tips rest in the ring's valleys.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamGeometry {
    /// Number of beams (§II-E: 10).
    pub count: u32,
    /// Radius of the roots (the shaft's rim), mm.
    pub root_radius: f64,
    /// Lean of each beam from radial, rad, tip ahead in the drive sense.
    pub lean: f64,
    /// Root-to-tip length, mm: the tip rests `clearance` inside the valleys.
    pub length: f64,
    /// Thickness, mm (§II-E: 13 µm).
    pub thickness: f64,
    /// Height along the spin axis, mm.
    pub height: f64,
    /// Height of their middle, mm (the ring's middle).
    pub center: f64,
    /// Gap left between a resting tip and the valley, mm (chosen: 0.01).
    pub clearance: f64,
    /// Depth of the slot each root is glued into, mm (chosen: 0.05).
    pub slot_depth: f64,
}

impl BeamGeometry {
    /// The angle of beam `i`'s root about the spin axis, rad.
    #[must_use]
    pub fn root_angle(&self, i: u32) -> f64 {
        TAU * f64::from(i) / f64::from(self.count)
    }
}

/// The wings (§II-A, §II-D): flat aluminium plates, pitched at α with the leading edge (the +θ
/// side) raised, so spinning in the drive sense pushes air down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingGeometry {
    /// Number of wings (§II-A: 2).
    pub count: u32,
    /// Where each plate begins, mm from the axis.
    pub root_radius: f64,
    /// The tip, R, mm (§II-A: 20).
    pub tip_radius: f64,
    /// Chord R/A_r, mm.
    pub chord: f64,
    /// Sheet thickness, mm (§II-D: 50 µm).
    pub thickness: f64,
    /// Angle of attack α, rad.
    pub pitch: f64,
    /// Height of the wings' mid-plane, mm.
    pub center: f64,
    /// Half-width of the spar joining each plate to the hub, mm (chosen: 0.3).
    pub spar_half_width: f64,
}

impl WingGeometry {
    /// The angle of wing `k` about the spin axis, rad.
    #[must_use]
    pub fn angle(&self, k: u32) -> f64 {
        TAU * f64::from(k) / f64::from(self.count)
    }
}

/// The fixed parts: support base, magnet and its holder, and the carbon-fibre rods' radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseGeometry {
    /// Half the side of the hollow square box, mm.
    pub half_side: f64,
    /// Wall thickness, mm.
    pub wall: f64,
    /// Heights of the box.
    pub span: Span,
    /// Magnet radius, mm.
    pub magnet_radius: f64,
    /// Magnet length along the arc's tangent, mm.
    pub magnet_length: f64,
    /// Angle of the magnet holder's post, rad.
    pub post_angle: f64,
    /// Radius of the holder's rod and post, mm.
    pub holder_radius: f64,
}

/// The revolute joints (§II-E): carbon-fibre rods in Kapton tubes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointGeometry {
    /// Rod radius, mm.
    pub rod_radius: f64,
    /// Heights of the rod fixed in the base (up into the shaft's lower tube).
    pub lower_rod: Span,
    /// Heights of the rod fixed in the wing hub (down into the shaft's upper tube).
    pub upper_rod: Span,
    /// Tube inner radius, mm.
    pub tube_inner_radius: f64,
    /// Tube outer radius, mm.
    pub tube_outer_radius: f64,
    /// Heights of the tube in the shaft's lower face.
    pub lower_tube: Span,
    /// Heights of the tube in the shaft's upper face.
    pub upper_tube: Span,
}

/// The wing hub.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HubGeometry {
    /// Radius, mm.
    pub radius: f64,
    /// Heights of the hub.
    pub span: Span,
}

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
        let plate = g.spring_plate_thickness_mm;
        let tube_outer = 0.5 * g.kapton_tube_outer_diameter_mm;
        let hole = tube_outer + GAP_MM;

        // Heights, bottom to top.
        let base_span = Span::from_low(0.0, g.base_height_mm);
        let ti_lower = Span::from_low(base_span.high, plate);
        let ti_beams = Span::from_low(ti_lower.high, f.titanium_spring.beam_length_mm);
        let ti_upper = Span::from_low(ti_beams.high, plate);
        let ring_span = Span::from_low(ti_upper.high, r.ring_height_mm);
        let shaft_span = Span::from_low(ring_span.low + GAP_MM, r.shaft_height_mm);
        let st_lower = Span::from_low(shaft_span.high, plate);
        let st_beams = Span::from_low(st_lower.high, f.steel_spring.beam_length_mm);
        let st_upper = Span::from_low(st_beams.high, plate);
        let hub_span = Span::from_low(st_upper.high, g.wing_hub_height_mm);
        let ring_middle = ring_span.middle();

        let ring_radius = 0.5 * r.ring_outer_diameter_mm;
        let shaft_radius = 0.5 * r.shaft_diameter_mm;
        let titanium = SpringGeometry {
            beams: f.titanium_spring.beams,
            // Between the coil's arms (which lie at 0 and π): half a beam spacing off.
            first_beam_angle: PI / f64::from(f.titanium_spring.beams),
            beam_radius: g.titanium_beam_radius_mm,
            beam_width: f.titanium_spring.beam_width_mm,
            beam_thickness: f.titanium_spring.beam_thickness_mm,
            lower_plate: ti_lower,
            beams_span: ti_beams,
            upper_plate: ti_upper,
            lower_plate_radius: g.titanium_beam_radius_mm
                + 0.5 * f.titanium_spring.beam_width_mm
                + 0.1,
            // The upper plate carries the ring: as wide as it.
            upper_plate_radius: ring_radius,
            hole_radius: hole,
            glued: vec![false; f.titanium_spring.beams as usize],
        };
        let st = &f.steel_spring;
        let steel_plate = g.steel_beam_radius_mm + 0.5 * st.beam_width_mm + 0.1;
        let steel = SpringGeometry {
            beams: st.beams,
            first_beam_angle: 0.0,
            beam_radius: g.steel_beam_radius_mm,
            beam_width: st.beam_width_mm,
            beam_thickness: st.beam_thickness_mm,
            lower_plate: st_lower,
            beams_span: st_beams,
            upper_plate: st_upper,
            lower_plate_radius: steel_plate,
            upper_plate_radius: steel_plate,
            hole_radius: hole,
            // §II-F: the glued beams spread evenly round the spring.
            glued: (0..st.beams)
                .map(|i| {
                    let every = (st.beams / st.glued_beams.max(1)).max(1);
                    st.glued_beams > 0 && i % every == 0 && i / every < st.glued_beams
                })
                .collect(),
        };

        let profile = RatchetProfile {
            r_hill: 0.5 * r.ring_tooth_tip_diameter_mm,
            r_valley: 0.5 * r.ring_tooth_root_diameter_mm,
            teeth: r.ring_teeth,
            steep: r.ring_steep_fraction,
        };
        let lean = r.beam_lean_deg.to_radians();
        let clearance = 0.01;
        let r_tip = profile.r_valley - clearance;
        // |R + L·d̂| = r_tip with d̂ at `lean` from radial: L² + 2RL cos λ + R² − r_tip² = 0.
        let c = lean.cos();
        let beam_length = -shaft_radius * c
            + (shaft_radius * shaft_radius * c * c - shaft_radius * shaft_radius + r_tip * r_tip)
                .sqrt();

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
                r_inner: ring_radius - 0.1,
                r_outer: f.coil.arm_radius_mm - 0.5 * f.coil.outer_diameter_mm + 0.1,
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
                clearance,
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
        let gcd = |mut a: u32, mut b: u32| {
            while b != 0 {
                (a, b) = (b, a % b);
            }
            a
        };
        b / gcd(b, t) * t
    }

    /// The tip of beam `i` at rest, in the shaft's frame, mm.
    #[must_use]
    pub fn beam_tip(&self, i: u32) -> DVec3 {
        let b = &self.beams;
        let a = b.root_angle(i);
        let root = Self::point(b.root_radius, a, b.center);
        let dir = DVec3::new((a + b.lean).cos(), (a + b.lean).sin(), 0.0);
        root + b.length * dir
    }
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
    fn beam_tips_rest_in_the_valleys_clear_of_the_hills() {
        let g = geometry();
        let p = g.ring.profile;
        for i in 0..g.beams.count {
            let tip = g.beam_tip(i);
            let r = tip.truncate().length();
            assert!((r - (p.r_valley - g.beams.clearance)).abs() < 1e-12, "{r}");
            assert!(r > p.r_hill);
        }
        assert!((p.radius_at(0.0) - p.r_hill).abs() < 1e-12);
        assert!((p.radius_at(p.steep * p.pitch()) - p.r_valley).abs() < 1e-9);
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
