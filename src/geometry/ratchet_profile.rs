//! The zig-zag of the ratchet ring's inner circumference: where the teeth are, in the ring's
//! frame.

use std::f64::consts::TAU;

/// The zig-zag of the ring's inner circumference (§II-E, Fig. 4), in the ring's frame.
///
/// Within each pitch the radius goes from a hill (tooth tip) to a valley (root) across the steep,
/// locking face, then back up to the next hill along a gentle slope. The ring turning in the
/// drive sense relative to the shaft drives a beam tip head-on into a steep face (it locks);
/// turning against it slides the tips up the slopes (free), as §II-E describes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatchetProfile {
    /// Radius of the tooth tips (hills), mm.
    pub r_hill: f64,
    /// Radius of the tooth roots (valleys), mm.
    pub r_valley: f64,
    /// Number of teeth.
    pub teeth: u32,
    /// Share of a pitch taken by the steep face, 0–1.
    pub steep: f64,
}

impl RatchetProfile {
    /// The tooth pitch, rad.
    #[must_use]
    pub fn pitch(&self) -> f64 {
        TAU / f64::from(self.teeth)
    }

    /// Computes the ring's inner radius at ring-frame angle `phi` (rad), mm.
    #[must_use]
    pub fn radius_at(&self, phi: f64) -> f64 {
        let u = (phi / self.pitch()).rem_euclid(1.0);
        if u < self.steep {
            self.r_hill + (self.r_valley - self.r_hill) * (u / self.steep)
        } else {
            self.r_valley + (self.r_hill - self.r_valley) * ((u - self.steep) / (1.0 - self.steep))
        }
    }

    /// The radius of an annulus with the same area as the toothed ring's opening, mm: the inner
    /// radius the ring's mass properties use (√ of the mean of r² over a pitch, exact for the
    /// area).
    #[must_use]
    pub fn area_radius(&self) -> f64 {
        // r(u) is linear on each face, so the mean of r² over a face is (a² + ab + b²)/3.
        let face = (self.r_hill * self.r_hill
            + self.r_hill * self.r_valley
            + self.r_valley * self.r_valley)
            / 3.0;
        face.sqrt()
    }
}
