//! Reading a simulation in progress: the state now, the trace so far, the coil's swing.

use super::{Inner, Simulation};
use crate::trace::{ModelKind, Sample, Trace};

impl Simulation {
    /// Every channel at the time reached (for the rigid model, at the last step boundary).
    pub fn state(&self) -> Sample {
        match &self.inner {
            Inner::Reduced(r) => match r.before {
                None => r.core.sample_now(&r.laws),
                Some((core, _)) => {
                    // The step that crossed the time reached, taken again to end there.
                    let mut c = core;
                    let mut scratch = Vec::new();
                    while c.t < self.now {
                        if c.step(&r.laws, &r.set, self.now, &mut scratch).is_err() {
                            return r.core.sample_now(&r.laws);
                        }
                    }
                    c.sample_now(&r.laws)
                }
            },
            Inner::Shafted(r) => {
                let shaft = r.shaft();
                match r.before {
                    None => r.core.sample_now(&r.laws, &shaft),
                    Some((core, _)) => {
                        let mut c = core;
                        let mut scratch = Vec::new();
                        while c.t < self.now {
                            if c.step(&r.laws, &shaft, &r.set, self.now, &mut scratch)
                                .is_err()
                            {
                                return r.core.sample_now(&r.laws, &shaft);
                            }
                        }
                        c.sample_now(&r.laws, &shaft)
                    }
                }
            }
            Inner::Rigid(run) => run.sample_now(),
        }
    }

    /// The free body now (flight.csv's channels at the last step boundary) for a rigid run with
    /// `flight.mode = "free"`; `None` for a clamped robot or the reduced model.
    #[must_use]
    pub fn flight(&self) -> Option<crate::trace::FlightSample> {
        match &self.inner {
            Inner::Rigid(run) => run.flight_now(),
            _ => None,
        }
    }

    /// The free body's flight.csv rows after `t_s` seconds up to the time reached (at the
    /// robot file's output rate; empty for a clamped robot or the reduced model): the mean lift
    /// over a controller's period, say, where one row would read the ratchet's ripple.
    #[must_use]
    pub fn flight_since(&self, t_s: f64) -> &[crate::trace::FlightSample] {
        let rows = match &self.inner {
            Inner::Rigid(run) => run.flight_samples(),
            _ => return &[],
        };
        let from = t_s * 1000.0;
        let first = rows.partition_point(|s| s.t_ms <= from);
        let last = rows.partition_point(|s| s.t_ms <= self.now + 1e-9);
        &rows[first..last.max(first)]
    }

    /// The largest |θ_coil| of the samples after `t_s` seconds up to the time reached, rad (0
    /// when there are none).
    #[must_use]
    pub fn coil_swing_since(&self, t_s: f64) -> f64 {
        let samples = match &self.inner {
            Inner::Reduced(r) => &r.samples[..],
            Inner::Shafted(r) => &r.samples[..],
            Inner::Rigid(run) => &run.samples[..],
        };
        let from = t_s * 1000.0;
        let first = samples.partition_point(|s| s.t <= from);
        samples[first..]
            .iter()
            .take_while(|s| s.t <= self.now + 1e-9)
            .map(|s| s.theta_coil.abs())
            .fold(0.0, f64::max)
    }

    /// The trace's header without its samples (model, provenance, drive frequency): to read a
    /// [`Self::state`] by channel name, put it in.
    #[must_use]
    pub fn trace_head(&self) -> Trace {
        let mut t = match &self.inner {
            Inner::Reduced(r) => r.core.trace(&r.laws, &r.set, Vec::new()),
            Inner::Shafted(r) => r.core.trace(&r.laws, &r.set, Vec::new()),
            Inner::Rigid(_) => Trace {
                model: ModelKind::Rigid,
                provenance: Default::default(),
                drive_frequency_hz: self.drive().frequency_at(self.horizon) * 1000.0,
                samples: Vec::new(),
                contact: None,
                flight: None,
            },
        };
        t.provenance = self.robot.provenance(self.model);
        t
    }

    /// The trace so far: every sample at or before the time reached.
    #[must_use]
    pub fn trace(&self) -> Trace {
        let mut trace = match &self.inner {
            Inner::Reduced(r) => {
                let keep = r.samples.partition_point(|s| s.t <= self.now + 1e-9);
                r.core.trace(&r.laws, &r.set, r.samples[..keep].to_vec())
            }
            Inner::Shafted(r) => {
                let keep = r.samples.partition_point(|s| s.t <= self.now + 1e-9);
                r.core.trace(&r.laws, &r.set, r.samples[..keep].to_vec())
            }
            Inner::Rigid(run) => run.trace_so_far(),
        };
        trace.provenance = self.robot.provenance(self.model);
        trace.provenance.duration_s = self.time_s();
        trace
    }
}
