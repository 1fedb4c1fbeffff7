//! One pass over a trace's steady window: the metrics, the ledger and (from `warnings`) what
//! they warn about.

use super::{Ledger, Metrics, SteadyState};
use crate::trace::{Sample, Trace};
use crate::units::{grams_per_watt, milligrams_force_from_mn, rev_per_s_from_rad_per_ms};

/// Cuts the window of `cycles` coil cycles from `t_start` into blocks of whole cycles and
/// compares their mean wing speeds (each from the wing angle advanced over the block).
fn steady_state(trace: &Trace, t_start: f64, cycles: u32, period: f64) -> SteadyState {
    let blocks = SteadyState::BLOCKS.min(cycles).max(1);
    let per = f64::from(cycles / blocks) * period;
    let means: Vec<f64> = (0..blocks)
        .map(|b| {
            let t0 = t_start + f64::from(b) * per;
            let (a, z) = (trace.at(t0), trace.at(t0 + per));
            rev_per_s_from_rad_per_ms((z.theta_wing - a.theta_wing) / per)
        })
        .collect();
    let mean = means.iter().sum::<f64>() / means.len() as f64;
    let scale = mean.abs().max(1.0);
    let drift_pct = 100.0 * (means[means.len() - 1] - means[0]) / scale;
    let (lo, hi) = means
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &m| {
            (l.min(m), h.max(m))
        });
    let spread_pct = 100.0 * (hi - lo) / scale;
    SteadyState {
        blocks,
        drift_pct,
        spread_pct,
        steady: blocks >= 2
            && drift_pct.abs() <= SteadyState::MAX_DRIFT_PCT
            && spread_pct <= SteadyState::MAX_SPREAD_PCT,
    }
}

/// Refines an extremum found at sample `i` by a parabola through its neighbours.
fn parabolic_peak(s: &[Sample], i: usize, f: impl Fn(&Sample) -> f64) -> f64 {
    if i == 0 || i + 1 >= s.len() {
        return f(&s[i]);
    }
    let (a, b, c) = (f(&s[i - 1]), f(&s[i]), f(&s[i + 1]));
    let denom = a - 2.0 * b + c;
    if denom.abs() < 1e-300 {
        return b;
    }
    let d = 0.5 * (a - c) / denom;
    if d.abs() > 1.0 {
        return b;
    }
    b - 0.25 * (a - c) * d
}

/// Largest value of `f` over `s`, refined by a parabola around the best sample.
fn refined_max(s: &[Sample], f: impl Fn(&Sample) -> f64 + Copy) -> f64 {
    let (i, _) = s
        .iter()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, x)| {
            let v = f(x);
            if v > bv {
                (i, v)
            } else {
                (bi, bv)
            }
        });
    parabolic_peak(s, i, f)
}

/// Fewer samples than this per coil cycle and the trace's coil frequency, phase and extremes are
/// not to be trusted: a warning says so (chosen: at 20 the nearest sample to a sine's peak is
/// within cos(π/20) = 98.8 % of it before the parabola refines it; at 2 or fewer the coil frequency
/// itself aliases).
pub const MIN_SAMPLES_PER_COIL_CYCLE: f64 = 20.0;

/// The steady window: the last `cycles` whole coil cycles of the trace.
pub(super) struct Window<'a> {
    /// The coil period, ms.
    pub(super) period: f64,
    /// The trace's end, ms.
    pub(super) t_end: f64,
    /// Coil cycles in the window.
    pub(super) cycles: u32,
    /// The window's start, ms.
    pub(super) t_start: f64,
    /// Index of the window's first sample.
    pub(super) i0: usize,
    /// The window's samples.
    pub(super) win: &'a [Sample],
    /// The state at the window's start (interpolated) and its last sample.
    pub(super) first: Sample,
    pub(super) last: Sample,
    /// The window's span, ms (never 0).
    pub(super) dt: f64,
}

impl<'a> Window<'a> {
    fn of(trace: &'a Trace, steady_cycles: u32) -> Self {
        let s = &trace.samples;
        let period = trace.coil_period_ms();
        let t_end = trace.end_time();
        let possible = (0.5 * t_end / period).floor().max(1.0) as u32;
        let cycles = steady_cycles.min(possible).max(1);
        let t_start = (t_end - f64::from(cycles) * period).max(0.0);
        let i0 = s.partition_point(|x| x.t < t_start - 1e-9);
        let win = &s[i0.min(s.len().saturating_sub(1))..];
        let first = trace.at(t_start);
        let last = s[s.len() - 1];
        let dt = (last.t - first.t).max(1e-12);
        Self {
            period,
            t_end,
            cycles,
            t_start,
            i0,
            win,
            first,
            last,
            dt,
        }
    }

