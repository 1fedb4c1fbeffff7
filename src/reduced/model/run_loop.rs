//! The two-body model's run loop as a resumable core: everything a step carries to the next,
//! one accepted step with its event location and samples, and the loop that steps to a target
//! time (`simulate` runs it to the end, the step API in calls, [`crate::sim`]).

use super::{
    active_events, dopri, events, next_step, rhs, sample, Counts, Event, Mode, ReducedError,
    ReducedSettings, Sys, N, SCALE, TC, TCON, WW,
};
use crate::laws::{Laws, RatchetState};
use crate::trace::{ModelKind, Sample, Trace};

/// Steps `core` until its time reaches `target` (ms), each step ending at `t_end` at the latest,
/// remembering in `before` the run before the last step and its sample count (for the step API,
/// [`crate::sim`]); compiled for AVX2 where the processor has it, as [`simulate`] is (the same
/// bits).
pub(crate) fn advance(
    core: &mut Core,
    l: &Laws,
    set: &ReducedSettings,
    target: f64,
    t_end: f64,
    samples: &mut Vec<Sample>,
    before: &mut Option<(Core, usize)>,
) -> Result<(), ReducedError> {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { advance_avx2(core, l, set, target, t_end, samples, before) };
    }
    advance_loop(core, l, set, target, t_end, samples, before)
}

/// [`advance_loop`] compiled for AVX2: call only where the processor has it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn advance_avx2(
    core: &mut Core,
    l: &Laws,
    set: &ReducedSettings,
    target: f64,
    t_end: f64,
    samples: &mut Vec<Sample>,
    before: &mut Option<(Core, usize)>,
) -> Result<(), ReducedError> {
    advance_loop(core, l, set, target, t_end, samples, before)
}

#[inline(always)]
fn advance_loop(
    core: &mut Core,
    l: &Laws,
    set: &ReducedSettings,
    target: f64,
    t_end: f64,
    samples: &mut Vec<Sample>,
    before: &mut Option<(Core, usize)>,
) -> Result<(), ReducedError> {
    while core.t < target {
        *before = Some((*core, samples.len()));
        core.step(l, set, t_end, samples)?;
    }
    Ok(())
}

/// Everything the run loop carries from one step to the next (the trace's samples apart): a
/// copy of it is the run at that instant, to go on from later ([`crate::sim`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Core {
    y: [f64; N],
    mode: Mode,
    /// The waveform's segment the run is in.
    k_half: u64,
    /// Time, ms.
    pub(crate) t: f64,
    /// The next step to try, ms.
    h: f64,
    h_max: f64,
    /// The right-hand side at `(t, y)`.
    f: [f64; N],
    /// Engaged time accumulates exactly, step by step (mode switches end steps).
    t_engaged: f64,
    engagements: u64,
    stop_hits: u64,
    next_sample: usize,
    n_samples: usize,
    /// Accepted steps.
    pub(crate) steps: u64,
}

impl Core {
    /// The run at t = 0 with its first sample.
    #[inline(always)]
    pub(crate) fn start(l: &Laws, set: &ReducedSettings) -> (Self, Vec<Sample>) {
        let wave = &l.actuator.drive;
        let mut y = [0.0; N];
        y[TC] = set.initial_coil_angle;
        let mode = Mode {
            ratchet: RatchetState::Free,
            stuck: true,
            dir: 1.0,
            stop: 0.0,
        };
        let k_half = wave.segment_of(0.0);
        let seg = wave.segment(k_half);
        let h_max = Self::h_max(l);
        let n_samples = set.clock.count(set.duration_ms) as usize;
        // Capacity capped: the count is bounded by the caller's checks, and a larger one grows.
        let mut samples = Vec::with_capacity(n_samples.min(1 << 20));
        samples.push(sample(l, mode, seg.at(0.0), 0.0, &y, Counts::default()));
        let core = Self {
            y,
            mode,
            k_half,
            t: 0.0,
            h: 1e-3_f64.min(h_max),
            h_max,
            f: rhs(l, mode, seg.at(0.0), &y),
            t_engaged: 0.0,
            engagements: 0,
            stop_hits: 0,
            next_sample: 1,
            n_samples,
            steps: 0,
        };
        (core, samples)
    }

    /// The longest step: long enough to let the tolerance choose the step, short enough that
    /// no event function can cross zero twice within one step (16 steps per coil cycle at
    /// least).
    fn h_max(l: &Laws) -> f64 {
        let half = l.actuator.drive.shortest_half_period();
        (2.0 * half / 16.0).min(half)
    }

