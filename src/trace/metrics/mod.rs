//! Steady-state metrics of a trace over a window of whole coil cycles, and the energy ledger:
//! the types here, the pass that computes them in `compute`, what they warn about in
//! `warnings`.

mod compute;
mod warnings;

pub(super) use self::compute::compute;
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
    /// The free body's metrics (`flight.mode = "free"` only; absent from metrics.json
    /// otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flight: Option<super::FlightMetrics>,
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
    /// up; `flight.liftoff_s` too: the robot never left the table), by its flattened name.
    #[must_use]
    pub fn first_non_finite(&self) -> Option<String> {
        fn walk(prefix: &str, v: &serde_json::Value) -> Option<String> {
            match v {
                // serde writes a non-finite f64 as null.
                serde_json::Value::Null
                    if prefix != "t95_s"
                        && prefix != "flight.liftoff_s"
                        && !prefix.starts_with("contact.") =>
                {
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
