//! The layout's pieces [`super::PartGeometry::new`] puts together: the parts' heights, the two
//! springs, the ring's profile seated on the beams, and the coil's stop posts.

use super::*;

/// Every part's height span, bottom to top: the base, the titanium spring's plates and beams,
/// the ring (the shaft inside it), the steel spring's and the wing hub.
pub(super) struct Heights {
    pub(super) base: Span,
    pub(super) ti_lower: Span,
    pub(super) ti_beams: Span,
    pub(super) ti_upper: Span,
    pub(super) ring: Span,
    pub(super) shaft: Span,
    pub(super) st_lower: Span,
    pub(super) st_beams: Span,
    pub(super) st_upper: Span,
    pub(super) hub: Span,
}

impl Heights {
    pub(super) fn of(f: &RobotFile) -> Self {
        let (g, r) = (&f.geometry, &f.ratchet);
        let plate = g.spring_plate_thickness_mm;
        let base = Span::from_low(0.0, g.base_height_mm);
        let ti_lower = Span::from_low(base.high, plate);
        let ti_beams = Span::from_low(ti_lower.high, f.titanium_spring.beam_length_mm);
        let ti_upper = Span::from_low(ti_beams.high, plate);
        let ring = Span::from_low(ti_upper.high, r.ring_height_mm);
        let shaft = Span::from_low(ring.low + GAP_MM, r.shaft_height_mm);
        let st_lower = Span::from_low(shaft.high, plate);
        let st_beams = Span::from_low(st_lower.high, f.steel_spring.beam_length_mm);
        let st_upper = Span::from_low(st_beams.high, plate);
        let hub = Span::from_low(st_upper.high, g.wing_hub_height_mm);
        Self {
            base,
            ti_lower,
            ti_beams,
            ti_upper,
            ring,
            shaft,
            st_lower,
            st_beams,
            st_upper,
            hub,
        }
    }
}

/// The titanium spring between the base and the coil rotor; its upper plate carries the ring.
pub(super) fn titanium_spring(
    f: &RobotFile,
    h: &Heights,
    ring_radius: f64,
    hole: f64,
) -> SpringGeometry {
    let g = &f.geometry;
    SpringGeometry {
        beams: f.titanium_spring.beams,
        // Between the coil's arms (which lie at 0 and π): half a beam spacing off.
        first_beam_angle: PI / f64::from(f.titanium_spring.beams),
        beam_radius: g.titanium_beam_radius_mm,
        beam_width: f.titanium_spring.beam_width_mm,
        beam_thickness: f.titanium_spring.beam_thickness_mm,
        lower_plate: h.ti_lower,
        beams_span: h.ti_beams,
        upper_plate: h.ti_upper,
        lower_plate_radius: g.titanium_beam_radius_mm + 0.5 * f.titanium_spring.beam_width_mm + 0.1,
        // The upper plate carries the ring: as wide as it.
        upper_plate_radius: ring_radius,
        hole_radius: hole,
        glued: vec![false; f.titanium_spring.beams as usize],
    }
}

/// The steel spring between the shaft and the wings, its glued beams spread evenly (§II-F).
pub(super) fn steel_spring(f: &RobotFile, h: &Heights, hole: f64) -> SpringGeometry {
    let (g, st) = (&f.geometry, &f.steel_spring);
    let steel_plate = g.steel_beam_radius_mm + 0.5 * st.beam_width_mm + 0.1;
    SpringGeometry {
        beams: st.beams,
        first_beam_angle: 0.0,
        beam_radius: g.steel_beam_radius_mm,
        beam_width: st.beam_width_mm,
        beam_thickness: st.beam_thickness_mm,
        lower_plate: h.st_lower,
        beams_span: h.st_beams,
        upper_plate: h.st_upper,
        lower_plate_radius: steel_plate,
        upper_plate_radius: steel_plate,
        hole_radius: hole,
        glued: (0..st.beams)
            .map(|i| {
                let every = (st.beams / st.glued_beams.max(1)).max(1);
                st.glued_beams > 0 && i % every == 0 && i / every < st.glued_beams
            })
            .collect(),
    }
}

/// The ring's tooth profile, phased so that (ring and shaft at the same angle) beam 0's tip
/// rests in the corner of valley 0, with the beams' lean (rad) and the length (mm) that reaches
/// from the shaft to that seat, clear of both faces.
pub(super) fn seated_profile(f: &RobotFile, shaft_radius: f64) -> (RatchetProfile, f64, f64) {
    let r = &f.ratchet;
    let mut profile = RatchetProfile {
        r_hill: 0.5 * r.ring_tooth_tip_diameter_mm,
        r_valley: 0.5 * r.ring_tooth_root_diameter_mm,
        teeth: r.ring_teeth,
        steep: r.ring_steep_fraction,
        phase: 0.0,
    };
    let lean = r.beam_lean_deg.to_radians();
    let tip_radius = f.contact.tip_radius_mm;
    let clearance = f.contact.tip_clearance_mm;
    let (r_seat, seat_angle) = profile
        .seat(tip_radius + clearance)
        .filter(|(r_s, _)| r_s.is_finite() && *r_s > shaft_radius)
        .unwrap_or((
            profile.r_valley - tip_radius - clearance,
            profile.steep * profile.pitch(),
        ));
    // |R + L·d̂| = r_seat with d̂ at `lean` from radial: L² + 2RL cos λ + R² − r_seat² = 0.
    let c = lean.cos();
    let beam_length = -shaft_radius * c
        + (shaft_radius * shaft_radius * c * c - shaft_radius * shaft_radius + r_seat * r_seat)
            .sqrt();
    let tip_angle = (beam_length * lean.sin()).atan2(shaft_radius + beam_length * c);
    profile.phase = tip_angle - seat_angle;
    (profile, lean, beam_length)
}

/// The coil's stop posts (§II-F): an arm (half width w/2 about its centre line) touches a post
/// of radius ρ whose axis sits at radius r_p and polar angle φ when r_p·sin(φ − θ) = w/2 + ρ, at
/// θ = θ_stop for the φ below; the posts stand from the box (`base_top`) up past the arms.
pub(super) fn stop_geometry(
    f: &RobotFile,
    arm_inner: f64,
    arm_outer: f64,
    base_top: f64,
    ring_middle: f64,
) -> StopGeometry {
    let g = &f.geometry;
    let angle = f.structure.max_coil_angle_deg.to_radians();
    let post_radius = 0.5 * g.stop_post_diameter_mm;
    let radius = 0.5 * (arm_inner + arm_outer);
    let reach = ((0.5 * g.arm_width_mm + post_radius) / radius).min(1.0);
    StopGeometry {
        present: f.structure.stop_stiffness > 0.0,
        angle,
        post_radius,
        radius,
        post_angle: angle + reach.asin(),
        // Up past the arms by two arm thicknesses, so a view from above shows them beside the
        // arms.
        span: Span {
            low: base_top,
            high: ring_middle + 2.5 * g.arm_thickness_mm,
        },
    }
}
