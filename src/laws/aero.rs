//! Wing aerodynamics, paper §II-A Eq. (1)–(4) and the drag factor b of Eq. (12).

use crate::params::AeroParams;

/// Eq. (2)'s coefficients as functions of the angle of attack: C_L = a·sin 2α,
/// C_D = c − d·cos 2α (the free body's inflow changes α, [`super::flight`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// a, the amplitude of C_L.
    pub cl_amplitude: f64,
    /// c, the offset of C_D.
    pub cd_offset: f64,
    /// d, the amplitude of C_D.
    pub cd_amplitude: f64,
}

impl Coefficients {
    /// The coefficients of `[aero]`.
    #[must_use]
    pub fn of(p: &AeroParams) -> Self {
        Self {
            cl_amplitude: p.lift_coefficient_amplitude,
            cd_offset: p.drag_coefficient_offset,
            cd_amplitude: p.drag_coefficient_amplitude,
        }
    }

    /// (C_L, C_D) at angle of attack `alpha`, rad.
    #[must_use]
    pub fn at(&self, alpha: f64) -> (f64, f64) {
        (
            self.cl_amplitude * (2.0 * alpha).sin(),
            self.cd_offset - self.cd_amplitude * (2.0 * alpha).cos(),
        )
    }
}

/// Lift and drag of the wings as functions of the wing speed ω (rad/ms).
///
/// All wings act at the centre of pressure p̂R with speed ω·p̂R, so
/// `F_L = n·½ρA(ωp̂R)²C_L` (mN), `F_D = n·½ρA(ωp̂R)²C_D` (mN), the drag torque
/// `τ = p̂R·F_D = b·ω²` (µN·m) with `b = n·½ρA·C_D·(p̂R)³` (Eq. 12), and `P_aero = τ·ω` (mW, Eq. 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aero {
    /// Lift factor: F_L = lift_factor·ω², mN·ms².
    pub lift_factor: f64,
    /// Drag force factor: F_D = drag_force_factor·ω², mN·ms².
    pub drag_force_factor: f64,
    /// Drag torque factor b of Eq. (12): τ = b·ω², µN·m·ms².
    pub b: f64,
    /// Radius of the centre of pressure p̂R, mm.
    pub pressure_radius: f64,
    /// Lift coefficient C_L (Eq. 2).
    pub c_l: f64,
    /// Drag coefficient C_D (Eq. 2).
    pub c_d: f64,
    /// Area of one wing A = R·R/A_r, mm².
    pub wing_area: f64,
}

impl Aero {
    /// Builds the aero law from the robot file's `[aero]` table; C_D must be positive.
    pub fn new(p: &AeroParams) -> Result<Self, super::LawError> {
        let alpha = p.angle_of_attack_deg.to_radians();
        let (c_l, c_d) = Coefficients::of(p).at(alpha);
        if c_d.is_nan() || c_d <= 0.0 {
            return Err(super::LawError::DragCoefficient {
                offset: p.drag_coefficient_offset,
                amplitude: p.drag_coefficient_amplitude,
                c_d,
                alpha_deg: p.angle_of_attack_deg,
            });
        }
        let wing_area = p.wing_length_mm * p.wing_length_mm / p.aspect_ratio;
        let pressure_radius = p.center_of_pressure * p.wing_length_mm;
        let q = f64::from(p.wing_count)
            * 0.5
            * p.air_density_mg_per_mm3
            * wing_area
            * pressure_radius
            * pressure_radius;
        Ok(Self {
            lift_factor: q * c_l,
            drag_force_factor: q * c_d,
            b: q * c_d * pressure_radius,
            pressure_radius,
            c_l,
            c_d,
            wing_area,
        })
    }

    /// Computes the total lift F_L of the wings, mN, at wing speed `omega` (rad/ms).
    #[inline]
    #[must_use]
    pub fn lift(&self, omega: f64) -> f64 {
        self.lift_factor * omega * omega
    }

    /// Computes the total drag force F_D at the centre of pressure, mN.
    #[inline]
    #[must_use]
    pub fn drag_force(&self, omega: f64) -> f64 {
        self.drag_force_factor * omega * omega
    }

    /// Computes the drag torque about the spin axis, µN·m, opposing the motion: `b·ω·|ω|`.
    #[inline]
    #[must_use]
    pub fn drag_torque(&self, omega: f64) -> f64 {
        self.b * omega * omega.abs()
    }

    /// Computes the aerodynamic power P_aero = F_D·ω·p̂R (Eq. 4), mW.
    #[inline]
    #[must_use]
    pub fn power(&self, omega: f64) -> f64 {
        self.b * (omega * omega * omega).abs()
    }
}
