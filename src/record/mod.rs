//! An interactive recording of a run for the Rerun viewer (`--record run.rrd`; open it with
//! `rerun run.rrd` or the web viewer): the parts' meshes from the one part geometry (the glTF's
//! nodes, [`crate::export::nodes`]) and their poses over time, each Kapton beam's link at its
//! pivot turned by its deflection, the contact ratchet's tip forces as arrows at the contact
//! points, every trace.csv channel as a time series, the ratchet's events and the run's warnings
//! as log lines — on one timeline, `sim_time` (simulated seconds).
//!
//! Entities: `robot/<node>` (meshes, static; transforms over time; `robot/shaft/beam_<i>` below
//! the shaft), `robot/tip_forces` (arrows, mN drawn as mm at [`FORCE_MM_PER_MN`]),
//! `trace/<column>` (scalars, trace.csv's header and unit), `events` and `warnings` (text logs).
//! Positions are the robot frame's, mm, +z along the spin axis downwards (DESIGN §1).
//!
//! Bounded: at most [`MAX_RECORDED_SAMPLES`] samples are recorded; a longer run is decimated to
//! every Nth sample, and the recording says which N (`recording/decimation`).

mod logged;

use self::logged::{log_contact, log_parts, time_column};
use std::path::Path;

use crate::export::nodes::{beam_deflections, node_angle, node_meshes, NODES};
use crate::geometry::{Material, PartGeometry, RobotMesh};
use crate::output::OutputError;
use crate::trace::events::EventKind;
use crate::trace::{Sample, Trace, COLUMNS};

/// Samples a recording holds at most (chosen: 40 000, two seconds at the 20 kHz the contact
/// ratchet's traces use; ≈ 60 MB of poses and channels).
pub const MAX_RECORDED_SAMPLES: usize = 40_000;

/// The tip-force arrows' scale, mm per mN (chosen: a 20 mN catch as long as the ring's radius,
/// ≈ 1.4 mm).
pub const FORCE_MM_PER_MN: f32 = 0.07;

/// The timeline every entity is logged on.
pub const TIMELINE: &str = "sim_time";

/// What went wrong writing a recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The decimation asked for would record more than the bound.
    #[error(
        "--record-every {every}: {samples} samples of the run would record {recorded}, more than \
         the {limit} a recording holds; record every {need}th sample or more (or leave \
         --record-every out to choose it)"
    )]
    TooManySamples {
        /// The decimation asked for.
        every: usize,
        /// Samples in the run.
        samples: usize,
        /// What it would record.
        recorded: usize,
        /// The bound.
        limit: usize,
        /// The least decimation that fits.
        need: usize,
    },
    /// The file cannot be written there.
    #[error("--record {path}: cannot be written ({cause}); choose another path")]
    BadPath {
        /// The path.
        path: String,
        /// Why.
        cause: String,
    },
    /// `--record-every 0`.
    #[error("--record-every 0: record every Nth sample, N ≥ 1")]
    ZeroDecimation,
    /// The SDK refused to write.
    #[error("writing the Rerun recording: {0}")]
    Sdk(String),
    /// The file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl crate::InputError for RecordError {
    fn is_input_error(&self) -> bool {
        matches!(
            self,
            Self::TooManySamples { .. } | Self::ZeroDecimation | Self::BadPath { .. }
        ) || matches!(self, Self::Output(e) if e.is_input_error())
    }
}

/// What a recording holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Recorded {
    /// Samples recorded.
    pub samples: usize,
    /// Every how many of the run's samples one was recorded.
    pub every: usize,
    /// Events logged.
    pub events: usize,
}

/// Where a command records its run, and how densely.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordTo {
    /// The `.rrd` file.
    pub path: std::path::PathBuf,
    /// Record every Nth sample (`None`: all, or the least N within [`MAX_RECORDED_SAMPLES`]).
    pub every: Option<usize>,
}

