//! The zig-zag of the ratchet ring's inner circumference: where the teeth are, in the ring's
//! frame.

use glam::DVec2;
use std::f64::consts::TAU;

/// The zig-zag of the ring's inner circumference (§II-E, Fig. 4), in the ring's frame.
///
/// Within each pitch the profile runs from a hill (tooth tip) to a valley (root) across the
/// steep, locking face, then back up to the next hill along the gentle slope; both faces are
/// straight (as a laser-cut ring's are, and as the contact ratchet's colliders are). The ring
/// turning in the drive sense relative to the shaft drives a beam tip head-on into a steep face
/// (it locks); turning against it slides the tips up the slopes (free), as §II-E describes.
/// Hill `k` is at ring-frame angle `phase + k·pitch`.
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
    /// Ring-frame angle of hill 0, rad.
    pub phase: f64,
}

/// The 2-D cross product.
fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Distance from `p` to the segment `ab`.
fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    (a + ab * t - p).length()
}

impl RatchetProfile {
    /// The tooth pitch, rad.
    #[must_use]
    pub fn pitch(&self) -> f64 {
        TAU / f64::from(self.teeth)
    }

    /// The profile's corners over one pitch, relative to its hill at angle 0: hill, valley, next
    /// hill (ring frame, mm).
    #[must_use]
    pub fn pitch_corners(&self) -> [DVec2; 3] {
        let p = self.pitch();
        [
            DVec2::new(self.r_hill, 0.0),
            DVec2::from_angle(self.steep * p) * self.r_valley,
            DVec2::from_angle(p) * self.r_hill,
        ]
    }

    /// Position of ring-frame angle `phi` within its pitch: (pitch index k, angle from hill k).
    fn locate(&self, phi: f64) -> (f64, f64) {
        let p = self.pitch();
        let k = ((phi - self.phase) / p).floor();
        (k, phi - self.phase - k * p)
    }

    /// Computes the ring's inner radius at ring-frame angle `phi` (rad), mm: where the ray at
    /// `phi` meets the straight face.
    #[must_use]
    pub fn radius_at(&self, phi: f64) -> f64 {
        let (_, a) = self.locate(phi);
        let [h, v, h2] = self.pitch_corners();
        let (p0, p1) = if a < self.steep * self.pitch() {
            (h, v)
        } else {
            (v, h2)
        };
        let d = p1 - p0;
        cross(p0, d) / cross(DVec2::from_angle(a), d)
    }

    /// Signed distance of ring-frame point `p` from the profile, mm: > 0 in the opening (where
    /// the tips move), < 0 inside the ring's material.
    #[must_use]
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        let (_, a) = self.locate(p.y.atan2(p.x));
        // The point turned into the frame of its pitch (hill k at angle 0), beside the faces of
        // the neighbouring pitches.
        let q = DVec2::from_angle(a) * p.length();
        let [h, v, h2] = self.pitch_corners();
        let mut dist = f64::INFINITY;
        for shift in [-1.0, 0.0, 1.0] {
            let rot = DVec2::from_angle(shift * self.pitch());
            for (a0, b0) in [(h, v), (v, h2)] {
                dist = dist.min(segment_distance(q, rot.rotate(a0), rot.rotate(b0)));
            }
        }
        if p.length() < self.radius_at(p.y.atan2(p.x)) {
            dist
        } else {
            -dist
        }
    }

    /// Where a ball of radius `d` rests in a valley corner, touching both faces: (radius, angle
    /// from hill 0 of its pitch), or `None` if the corner is degenerate.
    #[must_use]
    pub fn seat(&self, d: f64) -> Option<(f64, f64)> {
        let [h, v, h2] = self.pitch_corners();
        // Unit normals of the two face lines pointing into the opening (towards the axis).
        let inward = |a: DVec2, b: DVec2| {
            let t = (b - a).normalize();
            let n = DVec2::new(-t.y, t.x);
            if n.dot(-a) > 0.0 {
                n
            } else {
                -n
            }
        };
        let (n1, n2) = (inward(h, v), inward(v, h2));
        // The corner of the two lines moved by d into the opening: n·x = n·v + d for both.
        let (c1, c2) = (n1.dot(v) + d, n2.dot(v) + d);
        let det = cross(n1, n2);
        if det.abs() < 1e-12 {
            return None;
        }
        let x = DVec2::new((c1 * n2.y - c2 * n1.y) / det, (n1.x * c2 - n2.x * c1) / det);
        Some((x.length(), x.y.atan2(x.x)))
    }

    /// The radius of an annulus with the same area as the toothed ring's opening, mm: the inner
    /// radius the ring's mass properties use (exact for the area: each straight face and the axis
    /// bound a triangle).
    #[must_use]
    pub fn area_radius(&self) -> f64 {
        let [h, v, h2] = self.pitch_corners();
        let area_per_pitch = 0.5 * (cross(h, v) + cross(v, h2));
        (area_per_pitch * f64::from(self.teeth) / std::f64::consts::PI).sqrt()
    }
}
