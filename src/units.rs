//! Conversions at the edges of the mm–mg–ms house system (DESIGN.md §1).
//!
//! Inside spinwing: length mm, mass mg, time ms, angle rad; so force mN, torque µN·m (= mN·mm),
//! energy µJ, power mW, inertia mg·mm², stiffness µN·m/rad, angular speed rad/ms. Electrical
//! quantities are V, Ω and mA (V·mA = mW); the coil's coupling B·l·n is in N/A = mN/mA = V/(mm/ms).

use std::f64::consts::PI;

/// Converts rev/s to rad/ms.
#[must_use]
pub fn rad_per_ms_from_rev_per_s(rev_s: f64) -> f64 {
    rev_s * 2.0 * PI / 1000.0
}

/// Converts rad/ms to rev/s.
#[must_use]
pub fn rev_per_s_from_rad_per_ms(w: f64) -> f64 {
    w * 1000.0 / (2.0 * PI)
}

/// Converts a frequency in Hz to cycles per ms.
#[must_use]
pub fn per_ms_from_hz(hz: f64) -> f64 {
    hz / 1000.0
}

/// Degrees per radian (180/π), the one degree constant: `rad * DEG_PER_RAD` is degrees.
pub const DEG_PER_RAD: f64 = 180.0 / PI;

/// Standard gravity g₀, m/s² (9.80665 by definition, CGPM 1901); numerically also mN per
/// gram-force (1 gf = 1 g · g₀ = 9.80665 mN).
pub const STANDARD_GRAVITY_M_PER_S2: f64 = 9.806_65;

/// Standard gravity in house units, mm/ms² (= [`STANDARD_GRAVITY_M_PER_S2`] / 1000).
pub const STANDARD_GRAVITY_MM_PER_MS2: f64 = STANDARD_GRAVITY_M_PER_S2 / 1000.0;

/// Converts a force in mN to grams-force (1 gf = 9.80665 mN).
#[must_use]
pub fn grams_force_from_mn(force_mn: f64) -> f64 {
    force_mn / STANDARD_GRAVITY_M_PER_S2
}

/// Converts a force in mN to milligrams-force.
#[must_use]
pub fn milligrams_force_from_mn(force_mn: f64) -> f64 {
    grams_force_from_mn(force_mn) * 1000.0
}

/// Lift-to-power ratio in g/W from lift in mN and power in mW.
#[must_use]
pub fn grams_per_watt(lift_mn: f64, power_mw: f64) -> f64 {
    grams_force_from_mn(lift_mn) / (power_mw / 1000.0)
}
