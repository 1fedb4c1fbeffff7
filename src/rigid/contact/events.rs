//! Finds the contact ratchet's events ([`crate::trace::events`]) in each step's measurement:
//! the edges of a beam's load (catch, release) and of its overlap past the guard, its tip going
//! back over a crest (slip, or tunnelling when it sank past the guard on the way), and the
//! shaft turning back more than a catch pitch behind where the ratchet last engaged.

use super::Measurement;
use crate::trace::events::{EventKind, EventLog, RatchetEvent};

/// Per beam, what the last step left.
#[derive(Debug, Clone, Copy, Default)]
struct BeamWatch {
    loaded: bool,
    over_guard: bool,
    seat: i64,
    /// Deepest overlap since the tip last changed seat, mm.
    deepest: f64,
}

/// The detector, fed one measurement a step.
#[derive(Debug, Clone)]
pub struct EventDetector {
    load_threshold_unm: f64,
    guard_mm: f64,
    pitch_rad: f64,
    beams: Vec<BeamWatch>,
    /// The shaft's angle when the ratchet last engaged (some beam caught with none loaded),
    /// rad, and whether a backswing past it has been told.
    shaft_at_catch: Option<f64>,
    told: bool,
    started: bool,
    /// What was found.
    pub log: EventLog,
}

impl EventDetector {
    /// A detector for `beams` beams: load above `load_threshold_unm` is a catch, overlap past
    /// `guard_mm` the guard, `catches_per_turn` catch positions a turn.
    #[must_use]
    pub fn new(
        beams: usize,
        load_threshold_unm: f64,
        guard_mm: f64,
        catches_per_turn: u32,
    ) -> Self {
        Self {
            load_threshold_unm,
            guard_mm,
            pitch_rad: std::f64::consts::TAU / f64::from(catches_per_turn.max(1)),
            beams: vec![BeamWatch::default(); beams],
            shaft_at_catch: None,
            told: false,
            started: false,
            log: EventLog::default(),
        }
    }

    /// One step's measurement `m`, ending at `t_ms` with the ring at `theta_ring` and the shaft
    /// at `theta_shaft` (rad).
    pub fn observe(&mut self, t_ms: f64, m: &Measurement, theta_ring: f64, theta_shaft: f64) {
        let phi_deg = (theta_ring - theta_shaft).to_degrees();
        let first = !self.started;
        self.started = true;
        let was_engaged = self.beams.iter().any(|w| w.loaded);
        for (i, (w, b)) in self.beams.iter_mut().zip(&m.beams).enumerate() {
            let ev = |kind, overlap_mm| RatchetEvent {
                t_ms,
                kind,
                beam: Some(i as u32),
                phi_deg,
                force_mn: b.force_mn,
                overlap_mm,
                back_deg: 0.0,
            };
            if first {
                w.seat = b.seat;
            }
            w.deepest = w.deepest.max(b.overlap_mm);
            if b.seat != w.seat {
                if b.seat < w.seat {
                    let kind = if w.deepest > self.guard_mm {
                        EventKind::Tunnel
                    } else {
                        EventKind::Slip
                    };
                    for _ in b.seat..w.seat {
                        self.log.push(ev(kind, w.deepest));
                    }
                }
                w.seat = b.seat;
                w.deepest = b.overlap_mm;
            }
            let loaded = b.tip_torque_unm > self.load_threshold_unm;
            if loaded != w.loaded {
                let kind = if loaded {
                    EventKind::Catch
                } else {
                    EventKind::Release
                };
                self.log.push(ev(kind, b.overlap_mm));
                w.loaded = loaded;
            }
            let over = b.overlap_mm > self.guard_mm;
            if over && !w.over_guard {
                self.log.push(ev(EventKind::Overlap, b.overlap_mm));
            }
            w.over_guard = over;
        }
        if !was_engaged && self.beams.iter().any(|w| w.loaded) {
            self.shaft_at_catch = Some(theta_shaft);
            self.told = false;
        }
        let back = self.shaft_at_catch.map_or(0.0, |at| at - theta_shaft);
        if !self.told && back > self.pitch_rad {
            self.told = true;
            self.log.push(RatchetEvent {
                t_ms,
                kind: EventKind::Backswing,
                beam: None,
                phi_deg,
                force_mn: 0.0,
                overlap_mm: 0.0,
                back_deg: back.to_degrees(),
            });
        }
    }
}
