//! Lift that knows the robot moves (issue "Untethered"): the inflow through the rotor disk from
//! momentum theory, and the ground effect near the table. Both are for a free body; a clamped
//! robot keeps Eq. (1)–(4) as printed. The rigid model's free base (`flight.mode = "free"`,
//! src/rigid/run/flight.rs) applies them at the wings' speed in the air.
//!
//! **Inflow.** The paper's C_L and C_D (§II-A Eq. 2, after Whitney & Wood 2010, its reference
//! `passive_rot`, a fit to Dickinson's robotic-wing data) are coefficients of a wing turning in
//! its own wake: they already hold the hover inflow. What changes when the body climbs at V_c is the inflow: momentum theory
//! (Leishman, *Principles of Helicopter Aerodynamics*, 2nd ed., 2006, §2.13–2.14) gives the
//! hover induced velocity `v_h = √(T / 2ρA)` over the disk A = πR², and in climb
//! `v_i = −V_c/2 + √((V_c/2)² + v_h²)`; in descent faster than 2·v_h the windmill branch
//! `v_i = −V_c/2 − √((V_c/2)² − v_h²)`, and between them (the vortex-ring state, where momentum
//! theory has no solution) Leishman's empirical fit `v_i/v_h = 1 − 1.125x − 1.372x² − 1.718x³ −
//! 0.655x⁴`, x = V_c/v_h ∈ [−2, 0] (§2.14.3). At the centre of pressure (speed U = |ω|·p̂R) the
//! flow meets the wing at `φ = atan((V_c + v_i)/U)` against the hover's `atan(v_h/U)`: the
//! angle of attack drops by the difference, `α_eff = α − (φ − φ_h)`, and C_L(α_eff), C_D(α_eff)
//! of Eq. (2) take the place of C_L(α), C_D(α). The tilt of the force by the same small angle
//! is left out (≈ 1 % of the lift at a climb of 0.1 m/s). At V_c = 0 the factors are exactly 1.
//!
//! **Ground effect.** Cheeseman & Bennett (1955, ARC R&M 3021; Leishman §13.3): at a rotor
//! height z above the ground, `T_IGE / T_OGE = 1 / (1 − (R / 4z)²)`, from the method of images,
//! good to within the scatter of the rotor data for z/R ≥ 0.5. Below z/R = 0.5 the law is held at
//! its value there (4/3): the formula diverges at z/R = 0.25 and no data supports it that low.
//! Applied as a factor on the lift at the wings' speed (Cheeseman–Bennett's ratio is at equal
//! power; at a spin speed set by the drive it is the usual stand-in).

use super::aero::Coefficients;
use crate::params::AeroParams;
use std::f64::consts::PI;

/// The lowest rotor height over radius the ground-effect law is used at (Cheeseman & Bennett's
/// range); below it the factor is held.
pub const GROUND_EFFECT_MIN_HEIGHT_OVER_RADIUS: f64 = 0.5;

/// Inflow and ground effect for one rotor of the robot's wings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inflow {
    /// Air density, mg/mm³.
    rho: f64,
    /// Rotor radius R (the wing length), mm.
    radius: f64,
    /// Disk area πR², mm².
    disk_area: f64,
    /// Radius of the centre of pressure p̂R, mm.
    pressure_radius: f64,
    /// Angle of attack α, rad.
    alpha: f64,
    /// Eq. (2)'s C_L(α) and C_D(α), the aero law's.
    coefficients: Coefficients,
}

/// What the air does to a moving rotor against Eq. (1)–(4)'s clamped one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InflowFactors {
    /// C_L(α_eff)/C_L(α) times the ground effect.
    pub lift: f64,
    /// C_D(α_eff)/C_D(α).
    pub drag: f64,
    /// The ground effect's factor on the lift alone.
    pub ground: f64,
    /// The change of the inflow angle from hover, rad (positive in climb).
    pub inflow_angle_change: f64,
    /// The hover induced velocity at this thrust, mm/ms (= m/s).
    pub hover_induced_velocity: f64,
}

impl Inflow {
    /// The law for the wings of `[aero]`.
    #[must_use]
    pub fn new(p: &AeroParams) -> Self {
        Self {
            rho: p.air_density_mg_per_mm3,
            radius: p.wing_length_mm,
            disk_area: PI * p.wing_length_mm * p.wing_length_mm,
            pressure_radius: p.center_of_pressure * p.wing_length_mm,
            alpha: p.angle_of_attack_deg.to_radians(),
            coefficients: Coefficients::of(p),
        }
    }

    /// The hover induced velocity `√(T / 2ρA)`, mm/ms, at thrust `thrust` (mN).
    #[must_use]
    pub fn hover_induced_velocity(&self, thrust: f64) -> f64 {
        (thrust.max(0.0) / (2.0 * self.rho * self.disk_area)).sqrt()
    }

    /// The induced velocity through the disk, mm/ms, at climb speed `climb` (mm/ms, up
    /// positive) with hover induced velocity `v_h` (see the module doc for the three branches).
    #[must_use]
    pub fn induced_velocity(v_h: f64, climb: f64) -> f64 {
        if v_h <= 0.0 {
            return 0.0;
        }
        let x = climb / v_h;
        let ratio = if x >= 0.0 {
            -0.5 * x + (0.25 * x * x + 1.0).sqrt()
        } else if x >= -2.0 {
            1.0 - x * (1.125 + x * (1.372 + x * (1.718 + x * 0.655)))
        } else {
            -0.5 * x - (0.25 * x * x - 1.0).sqrt()
        };
        ratio * v_h
    }

