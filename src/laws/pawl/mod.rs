//! The compliant-pawl ratchet law (`ratchet.kind = "compliant"`): the Kapton beams of §II-E
//! quasi-static on the ring's drawn tooth profile, shared by the reduced and the rigid model.
//!
//! Each beam is the pseudo-rigid-body link the contact ratchet simulates (Howell 2001, §5.2: a
//! rigid link of length γL on a pin, a torsion spring K = γ·K_Θ·E·I/L), but without its mass:
//! its ≈ 9 kHz mode is far above the 250 Hz coil, so at every ring–shaft angle φ (ring minus
//! shaft, rad) the tip rests where the spring holds it against the profile. For each beam:
//!
//! 1. **Deflection**: the tip ball touches the drawn profile
//!    ([`crate::geometry::RatchetProfile`], the same straight faces the contact ratchet's
//!    colliders are) where its clearance ([`PartGeometry::tip_clearance`]) is zero; the beam
//!    bends towards the axis by the least angle δ that gets it there, 0 where the tip is clear.
//! 2. **Force**: the profile pushes the tip along the face's normal n with N ≥ 0 and Coulomb
//!    friction μN against the tip's slide along the face (μ of the steep or the gentle face,
//!    `contact.friction_steep` / `contact.friction_gentle`); the slide's sense is the sign σ of
//!    dφ/dt. The link is in equilibrium about its pin: N·((r_tip − r_pin) × (n − σμt̂)) = K·δ.
//! 3. **Lock**: where that lever is ≤ 0 (or the force it asks exceeds the beam's buckling
//!    load) with the ring advancing (σ = +1), no force along the face can bend the beam clear:
//!    the tip is wedged and the ratchet locks — the steep face's catch.
//! 4. **Torque**: r_tip × F about the spin axis drives the shaft (> 0 in the drive sense); the
//!    ring feels the opposite.
//!
//! The law is tabulated over one catch period 2π/lcm(beams, teeth) (the pattern of all beams
//! repeats there) on a fine grid, for both slide senses: the torque, the beams' stored energy
//! Σ½Kδ², and whether the ring advancing there is locked. The models read it by linear
//! interpolation and lock the ring to the shaft ([`PawlLaw::next_lock`]) where it is locked.
//!
//! Units: mm, mg, ms, rad (mN, µN·m, µJ).

mod fit;

pub use self::fit::{beam_stiffness, check_fit};
use self::fit::{cross, nearest, RotateInverse};
use crate::geometry::PartGeometry;
use crate::params::{fmt_value, RobotFile};
use glam::DVec2;
use std::f64::consts::TAU;

/// Grid points per catch period (chosen: 2048, so a 4° period is sampled every 0.002° — a
/// tip's deflection moves by < 1e-4 rad between points on the steepest face).
pub const GRID: usize = 2048;

/// The face a tip touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// Clear of the ring.
    None,
    /// The steep (locking) face.
    Steep,
    /// The gentle slope.
    Gentle,
}

/// One beam at one ring–shaft angle and slide sense.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PawlState {
    /// Deflection of the link from rest, rad (towards the axis for trailing tips).
    pub deflection: f64,
    /// The face the tip touches.
    pub face: Face,
    /// Normal force on the tip, mN (0 when clear; infinite when locked).
    pub normal_force_mn: f64,
    /// Resultant force on the tip in the shaft's frame, mN.
    pub force: DVec2,
    /// Torque of that force about the spin axis on the shaft, µN·m (> 0 drives).
    pub torque_unm: f64,
    /// The tip is wedged: the ring cannot advance (σ = +1) or retreat (σ = −1) here.
    pub locked: bool,
    /// The tip's centre in the shaft's frame, mm.
    pub tip: DVec2,
}

/// Why the law cannot be built from the robot's geometry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("key `{key}` = {value}: {reason}")]
pub struct PawlError {
    /// The key to change.
    pub key: String,
    /// Its value.
    pub value: String,
    /// What is wrong and what to do.
    pub reason: String,
}

/// Laws [`PawlLaw::shared`] keeps (chosen: 16, ≈ 1 MB each at most; a sweep over the ratchet's
/// own keys builds one a point anyway).
pub const SHARED_LAWS: usize = 16;

