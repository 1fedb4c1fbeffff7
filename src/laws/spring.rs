//! The torsion springs, §II-C (titanium, Table I) and §II-F (steel, Table II): linear, Hooke's
//! law, written once for both models.

use std::f64::consts::TAU;

/// A linear torsion spring of stiffness k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionSpring {
    /// Stiffness k, µN·m/rad.
    pub stiffness: f64,
}

impl TorsionSpring {
    /// Computes the restoring torque −k·θ on the end turned by `deflection` (rad) relative to the
    /// other end, µN·m; the other end feels its opposite.
    #[inline]
    #[must_use]
    pub fn torque(&self, deflection: f64) -> f64 {
        -self.stiffness * deflection
    }

    /// Computes the energy ½·k·θ² stored at `deflection` (rad), µJ.
    #[inline]
    #[must_use]
    pub fn energy(&self, deflection: f64) -> f64 {
        0.5 * self.stiffness * deflection * deflection
    }

    /// Computes the natural period 2π·√(I/k) of an inertia `inertia` (mg·mm²) on this spring, ms.
    #[must_use]
    pub fn period(&self, inertia: f64) -> f64 {
        TAU * (inertia / self.stiffness).sqrt()
    }
}
