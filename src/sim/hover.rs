//! `spinwing hover`: the free robot held at a height by its one input, the drive voltage,
//! through the step API ([`super::Simulation`]) — the issue "Untethered"'s hover controller for
//! the one rotor the robot has (several rotors, and with them yaw and tilt control, are not
//! built; one rotor has no yaw authority, so the body's yaw is reported, not controlled).
//!
//! A cascade, as quadcopter simulators hold altitude, every `hover.period_cycles` coil cycles:
//!
//! - **Height (outer)**: e = z_ref − z, and a vertical acceleration asked of the lift
//!   `a = a_ref + ω_n²·(e + ∫e dt / T_i) − 2ζω_n·(ż − ż_ref)` (`hover.natural_frequency_hz`,
//!   `hover.damping_ratio`, `hover.integral_time_s`; the integral runs only once the reference
//!   has reached the target, so it does not wind up over the spin-up and the climb: measured,
//!   it did, and carried the body 10 mm past the target). The reference z_ref is the body's
//!   height while it stands on the table, then a half-cosine climb from the liftoff height to
//!   `hover.target_height_mm` peaking at `hover.climb_rate_mm_per_s`, its acceleration
//!   `a_ref` added to `a` ([`climb_profile`]). **Gravity is fed
//!   forward** through the laws the model flies by: Eq. (1)'s lift is c·ω² times the ground
//!   cushion's factor G(z) (Cheeseman & Bennett, at the rotor's measured height) and the
//!   climb's factor K(ż) (momentum theory: climbing, the inflow cuts the angle of attack;
//!   both `laws/flight.rs`), so the wing speed that carries the weight W with the acceleration
//!   a is `f* = f_h·√((1 + a/g)/(G·K))`, f_h = √(W/c) the wings' hover speed in free air.
//!   Measured without them: the cushion's extra third of lift threw the body 19 mm past the
//!   target, and the climb's loss held it 15 mm behind a 40 mm/s reference.
//! - **Wing speed (inner)**: `V = clamp(kp·(f* − f) + ki·∫(f* − f) dt)` with f the wings'
//!   speed in the air: their mean speed over the period relative to the base (an encoder on the
//!   shaft) plus the body's yaw rate (a gyro) — the body of one rotor turns ever faster against
//!   the wings' drag, and a loop on the relative speed alone loses that much lift (measured: at
//!   the defaults the body sank from 42 to 19 mm over 5 s, yawing at −1.1 rev/s); as
//!   `spinwing control` otherwise. Both integrals stop while the voltage is held at a limit the
//!   error pushes into (anti-windup by conditional integration).
//!
//! What limits it: the ratchet only pushes. The drive can speed the wings up as fast as its
//! voltage allows, but they slow only by their drag, with the time constant
//! τ = I_wing / (dQ/dω) = I_wing/(2bω_h) near hover (Eq. (3)'s drag torque; 0.086 s for the
//! calibrated robot). A height loop much faster than 1/τ asks for braking that does not exist:
//! measured on the held robot, ω_n·τ up to ≈ 3 holds, from ≈ 4 (8 Hz) the voltage beats
//! between its limits in a limit cycle. The summary reports τ and ω_n·τ.

use super::{Simulation, StepError};
use crate::params::FlightMode;
use crate::robot::Robot;
use crate::trace::{ModelKind, Trace};
use crate::units::{rev_per_s_from_rad_per_ms, STANDARD_GRAVITY_M_PER_S2};

/// One update of the loops.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HoverRow {
    /// When, s.
    pub t_s: f64,
    /// The base's height above the table, mm.
    pub height_mm: f64,
    /// The height to hold, mm.
    pub target_mm: f64,
    /// The height the loop steers to now: the climb from liftoff to the target, mm.
    pub reference_mm: f64,
    /// Climb speed, m/s (up positive).
    pub climb_m_per_s: f64,
    /// The vertical acceleration the height loop asked for, m/s².
    pub accel_cmd_m_per_s2: f64,
    /// The wing speed the height loop asked for (f*), rev/s.
    pub f_cmd_rev_s: f64,
    /// The wings' speed in the air over the period that ended here (their mean speed relative
    /// to the base plus the body's yaw rate), rev/s.
    pub f_wing_rev_s: f64,
    /// The voltage set from here, V.
    pub voltage_v: f64,
    /// The base's yaw rate, rev/s.
    pub yaw_rate_rev_s: f64,
    /// Lift over weight, the mean over the period that ended here.
    pub lift_to_weight: f64,
    /// 1 while the base stands on the table, else 0.
    pub on_table: f64,
}