    /// The mean rate of an accumulated channel over the window.
    fn rate(&self, f: fn(&Sample) -> f64) -> f64 {
        (f(&self.last) - f(&self.first)) / self.dt
    }
}

/// The coil's frequency (Hz) and phase against the drive (degrees, and its circular spread) from
/// its upward zero crossings in `win`.
fn coil_timing(win: &[Sample], period: f64) -> (f64, f64, f64) {
    let deg = crate::units::DEG_PER_RAD;
    let mut crossings = Vec::new();
    for w in win.windows(2) {
        if w[0].theta_coil < 0.0 && w[1].theta_coil >= 0.0 {
            let u = w[0].theta_coil / (w[0].theta_coil - w[1].theta_coil);
            crossings.push(w[0].t + u * (w[1].t - w[0].t));
        }
    }
    let coil_frequency_hz = if crossings.len() >= 2 {
        1000.0 * (crossings.len() - 1) as f64 / (crossings[crossings.len() - 1] - crossings[0])
    } else {
        0.0
    };
    let (mut cx, mut cy) = (0.0, 0.0);
    for &t in &crossings {
        let ph = 2.0 * std::f64::consts::PI * (t / period).fract();
        cx += ph.cos();
        cy += ph.sin();
    }
    let n = crossings.len().max(1) as f64;
    let r = ((cx / n).powi(2) + (cy / n).powi(2)).sqrt().min(1.0);
    let coil_phase_deg = cy.atan2(cx).rem_euclid(2.0 * std::f64::consts::PI) * deg;
    let coil_phase_spread_deg = if crossings.is_empty() {
        180.0
    } else {
        (-2.0 * r.max(1e-300).ln()).max(0.0).sqrt() * deg
    };
    (coil_frequency_hz, coil_phase_deg, coil_phase_spread_deg)
}

/// The lift averaged over the window's samples (trapezoidal: lift is ∝ ω², not a rate of an
/// accumulated channel).
fn mean_lift(win: &[Sample]) -> f64 {
    let mut lift_int = 0.0;
    for w in win.windows(2) {
        lift_int += 0.5 * (w[0].lift + w[1].lift) * (w[1].t - w[0].t);
    }
    let span = (win[win.len() - 1].t - win[0].t).max(1e-12);
    lift_int / span
}

/// Spin-up: when the cycle means of the wing speed from the start first reach 95 % of
/// `omega_mean` (interpolated between cycle midpoints), s.
fn spin_up_t95(trace: &Trace, period: f64, t_end: f64, omega_mean: f64) -> Option<f64> {
    let target = 0.95 * omega_mean;
    let mut prev: Option<(f64, f64)> = None;
    let mut k = 0.0;
    while (k + 1.0) * period <= t_end + 1e-9 {
        let (a, b) = (trace.at(k * period), trace.at((k + 1.0) * period));
        let w = (b.theta_wing - a.theta_wing) / period;
        let mid = (k + 0.5) * period;
        if w >= target {
            return Some(
                match prev {
                    Some((pt, pw)) if w > pw => pt + (target - pw) / (w - pw) * (mid - pt),
                    _ => mid,
                } / 1000.0,
            );
        }
        prev = Some((mid, w));
        k += 1.0;
    }
    None
}

/// The energy ledger over the window, µJ: what went in against where it went.
fn ledger(w: &Window<'_>) -> Ledger {
    let (first, last) = (&w.first, &w.last);
    let e_in = last.e_in - first.e_in;
    let e_heat = last.e_heat - first.e_heat;
    let e_aero = last.e_aero - first.e_aero;
    let e_loss = last.e_loss - first.e_loss;
    let d_kin = last.e_kinetic - first.e_kinetic;
    let d_spring = last.e_spring - first.e_spring;
    let e_ratchet = last.e_ratchet - first.e_ratchet;
    let e_stop = last.e_stop - first.e_stop;
    let residual = e_in - (e_heat + e_aero + e_loss + e_ratchet + e_stop + d_kin + d_spring);
    Ledger {
        e_in_uj: e_in,
        e_heat_uj: e_heat,
        e_aero_uj: e_aero,
        e_loss_uj: e_loss,
        e_ratchet_uj: e_ratchet,
        e_stop_uj: e_stop,
        d_kinetic_uj: d_kin,
        d_spring_uj: d_spring,
        residual_uj: residual,
        residual_relative: if e_in.abs() > 0.0 {
            residual.abs() / e_in.abs()
        } else {
            0.0
        },
    }
}

