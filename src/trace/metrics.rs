//! Steady-state metrics of a trace over a window of whole coil cycles, and the energy ledger.
//!
//! Long file: the metrics and their warnings are one pass over the same window (each warning
//! reads the numbers computed beside it), with the ledger that closes over it.

use super::{Sample, Trace};
use crate::units::{grams_per_watt, milligrams_force_from_mn, rev_per_s_from_rad_per_ms};
use serde::Serialize;

/// Electrical energy in = heat + aero + losses + ratchet + stop + Δkinetic + Δspring, over the
/// steady window, µJ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ledger {
    /// Electrical energy drawn ∫V_s·I dt.
    pub e_in_uj: f64,
    /// Joule heat.
    pub e_heat_uj: f64,
    /// Aerodynamic work on the wings.
    pub e_aero_uj: f64,
    /// Work of the loss torque.
    pub e_loss_uj: f64,
    /// Energy the ratchet dissipated (catches; the contact ratchet's friction and impacts).
    pub e_ratchet_uj: f64,
    /// Energy the coil's stop dissipated (the arm's hits on the support base, §II-F).
    pub e_stop_uj: f64,
    /// Change of kinetic energy.
    pub d_kinetic_uj: f64,
    /// Change of spring energy.
    pub d_spring_uj: f64,
    /// in − (heat + aero + losses + ratchet + stop + Δkinetic + Δspring).
    pub residual_uj: f64,
    /// |residual| / in.
    pub residual_relative: f64,
}

/// Whether the steady window is steady: the window's wing speed in blocks of whole coil cycles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyState {
    /// Blocks the window is cut into (of whole coil cycles each).
    pub blocks: u32,
    /// Mean wing speed of the last block less that of the first, percent of the window's mean
    /// (of 1 rev/s when slower): the run is still spinning up or down.
    pub drift_pct: f64,
    /// Highest less lowest block mean, percent of the window's mean (of 1 rev/s when slower):
    /// the speed wanders from block to block.
    pub spread_pct: f64,
    /// |drift| ≤ [`SteadyState::MAX_DRIFT_PCT`] and spread ≤ [`SteadyState::MAX_SPREAD_PCT`].
    pub steady: bool,
}

impl SteadyState {
    /// Largest |drift| of a steady window, percent (chosen: ten times the calibrated robot's
    /// ripple-free drift over its last 0.4 s of a 2 s run, which is ≪ 0.01 %; a spin-up still
    /// under way at 1 s shows several percent).
    pub const MAX_DRIFT_PCT: f64 = 0.5;
    /// Largest spread of block means of a steady window, percent (chosen: as the drift).
    pub const MAX_SPREAD_PCT: f64 = 1.0;
    /// Blocks a window is cut into when it has enough cycles (chosen: 5 of 20 cycles for the
    /// default 100-cycle window).
    pub const BLOCKS: u32 = 5;
}

