//! Other mechanical losses: a constant friction torque τ_losses with a stick rule, §II-B, §II-F.

/// Coulomb friction on the flywheel: `τ_losses` opposes any motion; at rest the wheel sticks
/// until the driving torque exceeds `τ_losses` (else a constant torque would spin it backwards):
/// the stick rule of both models ([`Losses::breakaway_margin`], [`Losses::friction`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Losses {
    /// The friction torque τ_losses, µN·m (= P_losses / ω_ref, Eq. 11 and §II-F).
    pub torque: f64,
    /// Viscous damping of the coil rotor c, µN·m·ms/rad (`losses.coil_power_mw`; 0: none).
    pub coil_damping: f64,
}

impl Losses {
    /// Builds the loss torque that drains `power_mw` at wing speed `omega_ref` (rad/ms).
    #[must_use]
    pub fn from_power(power_mw: f64, omega_ref: f64) -> Self {
        Self {
            torque: power_mw / omega_ref,
            coil_damping: 0.0,
        }
    }

    /// Adds the coil rotor's viscous damping that drains `coil_power_mw` on a swing of
    /// amplitude `amplitude` (rad) at `frequency` (1/ms): c = P / ⟨ω²⟩, ⟨ω²⟩ = ½(2πf·A)².
    #[must_use]
    pub fn with_coil_power(self, coil_power_mw: f64, amplitude: f64, frequency: f64) -> Self {
        let w = std::f64::consts::TAU * frequency * amplitude;
        let mean_sq = 0.5 * w * w;
        Self {
            coil_damping: if coil_power_mw > 0.0 && mean_sq > 0.0 {
                coil_power_mw / mean_sq
            } else {
                0.0
            },
            ..self
        }
    }

    /// Computes the coil rotor's damping torque at speed `omega` (rad/ms), µN·m.
    #[inline]
    #[must_use]
    pub fn coil_torque(&self, omega: f64) -> f64 {
        -self.coil_damping * omega
    }

    /// Computes the power the coil's damping drains at speed `omega`, mW.
    #[inline]
    #[must_use]
    pub fn coil_power(&self, omega: f64) -> f64 {
        self.coil_damping * omega * omega
    }

    /// Computes the friction torque on a wheel moving at `omega` (rad/ms): −τ·sign(ω), 0 at rest.
    #[inline]
    #[must_use]
    pub fn moving_torque(&self, omega: f64) -> f64 {
        if omega > 0.0 {
            -self.torque
        } else if omega < 0.0 {
            self.torque
        } else {
            0.0
        }
    }

    /// Computes the friction torque on a wheel sliding in direction `dir` (+1 forward, −1
    /// backward): −τ·dir, the moving law with the direction held as a mode (the reduced model's
    /// right-hand side, smooth within a step that overshoots ω = 0 before the stick event).
    #[inline]
    #[must_use]
    pub fn sliding_torque(&self, dir: f64) -> f64 {
        -self.torque * dir
    }

    /// How far the other torques `applied` (µN·m) on a wheel at rest exceed the friction that
    /// holds it, µN·m: it breaks free when this turns positive (the reduced model locates that
    /// instant as a root).
    #[inline]
    #[must_use]
    pub fn breakaway_margin(&self, applied: f64) -> f64 {
        applied.abs() - self.torque
    }

    /// Computes the friction torque on a wheel at speed `omega` (rad/ms) that the other torques
    /// `applied` (µN·m) push: while `stuck` it holds the wheel (−applied); moving, it opposes the
    /// motion (−τ·sign ω); at rest just after breaking free, it opposes the push (−τ·sign applied),
    /// the one-sided limit of the moving law. Both models use this.
    #[inline]
    #[must_use]
    pub fn friction(&self, omega: f64, applied: f64, stuck: bool) -> f64 {
        if stuck {
            -applied
        } else if omega != 0.0 {
            self.moving_torque(omega)
        } else {
            -self.torque * applied.signum()
        }
    }

    /// Computes the power drained at speed `omega`, mW.
    #[inline]
    #[must_use]
    pub fn power(&self, omega: f64) -> f64 {
        self.torque * omega.abs()
    }
}