pub(crate) fn compute(trace: &Trace, steady_cycles: u32, max_coil_angle_deg: f64) -> Metrics {
    let s = &trace.samples;
    let w = Window::of(trace, steady_cycles);
    let (period, cycles, win, first, last, dt) = (w.period, w.cycles, w.win, w.first, w.last, w.dt);
    let deg = crate::units::DEG_PER_RAD;
    let (coil_frequency_hz, coil_phase_deg, coil_phase_spread_deg) = coil_timing(win, period);
    let drive_coil_frequency_hz = 0.5 * trace.drive_frequency_hz;

    let omega_mean = (last.theta_wing - first.theta_wing) / dt;
    let f_wing = rev_per_s_from_rad_per_ms(omega_mean);
    let f_max = rev_per_s_from_rad_per_ms(refined_max(win, |x| x.omega_wing));
    let f_min = rev_per_s_from_rad_per_ms(-refined_max(win, |x| -x.omega_wing));
    let ripple_pct = if f_wing > 0.0 {
        100.0 * (f_max - f_min) / (2.0 * f_wing)
    } else {
        0.0
    };

    let p_in = w.rate(|x| x.e_in);
    let p_heat = w.rate(|x| x.e_heat);
    let engaged_fraction = w.rate(|x| x.t_engaged);
    let lift = mean_lift(win);
    let t95 = if f_wing > 0.0 {
        spin_up_t95(trace, period, w.t_end, omega_mean)
    } else {
        None
    };
    let ledger = ledger(&w);
    let stop_hits_per_s = 1000.0 * (last.stop_hits - first.stop_hits) / dt;
    // The shaft's backward travel, per cycle.
    let back: f64 = win
        .windows(2)
        .map(|w| (w[1].theta_shaft - w[0].theta_shaft).min(0.0))
        .sum();
    let contact = trace.contact.as_ref().map_or_else(Default::default, |c| {
        let mut m =
            super::super::ContactMetrics::compute(c, s, w.i0.min(s.len().saturating_sub(1)));
        if m.tunnelling_events.is_some() {
            m.events = super::super::events::EventSummary::of(&c.events, first.t, last.t, cycles);
        }
        m
    });
    let steady_state = steady_state(trace, w.t_start, cycles, period);
    let theta_max = refined_max(win, |x| x.theta_coil) * deg;
    let theta_min = -refined_max(win, |x| -x.theta_coil) * deg;
    let theta_abs_max = theta_max.max(theta_min.abs());
    let coil = super::warnings::CoilSwing {
        theta_abs_max,
        max_coil_angle_deg,
        stop_hits_per_s,
        p_stop_mw: ledger.e_stop_uj / dt,
    };
    let (warnings, window_warnings) =
        super::warnings::warnings(trace, &w, steady_cycles, &steady_state, &coil);
    Metrics {
        provenance: trace.provenance.clone(),
        warnings,
        window_warnings,
        window_start_s: first.t / 1000.0,
        window_end_s: last.t / 1000.0,
        window_cycles: cycles,
        coil_frequency_hz,
        drive_coil_frequency_hz,
        coil_phase_deg,
        coil_phase_spread_deg,
        phase_locked: (coil_frequency_hz - drive_coil_frequency_hz).abs() < 0.05
            && coil_phase_spread_deg < 2.0,
        f_wing_rev_s: f_wing,
        f_wing_min_rev_s: f_min,
        f_wing_max_rev_s: f_max,
        ripple_pct,
        engaged_fraction,
        engagements_per_cycle: (last.engagements - first.engagements) / f64::from(cycles),
        engaged_ms_per_cycle: engaged_fraction * period,
        theta_coil_max_deg: theta_max,
        theta_coil_min_deg: theta_min,
        theta_coil_abs_max_deg: theta_abs_max,
        theta_coil_asymmetry_deg: theta_min.abs() - theta_max,
        theta_con_max_deg: refined_max(win, |x| x.theta_con) * deg,
        p_mech_mw: p_in - p_heat,
        p_heat_mw: p_heat,
        p_net_mw: p_in,
        p_aero_mw: w.rate(|x| x.e_aero),
        p_loss_mw: w.rate(|x| x.e_loss),
        p_ratchet_mw: ledger.e_ratchet_uj / dt,
        backswing_deg_per_cycle: -back * deg / f64::from(cycles),
        p_stop_mw: coil.p_stop_mw,
        stop_hits_per_s,
        lift_mn: lift,
        lift_mg: milligrams_force_from_mn(lift),
        lift_to_power_g_per_w: if p_in > 0.0 {
            grams_per_watt(lift, p_in)
        } else {
            0.0
        },
        spun_up: f_wing > 1.0,
        t95_s: t95,
        coil_hits_stop: coil.hits_stop(),
        steady_state,
        ledger,
        contact,
        flight: trace
            .flight
            .as_deref()
            .and_then(super::super::FlightMetrics::of),
    }
}