/// The compliant-pawl ratchet law, tabulated from the part geometry (see the module).
#[derive(Debug, Clone, PartialEq)]
pub struct PawlLaw {
    geometry: PartGeometry,
    /// Pseudo-rigid-body spring of each beam, µN·m/rad.
    k_beam: f64,
    mu_steep: f64,
    mu_gentle: f64,
    /// Euler buckling load of a beam, mN: a wedge asking more than this is a lock.
    buckling_mn: f64,
    /// The catch period, rad.
    period: f64,
    /// Its reciprocal, 1/rad.
    per_period: f64,
    /// Torque on the shaft at grid point j, for σ = −1 (index 0) and σ = +1 (index 1), µN·m.
    torque: [Vec<f64>; 2],
    /// Σ½Kδ² at grid point j, µJ.
    energy: Vec<f64>,
    /// Locked with the ring advancing at grid point j.
    lock: Vec<bool>,
    /// The grid points where the ring advancing is locked, ascending (an index list).
    lock_points: Vec<usize>,
}

impl PawlLaw {
    /// The law of `f`'s ratchet on geometry `g`, shared: a law built for the same inputs
    /// before in this process (every key it reads: `[ratchet]`, `[contact]` and the part
    /// geometry, compared exactly) is handed out again instead of being tabulated anew (≈ 30 ms:
    /// as long as a 2 s run on it, for every point of a sweep that varies the drive). At most
    /// [`SHARED_LAWS`] are kept, the least recently used dropped.
    pub fn shared(f: &RobotFile, g: &PartGeometry) -> Result<std::sync::Arc<Self>, PawlError> {
        use std::sync::{Arc, Mutex};
        static CACHE: Mutex<Vec<(String, Arc<PawlLaw>)>> = Mutex::new(Vec::new());
        let key = format!("{:?}|{:?}|{:?}", f.ratchet, f.contact, g);
        if let Ok(mut cache) = CACHE.lock() {
            if let Some(i) = cache.iter().position(|(k, _)| *k == key) {
                let hit = cache.remove(i);
                let law = hit.1.clone();
                cache.push(hit);
                return Ok(law);
            }
        }
        let law = Arc::new(Self::new(f, g)?);
        if let Ok(mut cache) = CACHE.lock() {
            if cache.len() >= SHARED_LAWS {
                cache.remove(0);
            }
            cache.push((key, law.clone()));
        }
        Ok(law)
    }

    /// Builds and tabulates the law for the robot's beams and ring; refuses a geometry the
    /// law cannot represent, naming the key.
    pub fn new(f: &RobotFile, g: &PartGeometry) -> Result<Self, PawlError> {
        let invalid = |key: &str, value: f64, reason: String| PawlError {
            key: key.into(),
            value: fmt_value(value),
            reason,
        };
        let p = g.ring.profile;
        if p.teeth == 0 {
            return Err(invalid(
                "ratchet.ring_teeth",
                0.0,
                "the compliant ratchet needs teeth (at least 1)".into(),
            ));
        }
        if g.beams.count == 0 {
            return Err(invalid(
                "ratchet.beams",
                0.0,
                "the compliant ratchet needs beams (at least 1)".into(),
            ));
        }
        if p.r_valley <= p.r_hill || !p.r_valley.is_finite() {
            return Err(invalid(
                "ratchet.ring_tooth_root_diameter_mm",
                f.ratchet.ring_tooth_root_diameter_mm,
                "the roots must lie outside the tooth tips (ratchet.ring_tooth_tip_diameter_mm), \
                 or the faces do not meet"
                    .into(),
            ));
        }
        if p.steep <= 0.0 || p.steep >= 1.0 || p.steep.is_nan() {
            return Err(invalid(
                "ratchet.ring_steep_fraction",
                f.ratchet.ring_steep_fraction,
                "strictly between 0 and 1: the steep and gentle faces must both have length".into(),
            ));
        }
        if !g.beams.length.is_finite() || g.beams.length <= 0.0 {
            return Err(invalid(
                "ratchet.shaft_diameter_mm",
                f.ratchet.shaft_diameter_mm,
                "no beam from the shaft's rim reaches a valley at ratchet.beam_lean_deg: the \
                 shaft is wider than the ring's valleys allow"
                    .into(),
            ));
        }
        check_fit(f, g)?;
        let (k_beam, buckling_mn) = beam_stiffness(f, g);
        let c = &f.contact;
        let mut law = Self {
            geometry: g.clone(),
            k_beam,
            mu_steep: c.friction_steep,
            mu_gentle: c.friction_gentle,
            buckling_mn,
            period: TAU / f64::from(g.catches_per_turn()),
            per_period: f64::from(g.catches_per_turn()) / TAU,
            torque: [Vec::new(), Vec::new()],
            energy: Vec::new(),
            lock: Vec::new(),
            lock_points: Vec::new(),
        };
        // A beam the teeth cannot bend clear anywhere is a geometry the law cannot take.
        let mut guess = vec![0.0; g.beams.count as usize];
        for j in 0..GRID {
            let phi = law.grid_angle(j);
            let mut torque = [0.0; 2];
            let mut energy = 0.0;
            let mut locked = false;
            for i in 0..g.beams.count {
                let touch = law.touch(i, phi, guess[i as usize]).ok_or_else(|| {
                        invalid(
                            "ratchet.beam_lean_deg",
                            f.ratchet.beam_lean_deg,
                            format!(
                                "beam {i} cannot bend clear of the ring's teeth at a ring–shaft \
                                 angle of {:.3}°: the beam is longer than the gap between the \
                                 shaft and the tooth tips allows (ratchet.ring_tooth_tip_diameter_mm, \
                                 ratchet.shaft_diameter_mm)",
                                phi.to_degrees()
                            ),
                        )
                    })?;
                guess[i as usize] = touch.delta;
                for (s, sigma) in [-1.0, 1.0].into_iter().enumerate() {
                    let b = law.force(i, &touch, sigma);
                    if s == 1 {
                        energy += 0.5 * k_beam * b.deflection * b.deflection;
                        locked |= b.locked;
                    }
                    if !b.locked {
                        torque[s] += b.torque_unm;
                    }
                }
            }
            law.torque[0].push(torque[0]);
            law.torque[1].push(torque[1]);
            law.energy.push(energy);
            law.lock.push(locked);
            if locked {
                law.lock_points.push(j);
            }
        }
        Ok(law)
    }

