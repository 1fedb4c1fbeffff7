//! Time series of a simulation: the [`Trace`] both models produce, and its [`Metrics`].

mod float_text;
mod metrics;
mod sample;

pub use self::metrics::{Ledger, Metrics};
pub use self::sample::{Column, Sample, COLUMNS};

use std::io::Write;

/// Which model produced a trace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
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

/// A simulation's time series: samples at a fixed rate, plus what is needed to read them.
#[derive(Debug, Clone)]
pub struct Trace {
    /// The model that produced it.
    pub model: ModelKind,
    /// Name of the robot simulated.
    pub robot: String,
    /// Square-wave drive frequency, Hz (the coil is expected at half of it).
    pub drive_frequency_hz: f64,
    /// Samples, time increasing, starting at t = 0.
    pub samples: Vec<Sample>,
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
    /// Rows are formatted into one reused block and handed to `w` 64 KiB at a time (a
    /// `BufWriter` passes writes that large straight through), the numbers by
    /// `float_text::write_f32`: the text of `{}` without `fmt`'s machinery.
    pub fn write_csv(&self, mut w: impl Write) -> std::io::Result<()> {
        const BLOCK: usize = 64 * 1024;
        let header: Vec<&str> = COLUMNS.iter().map(|c| c.header).collect();
        writeln!(w, "{}", header.join(","))?;
        let row_max = COLUMNS.len() * (float_text::MAX_LEN + 1);
        let mut block = vec![0u8; BLOCK + row_max];
        let mut len = 0;
        for s in &self.samples {
            for (i, c) in COLUMNS.iter().enumerate() {
                if i > 0 {
                    block[len] = b',';
                    len += 1;
                }
                let cell = (&mut block[len..len + float_text::MAX_LEN])
                    .try_into()
                    .expect("MAX_LEN bytes");
                len += float_text::write_f32(cell, (c.get)(s) as f32);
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