/// What the loops achieved.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HoverSummary {
    /// The height to hold, mm.
    pub target_height_mm: f64,
    /// The wings' hover speed in free air f_h = √(W/c) (the feed-forward), rev/s.
    pub hover_f_wing_rev_s: f64,
    /// The wings' aerodynamic spin-up time constant near hover, I_wing/(2bω_h), s.
    pub rotor_time_constant_s: f64,
    /// The height loop's ω_n·τ: how close the outer loop comes to the rotor's lag (≪ 1 holds).
    pub omega_n_tau: f64,
    /// When the body first left the table, s (`None`: never).
    pub liftoff_s: Option<f64>,
    /// The first time after which the height stays within `hover.band_mm` of the target, s
    /// (`None`: never).
    pub settle_s: Option<f64>,
    /// The highest the body went above the target, mm (0 if never above).
    pub overshoot_mm: f64,
    /// Mean height over the last tenth of the run, mm.
    pub final_height_mm: f64,
    /// RMS height error over the last tenth of the run, mm.
    pub final_error_rms_mm: f64,
    /// Mean f_wing over the last tenth of the run, rev/s.
    pub final_f_wing_rev_s: f64,
    /// Mean voltage over the last tenth of the run, V.
    pub final_voltage_v: f64,
    /// Mean yaw rate of the body over the last tenth of the run, rev/s (one rotor cannot hold
    /// it).
    pub final_yaw_rate_rev_s: f64,
    /// The share of updates at a voltage limit.
    pub saturated_fraction: f64,
}

/// A height-hold run: the model's trace (with its flight channels), the loops' log and their
/// summary.
#[derive(Debug, Clone)]
pub struct HoverRun {
    /// The model's trace, as `simulate` writes it.
    pub trace: Trace,
    /// One row per update.
    pub rows: Vec<HoverRow>,
    /// What it achieved.
    pub summary: HoverSummary,
}

/// The wings' hover speed in free air f_h (rev/s) and their spin-up time constant there (s)
/// for a robot of weight `weight_mn`.
#[must_use]
pub fn hover_point(robot: &Robot, weight_mn: f64) -> (f64, f64) {
    let aero = &robot.laws.aero;
    // lift(ω) = c·ω², so c = lift(1) (mN per (rad/ms)²).
    let omega_h = (weight_mn / aero.lift(1.0)).sqrt();
    // dQ/dω = 2bω for Q = b·ω|ω|: τ = I/(dQ/dω), ms.
    let tau_ms = robot.laws.i_wing * omega_h / (2.0 * aero.drag_torque(omega_h));
    (rev_per_s_from_rad_per_ms(omega_h), tau_ms / 1000.0)
}

