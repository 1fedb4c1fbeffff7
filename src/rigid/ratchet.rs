//! The ratchet as a one-way angular limit between ring and shaft, moved every step (DESIGN §7).
//!
//! With φ = θ_shaft − θ_ring (unwrapped), the ring may never overrun the shaft: φ ≥ lo. The
//! shaft may overrun the ring, and every step the limit follows it up: `lo = max(lo, φ)` for the
//! ideal clutch (it catches at any angle, as Eq. 13 assumes), or `lo = max(lo, pitch·⌊φ/pitch⌋)`
//! for a toothed ratchet (it catches only where some beam meets a valley: every
//! 2π/lcm(beams, teeth), [`crate::geometry::PartGeometry::catches_per_turn`]; up to one pitch of
//! backlash). The
//! upper limit `lo + π` never binds; the joint's offset is 0 (a positive offset makes the shaft
//! creep ahead and injects energy, DESIGN §7).

use crate::laws::pawl::PawlLaw;
use crate::params::RatchetKind;
use std::f64::consts::{PI, TAU};

/// The moving lower limit of the ring–shaft joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatchetLimit {
    /// Catch pitch, rad (0 for the ideal clutch).
    pitch: f64,
    /// The lower limit on φ, unwrapped, rad.
    lo: f64,
}

impl RatchetLimit {
    /// A ratchet in contact at relative angle `phi0` (rad), catching `catches_per_turn` times a
    /// turn when toothed.
    #[must_use]
    pub fn new(kind: RatchetKind, catches_per_turn: u32, phi0: f64) -> Self {
        let pitch = match kind {
            RatchetKind::Ideal => 0.0,
            RatchetKind::Toothed | RatchetKind::Contact | RatchetKind::Compliant => {
                TAU / f64::from(catches_per_turn.max(1))
            }
        };
        Self { pitch, lo: phi0 }
    }

    /// Follows the shaft up to relative angle `phi` (rad) and returns the new lower limit.
    pub fn update(&mut self, phi: f64) -> f64 {
        let catch = if self.pitch > 0.0 {
            // Tooth positions relative to the first contact; a tiny tolerance so a shaft resting
            // exactly on a tooth is not pushed back a whole pitch by rounding.
            let base = self.lo - self.pitch * (self.lo / self.pitch).floor();
            base + self.pitch * ((phi - base) / self.pitch + 1e-9).floor()
        } else {
            phi
        };
        self.lo = self.lo.max(catch);
        self.lo
    }

    /// A compliant-pawl ratchet ([`PawlLaw`]) at relative angle `phi0` (rad): the ring may
    /// advance up to the law's next lock, `φ ≥ −next_lock(−φ)`.
    #[must_use]
    pub fn with_law(law: &PawlLaw, phi0: f64) -> Self {
        let mut r = Self {
            pitch: 0.0,
            lo: f64::NEG_INFINITY,
        };
        r.update_law(law, phi0);
        r
    }

    /// Follows the shaft up to relative angle `phi` (rad) under the compliant-pawl law: the
    /// limit is the law's next lock ahead of the ring (a law that never locks keeps the limit
    /// 0.9π behind, so it never binds). Returns the new lower limit.
    pub fn update_law(&mut self, law: &PawlLaw, phi: f64) -> f64 {
        match law.next_lock(-phi) {
            Some(at) => self.lo = self.lo.max(-at),
            None => self.lo = phi - 0.9 * PI,
        }
        self.lo
    }

    /// The lower limit, unwrapped, rad.
    #[must_use]
    pub fn lower(&self) -> f64 {
        self.lo
    }

    /// The joint limits to hand to rapier: [lo, lo + π], with lo wrapped to (−π, π] (rapier
    /// measures the wrapped joint angle from the middle of the range).
    #[must_use]
    pub fn joint_limits(&self) -> [f64; 2] {
        let lo = wrap(self.lo);
        [lo, lo + PI]
    }
}

/// Wraps an angle to (−π, π].
#[must_use]
pub fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > PI {
        w - TAU
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ideal_follows_the_shaft_and_never_backs_off() {
        let mut r = RatchetLimit::new(RatchetKind::Ideal, 10, 0.0);
        assert_eq!(r.update(0.3), 0.3);
        assert_eq!(r.update(0.1), 0.3);
        assert_eq!(r.update(0.5), 0.5);
    }

    #[test]
    fn toothed_snaps_to_teeth_from_first_contact() {
        let pitch = TAU / 10.0;
        let mut r = RatchetLimit::new(RatchetKind::Toothed, 10, 0.05);
        assert_eq!(r.update(0.05 + 0.5 * pitch), 0.05);
        let lo = r.update(0.05 + 1.2 * pitch);
        assert!((lo - (0.05 + pitch)).abs() < 1e-12);
        assert!((r.update(0.0) - lo).abs() < 1e-15);
    }

    #[test]
    fn wrap_range() {
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap(-0.5) + 0.5).abs() < 1e-15);
        assert!((wrap(TAU + 0.25) - 0.25).abs() < 1e-12);
    }
}
