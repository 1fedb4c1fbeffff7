//! The coil's mechanical stop, §II-F: past `structure.max_coil_angle_deg` (30°) the arm that
//! joins the coil to the titanium spring meets the spring's support base. Written once for both
//! models.
//!
//! The stop is a Kelvin–Voigt contact on the coil rotor's angle: with the penetration
//! d = |θ_coil| − θ_stop > 0 it pushes the rotor back with k·d + c·ḋ, never pulling
//! (clamped at 0, so the arm leaves the base freely). The damping follows from a coefficient of
//! restitution e through the linear spring–damper's closed form, ζ = −ln e / √(π² + ln² e),
//! c = 2ζ·√(k·I_coil): a hit that stays on the linear branch rebounds at e times its approach
//! speed (the clamp makes the real rebound slightly faster, by up to 0.14 of the approach
//! speed at e = 0; tested). Neither number is in the
//! paper: both are `[structure]` keys marked CHOSEN with their reasons.

/// The stop's law: where it is, how stiff, how lossy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoilStop {
    /// Stop angle θ_stop, rad (§II-F: 30°).
    pub angle: f64,
    /// Contact stiffness k, µN·m/rad.
    pub stiffness: f64,
    /// Contact damping c, µN·m·ms/rad.
    pub damping: f64,
}

impl CoilStop {
    /// The stop at `angle` (rad) with stiffness `stiffness` (µN·m/rad) whose hits rebound with
    /// restitution `restitution` ∈ [0, 1] for a rotor of inertia `inertia` (mg·mm²).
    #[must_use]
    pub fn new(angle: f64, stiffness: f64, restitution: f64, inertia: f64) -> Self {
        Self {
            angle,
            stiffness,
            damping: 2.0 * damping_ratio(restitution) * (stiffness * inertia).sqrt(),
        }
    }

    /// Whether the robot has a stop at all (`structure.stop_stiffness` > 0; the paper's Eq. 10
    /// has none).
    #[inline]
    #[must_use]
    pub fn is_present(&self) -> bool {
        self.stiffness > 0.0
    }

    /// Computes the penetration |θ| − θ_stop past the stop, rad (≤ 0 while clear).
    #[inline]
    #[must_use]
    pub fn penetration(&self, theta: f64) -> f64 {
        theta.abs() - self.angle
    }

    /// The penetration past the stop while the arm is on it, rad (`None` while clear, or with
    /// no stop).
    #[inline]
    fn depth(&self, theta: f64) -> Option<f64> {
        let d = self.penetration(theta);
        (d > 0.0 && self.is_present()).then_some(d)
    }

    /// Computes the stop's torque on the coil rotor at angle `theta` (rad) and speed `omega`
    /// (rad/ms), µN·m: 0 while clear, else −sign(θ)·max(0, k·d + c·ḋ).
    #[inline]
    #[must_use]
    pub fn torque(&self, theta: f64, omega: f64) -> f64 {
        let Some(d) = self.depth(theta) else {
            return 0.0;
        };
        let s = theta.signum();
        -s * (self.stiffness * d + self.damping * s * omega).max(0.0)
    }

    /// Computes the elastic energy ½·k·d² held in the contact, µJ.
    #[inline]
    #[must_use]
    pub fn energy(&self, theta: f64) -> f64 {
        self.depth(theta)
            .map_or(0.0, |d| 0.5 * self.stiffness * d * d)
    }

    /// Computes the power the contact dissipates, mW: the work the rotor does on it less the
    /// change of its elastic energy, −τ·ω − k·d·ḋ (c·ḋ² on the linear branch; while the clamp
    /// holds the force at 0 the elastic energy still unloads, and is lost).
    #[inline]
    #[must_use]
    pub fn dissipation(&self, theta: f64, omega: f64) -> f64 {
        let Some(d) = self.depth(theta) else {
            return 0.0;
        };
        let d_rate = theta.signum() * omega;
        -self.torque(theta, omega) * omega - self.stiffness * d * d_rate
    }
}

/// The damping ratio ζ of a linear spring–damper whose free rebound has restitution `e`.
#[must_use]
fn damping_ratio(e: f64) -> f64 {
    if e <= 0.0 {
        // Critically damped: the fastest stop without a rebound.
        return 1.0;
    }
    let l = -e.min(1.0).ln();
    l / (std::f64::consts::PI * std::f64::consts::PI + l * l).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rotor thrown at the stop, integrated finely by hand (RK4 on the law): it comes back
    /// at about e times its speed, the energy lost is the dissipation's integral, and it never
    /// gets pulled in.
    #[test]
    fn a_hit_rebounds_with_its_restitution() {
        let inertia = 416.0;
        for e in [0.0, 0.3, 0.5, 0.9] {
            let stop = CoilStop::new(0.5, 4.0e5, e, inertia);
            let (mut th, mut w, mut lost) = (0.5, 1.0, 0.0);
            let dt = 1e-5;
            let acc = |th: f64, w: f64| stop.torque(th, w) / inertia;
            for _ in 0..200_000 {
                let k1 = (w, acc(th, w));
                let k2 = (
                    w + 0.5 * dt * k1.1,
                    acc(th + 0.5 * dt * k1.0, w + 0.5 * dt * k1.1),
                );
                let k3 = (
                    w + 0.5 * dt * k2.1,
                    acc(th + 0.5 * dt * k2.0, w + 0.5 * dt * k2.1),
                );
                let k4 = (w + dt * k3.1, acc(th + dt * k3.0, w + dt * k3.1));
                lost += stop.dissipation(th, w) * dt;
                th += dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                w += dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
                assert!(stop.torque(th, w) <= 0.0);
                if th < 0.5 - 1e-3 {
                    break;
                }
            }
            // The clamp lets the arm leave before d = 0, so the rebound is a little faster than
            // e: by up to e⁻² ≈ 0.135 at e = 0 (critical damping: the force reaches 0 while the
            // arm is still in, and it leaves with what it has then).
            let back = -w;
            assert!(back >= e - 0.02 && back <= e + 0.14, "e {e}: back {back}");
            let ke_lost = 0.5 * inertia * (1.0 - w * w);
            assert!(
                (lost - ke_lost).abs() < 1e-3 * ke_lost.max(1.0),
                "{lost} {ke_lost}"
            );
        }
    }

    #[test]
    fn clear_of_the_stop_nothing_acts() {
        let stop = CoilStop::new(0.5, 4.0e5, 0.5, 416.0);
        assert_eq!(stop.torque(0.49, 3.0), 0.0);
        assert_eq!(stop.torque(-0.49, -3.0), 0.0);
        assert_eq!(stop.energy(0.3), 0.0);
        assert!(stop.torque(0.51, 0.0) < 0.0);
        assert!(stop.torque(-0.51, 0.0) > 0.0);
    }
}
