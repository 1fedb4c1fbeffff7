//! The robot file's mechanism (the titanium and steel springs, the flywheel, the ratchet, the
//! losses, the structure and its stop) and the models' settings (simulation, rigid, contact,
//! part geometry).

use super::{AutoKeyword, RigidStep};
use serde::{Deserialize, Serialize};

/// Titanium torsion spring between the support base and the coil rotor, §II-C, Table I.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TitaniumSpringParams {
    /// Torsional stiffness k_coil, µN·m/rad (§II-C, Table I: 1100).
    pub stiffness: f64,
    /// Rotation before failure, degrees (Table I: 36).
    pub max_rotation_deg: f64,
    /// Parallel beam segments N (Table I: 8).
    pub beams: u32,
    /// Beam length, mm (Table I: 1.83).
    pub beam_length_mm: f64,
    /// Beam width, mm (Table I: 0.4).
    pub beam_width_mm: f64,
    /// Beam thickness, mm (Table I: 0.1).
    pub beam_thickness_mm: f64,
    /// Young's modulus of Ti6Al4V, GPa (§II-C: 114).
    pub youngs_modulus_gpa: f64,
    /// Fatigue strain limit (§II-C: 0.0043).
    pub fatigue_strain: f64,
    /// Density, mg/mm³ (§II-C: 4.5e-3).
    pub density_mg_per_mm3: f64,
    /// Spring mass, mg (Table III: 8).
    pub mass_mg: f64,
}

/// The wings as a flywheel, §II-D.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlywheelParams {
    /// Rotational inertia I_wing of the wing assembly, mg·mm² (§II-D: 5333).
    pub inertia_mg_mm2: f64,
    /// Mass of one wing, mg (§II-D: 20).
    pub wing_mass_mg: f64,
    /// Aluminium sheet thickness, mm (§II-D: 0.05).
    pub sheet_thickness_mm: f64,
    /// Mass of the whole wing assembly, mg (Table III: 47).
    pub assembly_mass_mg: f64,
}

/// Which ratchet law couples ring and shaft.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RatchetKind {
    /// Engages at any relative angle (the reduced model's Eq. 13).
    Ideal,
    /// Engages only at tooth positions: backlash up to one tooth pitch.
    Toothed,
    /// The mechanism itself: the Kapton beams' tips meeting the ring's teeth through rapier
    /// contacts (rigid model; [`ContactParams`]); the reduced model runs it as the
    /// compliant-pawl law.
    Contact,
    /// The compliant-pawl law ([`crate::laws::pawl::PawlLaw`]): the same beams and teeth,
    /// quasi-static, as a torque law of the ring–shaft angle that both models share.
    Compliant,
}

impl RatchetKind {
    /// The kind's name in the robot file.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Ideal => "ideal",
            Self::Toothed => "toothed",
            Self::Contact => "contact",
            Self::Compliant => "compliant",
        }
    }

    /// The kinds that model the beams and teeth themselves (`contact`, `compliant`).
    #[must_use]
    pub fn is_mechanism(self) -> bool {
        matches!(self, Self::Contact | Self::Compliant)
    }
}

/// The one-way ratchet between the coil's ring and the inner shaft, §II-E: the ring's zig-zag
/// teeth and the Kapton beams glued into the shaft that catch them. The toothed ratchet's catch
/// positions follow from both counts: some beam meets a valley every 2π/lcm(beams, ring_teeth).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RatchetParams {
    /// `ideal`, `toothed`, `contact` or `compliant`.
    pub kind: RatchetKind,
    /// Elastic Kapton beams glued into slots on the shaft's circumference (§II-E: 10).
    pub beams: u32,
    /// Inner shaft diameter, mm (§II-E: 2.8).
    pub shaft_diameter_mm: f64,
    /// Inner shaft height along the spin axis, mm (not in the paper: chosen 0.6).
    pub shaft_height_mm: f64,
    /// Kapton beam thickness, mm (§II-E: 0.013).
    pub beam_thickness_mm: f64,
    /// Height of each Kapton beam along the spin axis, mm (not in the paper: chosen 0.4).
    pub beam_height_mm: f64,
    /// Lean of each Kapton beam from the radial direction, degrees: > 0 puts the tip ahead of its
    /// root in the drive sense, < 0 behind it (trailing). Not in the paper: chosen −55, trailing,
    /// the only sense in which the tips lock against the steep faces (DESIGN §7).
    pub beam_lean_deg: f64,
    /// Teeth of the zig-zag on the ring's inner circumference (not in the paper: chosen 20).
    pub ring_teeth: u32,
    /// Diameter through the tips of the ring's teeth (the hills), mm (not in the paper: chosen
    /// 3.2, 0.2 mm outside the 2.8 mm shaft).
    pub ring_tooth_tip_diameter_mm: f64,
    /// Diameter through the roots of the ring's teeth (the valleys), mm (not in the paper:
    /// chosen 3.6).
    pub ring_tooth_root_diameter_mm: f64,
    /// Fraction of a tooth pitch taken by the steep (locking) face, 0–1 (not in the paper:
    /// chosen 0.15).
    pub ring_steep_fraction: f64,
    /// Ring outer diameter, mm (not in the paper: chosen 4.0, to clear the 2.8 mm shaft).
    pub ring_outer_diameter_mm: f64,
    /// Ring height along the spin axis, mm (not in the paper: chosen 0.5).
    pub ring_height_mm: f64,
    /// Inner shaft mass, mg (Table III: 7).
    pub shaft_mass_mg: f64,
    /// Ring mass, mg (Table III: 1).
    pub ring_mass_mg: f64,
}

