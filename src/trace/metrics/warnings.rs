//! What a trace's metrics warn about: a run too short or too coarse to trust, a window that is
//! not steady, a coil that swings past its stop.

use super::compute::{Window, MIN_SAMPLES_PER_COIL_CYCLE};
use super::SteadyState;
use crate::trace::Trace;

/// The coil's swing against its stop, for the warnings and the metrics.
pub(super) struct CoilSwing {
    /// |θ_coil| max over the window, degrees.
    pub(super) theta_abs_max: f64,
    /// The stop's angle, degrees (§II-F).
    pub(super) max_coil_angle_deg: f64,
    /// Stop hits a second.
    pub(super) stop_hits_per_s: f64,
    /// Power the stop's knocks absorb, mW.
    pub(super) p_stop_mw: f64,
}

impl CoilSwing {
    /// Without a stop (the paper's Eq. 10) the swing says whether the arm would hit the base: a
    /// peak refined between samples may read a hair past the stop angle without a hit, hence
    /// the 0.05°.
    pub(super) fn swings_past(&self) -> bool {
        self.stop_hits_per_s == 0.0 && self.theta_abs_max > self.max_coil_angle_deg + 0.05
    }

    /// With a stop a hit is counted where it happens; without one, the swing says.
    pub(super) fn hits_stop(&self) -> bool {
        self.stop_hits_per_s > 0.0 || self.swings_past()
    }
}

/// Every warning of the metrics, and those that concern only the window (a run too short, too
/// coarse or not steady: they travel with each sweep point).
pub(super) fn warnings(
    trace: &Trace,
    w: &Window<'_>,
    steady_cycles: u32,
    steady_state: &SteadyState,
    coil: &CoilSwing,
) -> (Vec<String>, Vec<String>) {
    let (period, t_end, cycles) = (w.period, w.t_end, w.cycles);
    let s = &trace.samples;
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
    let (theta_abs_max, max_coil_angle_deg) = (coil.theta_abs_max, coil.max_coil_angle_deg);
    if coil.swings_past() {
        warnings.push(format!(
            "the coil swings to |θ_coil| max = {theta_abs_max:.2}° (theta_coil_abs_max_deg), past \
             the {max_coil_angle_deg}° stop of §II-F (structure.max_coil_angle_deg): the real arm \
             would hit the support base (this robot has no stop: structure.stop_stiffness = 0)"
        ));
    } else if coil.hits_stop() {
        warnings.push(format!(
            "the coil hits its stop: the arm knocks the support base {:.0} times a second \
             (|θ_coil| max = {:.3}°, theta_coil_abs_max_deg, {:.3}° past \
             structure.max_coil_angle_deg = \
             {max_coil_angle_deg}°, §II-F), and the knocks absorb {:.3} mW; the paper tuned k_con \
             so that it never does (lower the drive, raise steel_spring.stiffness, or retune \
             titanium_spring.stiffness)",
            coil.stop_hits_per_s,
            theta_abs_max,
            theta_abs_max - max_coil_angle_deg,
            coil.p_stop_mw
        ));
    }
    (warnings, window_warnings)
}
