//! The rigid model's settings, and the checks that refuse a run before any step is taken.

use super::bodies::BodyInertias;
use crate::geometry::PartGeometry;
use crate::laws::Laws;
use crate::params::RobotFile;
use crate::trace::SampleClock;
use std::f64::consts::TAU;

pub use super::error::RigidError;

/// Settings of one rigid run (defaults from the robot file).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidSettings {
    /// Simulated time, ms.
    pub duration_ms: f64,
    /// Time step, ms.
    pub dt_ms: f64,
    /// When to record trace samples.
    pub clock: SampleClock,
    /// Initial coil angle, rad.
    pub initial_coil_angle: f64,
    /// Apply the Lorentz torque (off: the free titanium-spring oscillator).
    pub drive: bool,
    /// Couple ring and shaft through the ratchet (off: the rotor swings alone).
    pub ratchet: bool,
}

impl RigidSettings {
    /// The settings the robot file's `[simulation]` asks for, the step `"auto"` resolved by
    /// `auto_step_ms` (the fastest spring mode's period over `rigid.min_steps_per_spring_period`).
    #[must_use]
    pub fn new(file: &RobotFile, l: &Laws, g: &PartGeometry) -> Self {
        let s = &file.simulation;
        Self {
            duration_ms: s.duration_ms(),
            dt_ms: s
                .rigid_step_ms()
                .unwrap_or_else(|| auto_step_ms(file, l, g)),
            clock: SampleClock::uniform(s.sample_interval_ms()),
            initial_coil_angle: s.initial_coil_angle(),
            drive: true,
            ratchet: true,
        }
    }
}

/// The spring modes the rigid step must resolve: (what, inertia mg·mm², spring) — the rotor on
/// the titanium spring, the shaft on the steel spring against the wings (reduced inertia;
/// the mode that remains when the ratchet is free), and the rotor pressed into its stop (the
/// stop's contact stiffness beside the titanium spring's, §II-F).
fn spring_modes(
    l: &Laws,
    b: &BodyInertias,
) -> Vec<(&'static str, f64, crate::laws::TorsionSpring)> {
    let i_shaft = b.izz[1] * b.izz[2] / (b.izz[1] + b.izz[2]);
    let mut modes = vec![
        (
            "titanium spring on the coil rotor",
            b.izz[0],
            l.titanium_spring,
        ),
        ("steel spring on the ratchet shaft", i_shaft, l.steel_spring),
        (
            "coil stop (structure.stop_stiffness) on the coil rotor",
            b.izz[0],
            crate::laws::TorsionSpring {
                stiffness: l.titanium_spring.stiffness + l.coil_stop.stiffness,
            },
        ),
    ];
    if !l.coil_stop.is_present() {
        modes.pop();
    }
    modes
}

/// The step `simulation.rigid_step_us = "auto"` takes, ms: the fastest spring mode's period
/// over `rigid.min_steps_per_spring_period` (10.9 µs for the calibrated robot, whose 0.05 mg·mm²
/// shaft rings at 8.7 kHz on the steel spring).
#[must_use]
pub fn auto_step_ms(f: &RobotFile, l: &Laws, g: &PartGeometry) -> f64 {
    let b = BodyInertias::new(f, l, g);
    spring_modes(l, &b)
        .iter()
        .map(|(_, inertia, spring)| spring.period(*inertia) / f.rigid.min_steps_per_spring_period)
        .fold(f64::INFINITY, f64::min)
}

/// The most rigid steps one run may take (chosen: 2e8, ≈ 5 minutes of work at ≈ 1.6 µs a step;
/// the calibrated robot's 2 s at 5 µs is 4e5).
pub const MAX_STEPS: f64 = 2.0e8;