/// Steel torsion spring between the ratchet's shaft and the flywheel, §II-F, Table II.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteelSpringParams {
    /// Torsional stiffness k_con in use, µN·m/rad (§II-F: 150 after gluing).
    pub stiffness: f64,
    /// Stiffness as designed, µN·m/rad (Table II: 75). Reported only.
    pub designed_stiffness: f64,
    /// Rotation before failure, degrees (Table II: 48).
    pub max_rotation_deg: f64,
    /// Parallel beam segments N (Table II: 4).
    pub beams: u32,
    /// Beams glued (grounded) after fabrication (§II-F: 2).
    pub glued_beams: u32,
    /// Beam length, mm (Table II: 2.13).
    pub beam_length_mm: f64,
    /// Beam width, mm (Table II: 0.29).
    pub beam_width_mm: f64,
    /// Beam thickness, mm (Table II: 0.0508).
    pub beam_thickness_mm: f64,
    /// Spring mass, mg (Table III: 7).
    pub mass_mg: f64,
}

/// Other mechanical losses, a constant torque τ_losses, §II-B and §II-F.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LossParams {
    /// Power the loss torque drains at the reference speed, mW (§II-B: 6).
    pub power_mw: f64,
    /// Wing speed at which `power_mw` is drained, rev/s (§II-A: 47).
    pub reference_speed_rev_s: f64,
    /// The share of §II-B's other losses taken on the coil rotor (its aerodynamic damping,
    /// §II-B), mW: viscous damping −c·ω_coil sized to drain this at the §II-B swing
    /// (`field_fit.y_max_mm` at `field_fit.coil_frequency_hz`); 0 puts every loss on the
    /// flywheel, as Eq. (11) does. ≥ 0.
    pub coil_power_mw: f64,
}

/// Structural numbers that are not part of a moving body, Table III, §II-F.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StructureParams {
    /// Support base mass, mg (Table III: 13).
    pub support_base_mass_mg: f64,
    /// Total robot mass, mg (Table III: 133).
    pub total_mass_mg: f64,
    /// Coil angle at which the arm hits the support base, degrees (§II-F: 30), in (0, 90).
    pub max_coil_angle_deg: f64,
    /// Stiffness of the arm's contact with the support base past `max_coil_angle_deg`,
    /// µN·m/rad (chosen; ≥ 0, 0 = no stop, as the paper's Eq. 10 has none).
    pub stop_stiffness: f64,
    /// Coefficient of restitution of a hit on the stop, in [0, 1] (chosen).
    pub stop_restitution: f64,
}

/// Simulation settings (none of these are in the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationParams {
    /// Simulated time, seconds (chosen: 2).
    pub duration_s: f64,
    /// Initial coil deflection θ_coil(0), degrees (chosen: 0.1; from exact rest nothing moves).
    pub initial_coil_angle_deg: f64,
    /// Relative tolerance of the reduced model's adaptive integrator (chosen: 1e-6; tightening it
    /// tenfold moves f_wing by ~1e-5).
    pub rtol: f64,
    /// Rate at which the trace is sampled, Hz (chosen: 10000, 40 samples per coil cycle).
    pub output_rate_hz: f64,
    /// Metrics are taken over the last this many whole coil cycles (chosen: 100).
    pub steady_cycles: u32,
    /// Time step of the rigid-body model, µs, or `"auto"` (chosen): the largest step that gives
    /// the fastest spring mode `rigid.min_steps_per_spring_period` steps per period.
    pub rigid_step_us: RigidStep,
}

