//! Time series of a simulation: the [`Trace`] both models produce, and its [`Metrics`].

mod clock;
mod contact;
mod float_text;
mod metrics;
mod provenance;
mod sample;

pub use self::clock::{FineWindow, SampleClock};
pub use self::contact::{BeamSample, ContactChannels, ContactMetrics, ContactSample};
pub use self::metrics::{Ledger, Metrics, SteadyState};
pub use self::provenance::Provenance;
pub use self::sample::{Column, Sample, COLUMNS};

use std::io::Write;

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
        let sample = self.samples.iter().find_map(|s| {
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

    /// Writes the trace as CSV (header of `name_unit` columns; values as the shortest text of
    /// their f32 rounding, so files are compact and byte-identical for identical traces).
    ///
    /// A contact-ratchet trace has more columns after these: `loaded_beams`,
    /// `tunnelling_events`, `max_overlap_mm`, `e_ratchet_friction_uj`, then per beam `i`
    /// `beam{i}_deflection_deg`, `beam{i}_force_mn` (the resultant on its tip) and
    /// `beam{i}_contact`.
    ///
    /// Rows are formatted into one reused block and handed to `w` 64 KiB at a time (a
    /// `BufWriter` passes writes that large straight through), the numbers by
    /// `float_text::write_f32`: the text of `{}` without `fmt`'s machinery.
    pub fn write_csv(&self, mut w: impl Write) -> std::io::Result<()> {
        const BLOCK: usize = 64 * 1024;
        let mut header: Vec<String> = COLUMNS.iter().map(|c| c.header.to_string()).collect();
        let contact = self
            .contact
            .as_ref()
            .filter(|c| c.samples.len() == self.samples.len());
        let mut extra_columns = 0;
        if let Some(c) = contact {
            header.extend(
                [
                    "loaded_beams",
                    "tunnelling_events",
                    "max_overlap_mm",
                    "e_ratchet_friction_uj",
                ]
                .map(String::from),
            );
            for i in 0..c.beams {
                header.push(format!("beam{i}_deflection_deg"));
                header.push(format!("beam{i}_force_mn"));
                header.push(format!("beam{i}_contact"));
            }
            extra_columns = 4 + 3 * c.beams;
        }
        writeln!(w, "{}", header.join(","))?;
        let row_max = (COLUMNS.len() + extra_columns) * (float_text::MAX_LEN + 1);
        let mut block = vec![0u8; BLOCK + row_max];
        let mut len = 0;
        let cell = |block: &mut [u8], len: &mut usize, first: bool, v: f32| {
            if !first {
                block[*len] = b',';
                *len += 1;
            }
            let out = (&mut block[*len..*len + float_text::MAX_LEN])
                .try_into()
                .expect("MAX_LEN bytes");
            *len += float_text::write_f32(out, v);
        };
        for (k, s) in self.samples.iter().enumerate() {
            for (i, c) in COLUMNS.iter().enumerate() {
                cell(&mut block, &mut len, i == 0, (c.get)(s) as f32);
            }
            if let Some(c) = contact {
                let m = &c.samples[k];
                for v in [m.loaded_beams, m.tunnelling, m.max_overlap, m.e_friction] {
                    cell(&mut block, &mut len, false, v as f32);
                }
                for b in c.beams_of(k) {
                    let deg = (f64::from(b.deflection) * crate::units::DEG_PER_RAD) as f32;
                    cell(&mut block, &mut len, false, deg);
                    cell(&mut block, &mut len, false, b.force_mn() as f32);
                    cell(&mut block, &mut len, false, b.contact);
                }
            }
            block[len] = b'\n';
            len += 1;
            if len >= BLOCK {
                w.write_all(&block[..len])?;
                len = 0;
            }
        }
        w.write_all(&block[..len])
    }

    /// Computes the steady-state metrics over the last `steady_cycles` coil cycles.
    #[must_use]
    pub fn metrics(&self, steady_cycles: u32, max_coil_angle_deg: f64) -> Metrics {
        metrics::compute(self, steady_cycles, max_coil_angle_deg)
    }
}