/// Runs the rigid model on `robot` (its `flight.mode` must be `"free"`) to its
/// `simulation.duration_s` with the loops of its `[hover]`, calling `progress` with the
/// fraction done.
pub fn hold_height(robot: &Robot, progress: &mut dyn FnMut(f64)) -> Result<HoverRun, StepError> {
    if robot.file.flight.mode != FlightMode::Free {
        return Err(StepError::Argument {
            name: "flight.mode",
            value: robot.file.flight.mode.name().into(),
            expected: "\"free\": hover holds a free body (`spinwing hover` sets it)".into(),
        });
    }
    let k = &robot.file.hover;
    let mut sim = Simulation::new(robot, ModelKind::Rigid)?;
    let first = sim
        .flight()
        .ok_or_else(|| StepError::Unsupported("hover needs the rigid model's free body".into()))?;
    let (f_h, tau_s) = hover_point(robot, first.weight_mn);
    let omega_h = f_h * 2.0 * std::f64::consts::PI / 1000.0;
    let inflow = crate::laws::flight::Inflow::new(&robot.file.aero);
    let g = STANDARD_GRAVITY_M_PER_S2 * 1000.0; // mm/s²
    let wn = 2.0 * std::f64::consts::PI * k.natural_frequency_hz;
    let period = k.period_cycles * 2.0 / robot.file.drive.frequency_hz;
    let end = sim.duration_s();
    let clamp = |v: f64| v.clamp(k.voltage_min_v, k.voltage_max_v);
    let (mut z_int, mut f_int) = (0.0, 0.0);
    let mut theta_prev = sim.state().theta_wing;
    let mut t_prev = 0.0;
    let mut left_table = false;
    let mut lift_from = (0.0, 0.0);
    let mut holding = false;
    let mut rows = Vec::new();
    let mut n = 0u64;
    // From rest: f* = f_h asks kp·f_h of the driver, the most it gives at once.
    let mut volts = clamp(k.kp_v_per_rev_s * f_h);
    sim.set_voltage(volts)?;
    while sim.time_s() < end {
        n += 1;
        let until = (n as f64 * period).min(end);
        sim.advance_to(until)?;
        let dt_s = sim.time_s() - t_prev;
        if dt_s <= 0.0 {
            // A period shorter than the rigid step: wait for the next step boundary.
            if until >= end {
                break;
            }
            continue;
        }
        let s = sim.state();
        let fl = sim.flight().ok_or_else(|| {
            StepError::Unsupported("hover needs the rigid model's free body".into())
        })?;
        // Lift over weight as the mean over the period (one row reads the ratchet's ripple at
        // the same phase every period: the loop's period is whole coil cycles).
        let since = sim.flight_since(t_prev);
        let lift_to_weight = if since.is_empty() {
            fl.lift_mn / fl.weight_mn
        } else {
            since.iter().map(|r| r.lift_mn / r.weight_mn).sum::<f64>() / since.len() as f64
        };
        // The wings' speed in the air: the shaft's mean over the period relative to the base
        // (an encoder) plus the body's yaw rate (a gyro). Lift follows it, not the relative
        // speed: one rotor's body turns against the wings' drag ever faster, and a loop on
        // the relative speed alone would lose that much lift.
        let f_wing = rev_per_s_from_rad_per_ms((s.theta_wing - theta_prev) / (dt_s * 1000.0))
            + fl.yaw_rate_rev_s;
        theta_prev = s.theta_wing;
        t_prev = sim.time_s();
        if !left_table && fl.on_table < 0.5 {
            left_table = true;
            lift_from = (sim.time_s(), fl.height_mm);
        }
        // The reference: on the table, where the body is (f* = f_h: the wings spin up to the
        // hover speed and the ground cushion lifts the body off); from liftoff, a smooth climb
        // to the target (see `climb_profile`).
        let (z_ref, v_ref, a_ref) = if left_table {
            climb_profile(
                lift_from.1,
                k.target_height_mm,
                k.climb_rate_mm_per_s,
                sim.time_s() - lift_from.0,
            )
        } else {
            (fl.height_mm, 0.0, 0.0)
        };
        holding |= left_table && v_ref == 0.0;
        // Height loop: mm, s.
        let e_z = z_ref - fl.height_mm;
        let climb_mm_s = fl.climb_m_per_s * 1000.0 - v_ref;
        let i_gain = if k.integral_time_s > 0.0 {
            1.0 / k.integral_time_s
        } else {
            0.0
        };
        let z_trial = if holding { z_int + e_z * dt_s } else { z_int };
        let accel = |zi: f64| {
            a_ref + wn * wn * (e_z + i_gain * zi) - 2.0 * k.damping_ratio * wn * climb_mm_s
        };
        // Gravity, the ground cushion and the climb's inflow fed forward through the laws the
        // model flies by: lift = c·ω²·K, K = G(z)·K_climb(ż) (Cheeseman & Bennett's factor at
        // the rotor's height, 1 with flight.ground_effect = false; momentum theory's loss of
        // lift in climb, `laws/flight.rs`), from the measured height and climb. On the table
        // the wings are asked for f_h itself: the cushion then lifts the body off on the way
        // up (asked f_h/√G there, lift would only equal the weight).
        let factor = if left_table {
            let climb = inflow
                .factors(omega_h, first.weight_mn, fl.climb_m_per_s, None)
                .lift;
            (fl.ground_factor * climb).max(1e-9)
        } else {
            1.0
        };
        let f_cmd_of = |a: f64| f_h * ((1.0 + a / g).max(0.0) / factor).sqrt();
        // Wing-speed loop.
        let f_cmd = f_cmd_of(accel(z_trial));
        let e_f = f_cmd - f_wing;
        let f_trial = f_int + k.ki_v_per_rev * e_f * dt_s;
        let raw = k.kp_v_per_rev_s * e_f + f_trial;
        let out = clamp(raw);
        // Integrate only while the output is not held at a limit the error pushes into.
        if out == raw || (raw > out) != (e_f > 0.0) {
            f_int = f_trial;
            z_int = z_trial;
        }
        volts = out;
        rows.push(HoverRow {
            t_s: sim.time_s(),
            height_mm: fl.height_mm,
            target_mm: k.target_height_mm,
            reference_mm: z_ref,
            climb_m_per_s: fl.climb_m_per_s,
            accel_cmd_m_per_s2: accel(z_int) / 1000.0,
            f_cmd_rev_s: f_cmd,
            f_wing_rev_s: f_wing,
            voltage_v: volts,
            yaw_rate_rev_s: fl.yaw_rate_rev_s,
            lift_to_weight,
            on_table: fl.on_table,
        });
        if sim.time_s() < end {
            sim.set_voltage(volts)?;
        }
        progress(sim.time_s() / end);
    }
    let summary = summarise(&rows, k, f_h, tau_s, wn);
    Ok(HoverRun {
        trace: sim.finish()?,
        rows,
        summary,
    })
}