    /// The catch period, rad: 2π/lcm(beams, teeth).
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The beams' pseudo-rigid-body spring, µN·m/rad.
    #[must_use]
    pub fn k_beam(&self) -> f64 {
        self.k_beam
    }

    /// The ring–shaft angle of grid point `j`, rad.
    fn grid_angle(&self, j: usize) -> f64 {
        self.period * j as f64 / GRID as f64
    }

    fn deflection(&self, i: u32, phi: f64, guess: f64) -> Option<f64> {
        fit::deflection(&self.geometry, i, phi, guess)
    }

    /// Beam `i` at ring–shaft angle `phi` (rad) sliding in sense `sigma` (sign of dφ/dt):
    /// deflection, force, torque, lock; `None` if the teeth cannot bend it clear.
    #[must_use]
    pub fn beam(&self, i: u32, phi: f64, sigma: f64) -> Option<PawlState> {
        self.touch(i, phi, 0.0).map(|c| self.force(i, &c, sigma))
    }

    /// Where beam `i`'s tip rests at `phi`: its deflection, centre, the face it touches with
    /// that face's normal, and the direction it slides along the face as φ grows.
    fn touch(&self, i: u32, phi: f64, guess: f64) -> Option<Touch> {
        let g = &self.geometry;
        let b = &g.beams;
        let delta = self.deflection(i, phi, guess)?;
        let tip = b.tip(i, delta);
        let mut c = Touch {
            delta,
            tip,
            face: Face::None,
            normal: DVec2::ZERO,
            slide: DVec2::ZERO,
        };
        if delta == 0.0 {
            return Some(c);
        }
        // Everything in the shaft's frame: the ring turned `phi` ahead.
        let turn = DVec2::from_angle(phi);
        let (q_ring, face) = nearest(&g.ring.profile, turn.rotate_towards_inverse(tip));
        let n = (tip - turn.rotate(q_ring)).normalize_or_zero();
        if n == DVec2::ZERO {
            return Some(c);
        }
        // The tip's slide over the ring as φ grows (shaft's frame): the ring's turn moves the
        // contact by −J·tip relative to the tip, the beam's bend moves the tip by
        // J·(tip − pin)·δ′, and staying on the face fixes δ′ (n · slide = 0).
        let perp = |v: DVec2| DVec2::new(-v.y, v.x);
        let (spin, bend) = (-perp(tip), perp(tip - b.pivot(i)));
        let nb = n.dot(bend);
        let slide = if nb.abs() > 1e-300 {
            spin - bend * (n.dot(spin) / nb)
        } else {
            spin
        };
        c.face = face;
        c.normal = n;
        c.slide = (slide - n * slide.dot(n)).normalize_or_zero();
        Some(c)
    }

