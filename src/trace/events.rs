//! The contact ratchet's events: each catch, release, slip, tunnelling, backswing past a catch
//! and tip overlap beyond the guard, with its time and beam, as the rigid model's steps find
//! them (not the trace's samples: a 20 µs slip between two samples is still an event), and
//! their summary for metrics.json.

use serde::Serialize;

/// What happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EventKind {
    /// A beam's tip starts carrying the drive (its torque on the shaft rises past
    /// `contact.load_threshold_unm`).
    Catch,
    /// It stops carrying it.
    Release,
    /// A tip goes back over the crest of the steep face it locks on, its overlap with the teeth
    /// within the guard: the design let go (leading tips, a frictionless or too gentle steep
    /// face, a soft beam), not the solver.
    Slip,
    /// The same crossing with the tip sunk beyond `contact.max_overlap_mm` into the tooth on
    /// the way: it went through the face, a solver failure (a coarse step, soft contacts).
    Tunnel,
    /// The shaft turns back more than one catch pitch (2π / lcm(beams, teeth)) behind where it
    /// was when the ratchet last engaged: it gave back the whole stroke that catch won (the
    /// steel spring's recoil through a ratchet that does not hold).
    Backswing,
    /// A tip sinks into a tooth beyond `contact.max_overlap_mm`.
    Overlap,
}

impl EventKind {
    /// Every kind, in the order of the summary's counts.
    pub const ALL: [Self; 6] = [
        Self::Catch,
        Self::Release,
        Self::Slip,
        Self::Tunnel,
        Self::Backswing,
        Self::Overlap,
    ];

    /// Its name in events.csv, metrics.json and `--at`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Catch => "catch",
            Self::Release => "release",
            Self::Slip => "slip",
            Self::Tunnel => "tunnel",
            Self::Backswing => "backswing",
            Self::Overlap => "overlap",
        }
    }

    /// Whether pictures mark it (what goes wrong: not catches and releases).
    #[must_use]
    pub fn is_marked(self) -> bool {
        !matches!(self, Self::Catch | Self::Release)
    }

    /// Whether it is a tip going back over its steep face (a slip or a tunnelling): what the
    /// trace's tunnelling counter counts.
    #[must_use]
    pub fn is_crossing(self) -> bool {
        matches!(self, Self::Slip | Self::Tunnel)
    }

    /// Index into [`EventKind::ALL`].
    #[must_use]
    pub fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for EventKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One event.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RatchetEvent {
    /// End of the step it happened in, ms.
    pub t_ms: f64,
    /// What happened.
    pub kind: EventKind,
    /// The beam (0-based), or `None` for the shaft's backswing.
    pub beam: Option<u32>,
    /// Ring–shaft angle then, degrees (θ_coil − θ_shaft; unwrapped).
    pub phi_deg: f64,
    /// The beam's resultant tip force then, mN (0 for a backswing).
    pub force_mn: f64,
    /// The beam's tip overlap with the teeth then, mm (for a slip or tunnelling: the deepest
    /// since the tip last settled behind a crest; for a backswing: 0).
    pub overlap_mm: f64,
    /// For a backswing, how far the shaft has turned back, degrees; otherwise 0.
    pub back_deg: f64,
}

/// How long after an event a still or a frame marks it, ms (chosen: 1 ms, an eighth of a coil
/// cycle: a slip shows in the frames around it, not for the rest of the stroke). A video frame
/// also marks every event since the frame before, so none falls between frames.
pub const MARK_MS: f64 = 1.0;

/// Events a run keeps at most (chosen: 400 000, ≈ 25 MB; a chattering 10-beam ratchet makes
/// ≈ 30 000 a simulated second). Past it they are still counted, not kept.
pub const MAX_EVENTS: usize = 400_000;

/// A run's events, and how many of each kind happened (kept or not).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EventLog {
    /// The events kept, time increasing (at most [`MAX_EVENTS`]).
    pub events: Vec<RatchetEvent>,
    /// How many of each kind happened, in [`EventKind::ALL`]'s order.
    pub counts: [u64; 6],
}

impl EventLog {
    /// Records one event.
    pub fn push(&mut self, e: RatchetEvent) {
        self.counts[e.kind.index()] += 1;
        if self.events.len() < MAX_EVENTS {
            self.events.push(e);
        }
    }

    /// Events happened but not kept (past [`MAX_EVENTS`]).
    #[must_use]
    pub fn dropped(&self) -> u64 {
        self.counts.iter().sum::<u64>() - self.events.len() as u64
    }

    /// The events from time `t` (ms) on; the counts those kept give.
    #[must_use]
    pub fn since(&self, t: f64) -> Self {
        let mut out = Self::default();
        for e in self.events.iter().filter(|e| e.t_ms >= t) {
            out.push(*e);
        }
        out
    }

    /// The kept events of `kind` within `[from, to]` ms.
    pub fn of_kind(
        &self,
        kind: EventKind,
        from: f64,
        to: f64,
    ) -> impl Iterator<Item = &RatchetEvent> {
        self.events
            .iter()
            .filter(move |e| e.kind == kind && e.t_ms >= from && e.t_ms <= to)
    }

    /// The events a picture marks (slips, tunnelling, backswings, overlaps: what goes wrong;
    /// catches and releases show as the engaged tint) within `[from, to]` ms.
    #[must_use]
    pub fn marks(&self, from: f64, to: f64) -> Vec<RatchetEvent> {
        let start = self.events.partition_point(|e| e.t_ms < from);
        self.events[start..]
            .iter()
            .take_while(|e| e.t_ms <= to)
            .filter(|e| e.kind.is_marked())
            .copied()
            .collect()
    }