/// Steady-state metrics (over `window_*`) and spin-up, in report units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// What produced the trace (robot, overrides, model, step, version).
    pub provenance: super::Provenance,
    /// Every warning about these numbers (not steady, coil past its stop, wings not spinning, …):
    /// read them before the numbers.
    pub warnings: Vec<String>,
    /// Those of `warnings` that judge only the window these numbers come from (a run too short,
    /// too coarsely sampled, not steady): a command that shows a run rather than its numbers
    /// (render, video, export) leaves them out ([`Metrics::run_warnings`]).
    #[serde(skip)]
    pub window_warnings: Vec<String>,
    /// Start of the steady window, s.
    pub window_start_s: f64,
    /// End of the steady window, s.
    pub window_end_s: f64,
    /// Whole coil cycles in the window.
    pub window_cycles: u32,
    /// Coil oscillation frequency from its zero crossings, Hz (NaN-free: 0 if it does not move).
    pub coil_frequency_hz: f64,
    /// Expected coil frequency, half the drive frequency, Hz.
    pub drive_coil_frequency_hz: f64,
    /// Mean phase of the coil's upward zero crossing within the drive's coil period, degrees.
    pub coil_phase_deg: f64,
    /// Circular spread of that phase over the window, degrees (small when phase-locked).
    pub coil_phase_spread_deg: f64,
    /// Coil at the drive frequency within 0.05 Hz with a phase spread under 2°.
    pub phase_locked: bool,
    /// Mean wing speed, rev/s (from the wing angle advanced over the window).
    pub f_wing_rev_s: f64,
    /// Lowest wing speed in the window, rev/s.
    pub f_wing_min_rev_s: f64,
    /// Highest wing speed in the window, rev/s.
    pub f_wing_max_rev_s: f64,
    /// Ripple ±(max − min)/(2·mean), percent.
    pub ripple_pct: f64,
    /// Fraction of the window's time with the ratchet engaged (the time integral of the
    /// `engaged` channel; for the rigid model this counts the shaft's brief chatter catches too).
    pub engaged_fraction: f64,
    /// Engagements (free → engaged) per coil cycle: 1 for a clean catch each cycle, more when the
    /// ratchet chatters.
    pub engagements_per_cycle: f64,
    /// Engaged time per coil cycle, ms.
    pub engaged_ms_per_cycle: f64,
    /// Largest coil angle, degrees.
    pub theta_coil_max_deg: f64,
    /// Smallest (most negative) coil angle, degrees.
    pub theta_coil_min_deg: f64,
    /// Largest |θ_coil| in the window, degrees: the swing the coil stop (§II-F's 30°) and the
    /// titanium spring's limit are judged by, and the one angle every warning names.
    pub theta_coil_abs_max_deg: f64,
    /// |θ_min| − θ_max, degrees (the paper: ≈ 2°).
    pub theta_coil_asymmetry_deg: f64,
    /// Largest steel spring deflection, degrees.
    pub theta_con_max_deg: f64,
    /// Mean mechanical power, mW.
    pub p_mech_mw: f64,
    /// Mean Joule heat, mW.
    pub p_heat_mw: f64,
    /// Mean electrical power, mW.
    pub p_net_mw: f64,
    /// Mean aerodynamic power, mW.
    pub p_aero_mw: f64,
    /// Mean power of the loss torque, mW.
    pub p_loss_mw: f64,
    /// Mean power the ratchet itself dissipated (its catches; the contact ratchet's impacts and
    /// friction), mW.
    pub p_ratchet_mw: f64,
    /// The shaft's backward travel per coil cycle, degrees: how far it swings back against the
    /// drive sense (on the steel spring, between catches) each cycle.
    pub backswing_deg_per_cycle: f64,
    /// Mean power the coil's stop dissipated, mW (0 when the arm never reaches it).
    pub p_stop_mw: f64,
    /// Hits of the arm on the coil's stop per second over the window (§II-F: the robot was
    /// tuned to have none).
    pub stop_hits_per_s: f64,
    /// Mean lift, mN.
    pub lift_mn: f64,
    /// Mean lift, mg-force.
    pub lift_mg: f64,
    /// Lift-to-power ratio lift / P_net, g/W.
    pub lift_to_power_g_per_w: f64,
    /// Whether the wings spin up (mean speed above 1 rev/s).
    pub spun_up: bool,
    /// Time at which the cycle-mean wing speed first reaches 95 % of the steady mean, s.
    pub t95_s: Option<f64>,
    /// The coil reaches its mechanical stop (structure.max_coil_angle_deg, §II-F) in the window.
    pub coil_hits_stop: bool,
    /// Whether the window is steady.
    pub steady_state: SteadyState,
    /// Energy ledger over the window.
    pub ledger: Ledger,
    /// The contact ratchet's metrics (all absent for other ratchets and the reduced model).
    pub contact: super::ContactMetrics,
}

impl Metrics {
    /// The warnings about the run itself, in order: `warnings` less the window's
    /// (`window_warnings`), what render, snapshots, video and export print before their files.
    #[must_use]
    pub fn run_warnings(&self) -> Vec<String> {
        self.warnings
            .iter()
            .filter(|w| !self.window_warnings.contains(w))
            .cloned()
            .collect()
    }

    /// The first metric that is NaN or infinite (`t95_s` may be absent: the wings never spun
    /// up), by its flattened name.
    #[must_use]
    pub fn first_non_finite(&self) -> Option<String> {
        fn walk(prefix: &str, v: &serde_json::Value) -> Option<String> {
            match v {
                // serde writes a non-finite f64 as null.
                serde_json::Value::Null if prefix != "t95_s" && !prefix.starts_with("contact.") => {
                    Some(prefix.to_string())
                }
                serde_json::Value::Array(items) => items
                    .iter()
                    .any(|i| i.is_null())
                    .then(|| prefix.to_string()),
                serde_json::Value::Object(map) => map.iter().find_map(|(k, v)| {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v)
                }),
                _ => None,
            }
        }
        let v = serde_json::to_value(self).ok()?;
        walk("", &v)
    }
}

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