impl SimulationParams {
    /// Simulated time in house units, ms.
    #[must_use]
    pub fn duration_ms(&self) -> f64 {
        self.duration_s * 1000.0
    }

    /// Interval between trace samples, ms.
    #[must_use]
    pub fn sample_interval_ms(&self) -> f64 {
        1000.0 / self.output_rate_hz
    }

    /// Initial coil angle, rad.
    #[must_use]
    pub fn initial_coil_angle(&self) -> f64 {
        self.initial_coil_angle_deg.to_radians()
    }

    /// The rigid-body time step pinned by the file, ms (`None` for `"auto"`).
    #[must_use]
    pub fn rigid_step_ms(&self) -> Option<f64> {
        match self.rigid_step_us {
            RigidStep::Value(us) => Some(us / 1000.0),
            RigidStep::Keyword(AutoKeyword::Auto) => None,
        }
    }
}

/// Settings of the rigid-body model that the reduced model does not need.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RigidParams {
    /// Inertia of the ratchet's inner shaft about the spin axis, mg·mm², or negative for "from the
    /// shaft's shape and Table III mass" (chosen default: 0.05, small, to match the reduced model's
    /// massless shaft, §II-F; the rigid model converges to the reduced one as it falls).
    pub shaft_inertia_mg_mm2: f64,
    /// The rigid step must resolve the fastest spring mode (the steel spring on the shaft, or the
    /// titanium spring on the rotor) with at least this many steps per period; `"auto"` steps take
    /// exactly this many (chosen: 10.5, ω·dt ≤ 0.6, inside symplectic Euler's stability limit of
    /// ω·dt < 2; f_wing moves 0.03 % from a 5 µs step, see the presets).
    pub min_steps_per_spring_period: f64,
}

impl Default for RigidParams {
    fn default() -> Self {
        Self {
            shaft_inertia_mg_mm2: 0.05,
            min_steps_per_spring_period: 10.5,
        }
    }
}

/// The contact-resolved ratchet (`ratchet.kind = "contact"`): each Kapton beam a pseudo-rigid-body
/// link (Howell 2001, §5.2) on a revolute pin on the shaft with a torsion spring, its tip a small
/// ball that meets the ring's teeth through rapier contacts; the solver settings it needs. Not in
/// the paper; every number is cited or chosen in the preset files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactParams {
    /// Young's modulus of the beams' Kapton, GPa.
    pub youngs_modulus_gpa: f64,
    /// Density of the beams' Kapton, mg/mm³.
    pub density_mg_per_mm3: f64,
    /// Pseudo-rigid-body characteristic radius factor γ (pivot at (1 − γ)·L from the root).
    pub prbm_gamma: f64,
    /// Pseudo-rigid-body stiffness coefficient K_Θ (spring K = γ·K_Θ·E·I/L).
    pub prbm_k_theta: f64,
    /// Radius of the ball collider at each beam tip, mm.
    pub tip_radius_mm: f64,
    /// Gap between a resting tip ball and the faces of its valley, mm.
    pub tip_clearance_mm: f64,
    /// Friction coefficient between a tip and a steep (locking) face.
    pub friction_steep: f64,
    /// Friction coefficient between a tip and a gentle slope.
    pub friction_gentle: f64,
    /// Restitution coefficient between a tip and the ring, 0–1.
    pub restitution: f64,
    /// Radial depth of the ring's collider slabs behind the tooth profile, mm.
    pub ring_backing_mm: f64,
    /// Time step of a contact run, µs (replaces `simulation.rigid_step_us` while contacts run).
    pub step_us: f64,
    /// Solver substeps per step (rapier's `num_solver_iterations`).
    pub substeps: u32,
    /// PGS iterations per substep (rapier's `num_internal_pgs_iterations`).
    pub pgs_iterations: u32,
    /// Stabilisation iterations per substep (rapier's `num_internal_stabilization_iterations`).
    pub stabilization_iterations: u32,
    /// Natural frequency of the contacts' soft constraint, 1/ms.
    pub contact_frequency_per_ms: f64,
    /// Damping ratio of the contacts' soft constraint.
    pub contact_damping_ratio: f64,
    /// Contact prediction distance, mm (rapier's `normalized_prediction_distance` at
    /// `length_unit` 1).
    pub prediction_distance_mm: f64,
    /// Reuse contacts between steps (rapier's `contact_recycling`); refused when true.
    pub contact_recycling: bool,
    /// A beam carries load when its tip's torque on the shaft exceeds this, µN·m.
    pub load_threshold_unm: f64,
    /// Guard: more tip tunnelling events (a tip passing a steep face the wrong way) than this in
    /// a run puts a WARNING in the metrics.
    pub max_tunnelling_events: u32,
    /// Guard: a tip overlapping the ring by more than this, mm, puts a WARNING in the metrics.
    pub max_overlap_mm: f64,
    /// Warm start, s: the run is the ideal-clutch rigid model up to here, then the contact
    /// ratchet (beams at rest) from here on; 0 runs the contact ratchet from rest.
    pub start_s: f64,
}

