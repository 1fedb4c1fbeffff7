//! The three-body model's run loop as a resumable core (as the two-body model's,
//! `super::super::model::run_loop`): one accepted step with its events and samples, and the
//! loop that steps to a target time.

use super::{
    active_events, dopri, events, next_step, parting, rhs, sample, together_torque, Counts, Event,
    Mode, ReducedError, ReducedSettings, Shaft, Sys, MECH, N, TC, TS, TW, WC, WS, WW,
};
use crate::laws::Laws;
use crate::trace::{ModelKind, Sample, Trace};

/// Steps `core` until its time reaches `target` (ms), as the two-body model's
/// [`super::model::advance`] does (AVX2 where the processor has it; the same bits).
#[allow(clippy::too_many_arguments)]
pub(crate) fn advance(
    core: &mut Core,
    l: &Laws,
    s: &Shaft,
    set: &ReducedSettings,
    target: f64,
    t_end: f64,
    samples: &mut Vec<Sample>,
    before: &mut Option<(Core, usize)>,
) -> Result<(), ReducedError> {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { advance_avx2(core, l, s, set, target, t_end, samples, before) };
    }
    advance_loop(core, l, s, set, target, t_end, samples, before)
}

/// [`advance_loop`] compiled for AVX2: call only where the processor has it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
fn advance_avx2(
    core: &mut Core,
    l: &Laws,
    s: &Shaft,
    set: &ReducedSettings,
    target: f64,
    t_end: f64,
    samples: &mut Vec<Sample>,
    before: &mut Option<(Core, usize)>,
) -> Result<(), ReducedError> {
    advance_loop(core, l, s, set, target, t_end, samples, before)
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn advance_loop(
    core: &mut Core,
    l: &Laws,
    s: &Shaft,
    set: &ReducedSettings,
    target: f64,
    t_end: f64,
    samples: &mut Vec<Sample>,
    before: &mut Option<(Core, usize)>,
) -> Result<(), ReducedError> {
    while core.t < target {
        *before = Some((*core, samples.len()));
        core.step(l, s, set, t_end, samples)?;
    }
    Ok(())
}

/// Everything the three-body run loop carries from one step to the next (the samples apart).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Core {
    y: [f64; N],
    mode: Mode,
    k_half: u64,
    /// Time, ms.
    pub(crate) t: f64,
    h: f64,
    h_max: f64,
    f: [f64; N],
    counts: Counts,
    next_sample: usize,
    n_samples: usize,
    /// Accepted steps.
    pub(crate) steps: u64,
}