    /// Cheeseman & Bennett's `1/(1 − (R/4z)²)` at rotor height `height` (mm above the ground),
    /// held at z/R = 0.5 below that.
    #[must_use]
    pub fn ground_effect(&self, height: f64) -> f64 {
        let z = height.max(GROUND_EFFECT_MIN_HEIGHT_OVER_RADIUS * self.radius);
        let q = self.radius / (4.0 * z);
        1.0 / (1.0 - q * q)
    }

    /// The factors on Eq. (1)'s lift and Eq. (3)'s drag for wings turning at `omega` (rad/ms,
    /// relative to the air) with Eq. (1)'s lift `lift_eq1` (mN), the body climbing at `climb`
    /// (mm/ms, up positive), the rotor `height` mm above the ground (`None`: no ground effect).
    #[must_use]
    pub fn factors(
        &self,
        omega: f64,
        lift_eq1: f64,
        climb: f64,
        height: Option<f64>,
    ) -> InflowFactors {
        let ground = height.map_or(1.0, |h| self.ground_effect(h));
        let v_h = self.hover_induced_velocity(lift_eq1);
        let u = omega.abs() * self.pressure_radius;
        let change = if climb == 0.0 || u <= 0.0 {
            0.0
        } else {
            let v_i = Self::induced_velocity(v_h, climb);
            (climb + v_i).atan2(u) - v_h.atan2(u)
        };
        let (lift, drag) = if change == 0.0 {
            (1.0, 1.0)
        } else {
            let (cl, cd) = self.coefficients.at(self.alpha - change);
            let (cl0, cd0) = self.coefficients.at(self.alpha);
            (cl / cl0, cd / cd0)
        };
        InflowFactors {
            lift: lift * ground,
            drag,
            ground,
            inflow_angle_change: change,
            hover_induced_velocity: v_h,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inflow() -> Inflow {
        let f =
            crate::params::RobotFile::from_toml("calibrated", crate::params::CALIBRATED_TOML, &[])
                .unwrap();
        Inflow::new(&f.aero)
    }

    /// Hovering (no climb) and far from the ground the factors are exactly 1: Eq. (1)–(4).
    #[test]
    fn hover_far_from_the_ground_is_eq_1_to_4() {
        let law = inflow();
        let f = law.factors(0.3, 1.4, 0.0, None);
        assert_eq!((f.lift, f.drag, f.inflow_angle_change), (1.0, 1.0, 0.0));
        // 100 rotor radii up the ground effect is 1 to 1e-5.
        let far = law.factors(0.3, 1.4, 0.0, Some(2000.0));
        assert!((far.lift - 1.0).abs() < 1e-5, "{}", far.lift);
    }

    /// Momentum theory: v_h = √(T/2ρA) by hand for the robot's 20 mm wings; in climb
    /// v_i(v_i + V_c) = v_h² (the climb branch solves it); the three branches meet.
    #[test]
    fn momentum_theory_by_hand() {
        let law = inflow();
        // 1.4 mN on π·20² mm² of 1.22e-3 mg/mm³ air: √(1.4/(2·1.22e-3·1256.6)) = 0.6757 m/s.
        let v_h = law.hover_induced_velocity(1.4);
        assert!((v_h - 0.675_7).abs() < 1e-4, "{v_h}");
        for climb in [0.01, 0.3, 2.0] {
            let v_i = Inflow::induced_velocity(v_h, climb);
            assert!((v_i * (v_i + climb) - v_h * v_h).abs() < 1e-12);
        }
        // Leishman's fit meets the climb branch at x = 0 and the windmill branch near x = −2.
        assert_eq!(Inflow::induced_velocity(v_h, 0.0), v_h);
        let at = |x: f64| Inflow::induced_velocity(1.0, x);
        assert!(
            (at(-2.0) - at(-2.0 - 1e-9)).abs() < 0.03,
            "{} {}",
            at(-2.0),
            at(-2.000_000_001)
        );
    }

    /// Climbing lowers the angle of attack: less lift, and for α = 30° less drag too; sinking
    /// raises both.
    #[test]
    fn climb_lowers_the_lift() {
        let law = inflow();
        let up = law.factors(0.3, 1.4, 0.1, None);
        let down = law.factors(0.3, 1.4, -0.1, None);
        assert!(up.lift < 1.0 && up.inflow_angle_change > 0.0, "{up:?}");
        assert!(
            down.lift > 1.0 && down.inflow_angle_change < 0.0,
            "{down:?}"
        );
    }

    /// Cheeseman–Bennett by hand: z = R gives 1/(1 − 1/16) = 16/15; below z/R = 0.5 the factor
    /// is held at 4/3.
    #[test]
    fn ground_effect_by_hand() {
        let law = inflow();
        assert!((law.ground_effect(20.0) - 16.0 / 15.0).abs() < 1e-12);
        assert!((law.ground_effect(10.0) - 4.0 / 3.0).abs() < 1e-12);
        assert_eq!(law.ground_effect(1.0), law.ground_effect(10.0));
        assert!(law.ground_effect(15.0) > law.ground_effect(30.0));
    }
}
