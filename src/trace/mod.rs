//! Time series of a simulation: the [`Trace`] both models produce, and its [`Metrics`].

mod clock;
mod contact;
mod csv;
pub mod events;
mod flight;
mod float_text;
mod metrics;
pub mod moment;
mod provenance;
mod sample;

pub use self::clock::{FineWindow, SampleClock};
pub use self::contact::{BeamSample, ContactChannels, ContactMetrics, ContactSample};
pub use self::flight::{write_flight_csv, FlightMetrics, FlightSample, FLIGHT_COLUMNS};
pub use self::metrics::{Ledger, Metrics, SteadyState};
pub use self::provenance::Provenance;
pub use self::sample::{unit_of, Column, Sample, COLUMNS};

/// Which model produced a trace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// The paper's reduced ODE model, Eq. (10)–(13).
    Reduced,
    /// The rigid-body model in rapier3d.
    Rigid,
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Reduced => "reduced",
            Self::Rigid => "rigid",
        })
    }
}

/// A simulation's time series: samples at the times of a [`SampleClock`] (a fixed rate, or a
/// finer one inside a window), plus what is needed to read them.
#[derive(Debug, Clone)]
pub struct Trace {
    /// The model that produced it.
    pub model: ModelKind,
    /// What produced it (robot, overrides, model, step, version).
    pub provenance: Provenance,
    /// Square-wave drive frequency, Hz (the coil is expected at half of it).
    pub drive_frequency_hz: f64,
    /// Samples, time increasing, starting at t = 0.
    pub samples: Vec<Sample>,
    /// The contact ratchet's per-beam channels, one set per sample (rigid model with
    /// `ratchet.kind = "contact"` only).
    pub contact: Option<ContactChannels>,
    /// The free body's channels, one per sample (rigid model with `flight.mode = "free"`
    /// only).
    pub flight: Option<Vec<FlightSample>>,
}

impl Trace {
    /// The coil period expected from the drive (2 / f_drive), ms.
    #[must_use]
    pub fn coil_period_ms(&self) -> f64 {
        2000.0 / self.drive_frequency_hz
    }

    /// The last sample's time, ms.
    #[must_use]
    pub fn end_time(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t)
    }

    /// The first sample with a NaN or infinite value, as (time ms, CSV column), if any.
    #[must_use]
    pub fn first_non_finite(&self) -> Option<(f64, &'static str)> {
        // Most traces are wholly finite: one quick pass over the channels, then the search by
        // column (the same answer) only from the first sample the quick pass doubts.
        let doubtful = self
            .samples
            .iter()
            .position(|s| !s.is_bounded())
            .unwrap_or(self.samples.len());
        let sample = self.samples[doubtful..].iter().find_map(|s| {
            COLUMNS
                .iter()
                .find(|c| !(c.get)(s).is_finite())
                .map(|c| (s.t, c.header))
        });
        sample.or_else(|| {
            let (i, what) = self.contact.as_ref()?.first_non_finite()?;
            Some((self.samples.get(i).map_or(0.0, |s| s.t), what))
        })
    }

    /// The contact ratchet's beams at time `t` (ms), interpolated like [`Trace::at`]; `None`
    /// for a trace without contact channels.
    #[must_use]
    pub fn beams_at(&self, t: f64) -> Option<Vec<BeamSample>> {
        let c = self.contact.as_ref()?;
        let s = &self.samples;
        if s.is_empty() || c.samples.len() != s.len() {
            return None;
        }
        if t <= s[0].t {
            return Some(c.beams_of(0).to_vec());
        }
        if t >= s[s.len() - 1].t {
            return Some(c.beams_of(s.len() - 1).to_vec());
        }
        let i = s.partition_point(|x| x.t <= t) - 1;
        let u = (t - s[i].t) / (s[i + 1].t - s[i].t);
        Some(c.beams_between(i, u))
    }

    /// The free body's channels at time `t` (ms), interpolated linearly between the two
    /// neighbouring samples (`on_table` from the earlier one); `None` for a clamped trace. `t` is
    /// clamped to the trace.
    #[must_use]
    pub fn flight_at(&self, t: f64) -> Option<FlightSample> {
        let f = self.flight.as_ref()?;
        let s = &self.samples;
        if s.is_empty() || f.len() != s.len() {
            return None;
        }
        if t <= s[0].t {
            return Some(f[0]);
        }
        if t >= s[s.len() - 1].t {
            return Some(f[s.len() - 1]);
        }
        let i = s.partition_point(|x| x.t <= t) - 1;
        let u = (t - s[i].t) / (s[i + 1].t - s[i].t);
        Some(FlightSample::lerp(&f[i], &f[i + 1], u, t))
    }

    /// Samples the trace at time `t` (ms), interpolating continuous channels linearly between the
    /// two neighbouring samples; the ratchet state is taken from the earlier one, so a pose is
    /// never blended across an engage or release. `t` is clamped to the trace.
    #[must_use]
    pub fn at(&self, t: f64) -> Sample {
        let s = &self.samples;
        if s.is_empty() {
            return Sample::default();
        }
        if t <= s[0].t {
            return s[0];
        }
        if t >= s[s.len() - 1].t {
            return s[s.len() - 1];
        }
        let i = s.partition_point(|x| x.t <= t) - 1;
        let (a, b) = (&s[i], &s[i + 1]);
        let u = (t - a.t) / (b.t - a.t);
        Sample {
            t,
            ..Sample::lerp(a, b, u)
        }
    }

    /// The part of the trace from time `t` (ms) on: its samples, and the contact channels'
    /// beside them (what a video's window shows, for the warnings about it).
    #[must_use]
    pub fn since(&self, t: f64) -> Self {
        let i0 = self.samples.partition_point(|x| x.t < t);
        let contact = self.contact.as_ref().map(|c| c.since(i0, t));
        let flight = self.flight.as_ref().map(|f| f[i0.min(f.len())..].to_vec());
        Self {
            samples: self.samples[i0..].to_vec(),
            contact,
            flight,
            provenance: self.provenance.clone(),
            ..*self
        }
    }

    /// Computes the steady-state metrics over the last `steady_cycles` coil cycles.
    #[must_use]
    pub fn metrics(&self, steady_cycles: u32, max_coil_angle_deg: f64) -> Metrics {
        metrics::compute(self, steady_cycles, max_coil_angle_deg)
    }
}