    /// events.csv: `comment` (`# `-prefixed lines: the trace's provenance), the header, one
    /// row per kept event.
    pub fn write_csv(&self, comment: &str, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        w.write_all(comment.as_bytes())?;
        if self.dropped() > 0 {
            writeln!(
                w,
                "# {} more events happened and are counted in metrics.json, not listed (at most \
                 {MAX_EVENTS} are kept)",
                self.dropped()
            )?;
        }
        writeln!(w, "t_ms,event,beam,phi_deg,force_mn,overlap_mm,back_deg")?;
        for e in &self.events {
            writeln!(
                w,
                "{:.6},{},{},{:.4},{:.4},{:.6},{:.4}",
                e.t_ms,
                e.kind,
                e.beam.map_or(String::new(), |b| b.to_string()),
                e.phi_deg,
                e.force_mn,
                e.overlap_mm,
                e.back_deg
            )?;
        }
        Ok(())
    }
}

/// What metrics.json says of a contact run's events (every field `None` for a run without
/// them, so every run has the same columns: `contact.events.slip` and the like, for `--where`).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct EventSummary {
    /// Catches over the whole contact run.
    pub catch: Option<u64>,
    /// Releases.
    pub release: Option<u64>,
    /// Slips (a tip back over its steep face's crest within the overlap guard: the design).
    pub slip: Option<u64>,
    /// Tunnellings (the same, through the tooth: the solver).
    pub tunnel: Option<u64>,
    /// Backswings of the shaft past a catch.
    pub backswing: Option<u64>,
    /// Tips sunk beyond the overlap guard.
    pub overlap: Option<u64>,
    /// Slips and tunnellings in the steady window, per coil cycle.
    pub slips_per_cycle: Option<f64>,
    /// Catches in the steady window, per coil cycle (all beams).
    pub catches_per_cycle: Option<f64>,
    /// Backswings in the steady window, per coil cycle.
    pub backswings_per_cycle: Option<f64>,
    /// When the first slip or tunnelling happened, s (`None` also when none did).
    pub first_slip_s: Option<f64>,
    /// The beams that slipped or tunnelled at least once (among the kept events).
    pub beams_slipped: Option<Vec<u32>>,
    /// Events counted but not listed in events.csv (past its bound).
    pub not_listed: Option<u64>,
}

impl EventSummary {
    /// The summary of `log` with the steady window `[from, to]` ms of `cycles` coil cycles.
    #[must_use]
    pub fn of(log: &EventLog, from: f64, to: f64, cycles: u32) -> Self {
        let c = log.counts;
        let in_window = |k: EventKind| log.of_kind(k, from, to).count() as f64;
        let per_cycle = |n: f64| {
            Some(if cycles > 0 {
                n / f64::from(cycles)
            } else {
                0.0
            })
        };
        let slipped = |e: &&RatchetEvent| e.kind.is_crossing();
        let mut beams: Vec<u32> = log
            .events
            .iter()
            .filter(slipped)
            .filter_map(|e| e.beam)
            .collect();
        beams.sort_unstable();
        beams.dedup();
        Self {
            catch: Some(c[0]),
            release: Some(c[1]),
            slip: Some(c[2]),
            tunnel: Some(c[3]),
            backswing: Some(c[4]),
            overlap: Some(c[5]),
            slips_per_cycle: per_cycle(in_window(EventKind::Slip) + in_window(EventKind::Tunnel)),
            catches_per_cycle: per_cycle(in_window(EventKind::Catch)),
            backswings_per_cycle: per_cycle(in_window(EventKind::Backswing)),
            first_slip_s: log.events.iter().find(slipped).map(|e| e.t_ms / 1000.0),
            beams_slipped: Some(beams),
            not_listed: Some(log.dropped()),
        }
    }

    /// Slips and tunnellings together (0 without events).
    #[must_use]
    pub fn slips_and_tunnels(&self) -> u64 {
        self.slip.unwrap_or(0) + self.tunnel.unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(t: f64, kind: EventKind) -> RatchetEvent {
        RatchetEvent {
            t_ms: t,
            kind,
            beam: Some(1),
            phi_deg: 0.0,
            force_mn: 0.0,
            overlap_mm: 0.0,
            back_deg: 0.0,
        }
    }

    #[test]
    fn the_log_counts_past_its_bound_and_the_summary_reads_the_window() {
        let mut log = EventLog::default();
        for i in 0..(MAX_EVENTS + 5) {
            log.push(ev(i as f64 * 1e-3, EventKind::Catch));
        }
        assert_eq!(log.counts[0], (MAX_EVENTS + 5) as u64);
        assert_eq!(log.dropped(), 5);
        let mut small = EventLog::default();
        small.push(ev(1.0, EventKind::Catch));
        small.push(ev(5.0, EventKind::Slip));
        small.push(ev(6.0, EventKind::Catch));
        small.push(ev(7.0, EventKind::Tunnel));
        let s = EventSummary::of(&small, 4.0, 8.0, 2);
        assert_eq!((s.catch, s.slip, s.tunnel), (Some(2), Some(1), Some(1)));
        assert_eq!(s.slips_per_cycle, Some(1.0));
        assert_eq!(s.catches_per_cycle, Some(0.5));
        assert_eq!(s.first_slip_s, Some(0.005));
        assert_eq!(s.beams_slipped, Some(vec![1]));
        let mut csv = Vec::new();
        small.write_csv("# spinwing test\n", &mut csv).unwrap();
        let text = String::from_utf8(csv).unwrap();
        assert!(
            text.starts_with("# spinwing test\nt_ms,event,beam,"),
            "{text}"
        );
        assert!(text.contains("\n5.000000,slip,1,"), "{text}");
        assert_eq!(small.since(5.5).counts, [1, 0, 0, 1, 0, 0]);
    }
}
