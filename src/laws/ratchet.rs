//! The ratchet law, paper §II-F Eq. (13): torque passes from ring to shaft only anticlockwise.

/// Whether the ratchet is engaged, and the law that switches it (Eq. 13).
///
/// The steel spring's deflection θ_con = θ_shaft − θ_wing is never negative: it grows while
/// the coil (ring) runs faster than the wings, and the ratchet slips free once θ_con is back to 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RatchetState {
    /// Ring and shaft locked: θ̇_con = ω_coil − ω_wing.
    Engaged,
    /// The shaft overruns the ring: θ_con = 0, θ̇_con = 0.
    #[default]
    Free,
}

impl RatchetState {
    /// Eq. (13): the rate of the steel spring's deflection in this state, rad/ms.
    #[inline]
    #[must_use]
    pub fn theta_con_rate(self, omega_coil: f64, omega_wing: f64) -> f64 {
        match self {
            Self::Engaged => omega_coil - omega_wing,
            Self::Free => 0.0,
        }
    }

    /// 1.0 when engaged, 0.0 when free (for traces and plots).
    #[must_use]
    pub fn as_f64(self) -> f64 {
        match self {
            Self::Engaged => 1.0,
            Self::Free => 0.0,
        }
    }
}