/// Checks that the step resolves every spring mode and the run has at least one step; returns
/// the inertias the model will use.
pub fn check(
    f: &RobotFile,
    l: &Laws,
    g: &PartGeometry,
    set: &RigidSettings,
) -> Result<BodyInertias, RigidError> {
    let invalid = |key: &str, value: f64, reason: String| RigidError::Invalid {
        key: key.into(),
        value: crate::params::fmt_value(value),
        reason,
    };
    let step_us = set.dt_ms * 1000.0;
    if !(set.dt_ms.is_finite() && set.dt_ms > 0.0) {
        return Err(invalid(
            "simulation.rigid_step_us",
            step_us,
            "must be a finite number > 0".into(),
        ));
    }
    if !(set.duration_ms.is_finite() && set.duration_ms >= set.dt_ms) {
        return Err(invalid(
            "simulation.duration_s",
            set.duration_ms / 1000.0,
            format!(
                "must cover at least one rigid step ({} µs)",
                crate::params::fmt_value(step_us)
            ),
        ));
    }
    let steps = set.duration_ms / set.dt_ms;
    if steps > MAX_STEPS {
        return Err(invalid(
            "simulation.rigid_step_us",
            step_us,
            format!(
                "simulation.duration_s / simulation.rigid_step_us = {} steps exceeds the limit of \
                 {} (≈ 1.6 µs of work each): shorten the run or lengthen the step",
                crate::params::fmt_value(steps),
                crate::params::fmt_value(MAX_STEPS)
            ),
        ));
    }
    if !(set.clock.interval_ms.is_finite() && set.clock.interval_ms > 0.0) {
        return Err(invalid(
            "simulation.output_rate_hz",
            1000.0 / set.clock.interval_ms,
            "must be a finite number > 0".into(),
        ));
    }
    let b = BodyInertias::new(f, l, g);
    if set.ratchet && f.ratchet.kind == crate::params::RatchetKind::Contact {
        check_contact(f, l, g, set, &b)?;
    }
    let modes = spring_modes(l, &b);
    let n_min = f.rigid.min_steps_per_spring_period;
    // The fastest mode bounds the step: a step too large for several names the one whose
    // bound is the one to meet.
    let fastest = modes
        .into_iter()
        .map(|(what, inertia, spring)| (what, spring.period(inertia)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    crate::rigid::run::check_free(
        f,
        set.ratchet && f.ratchet.kind == crate::params::RatchetKind::Contact,
    )?;
    if let Some((what, period)) = fastest {
        // A hair of tolerance: the "auto" step is exactly period / n_min.
        if set.dt_ms > period / n_min * (1.0 + 1e-12) {
            return Err(invalid(
                "simulation.rigid_step_us",
                step_us,
                format!(
                    "too large for the {what} (period {} µs): the step must be at most 1/{n_min} \
                     of it (rigid.min_steps_per_spring_period), i.e. ≤ {} µs; \
                     simulation.rigid_step_us = \"auto\" takes that step",
                    crate::params::fmt_sig(period * 1000.0),
                    crate::params::fmt_sig(period * 1000.0 / n_min)
                ),
            ));
        }
    }
    Ok(b)
}

/// The contact ratchet's checks: the mechanism fits the ring, its solver settings are not ones
/// known to fail, the contact step resolves every mode (the beams', and the springs' with the
/// links on the shaft) to ω·dt ≤ [`super::contact::MAX_BEAM_OMEGA_DT`], and the contact window
/// has steps to take.
fn check_contact(
    f: &RobotFile,
    l: &Laws,
    g: &PartGeometry,
    set: &RigidSettings,
    b: &BodyInertias,
) -> Result<(), RigidError> {
    use super::contact::{check_settings, Mechanism, MAX_BEAM_OMEGA_DT};
    let fmt = crate::params::fmt_value;
    let m = Mechanism::new(f, g)?;
    check_settings(f, &m, b.izz[1])?;
    let c = &f.contact;
    let dt = c.step_us / 1000.0;
    let start_ms = c.start_s * 1000.0;
    if set.duration_ms - start_ms < dt {
        return Err(RigidError::Invalid {
            key: "contact.start_s".into(),
            value: fmt(c.start_s),
            reason: format!(
                "leaves less than one contact step (contact.step_us = {} µs) before \
                 simulation.duration_s = {} s",
                fmt(c.step_us),
                fmt(set.duration_ms / 1000.0)
            ),
        });
    }
    let steps = (set.duration_ms - start_ms) / dt + start_ms / set.dt_ms;
    if steps > MAX_STEPS {
        return Err(RigidError::Invalid {
            key: "contact.step_us".into(),
            value: fmt(c.step_us),
            reason: format!(
                "the run takes {} steps, more than the limit of {}: shorten the contact window \
                 (contact.start_s to simulation.duration_s) or lengthen the step",
                fmt(steps),
                fmt(MAX_STEPS)
            ),
        });
    }
    // The shaft assembly: the shaft and the links (each a rod from its pivot), about the axis.
    let links: f64 = (0..g.beams.count)
        .map(|i| {
            let centre = g.beams.pivot(i)
                + glam::DVec2::from_angle(g.beams.rest_direction(i)) * (0.5 * m.link_length_mm);
            m.link_mass_mg * (centre.length_squared() + m.link_length_mm.powi(2) / 12.0)
        })
        .sum();
    let assembly = b.izz[1] + links;
    let modes = [
        (
            "titanium spring on the coil rotor",
            b.izz[0],
            l.titanium_spring,
        ),
        (
            "steel spring on the shaft and its beams",
            assembly * b.izz[2] / (assembly + b.izz[2]),
            l.steel_spring,
        ),
    ];
    for (what, inertia, spring) in modes {
        let w = TAU / spring.period(inertia);
        if w * dt > MAX_BEAM_OMEGA_DT {
            return Err(RigidError::Invalid {
                key: "contact.step_us".into(),
                value: fmt(c.step_us),
                reason: format!(
                    "ω·dt = {:.2} > {MAX_BEAM_OMEGA_DT} for the {what}: a step of at most {} µs",
                    w * dt,
                    fmt(MAX_BEAM_OMEGA_DT / w * 1000.0)
                ),
            });
        }
    }
    Ok(())
}