pub(super) fn compute(trace: &Trace, steady_cycles: u32, max_coil_angle_deg: f64) -> Metrics {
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
    let deg = crate::units::DEG_PER_RAD;

    // Coil zero crossings (upward) → frequency and phase relative to the drive.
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

    let mean = |f: fn(&Sample) -> f64| -> f64 { (f(&last) - f(&first)) / dt };
    let p_in = mean(|x| x.e_in);
    let p_heat = mean(|x| x.e_heat);
    let p_aero = mean(|x| x.e_aero);
    let p_loss = mean(|x| x.e_loss);
    let engaged_fraction = mean(|x| x.t_engaged);
    let engagements_per_cycle = (last.engagements - first.engagements) / f64::from(cycles);

    // Lift is ∝ ω²: average it over the window's samples (trapezoidal).
    let mut lift_int = 0.0;
    for w in win.windows(2) {
        lift_int += 0.5 * (w[0].lift + w[1].lift) * (w[1].t - w[0].t);
    }
    let span = (win[win.len() - 1].t - win[0].t).max(1e-12);
    let lift = lift_int / span;

    // Spin-up: cycle means of the wing speed from the start.
    let mut t95 = None;
    if f_wing > 0.0 {
        let target = 0.95 * omega_mean;
        let mut prev: Option<(f64, f64)> = None;
        let mut k = 0.0;
        while (k + 1.0) * period <= t_end + 1e-9 {
            let (a, b) = (trace.at(k * period), trace.at((k + 1.0) * period));
            let w = (b.theta_wing - a.theta_wing) / period;
            let mid = (k + 0.5) * period;
            if w >= target {
                t95 = Some(
                    match prev {
                        Some((pt, pw)) if w > pw => pt + (target - pw) / (w - pw) * (mid - pt),
                        _ => mid,
                    } / 1000.0,
                );
                break;
            }
            prev = Some((mid, w));
            k += 1.0;
        }
    }

    let e_in = last.e_in - first.e_in;
    let e_heat = last.e_heat - first.e_heat;
    let e_aero = last.e_aero - first.e_aero;
    let e_loss = last.e_loss - first.e_loss;
    let d_kin = last.e_kinetic - first.e_kinetic;
    let d_spring = last.e_spring - first.e_spring;
    let e_ratchet = last.e_ratchet - first.e_ratchet;
    let p_ratchet = e_ratchet / dt;
    let e_stop = last.e_stop - first.e_stop;
    let stop_hits_per_s = 1000.0 * (last.stop_hits - first.stop_hits) / dt;
    // The shaft's backward travel, per cycle.
    let back: f64 = win
        .windows(2)
        .map(|w| (w[1].theta_shaft - w[0].theta_shaft).min(0.0))
        .sum();
    let backswing = -back * deg / f64::from(cycles);
    let contact = trace.contact.as_ref().map_or_else(Default::default, |c| {
        let mut m = super::ContactMetrics::compute(c, s, i0.min(s.len().saturating_sub(1)));
        if m.tunnelling_events.is_some() {
            m.events = super::events::EventSummary::of(&c.events, first.t, last.t, cycles);
        }
        m
    });
    let residual = e_in - (e_heat + e_aero + e_loss + e_ratchet + e_stop + d_kin + d_spring);

    let steady_state = steady_state(trace, t_start, cycles, period);

    let theta_max = refined_max(win, |x| x.theta_coil) * deg;
    let theta_min = -refined_max(win, |x| -x.theta_coil) * deg;
    let lift_to_power = if p_in > 0.0 {
        grams_per_watt(lift, p_in)
    } else {
        0.0
    };
    let spun_up = f_wing > 1.0;
    let theta_abs_max = theta_max.max(theta_min.abs());
    // With a stop a hit is counted where it happens (a peak refined between samples may read a
    // hair past the stop angle without one); without one (the paper's Eq. 10), the swing says.
    let swings_past = stop_hits_per_s == 0.0 && theta_abs_max > max_coil_angle_deg + 0.05;
    let coil_hits_stop = stop_hits_per_s > 0.0 || swings_past;
    let mut warnings = Vec::new();
    if t_end < period {
        warnings.push(format!(
            "the run ({:.3} ms) is shorter than one coil cycle ({period:.3} ms, twice the drive \
             period of drive.frequency_hz): no number below means anything; simulate at least \
             {:.3} s (simulation.duration_s or --duration)",
            t_end,
            2.0 * f64::from(steady_cycles) * period / 1000.0
        ));
    }
    // Samples per coil cycle as the trace holds them (the coil's frequency, phase and extremes
    // are read from its samples: below ~20 per cycle they alias or come out coarse).
    let per_cycle = if t_end > 0.0 {
        (s.len() - 1) as f64 * period / t_end
    } else {
        0.0
    };
    if per_cycle < MIN_SAMPLES_PER_COIL_CYCLE {
        warnings.push(format!(
            "the trace holds {per_cycle:.1} samples per coil cycle ({:.1} Hz): the coil's \
             frequency, phase, angle extremes and θ_con are aliased or coarse at so few; set \
             simulation.output_rate_hz to at least {:.0} Hz",
            1000.0 / period,
            MIN_SAMPLES_PER_COIL_CYCLE * 1000.0 / period
        ));
    }
    if cycles < steady_cycles {
        warnings.push(format!(
            "the run is too short for the steady window of {steady_cycles} coil cycles \
             (simulation.steady_cycles) after as long a spin-up: these metrics cover only the \
             last {cycles}; simulate at least {:.3} s",
            2.0 * f64::from(steady_cycles) * period / 1000.0
        ));
    }
    if steady_state.blocks < 2 {
        warnings.push(
            "the steady window is one coil cycle: too short to tell whether the run is steady"
                .into(),
        );
    } else if !steady_state.steady {
        warnings.push(format!(
            "not at steady state: the wing speed's {}-block means drift {:+.2} % and spread \
             {:.2} % over the window (steady: ≤ {} % and ≤ {} %): the run is still spinning up or \
             never settles; read these numbers as a snapshot, or simulate longer",
            steady_state.blocks,
            steady_state.drift_pct,
            steady_state.spread_pct,
            SteadyState::MAX_DRIFT_PCT,
            SteadyState::MAX_SPREAD_PCT
        ));
    }
    let window_warnings = warnings.clone();
    if swings_past {
        warnings.push(format!(
            "the coil swings to |θ_coil| max = {theta_abs_max:.2}° (theta_coil_abs_max_deg), past \
             the {max_coil_angle_deg}° stop of §II-F (structure.max_coil_angle_deg): the real arm \
             would hit the support base (this robot has no stop: structure.stop_stiffness = 0)"
        ));
    } else if coil_hits_stop {
        warnings.push(format!(
            "the coil hits its stop: the arm knocks the support base {:.0} times a second \
             (|θ_coil| max = {:.3}°, theta_coil_abs_max_deg, {:.3}° past \
             structure.max_coil_angle_deg = \
             {max_coil_angle_deg}°, §II-F), and the knocks absorb {:.3} mW; the paper tuned k_con \
             so that it never does (lower the drive, raise steel_spring.stiffness, or retune \
             titanium_spring.stiffness)",
            stop_hits_per_s,
            theta_abs_max,
            theta_abs_max - max_coil_angle_deg,
            e_stop / dt
        ));
    }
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
        engagements_per_cycle,
        engaged_ms_per_cycle: engaged_fraction * period,
        theta_coil_max_deg: theta_max,
        theta_coil_min_deg: theta_min,
        theta_coil_abs_max_deg: theta_abs_max,
        theta_coil_asymmetry_deg: theta_min.abs() - theta_max,
        theta_con_max_deg: refined_max(win, |x| x.theta_con) * deg,
        p_mech_mw: p_in - p_heat,
        p_heat_mw: p_heat,
        p_net_mw: p_in,
        p_aero_mw: p_aero,
        p_loss_mw: p_loss,
        p_ratchet_mw: p_ratchet,
        backswing_deg_per_cycle: backswing,
        p_stop_mw: e_stop / dt,
        stop_hits_per_s,
        lift_mn: lift,
        lift_mg: milligrams_force_from_mn(lift),
        lift_to_power_g_per_w: lift_to_power,
        spun_up,
        t95_s: t95,
        coil_hits_stop,
        steady_state,
        ledger: Ledger {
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
        },
        contact,
    }
}