/// Dimensions of the parts that neither model's physics depends on (drawing and tilt inertia
/// only). The paper gives none of these unless a field says so; dimensions it does give are read
/// from their own sections (`aero`, `coil`, `magnet`, `titanium_spring`, `steel_spring`,
/// `ratchet`, `flywheel`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeometryParams {
    /// Carbon-fibre rod diameter, mm (§II-E: 0.3).
    pub cf_rod_diameter_mm: f64,
    /// Kapton tube length, mm (§II-E: 0.5).
    pub kapton_tube_length_mm: f64,
    /// Kapton tube inner diameter, mm (§II-E: 0.34).
    pub kapton_tube_inner_diameter_mm: f64,
    /// Kapton tube outer diameter, mm (§II-E: 0.4).
    pub kapton_tube_outer_diameter_mm: f64,
    /// Side of the hollow square support base, mm (not in the paper: chosen 3.0).
    pub base_side_mm: f64,
    /// Height of the support base, mm (not in the paper: chosen 2.0).
    pub base_height_mm: f64,
    /// Wall thickness of the support base, mm (§II-H Assembly: 50 µm aluminium).
    pub base_wall_thickness_mm: f64,
    /// Radius of the titanium spring's beam centres from the spin axis, mm (not in the paper:
    /// chosen 0.9).
    pub titanium_beam_radius_mm: f64,
    /// Radius of the steel spring's beam centres from the spin axis, mm (not in the paper: chosen
    /// 0.75).
    pub steel_beam_radius_mm: f64,
    /// Thickness of the spring end plates, mm (not in the paper: chosen 0.1).
    pub spring_plate_thickness_mm: f64,
    /// Width of each coil arm (tangential), mm (not in the paper: chosen 0.4).
    pub arm_width_mm: f64,
    /// Thickness of each coil arm (axial), mm (not in the paper: chosen 0.15).
    pub arm_thickness_mm: f64,
    /// Angle from the coil's neutral position at which the magnet holder's post stands, degrees
    /// (not in the paper: chosen −70, beyond the coil's ±30° swing).
    pub magnet_post_angle_deg: f64,
    /// Diameter of the magnet holder's rod and post, mm (not in the paper: chosen 0.35).
    pub magnet_holder_diameter_mm: f64,
    /// Wing hub diameter, mm (not in the paper: chosen 3.0).
    pub wing_hub_diameter_mm: f64,
    /// Wing hub height, mm (not in the paper: chosen 0.4).
    pub wing_hub_height_mm: f64,
    /// Radius where each wing plate begins, mm; a spar joins it to the hub (not in the paper:
    /// chosen 2.6 so the pitched plate clears the steel spring; the tip stays at R).
    pub wing_root_radius_mm: f64,
    /// Diameter of the posts on the support base that the arms meet at
    /// ±`structure.max_coil_angle_deg` (the coil's stop, §II-F), mm (not in the paper: chosen
    /// 0.2).
    pub stop_post_diameter_mm: f64,
}

impl Default for GeometryParams {
    fn default() -> Self {
        Self {
            cf_rod_diameter_mm: 0.3,
            kapton_tube_length_mm: 0.5,
            kapton_tube_inner_diameter_mm: 0.34,
            kapton_tube_outer_diameter_mm: 0.4,
            base_side_mm: 3.0,
            base_height_mm: 2.0,
            base_wall_thickness_mm: 0.05,
            titanium_beam_radius_mm: 0.9,
            steel_beam_radius_mm: 0.75,
            spring_plate_thickness_mm: 0.1,
            arm_width_mm: 0.4,
            arm_thickness_mm: 0.15,
            magnet_post_angle_deg: -70.0,
            magnet_holder_diameter_mm: 0.35,
            wing_hub_diameter_mm: 3.0,
            wing_hub_height_mm: 0.4,
            wing_root_radius_mm: 2.6,
            stop_post_diameter_mm: 0.2,
        }
    }
}