    /// Takes the next accepted step, ending it at `t_end` (ms) at the latest, and records the
    /// samples that fall in it.
    #[inline(always)]
    pub(crate) fn step(
        &mut self,
        l: &Laws,
        set: &ReducedSettings,
        t_end: f64,
        samples: &mut Vec<Sample>,
    ) -> Result<(), ReducedError> {
        let wave = &l.actuator.drive;
        let (t, y, f, mode) = (self.t, self.y, self.f, self.mode);
        let seg = wave.segment(self.k_half);
        let mut h = self.h;
        let (h_try, hits_stop, t_stop, t_edge, st, err) = loop {
            let t_edge = wave.edge(self.k_half);
            let t_stop = t_edge.min(t_end);
            let to_stop = t_stop - t;
            let hits_stop = h >= to_stop;
            let h_try = if hits_stop { to_stop } else { h };
            let sys = Sys { l, mode, seg };
            let st = dopri::step(&sys, t, &y, &f, h_try);
            let mut err = 0.0_f64;
            for i in 0..5 {
                let tol = set.rtol * (SCALE[i] + y[i].abs().max(st.y[i].abs()));
                err = err.max(st.err[i].abs() / tol);
            }
            if err.is_finite() && err <= 1.0 {
                break (h_try, hits_stop, t_stop, t_edge, st, err);
            }
            h = h_try
                * if err.is_finite() {
                    (0.9 * err.powf(-0.2)).max(0.2)
                } else {
                    0.1
                };
            #[cfg(test)]
            super::tests::STEPS.with(|c| c.set((c.get().0, c.get().1 + 1)));
            if h < 1e-12 {
                return Err(ReducedError::StepUnderflow { t_ms: t, h_ms: h });
            }
        };
        let sys = Sys { l, mode, seg };
        // Earliest event inside the accepted step.
        let (events, n_ev) = active_events(l, mode);
        let first = events::first(&sys, &events[..n_ev], t, &y, &f, &st, h_try, 5);
        let (h_taken, y1, f1, event) = match first {
            Some((s, ev, taken)) if s < h_try => {
                let st2 = taken.unwrap_or_else(|| dopri::step(&sys, t, &y, &f, s));
                (s, st2.y, st2.f, Some(ev))
            }
            Some((_, ev, _)) => (h_try, st.y, st.f, Some(ev)),
            None => (h_try, st.y, st.f, None),
        };
        // Samples inside (t, t + h_taken], in this step's mode.
        let t1 = if event.is_none() && hits_stop {
            t_stop
        } else {
            t + h_taken
        };
        while self.next_sample < self.n_samples {
            let ts = set.clock.time(self.next_sample);
            if ts > t1 + 1e-12 {
                break;
            }
            let u = ((ts - t) / h_taken).clamp(0.0, 1.0);
            let mut z = [0.0; N];
            for i in 0..N {
                z[i] = dopri::hermite(y[i], f[i], y1[i], f1[i], h_taken, u);
            }
            let eng = if mode.ratchet == RatchetState::Engaged {
                ts - t
            } else {
                0.0
            };
            let counts = Counts {
                t_engaged: self.t_engaged + eng,
                engagements: self.engagements,
                stop_hits: self.stop_hits,
            };
            samples.push(sample(l, mode, seg.at(ts), ts, &z, counts));
            self.next_sample += 1;
        }
        if mode.ratchet == RatchetState::Engaged {
            self.t_engaged += t1 - t;
        }
        self.t = t1;
        let mut y = y1;
        let mut mode = mode;
        let mut changed = false;
        if let Some(ev) = event {
            changed = true;
            match ev {
                Event::Engage => {
                    mode.ratchet = RatchetState::Engaged;
                    y[TCON] = 0.0;
                    self.engagements += 1;
                }
                Event::Release => {
                    mode.ratchet = RatchetState::Free;
                    y[TCON] = 0.0;
                }
                Event::Stick => {
                    mode.stuck = true;
                    y[WW] = 0.0;
                }
                Event::Unstick => {
                    // It breaks free the way the spring pushes it (the only torque on a
                    // wheel at rest: drag is zero there).
                    mode.stuck = false;
                    mode.dir = if -l.steel_spring.torque(y[TCON]) < 0.0 {
                        -1.0
                    } else {
                        1.0
                    };
                }
                Event::StopPlus => {
                    mode.stop = 1.0;
                    self.stop_hits += 1;
                }
                Event::StopMinus => {
                    mode.stop = -1.0;
                    self.stop_hits += 1;
                }
                Event::StopLeave => mode.stop = 0.0,
            }
        }
        let mut seg = seg;
        if event.is_none() && hits_stop && t_stop == t_edge {
            self.k_half += 1;
            seg = wave.segment(self.k_half);
            changed = true;
        }
        self.y = y;
        self.mode = mode;
        if !y.iter().all(|x| x.is_finite()) {
            return Err(ReducedError::NonFinite { t_ms: self.t });
        }
        l.actuator.check_coil_angle(self.t, y[TC])?;
        self.f = if changed {
            rhs(l, mode, seg.at(self.t), &y)
        } else {
            f1
        };
        self.h = next_step(h_try.max(h), err, self.h_max);
        self.steps += 1;
        #[cfg(test)]
        super::tests::STEPS.with(|c| c.set((c.get().0 + 1, c.get().1)));
        Ok(())
    }

    /// The supply changed at the current time (a new voltage, frequency or waveform in `l`):
    /// the segment, the longest step and the right-hand side follow it.
    pub(crate) fn input_changed(&mut self, l: &Laws) {
        let wave = &l.actuator.drive;
        self.k_half = wave.segment_of(self.t);
        self.h_max = Self::h_max(l);
        self.h = self.h.min(self.h_max);
        self.f = rhs(l, self.mode, wave.supply(self.t), &self.y);
    }

    /// The sample of every channel at the current time.
    pub(crate) fn sample_now(&self, l: &Laws) -> Sample {
        let wave = &l.actuator.drive;
        let counts = Counts {
            t_engaged: self.t_engaged,
            engagements: self.engagements,
            stop_hits: self.stop_hits,
        };
        sample(
            l,
            self.mode,
            wave.segment(self.k_half).at(self.t),
            self.t,
            &self.y,
            counts,
        )
    }

    /// The trace of `samples`.
    pub(crate) fn trace(&self, l: &Laws, set: &ReducedSettings, samples: Vec<Sample>) -> Trace {
        Trace {
            model: ModelKind::Reduced,
            provenance: Default::default(),
            drive_frequency_hz: l.actuator.drive.frequency_at(set.duration_ms) * 1000.0,
            samples,
            contact: None,
            flight: None,
        }
    }
}