    /// The quasi-static force on a resting tip sliding in sense `sigma`.
    fn force(&self, i: u32, c: &Touch, sigma: f64) -> PawlState {
        let free = PawlState {
            deflection: c.delta,
            face: c.face,
            normal_force_mn: 0.0,
            force: DVec2::ZERO,
            torque_unm: 0.0,
            locked: false,
            tip: c.tip,
        };
        if c.face == Face::None {
            return free;
        }
        let mu = match c.face {
            Face::Steep => self.mu_steep,
            _ => self.mu_gentle,
        };
        // Friction opposes the tip's slide over the ring: −σ·μN·t̂.
        let dir = c.normal - c.slide * (sigma * mu);
        let lever = cross(c.tip - self.geometry.beams.pivot(i), dir);
        let need = self.k_beam * c.delta; // µN·m = mN·mm
        let normal = if lever * need > 0.0 {
            need / lever
        } else {
            f64::INFINITY
        };
        if !normal.is_finite() || normal > self.buckling_mn {
            return PawlState {
                normal_force_mn: f64::INFINITY,
                locked: true,
                ..free
            };
        }
        let force = dir * normal;
        PawlState {
            normal_force_mn: normal,
            force,
            torque_unm: cross(c.tip, force),
            ..free
        }
    }

    /// Position of `phi` on the grid: (index j, fraction to j + 1).
    #[inline(always)]
    fn locate(&self, phi: f64) -> (usize, f64) {
        // Periods from φ's, then the grid cell: one multiply and one floor, no remainder call.
        let x = phi * self.per_period;
        let x = (x - x.floor()) * GRID as f64;
        let j = (x as usize).min(GRID - 1);
        (j, x - j as f64)
    }

    /// The torque the ratchet puts on the shaft at ring–shaft angle `phi` while it slides in
    /// sense `sigma` (the ring feels the opposite), µN·m, by linear interpolation of the table.
    #[inline(always)]
    #[must_use]
    pub fn torque(&self, phi: f64, sigma: f64) -> f64 {
        let (j, u) = self.locate(phi);
        let s = usize::from(sigma > 0.0);
        let t = &self.torque[s];
        let k = if j + 1 == GRID { 0 } else { j + 1 };
        t[j] + (t[k] - t[j]) * u
    }

    /// The beams' stored energy Σ½Kδ² at `phi`, µJ.
    #[inline]
    #[must_use]
    pub fn energy(&self, phi: f64) -> f64 {
        let (j, u) = self.locate(phi);
        let k = if j + 1 == GRID { 0 } else { j + 1 };
        self.energy[j] + (self.energy[k] - self.energy[j]) * u
    }

    /// Whether the ring advancing at `phi` is locked (nearest grid point at or below).
    #[must_use]
    pub fn locked(&self, phi: f64) -> bool {
        self.lock[self.locate(phi).0]
    }

    /// The least ring–shaft angle ≥ `phi` at which the ring advancing locks onto the shaft,
    /// rad (unwrapped, in `phi`'s turn); `None` if the ratchet never locks.
    #[must_use]
    pub fn next_lock(&self, phi: f64) -> Option<f64> {
        if self.lock_points.is_empty() {
            return None;
        }
        let base = (phi / self.period).floor();
        let (j, _) = self.locate(phi);
        let idx = self.lock_points.partition_point(|&p| p < j);
        let (k, turn) = match self.lock_points.get(idx) {
            Some(&p) => (p, base),
            None => (self.lock_points[0], base + 1.0),
        };
        let at = (turn + k as f64 / GRID as f64) * self.period;
        Some(at.max(phi))
    }

    /// The share of the catch period over which the ring advancing locks.
    #[must_use]
    pub fn lock_share(&self) -> f64 {
        self.lock_points.len() as f64 / GRID as f64
    }

    /// The number of beams.
    #[must_use]
    pub fn beams(&self) -> u32 {
        self.geometry.beams.count
    }
}

/// Where a tip rests (see [`PawlLaw::touch`]).
#[derive(Debug, Clone, Copy)]
struct Touch {
    delta: f64,
    tip: DVec2,
    face: Face,
    normal: DVec2,
    slide: DVec2,
}

#[cfg(test)]
mod tests;
