//! Picking an instant of a run by what happens then (`render --at slip`, `snapshots --at
//! catch:3`, `video --at engaged`): a time in seconds, or the first (or Nth) engaged or free
//! span, catch, slip, tunnelling, backswing or overlap at steady state.

use super::events::EventKind;
use super::Trace;

/// What `--at` names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Moment {
    /// A time, s.
    Seconds(f64),
    /// The `n`th (1-based) of `what` in the steady window.
    Named {
        /// What happens.
        what: Happening,
        /// Which one, counting from 1.
        n: u32,
    },
}

/// What a named moment is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Happening {
    /// The middle of a span with the ratchet engaged.
    Engaged,
    /// The middle of a span with it free.
    Free,
    /// The instant the ratchet engages (the trace's engaged channel rising: every model).
    Catch,
    /// A contact ratchet's event of this kind (slip, tunnel, backswing, overlap).
    Event(EventKind),
}

impl Happening {
    /// Every name `--at` takes, for the messages.
    pub const NAMES: [&'static str; 7] = [
        "engaged",
        "free",
        "catch",
        "slip",
        "tunnel",
        "backswing",
        "overlap",
    ];

    fn name(self) -> &'static str {
        match self {
            Self::Engaged => "engaged",
            Self::Free => "free",
            Self::Catch => "catch",
            Self::Event(k) => k.name(),
        }
    }
}

impl std::str::FromStr for Moment {
    type Err = String;

    /// Seconds (`0.25`), or a name with an optional count (`slip`, `catch:3`).
    fn from_str(text: &str) -> Result<Self, String> {
        let text = text.trim();
        if let Ok(s) = text.parse::<f64>() {
            return Ok(Self::Seconds(s));
        }
        let (name, n) = match text.split_once(':') {
            Some((name, n)) => (
                name,
                n.trim()
                    .parse::<u32>()
                    .ok()
                    .filter(|&n| n >= 1)
                    .ok_or_else(|| {
                        format!("`{text}`: the count after `:` must be a whole number ≥ 1")
                    })?,
            ),
            None => (text, 1),
        };
        let what = match name.trim() {
            "engaged" => Happening::Engaged,
            "free" => Happening::Free,
            "catch" => Happening::Catch,
            "slip" => Happening::Event(EventKind::Slip),
            "tunnel" => Happening::Event(EventKind::Tunnel),
            "backswing" => Happening::Event(EventKind::Backswing),
            "overlap" => Happening::Event(EventKind::Overlap),
            _ => {
                return Err(format!(
                    "`{text}`: expected seconds or one of {} (optionally `:N` for the Nth at \
                     steady state)",
                    Happening::NAMES.join(", ")
                ))
            }
        };
        Ok(Self::Named { what, n })
    }
}

impl std::fmt::Display for Moment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Seconds(s) => write!(f, "{s}"),
            Self::Named { what, n: 1 } => f.write_str(what.name()),
            Self::Named { what, n } => write!(f, "{}:{n}", what.name()),
        }
    }
}

/// The instants (ms) of `what` in `[from, to]` ms of `trace`, time increasing (events of one
/// step, on several beams, one instant).
#[must_use]
pub fn instants(trace: &Trace, what: Happening, from: f64, to: f64) -> Vec<f64> {
    let s = &trace.samples;
    let inside = |t: f64| t >= from && t <= to;
    match what {
        Happening::Catch => (1..s.len())
            .filter(|&i| s[i].engaged > 0.5 && s[i - 1].engaged <= 0.5 && inside(s[i].t))
            .map(|i| s[i].t)
            .collect(),
        Happening::Engaged | Happening::Free => {
            let want = what == Happening::Engaged;
            let mut out = Vec::new();
            let mut i = s.partition_point(|x| x.t < from);
            while i < s.len() && s[i].t <= to {
                let state = s[i].engaged > 0.5;
                let mut j = i;
                while j + 1 < s.len() && s[j + 1].t <= to && (s[j + 1].engaged > 0.5) == state {
                    j += 1;
                }
                if state == want {
                    out.push(0.5 * (s[i].t + s[j].t));
                }
                i = j + 1;
            }
            out
        }
        Happening::Event(kind) => trace.contact.as_ref().map_or_else(Vec::new, |c| {
            // Beams that slip together (in one step) make one instant.
            let mut t: Vec<f64> = c.events.of_kind(kind, from, to).map(|e| e.t_ms).collect();
            t.dedup();
            t
        }),
    }
}