/// The reference climb from `z0` to `z1` (mm) at `t` s after it began: height, speed and
/// acceleration (mm, mm/s, mm/s²) of a half-cosine, `z0 + Δ·(1 − cos πs)/2`, s = t/T, peaking
/// at `v_max` mm/s (T = πΔ/2v_max), whose acceleration the height loop feeds forward. A ramp
/// (a step in speed) left the body 15–45 mm behind it at ω_n = 2π·0.25 (the loop's lag
/// 2ζv/ω_n) and wound the integral up.
#[must_use]
pub fn climb_profile(z0: f64, z1: f64, v_max: f64, t: f64) -> (f64, f64, f64) {
    let d = z1 - z0;
    let span = std::f64::consts::PI * d.abs() / (2.0 * v_max);
    if d == 0.0 || t >= span || span.is_nan() || span <= 0.0 {
        return (z1, 0.0, 0.0);
    }
    let w = std::f64::consts::PI / span;
    let s = w * t.max(0.0);
    (
        z0 + d * 0.5 * (1.0 - s.cos()),
        d * 0.5 * w * s.sin(),
        d * 0.5 * w * w * s.cos(),
    )
}

fn summarise(
    rows: &[HoverRow],
    k: &crate::params::HoverParams,
    f_h: f64,
    tau_s: f64,
    wn: f64,
) -> HoverSummary {
    let target = k.target_height_mm;
    let settle_s = match rows
        .iter()
        .rposition(|r| (r.height_mm - target).abs() > k.band_mm)
    {
        None => rows.first().map(|_| 0.0),
        Some(i) if i + 1 < rows.len() => Some(rows[i].t_s),
        Some(_) => None,
    };
    let tail = &rows[rows.len() - (rows.len() / 10).max(1).min(rows.len())..];
    let mean =
        |f: &dyn Fn(&HoverRow) -> f64| tail.iter().map(f).sum::<f64>() / tail.len().max(1) as f64;
    HoverSummary {
        target_height_mm: target,
        hover_f_wing_rev_s: f_h,
        rotor_time_constant_s: tau_s,
        omega_n_tau: wn * tau_s,
        liftoff_s: rows.iter().find(|r| r.on_table < 0.5).map(|r| r.t_s),
        settle_s,
        overshoot_mm: rows
            .iter()
            .map(|r| r.height_mm - target)
            .fold(0.0, f64::max),
        final_height_mm: mean(&|r| r.height_mm),
        final_error_rms_mm: mean(&|r| (r.height_mm - target).powi(2)).sqrt(),
        final_f_wing_rev_s: mean(&|r| r.f_wing_rev_s),
        final_voltage_v: mean(&|r| r.voltage_v),
        final_yaw_rate_rev_s: mean(&|r| r.yaw_rate_rev_s),
        saturated_fraction: rows
            .iter()
            .filter(|r| r.voltage_v <= k.voltage_min_v || r.voltage_v >= k.voltage_max_v)
            .count() as f64
            / rows.len().max(1) as f64,
    }
}

impl HoverRun {
    /// hover.csv: one row per update.
    pub fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        write!(w, "{}", self.trace.provenance.comment_lines())?;
        writeln!(
            w,
            "t_s,height_mm,target_mm,reference_mm,climb_m_per_s,accel_cmd_m_per_s2,f_cmd_rev_s,f_wing_rev_s,\
             voltage_v,yaw_rate_rev_s,lift_to_weight,on_table"
        )?;
        for r in &self.rows {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{}",
                r.t_s,
                r.height_mm,
                r.target_mm,
                r.reference_mm,
                r.climb_m_per_s,
                r.accel_cmd_m_per_s2,
                r.f_cmd_rev_s,
                r.f_wing_rev_s,
                r.voltage_v,
                r.yaw_rate_rev_s,
                r.lift_to_weight,
                r.on_table
            )?;
        }
        Ok(())
    }
}
