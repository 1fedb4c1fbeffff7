//! The compliant-pawl law's geometry: the beams' pseudo-rigid-body spring, the fit of their tips
//! in the ring's teeth, and the profile's nearest face to a point.

use super::{Face, PawlError};
use crate::geometry::{PartGeometry, RatchetProfile};
use crate::params::{fmt_value, RobotFile};
use glam::DVec2;
use std::f64::consts::PI;

/// The pseudo-rigid-body spring of one beam, K = γ·K_Θ·E·I/L with I = h·t³/12, µN·m/rad, and
/// its Euler buckling load π²EI/(4L²), mN.
#[must_use]
pub fn beam_stiffness(f: &RobotFile, g: &PartGeometry) -> (f64, f64) {
    let c = &f.contact;
    let b = &g.beams;
    let e = c.youngs_modulus_gpa * 1e6; // GPa → mN/mm²
    let ei = e * b.height * b.thickness.powi(3) / 12.0;
    (
        c.prbm_gamma * c.prbm_k_theta * ei / b.length,
        PI * PI * ei / (4.0 * b.length * b.length),
    )
}

/// Checks that the beams' tips fit the ring's teeth as both the law and the contact ratchet
/// need: the tip ball at most a quarter of the tooth depth, resting in a valley corner clear of
/// both faces, on a link longer than itself; each failure names its key.
pub fn check_fit(f: &RobotFile, g: &PartGeometry) -> Result<(), PawlError> {
    let c = &f.contact;
    let p = g.ring.profile;
    let b = &g.beams;
    let invalid = |key: &str, value: f64, reason: String| PawlError {
        key: key.into(),
        value: fmt_value(value),
        reason,
    };
    let depth = p.r_valley - p.r_hill;
    if c.tip_radius_mm > 0.25 * depth {
        return Err(invalid(
            "contact.tip_radius_mm",
            c.tip_radius_mm,
            format!(
                "at most a quarter of the tooth depth ({} mm, ratchet.ring_tooth_root − \
                     tip diameters / 2), or the tip ball cannot reach the valley corner",
                crate::params::fmt_sig(depth)
            ),
        ));
    }
    let d = c.tip_radius_mm + c.tip_clearance_mm;
    match p.seat(d) {
        Some((r, a)) if r > p.r_hill + d && a > 0.0 && a < p.pitch() => {}
        _ => {
            return Err(invalid(
                "contact.tip_radius_mm",
                c.tip_radius_mm,
                "with contact.tip_clearance_mm the tip ball does not fit in the valley corner"
                    .into(),
            ))
        }
    }
    if b.link_length() <= 2.0 * c.tip_radius_mm {
        return Err(invalid(
            "contact.prbm_gamma",
            c.prbm_gamma,
            format!(
                "the link (γ × beam length {} mm) is shorter than the tip ball",
                fmt_value(b.length)
            ),
        ));
    }
    Ok(())
}

/// The nearest point of the profile to ring-frame point `p`, and the face it is on.
pub(super) fn nearest(profile: &RatchetProfile, p: DVec2) -> (DVec2, Face) {
    let pitch = profile.pitch();
    let phi = p.y.atan2(p.x);
    let k = ((phi - profile.phase) / pitch).floor();
    let [h, v, h2] = profile.pitch_corners();
    let mut best = (f64::INFINITY, DVec2::ZERO, Face::None);
    for shift in [-1.0, 0.0, 1.0] {
        let rot = DVec2::from_angle(profile.phase + (k + shift) * pitch);
        for (a0, b0, face) in [(h, v, Face::Steep), (v, h2, Face::Gentle)] {
            let (a, b) = (rot.rotate(a0), rot.rotate(b0));
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
            let q = a + ab * t;
            let d = (q - p).length();
            if d < best.0 {
                best = (d, q, face);
            }
        }
    }
    (best.1, best.2)
}

/// The 2-D cross product.
pub(super) fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The turn of a 2-D rotation's inverse (glam names only the forward one).
pub(super) trait RotateInverse {
    fn rotate_towards_inverse(self, v: DVec2) -> DVec2;
}

impl RotateInverse for DVec2 {
    fn rotate_towards_inverse(self, v: DVec2) -> DVec2 {
        DVec2::new(self.x, -self.y).rotate(v)
    }
}

/// The least deflection (towards the axis) that puts beam `i`'s tip on the profile or clear
/// of it at ring–shaft angle `phi`: 0 where it is clear at rest; `None` if no deflection
/// up to 80° clears it. `guess` (a neighbouring angle's answer, or 0) only speeds the search:
/// a bracket is walked from it in 0.002 rad steps towards rest, then closed by the Illinois
/// method to 1e-13 rad.
pub(super) fn deflection(g: &PartGeometry, i: u32, phi: f64, guess: f64) -> Option<f64> {
    let clearance = |d: f64| g.tip_clearance(i, d, phi);
    let c0 = clearance(0.0);
    if c0 >= 0.0 {
        return Some(0.0);
    }
    let inward = g.beams.inward();
    let step = 0.002 * inward;
    // A bracket [lo, hi]: lo not clear (nearer rest), hi clear.
    let mut hi = if guess * inward > 0.0 { guess } else { step };
    let mut c_hi = clearance(hi);
    let (mut lo, mut c_lo);
    if c_hi >= 0.0 {
        lo = hi - step;
        loop {
            if lo * inward <= 0.0 {
                lo = 0.0;
                c_lo = c0;
                break;
            }
            c_lo = clearance(lo);
            if c_lo < 0.0 {
                break;
            }
            hi = lo;
            c_hi = c_lo;
            lo -= step;
        }
    } else {
        lo = hi;
        c_lo = c_hi;
        loop {
            hi = lo + step;
            if hi.abs() > 1.4 {
                return None;
            }
            c_hi = clearance(hi);
            if c_hi >= 0.0 {
                break;
            }
            lo = hi;
            c_lo = c_hi;
        }
    }
    let mut side = 0;
    for _ in 0..80 {
        if (hi - lo).abs() <= 1e-13 {
            break;
        }
        let mut x = hi - c_hi * (hi - lo) / (c_hi - c_lo);
        if !x.is_finite() || (x - lo) * (x - hi) >= 0.0 {
            x = 0.5 * (lo + hi);
        }
        let cx = clearance(x);
        if cx >= 0.0 {
            hi = x;
            c_hi = cx;
            if side == 1 {
                c_lo *= 0.5;
            }
            side = 1;
        } else {
            lo = x;
            c_lo = cx;
            if side == -1 {
                c_hi *= 0.5;
            }
            side = -1;
        }
    }
    Some(hi)
}