impl RecordTo {
    /// Checks the path (an `.rrd` file that can be written) and the decimation against a run of
    /// about `samples` samples, before the run.
    pub fn check(&self, samples: usize) -> Result<(), RecordError> {
        let bad = |cause: String| RecordError::BadPath {
            path: self.path.display().to_string(),
            cause,
        };
        if self.path.extension().and_then(|e| e.to_str()) != Some("rrd") {
            return Err(bad("expected a .rrd file".into()));
        }
        crate::output::check_file(&self.path).map_err(|e| match e {
            OutputError::BadFile { cause, .. } | OutputError::UnwritableDir { cause, .. } => {
                bad(cause)
            }
            other => RecordError::Output(other),
        })?;
        decimation(samples, self.every).map(|_| ())
    }

    /// Writes the recording of `trace` with `warnings` (robot geometry `g`).
    pub fn write(
        &self,
        g: &PartGeometry,
        trace: &Trace,
        warnings: &[String],
    ) -> Result<Recorded, RecordError> {
        let every = decimation(trace.samples.len(), self.every)?;
        write_rrd(g, trace, warnings, &self.path, every)
    }
}

/// The decimation for `samples` samples: `every` as given (checked against the bound), or the
/// least that fits.
pub fn decimation(samples: usize, every: Option<usize>) -> Result<usize, RecordError> {
    let need = samples.div_ceil(MAX_RECORDED_SAMPLES).max(1);
    match every {
        None => Ok(need),
        Some(0) => Err(RecordError::ZeroDecimation),
        Some(k) if samples.div_ceil(k) > MAX_RECORDED_SAMPLES => Err(RecordError::TooManySamples {
            every: k,
            samples,
            recorded: samples.div_ceil(k),
            limit: MAX_RECORDED_SAMPLES,
            need,
        }),
        Some(k) => Ok(k),
    }
}

fn sdk(e: impl std::fmt::Display) -> RecordError {
    RecordError::Sdk(e.to_string())
}

/// Points per tooth pitch of the table of the renderer's beam pose (chosen: 512, a table cell
/// 0.016° of ring turn on 45 teeth).
const POSE_TABLE_POINTS: usize = 512;

/// Each beam's deflection (rad) in each of `samples` as pictures draw it: the contact ratchet's
/// simulated one; otherwise the renderer's rule ([`PartGeometry::clear_deflection`]) from a
/// table over one tooth pitch — every beam is beam 0 turned by 2πi/B, and the teeth repeat every
/// pitch — interpolated (the rule itself costs a root search per beam and sample: 1 s for a
/// second of trace).
fn drawn_deflections(g: &PartGeometry, trace: &Trace, samples: &[&Sample]) -> Vec<Vec<f64>> {
    if trace.contact.is_some() {
        return beam_deflections(g, trace, samples);
    }
    let (beams, pitch) = (g.beams.count, g.ring.profile.pitch());
    let n = POSE_TABLE_POINTS;
    let table: Vec<f64> = (0..=n)
        .map(|k| {
            g.clear_deflection(0, pitch * k as f64 / n as f64)
                .unwrap_or(0.0)
        })
        .collect();
    let at = |phi: f64| {
        let x = phi.rem_euclid(pitch) / pitch * n as f64;
        let k = (x.floor() as usize).min(n - 1);
        let u = x - k as f64;
        table[k] + (table[k + 1] - table[k]) * u
    };
    samples
        .iter()
        .map(|s| {
            (0..beams)
                .map(|i| {
                    let turn = std::f64::consts::TAU * f64::from(i) / f64::from(beams);
                    at(s.theta_coil - s.theta_shaft - turn)
                })
                .collect()
        })
        .collect()
}

/// An entity name for a node (`coil rotor + ring` → `coil_rotor_ring`).
fn entity_name(node: &str) -> String {
    node.split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .collect::<Vec<_>>()
        .join("_")
}

/// A turn by `angle` about +z as Rerun's quaternion (x, y, z, w).
fn about_z(angle: f64) -> rerun::Quaternion {
    let h = 0.5 * angle;
    rerun::Quaternion::from_xyzw([0.0, 0.0, h.sin() as f32, h.cos() as f32])
}