impl Core {
    /// The run at t = 0 with its first sample.
    #[inline(always)]
    pub(crate) fn start(l: &Laws, s: &Shaft, set: &ReducedSettings) -> (Self, Vec<Sample>) {
        let wave = &l.actuator.drive;
        let h_max = Self::h_max(l);
        let mut y = [0.0; N];
        y[TC] = set.initial_coil_angle;
        let lock0 = s
            .law
            .and_then(|w| w.next_lock(0.0))
            .unwrap_or(f64::INFINITY);
        let mode = Mode {
            locked: false,
            sigma: 1.0,
            stuck: true,
            dir: 1.0,
            stop: 0.0,
            lock_at: lock0,
            sigma_lock_free: false,
        };
        let k_half = wave.segment_of(0.0);
        let seg = wave.segment(k_half);
        let n_samples = set.clock.count(set.duration_ms) as usize;
        let mut samples = Vec::with_capacity(n_samples.min(1 << 20));
        let counts = Counts::default();
        samples.push(sample(l, s, mode, seg.at(0.0), 0.0, &y, counts));
        let core = Self {
            y,
            mode,
            k_half,
            t: 0.0,
            h: 1e-3_f64.min(h_max),
            h_max,
            f: rhs(l, s, mode, seg.at(0.0), &y),
            counts,
            next_sample: 1,
            n_samples,
            steps: 0,
        };
        (core, samples)
    }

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
        s: &Shaft,
        set: &ReducedSettings,
        t_end: f64,
        samples: &mut Vec<Sample>,
    ) -> Result<(), ReducedError> {
        let wave = &l.actuator.drive;
        let (mut t, mut y, mut f, mut mode, mut k_half) =
            (self.t, self.y, self.f, self.mode, self.k_half);
        let (mut counts, mut next_sample, n_samples) =
            (self.counts, self.next_sample, self.n_samples);
        let mut seg = wave.segment(k_half);
        let mut h = self.h;
        let h_max = self.h_max;
        loop {
            let t_edge = wave.edge(k_half);
            let t_stop = t_edge.min(t_end);
            let to_stop = t_stop - t;
            let hits_stop = h >= to_stop;
            let h_try = if hits_stop { to_stop } else { h };
            let sys = Sys { l, s, mode, seg };
            let st = dopri::step(&sys, t, &y, &f, h_try);
            let mut err = 0.0_f64;
            for ((y0, y1), e) in y.iter().zip(&st.y).zip(&st.err).take(MECH) {
                let tol = set.rtol * (1.0 + y0.abs().max(y1.abs()));
                err = err.max(e.abs() / tol);
            }
            if !err.is_finite() || err > 1.0 {
                h = h_try
                    * if err.is_finite() {
                        (0.9 * err.powf(-0.2)).max(0.2)
                    } else {
                        0.1
                    };
                if h < 1e-12 {
                    return Err(ReducedError::StepUnderflow { t_ms: t, h_ms: h });
                }
                continue;
            }
            let (events, n_ev) = active_events(l, s, mode);
            let first = events::first(&sys, &events[..n_ev], t, &y, &f, &st, h_try, MECH);
            let (h_taken, y1, f1, event) = match first {
                Some((at, ev, taken)) if at < h_try => {
                    let st2 = taken.unwrap_or_else(|| dopri::step(&sys, t, &y, &f, at));
                    (at, st2.y, st2.f, Some(ev))
                }
                Some((_, ev, _)) => (h_try, st.y, st.f, Some(ev)),
                None => (h_try, st.y, st.f, None),
            };
            let t1 = if event.is_none() && hits_stop {
                t_stop
            } else {
                t + h_taken
            };
            while next_sample < n_samples {
                let ts = set.clock.time(next_sample);
                if ts > t1 + 1e-12 {
                    break;
                }
                let u = ((ts - t) / h_taken).clamp(0.0, 1.0);
                let mut z = [0.0; N];
                for i in 0..N {
                    z[i] = dopri::hermite(y[i], f[i], y1[i], f1[i], h_taken, u);
                }
                let c = Counts {
                    t_engaged: counts.t_engaged + if mode.engaged() { ts - t } else { 0.0 },
                    ..counts
                };
                samples.push(sample(l, s, mode, seg.at(ts), ts, &z, c));
                next_sample += 1;
            }
            if mode.engaged() {
                counts.t_engaged += t1 - t;
            }
            t = t1;
            y = y1;
            let mut changed = false;
            if let Some(ev) = event {
                changed = true;
                match ev {
                    Event::Catch | Event::Meet => {
                        // Ring and shaft meet: an inelastic catch at a lock (they leave with
                        // their common momentum), or equal speeds; then they part at once if the
                        // tips cannot carry what turning together needs.
                        let (ic, is) = (l.i_coil, s.inertia);
                        let w = (ic * y[WC] + is * y[WS]) / (ic + is);
                        counts.e_impact += 0.5 * ic * is / (ic + is) * (y[WC] - y[WS]).powi(2);
                        y[WC] = w;
                        y[WS] = w;
                        mode.locked = true;
                        let phi = y[TC] - y[TS];
                        let sys = Sys { l, s, mode, seg };
                        match parting(s, phi, together_torque(&sys, t, &y)) {
                            Some(sigma) => {
                                mode.locked = false;
                                mode.sigma = sigma;
                            }
                            None => {
                                mode.sigma_lock_free = s.law.is_some_and(|w| !w.locked(phi));
                                if !mode.sigma_lock_free {
                                    counts.engagements += 1;
                                }
                            }
                        }
                    }
                    Event::SlipBack => {
                        mode.locked = false;
                        mode.sigma = -1.0;
                    }
                    Event::SlipOn => {
                        mode.locked = false;
                        mode.sigma = 1.0;
                    }
                    Event::Stick => {
                        mode.stuck = true;
                        y[WW] = 0.0;
                    }
                    Event::Unstick => {
                        mode.stuck = false;
                        mode.dir = if -l.steel_spring.torque(y[TS] - y[TW]) < 0.0 {
                            -1.0
                        } else {
                            1.0
                        };
                    }
                    Event::StopPlus => {
                        mode.stop = 1.0;
                        counts.stop_hits += 1;
                    }
                    Event::StopMinus => {
                        mode.stop = -1.0;
                        counts.stop_hits += 1;
                    }
                    Event::StopLeave => mode.stop = 0.0,
                }
            }
            if !mode.locked {
                if let Some(w) = s.law {
                    let phi = y[TC] - y[TS];
                    mode.lock_at = w.next_lock(phi).unwrap_or(f64::INFINITY);
                }
            }
            if event.is_none() && hits_stop && t_stop == t_edge {
                k_half += 1;
                seg = wave.segment(k_half);
                changed = true;
            }
            if !y.iter().all(|x| x.is_finite()) {
                return Err(ReducedError::NonFinite { t_ms: t });
            }
            l.actuator.check_coil_angle(t, y[TC])?;
            f = if changed {
                rhs(l, s, mode, seg.at(t), &y)
            } else {
                f1
            };
            h = next_step(h_try.max(h), err, h_max);
            break;
        }
        self.t = t;
        self.y = y;
        self.f = f;
        self.mode = mode;
        self.k_half = k_half;
        self.counts = counts;
        self.next_sample = next_sample;
        self.h = h;
        self.steps += 1;
        Ok(())
    }

    /// The supply changed at the current time: the segment, the longest step and the
    /// right-hand side follow it.
    pub(crate) fn input_changed(&mut self, l: &Laws, s: &Shaft) {
        let wave = &l.actuator.drive;
        self.k_half = wave.segment_of(self.t);
        self.h_max = Self::h_max(l);
        self.h = self.h.min(self.h_max);
        self.f = rhs(l, s, self.mode, wave.supply(self.t), &self.y);
    }

    /// The sample of every channel at the current time.
    pub(crate) fn sample_now(&self, l: &Laws, s: &Shaft) -> Sample {
        let v = l.actuator.drive.segment(self.k_half).at(self.t);
        sample(l, s, self.mode, v, self.t, &self.y, self.counts)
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
