//! Other mechanical losses: a constant friction torque τ_losses with a stick rule, §II-B, §II-F.

/// Coulomb friction on the flywheel: `τ_losses` opposes any motion; at rest the wheel sticks
/// until the driving torque exceeds `τ_losses` (else a constant torque would spin it backwards):
/// the stick rule of both models ([`Losses::breakaway_margin`], [`Losses::friction`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Losses {
    /// The friction torque τ_losses, µN·m (= P_losses / ω_ref, Eq. 11 and §II-F).
    pub torque: f64,
}

impl Losses {
    /// Builds the loss torque that drains `power_mw` at wing speed `omega_ref` (rad/ms).
    #[must_use]
    pub fn from_power(power_mw: f64, omega_ref: f64) -> Self {
        Self {
            torque: power_mw / omega_ref,
        }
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
