//! The dimensions and placement of each group of parts, as [`super::PartGeometry`] holds them:
//! heights along the spin axis ([`Span`]), the two springs, the coil, arms, ring, shaft, Kapton
//! beams, wings, the fixed parts and the joints.

use std::f64::consts::TAU;

use super::ratchet_profile::RatchetProfile;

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
    /// Lean of each beam from radial, rad: > 0 tip ahead of the root in the drive sense, < 0
    /// trailing.
    pub lean: f64,
    /// Root-to-tip length, mm: the tip ball's centre rests in a valley corner, `clearance` clear
    /// of both faces.
    pub length: f64,
    /// Thickness, mm (§II-E: 13 µm).
    pub thickness: f64,
    /// Height along the spin axis, mm.
    pub height: f64,
    /// Height of their middle, mm (the ring's middle).
    pub center: f64,
    /// Radius of the ball at each tip (the contact ratchet's collider), mm.
    pub tip_radius: f64,
    /// Gap left between a resting tip ball and the faces of its valley, mm.
    pub clearance: f64,
    /// Pseudo-rigid-body factor γ: each beam bends about a pivot (1 − γ)·length from its root.
    pub prbm_gamma: f64,
    /// Depth of the slot each root is glued into, mm (chosen: 0.05).
    pub slot_depth: f64,
}

impl BeamGeometry {
    /// The angle of beam `i`'s root about the spin axis, rad.
    #[must_use]
    pub fn root_angle(&self, i: u32) -> f64 {
        TAU * f64::from(i) / f64::from(self.count)
    }

    /// The direction of beam `i` at rest, rad about the spin axis (root angle + lean).
    #[must_use]
    pub fn rest_direction(&self, i: u32) -> f64 {
        self.root_angle(i) + self.lean
    }

    /// Beam `i`'s root in the shaft's plane (x, y), mm.
    #[must_use]
    pub fn root(&self, i: u32) -> glam::DVec2 {
        glam::DVec2::from_angle(self.root_angle(i)) * self.root_radius
    }

    /// Beam `i`'s pseudo-rigid-body pivot in the shaft's plane, mm.
    #[must_use]
    pub fn pivot(&self, i: u32) -> glam::DVec2 {
        self.root(i)
            + glam::DVec2::from_angle(self.rest_direction(i))
                * ((1.0 - self.prbm_gamma) * self.length)
    }

    /// The link length γ·length (pivot to tip), mm.
    #[must_use]
    pub fn link_length(&self) -> f64 {
        self.prbm_gamma * self.length
    }

    /// The centre of beam `i`'s tip ball in the shaft's plane with its link turned `deflection`
    /// (rad, about the spin axis) from rest, mm.
    #[must_use]
    pub fn tip(&self, i: u32, deflection: f64) -> glam::DVec2 {
        self.pivot(i)
            + glam::DVec2::from_angle(self.rest_direction(i) + deflection) * self.link_length()
    }

    /// Points along beam `i`'s centre line as it is drawn with its link turned `deflection`
    /// (rad): straight from the root to the pivot, then the link to the tip's centre — the
    /// pseudo-rigid-body pose the contact ratchet simulates and the shader draws; `n` ≥ 2 points
    /// on the link. In the shaft's plane, mm.
    #[must_use]
    pub fn centre_line(&self, i: u32, deflection: f64, n: u32) -> Vec<glam::DVec2> {
        let (root, pivot) = (self.root(i), self.pivot(i));
        let n = n.max(2);
        std::iter::once(root)
            .chain((0..n).map(|k| {
                let u = f64::from(k) / f64::from(n - 1);
                pivot
                    + glam::DVec2::from_angle(self.rest_direction(i) + deflection)
                        * (u * self.link_length())
            }))
            .collect()
    }

    /// The sense in which a deflection pulls a tip towards the axis (−1 or +1: the lean's sign).
    #[must_use]
    pub fn inward(&self) -> f64 {
        if self.lean < 0.0 {
            -1.0
        } else {
            1.0
        }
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
    /// The coil's stop (§II-F): posts standing on the base, one either side of each arm, placed
    /// so that an arm's side meets one when the rotor has turned ±`structure.max_coil_angle_deg`.
    pub stop: StopGeometry,
}

/// The posts the arms meet at the coil's stop angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopGeometry {
    /// Whether the robot has a stop (`structure.stop_stiffness` > 0); without one no post is
    /// drawn.
    pub present: bool,
    /// The stop angle θ_stop, rad.
    pub angle: f64,
    /// Radius of each post, mm.
    pub post_radius: f64,
    /// Distance of the posts' axes from the spin axis, mm (the arms' middle).
    pub radius: f64,
    /// Polar angle of the posts' axes: the +θ post of the arm at 0 (the others at −, and at
    /// π ±), rad.
    pub post_angle: f64,
    /// Heights of the posts: from the base's top to above the arms.
    pub span: Span,
}

impl StopGeometry {
    /// The four posts' polar angles, rad: the +θ and −θ posts of the arm at 0, then of the arm
    /// at π.
    #[must_use]
    pub fn post_angles(&self) -> [f64; 4] {
        let a = self.post_angle;
        [a, -a, std::f64::consts::PI + a, std::f64::consts::PI - a]
    }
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