/// Writes the recording of `trace` (of the robot with geometry `g`) with `warnings` to `path`,
/// every `every`th sample ([`decimation`]); atomically (a temporary file renamed into place).
pub fn write_rrd(
    g: &PartGeometry,
    trace: &Trace,
    warnings: &[String],
    path: &Path,
    every: usize,
) -> Result<Recorded, RecordError> {
    crate::output::check_file(path)?;
    let tmp = crate::output::temp_path(path);
    crate::output::register_temporary(&tmp);
    let result = record(g, trace, warnings, &tmp, every);
    let result = result.and_then(|r| {
        std::fs::rename(&tmp, path).map_err(|source| {
            RecordError::Output(OutputError::Write {
                path: path.display().to_string(),
                source,
            })
        })?;
        Ok(r)
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    crate::output::unregister_temporary(&tmp);
    result
}

fn record(
    g: &PartGeometry,
    trace: &Trace,
    warnings: &[String],
    file: &Path,
    every: usize,
) -> Result<Recorded, RecordError> {
    let rec = rerun::RecordingStreamBuilder::new("spinwing")
        .save(file)
        .map_err(sdk)?;
    let samples: Vec<&Sample> = trace.samples.iter().step_by(every.max(1)).collect();
    let times: Vec<f64> = samples.iter().map(|s| s.t / 1000.0).collect();
    let time = || time_column(&times);

    rec.log_static("robot", &rerun::ViewCoordinates::RIGHT_HAND_Z_DOWN())
        .map_err(sdk)?;
    rec.log_static(
        "recording/decimation",
        &rerun::TextDocument::new(format!(
            "{}\n\nevery {every} of the run's {} samples recorded ({} in all); events and \
             warnings are all here",
            trace.provenance.summary(),
            trace.samples.len(),
            samples.len()
        )),
    )
    .map_err(sdk)?;

    log_parts(&rec, g, trace, &samples, &times)?;
    // Every trace.csv channel as a time series.
    for c in COLUMNS.iter().skip(1) {
        rec.send_columns(
            format!("trace/{}", c.header),
            [time()],
            rerun::Scalars::new(samples.iter().map(|s| (c.get)(s)))
                .columns_of_unit_batches()
                .map_err(sdk)?,
        )
        .map_err(sdk)?;
    }
    let mut events = 0;
    if let Some(ch) = trace
        .contact
        .as_ref()
        .filter(|c| c.samples.len() == trace.samples.len())
    {
        events = log_contact(&rec, g, trace, ch, every, &times)?;
    }
    rec.set_duration_secs(TIMELINE, times.first().copied().unwrap_or(0.0));
    for w in warnings {
        rec.log(
            "warnings",
            &rerun::TextLog::new(w.as_str()).with_level(rerun::TextLogLevel::WARN),
        )
        .map_err(sdk)?;
    }
    rec.flush_blocking().map_err(sdk)?;
    drop(rec);
    Ok(Recorded {
        samples: samples.len(),
        every,
        events,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tabulated_beam_pose_is_the_renderers_rule() {
        //! Every beam at every ring–shaft angle: the table's pose within 2 mrad of
        //! `clear_deflection` (a table cell's turn; away from the jump where a tip crosses a
        //! crest).
        let r =
            crate::robot::Robot::load("mechanism", &["simulation.duration_s=0.01".into()]).unwrap();
        let g = &r.geometry;
        let samples: Vec<Sample> = (0..997)
            .map(|k| Sample {
                theta_coil: f64::from(k) * 0.0173,
                theta_shaft: -f64::from(k) * 0.0031,
                ..Sample::default()
            })
            .collect();
        let refs: Vec<&Sample> = samples.iter().collect();
        let trace = Trace {
            model: crate::trace::ModelKind::Reduced,
            provenance: Default::default(),
            drive_frequency_hz: 500.0,
            samples: samples.clone(),
            contact: None,
            flight: None,
        };
        let table = drawn_deflections(g, &trace, &refs);
        let exact = beam_deflections(g, &trace, &refs);
        let mut off = 0;
        for (a, b) in table.iter().zip(&exact) {
            for (x, y) in a.iter().zip(b) {
                off += usize::from((x - y).abs() > 2e-3);
            }
        }
        assert!(
            off * 200 < table.len() * g.beams.count as usize,
            "{off} poses off"
        );
    }
}