/// The instant (ms) `moment` names in `trace`, whose steady window starts at `window_from`
/// ms: a time as given; a named one, the Nth in the window. The error says what the run has
/// instead (how many there are in the window and before it, the first one's time).
pub fn locate(trace: &Trace, moment: Moment, window_from: f64) -> Result<f64, String> {
    let (what, n) = match moment {
        Moment::Seconds(s) => return Ok(s * 1000.0),
        Moment::Named { what, n } => (what, n),
    };
    let end = trace.end_time();
    if let Happening::Event(kind) = what {
        if trace.contact.is_none() {
            return Err(format!(
                "`{moment}`: a {kind} is one of the contact ratchet's events, and this run has \
                 no beams on teeth ({} model); use --model rigid with ratchet.kind = contact",
                trace.model
            ));
        }
    }
    let found = instants(trace, what, window_from, end);
    if let Some(&t) = found.get(n as usize - 1) {
        return Ok(t);
    }
    let before = instants(trace, what, 0.0, window_from);
    let earlier = match before.first() {
        Some(t) => format!(
            "; {} before it, the first at {:.4} s (give that time instead)",
            before.len(),
            t / 1000.0
        ),
        None => "; none before it either".into(),
    };
    Err(format!(
        "`{moment}`: the steady window ({:.3}–{:.3} s) has {} {}{earlier}",
        window_from / 1000.0,
        end / 1000.0,
        found.len(),
        what.name(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::{ModelKind, Sample};

    fn trace() -> Trace {
        // Engaged on [1, 2] and [4, 5] ms, sampled every 0.5 ms.
        let samples = (0..=12)
            .map(|k| {
                let t = f64::from(k) * 0.5;
                Sample {
                    t,
                    engaged: f64::from(u8::from(
                        (1.0..=2.0).contains(&t) || (4.0..=5.0).contains(&t),
                    )),
                    ..Sample::default()
                }
            })
            .collect();
        Trace {
            model: ModelKind::Reduced,
            provenance: Default::default(),
            drive_frequency_hz: 500.0,
            samples,
            contact: None,
            flight: None,
        }
    }

    #[test]
    fn names_parse_and_find_their_instants_in_the_window() {
        assert_eq!("0.25".parse::<Moment>(), Ok(Moment::Seconds(0.25)));
        assert_eq!(
            "catch:2".parse::<Moment>(),
            Ok(Moment::Named {
                what: Happening::Catch,
                n: 2
            })
        );
        assert!("catch:0".parse::<Moment>().is_err());
        assert!("slips"
            .parse::<Moment>()
            .unwrap_err()
            .contains("engaged, free"));
        let t = trace();
        assert_eq!(locate(&t, "catch".parse().unwrap(), 0.0), Ok(1.0));
        assert_eq!(locate(&t, "catch:2".parse().unwrap(), 0.0), Ok(4.0));
        assert_eq!(locate(&t, "engaged:2".parse().unwrap(), 0.0), Ok(4.5));
        assert_eq!(locate(&t, "free".parse().unwrap(), 3.0), Ok(3.25));
        // Counted in the window only; the error says what came before.
        let e = locate(&t, "catch:2".parse().unwrap(), 3.0).unwrap_err();
        assert!(
            e.contains("has 1 catch") && e.contains("the first at 0.0010 s"),
            "{e}"
        );
        let e = locate(&t, "slip".parse().unwrap(), 0.0).unwrap_err();
        assert!(e.contains("contact ratchet"), "{e}");
    }
}
