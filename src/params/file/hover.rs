//! `[hover]`: the height-hold loop of `spinwing hover` (the issue "Untethered", item 5, for the
//! one rotor the robot has): a free body held at a height by its one input, the drive voltage.
//! None of these are in the paper; each default says why it was chosen.

use serde::{Deserialize, Serialize};

/// `[hover]`: a cascade of a height loop (outer: height error → vertical acceleration, with
/// gravity fed forward through the lift law) and a wing-speed loop (inner: a PI on the drive
/// voltage, as `[control]`'s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HoverParams {
    /// The height to hold, mm above the table (chosen: 40, two wing lengths up: out of most of
    /// the ground cushion, where Cheeseman & Bennett's factor is ≈ 1.01).
    pub target_height_mm: f64,
    /// How fast the reference climbs from liftoff to the target, mm/s (chosen: 40, the target
    /// in ≈ 1 s; the held robot climbs freely at up to 720 mm/s at 2.75 V, so lift is in hand).
    pub climb_rate_mm_per_s: f64,
    /// The height loop's natural frequency, Hz (chosen: 1, ω_n = 6.3 rad/s, ω_n·τ = 0.54 against
    /// the wings' 0.086 s drag time constant near hover; measured on the held robot, 5 s from
    /// rest: 0.25 Hz holds within 1 mm from 4.3 s, 1–4 Hz within 0.15 mm from the climb's end
    /// at 1.6 s; from 8 Hz (ω_n·τ ≈ 4) the loop asks the wings to slow faster than their drag
    /// can — the ratchet only pushes — and the voltage beats between its limits).
    pub natural_frequency_hz: f64,
    /// The height loop's damping ratio (chosen: 0.9, nearly critically damped: an overshoot
    /// would carry the body up on a lift the wings can shed only by their drag).
    pub damping_ratio: f64,
    /// The height loop's integral time, s; 0 (chosen default) turns the integral off: the laws
    /// fed forward leave 0.1 mm at 1 Hz on the robot they model; an integral (T_i > 0, e.g. 1)
    /// removes a model error — another ratchet law, a mass unaccounted — at the cost of an
    /// overshoot (measured: 2.1 mm at 1 Hz, T_i = 1 s). It runs only once the reference has
    /// reached the target.
    pub integral_time_s: f64,
    /// The wing-speed loop's proportional gain, V per rev/s (chosen: 0.2, `[control]`'s tuning).
    pub kp_v_per_rev_s: f64,
    /// The wing-speed loop's integral gain, V per rev (chosen: 2, `[control]`'s tuning).
    pub ki_v_per_rev: f64,
    /// The loops' period in coil cycles (chosen: 2, ≈ 8 ms at 505 Hz: f_wing the mean over it).
    pub period_cycles: f64,
    /// The lowest voltage the driver gives, V (chosen: 0).
    pub voltage_min_v: f64,
    /// The highest voltage the loop sets, V (chosen: 3.25: from there the coil is on its 30°
    /// stop and more voltage buys almost no lift — the flight study, README "The flight study").
    pub voltage_max_v: f64,
    /// The band the height must stay in to count as held, mm (chosen: 1, a twentieth of R).
    pub band_mm: f64,
}

impl Default for HoverParams {
    fn default() -> Self {
        Self {
            target_height_mm: 40.0,
            climb_rate_mm_per_s: 40.0,
            natural_frequency_hz: 1.0,
            damping_ratio: 0.9,
            integral_time_s: 0.0,
            kp_v_per_rev_s: 0.2,
            ki_v_per_rev: 2.0,
            period_cycles: 2.0,
            voltage_min_v: 0.0,
            voltage_max_v: 3.25,
            band_mm: 1.0,
        }
    }
}
