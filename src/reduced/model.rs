//! The paper's reduced model, Eq. (10)–(13), as a hybrid system integrated event by event.
//!
//! State `(θ_coil, ω_coil, θ_con, θ_wing, ω_wing)` plus energy quadratures, and two discrete modes:
//! the ratchet (engaged / free, Eq. 13) and the flywheel's stick rule (moving / stuck). Within a
//! mode the ODE is smooth; the integrator never steps across a square-wave edge (steps end on
//! them) and locates mode switches as roots of event functions by re-taking the step to the root:
//!
//! | mode            | event function            | switch                              |
//! |-----------------|---------------------------|-------------------------------------|
//! | free            | ω_coil − ω_wing ↑ 0       | engage (the ring catches the shaft) |
//! | engaged         | θ_con ↓ 0                 | release (θ_con never negative)      |
//! | wing moving     | ω_wing reaches 0          | stick (the friction −τ·sign of the  |
//! |                 |                           | motion is the mode's, constant)     |
//! | stuck, engaged  | k_con·θ_con − τ_losses ↑ 0 | the spring breaks the wheel free    |
//! | coil clear      | ±θ_coil − θ_stop ↑ 0      | the arm hits the support base       |
//! | coil at stop    | θ_stop − s·θ_coil ↑ 0     | the arm leaves the base             |
//!
//! The stop's contact law ([`crate::laws::CoilStop`]) acts only in the at-stop mode, so a run
//! that never reaches the stop integrates exactly the equations it did before the stop existed.
//! The right-hand side, the modes and the events are here; the run loop, which shares their
//! state layout and must change with them, is `model/run_loop.rs`.

use super::{dopri, events};
use crate::laws::waveform::Segment;
use crate::laws::{CoilOutOfRange, Laws, RatchetState};
use crate::params::RobotFile;
use crate::trace::{Sample, SampleClock, Trace};

const TC: usize = 0;
const WC: usize = 1;
const TCON: usize = 2;
const TW: usize = 3;
const WW: usize = 4;
const EIN: usize = 5;
const EHEAT: usize = 6;
const EAERO: usize = 7;
const ELOSS: usize = 8;
const ESTOP: usize = 9;
const N: usize = 10;

/// Error-control scales of the mechanical states (rad, rad/ms): the error allowed on component i
/// is rtol·(scale_i + |y_i|). Energy quadratures follow the mechanics and are not controlled.
const SCALE: [f64; 5] = [1.0, 1.0, 1.0, 1.0, 1.0];

/// Why the reduced model stopped without a trace.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReducedError {
    /// The coil swung past the end of the B(y) table.
    #[error(transparent)]
    CoilOutOfRange(#[from] CoilOutOfRange),
    /// The state became NaN or infinite (parameters far outside the robot's range).
    #[error("the reduced model's state became non-finite (NaN or infinite) at t = {t_ms:.3} ms")]
    NonFinite {
        /// When.
        t_ms: f64,
    },
    /// A free body asked of the reduced model, which is the clamped robot.
    #[error(
        "key `flight.mode` = \"free\": the reduced model is the clamped robot of Eq. (10)–(13), \
         with no body to move; run the free body with the rigid model (--model rigid), or set \
         flight.mode = \"clamped\""
    )]
    FreeFlight,
    /// The integrator could not keep the error in bounds.
    #[error("the integrator's step fell below {h_ms:e} ms at t = {t_ms:.6} ms (a stiff or non-finite state); loosen simulation.rtol or check the parameters")]
    StepUnderflow {
        /// When.
        t_ms: f64,
        /// The step.
        h_ms: f64,
    },
}

impl crate::InputError for ReducedError {
    fn is_input_error(&self) -> bool {
        // Both follow from the robot's parameters (a drive too strong for the springs, a
        // tolerance the state cannot meet).
        true
    }
}

/// The discrete state of the hybrid system.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Mode {
    ratchet: RatchetState,
    stuck: bool,
    /// The direction the wheel slides in while not stuck (+1 forward, −1 backward), set when it
    /// breaks free: the sliding friction −τ·dir is the mode's, not the sign of the current ω,
    /// so a step that overshoots ω = 0 sees a smooth right-hand side and the stick event is
    /// located as a root (a friction that flipped inside the step made the error estimate
    /// first-order: every decade of rtol below 1e-9 cost ten times the steps).
    dir: f64,
    /// The coil's arm on its stop: +1 past +θ_stop, −1 past −θ_stop, 0 clear.
    stop: f64,
}

/// Settings of one run (defaults from the robot file's `[simulation]`).
#[derive(Debug, Clone, Copy)]
pub struct ReducedSettings {
    /// Simulated time, ms.
    pub duration_ms: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// When to record trace samples.
    pub clock: SampleClock,
    /// Initial coil angle, rad.
    pub initial_coil_angle: f64,
}

impl ReducedSettings {
    /// The settings the robot file's `[simulation]` asks for.
    #[must_use]
    pub fn from_file(file: &RobotFile) -> Self {
        let s = &file.simulation;
        Self {
            duration_ms: s.duration_ms(),
            rtol: s.rtol,
            clock: SampleClock::uniform(s.sample_interval_ms()),
            initial_coil_angle: s.initial_coil_angle(),
        }
    }
}

/// Computes the state derivative in a mode with supply `v_s`.
#[inline(always)]
fn rhs(l: &Laws, mode: Mode, v_s: f64, y: &[f64; N]) -> [f64; N] {
    let act = &l.actuator;
    let kappa = act.coupling.eval(act.arm_radius * y[TC]);
    let e = act.electrical_with_coupling(kappa, y[WC], v_s);
    let engaged = mode.ratchet == RatchetState::Engaged;
    // The steel spring's torque on the wings (its reaction turns the coil back).
    let tau_con = if engaged {
        -l.steel_spring.torque(y[TCON])
    } else {
        0.0
    };
    let ww = if mode.stuck { 0.0 } else { y[WW] };
    let mut d = [0.0; N];
    d[TC] = y[WC];
    // Eq. (10): I_coil θ̈_coil = −k_coil θ_coil − k_con θ_con + r·F_coil, and the stop's push
    // while the arm is on it (§II-F).
    // The coil's share of the other losses, when it has one, is a torque beside them.
    let mut tau_coil = l.titanium_spring.torque(y[TC]) - tau_con + e.torque;
    if l.losses.coil_damping != 0.0 {
        tau_coil += l.losses.coil_torque(y[WC]);
    }
    if mode.stop != 0.0 {
        tau_coil += l.coil_stop.torque(y[TC], y[WC]);
    }
    d[WC] = tau_coil / l.i_coil;
    // Eq. (13).
    d[TCON] = mode.ratchet.theta_con_rate(y[WC], ww);
    d[TW] = ww;
    // Eq. (11): I_wing θ̈_wing = k_con θ_con − b θ̇² − τ_losses (zero while stuck).
    // (Stuck, the friction holds the wheel: the sum is exactly 0.)
    let applied = tau_con - l.aero.drag_torque(ww);
    let friction = if mode.stuck {
        l.losses.friction(ww, applied, true)
    } else {
        l.losses.sliding_torque(mode.dir)
    };
    d[WW] = (applied + friction) / l.i_wing;
    d[EIN] = e.p_net;
    d[EHEAT] = e.p_heat;
    d[EAERO] = l.aero.power(ww);
    d[ELOSS] = if mode.stuck { 0.0 } else { l.losses.power(ww) };
    if l.losses.coil_damping != 0.0 {
        d[ELOSS] += l.losses.coil_power(y[WC]);
    }
    if mode.stop != 0.0 {
        d[ESTOP] = l.coil_stop.dissipation(y[TC], y[WC]);
    }
    d
}

/// The ODE of one mode with its supply level, for the integrator.
struct Sys<'a> {
    l: &'a Laws,
    mode: Mode,
    seg: Segment<'a>,
}

impl dopri::System<N> for Sys<'_> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; N]) -> [f64; N] {
        rhs(self.l, self.mode, self.seg.at(t), y)
    }
}

impl events::Switches<N> for Sys<'_> {
    type Event = Event;
    #[inline(always)]
    fn value(&self, ev: Event, _t: f64, y: &[f64; N]) -> f64 {
        event_value(self.l, self.mode, ev, y)
    }
}

/// The event functions active in a mode: (which, value). A switch fires when the value crosses
/// from ≤ 0 to > 0 (each function is written so that its trigger is an upward crossing).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Event {
    Engage,
    Release,
    Stick,
    Unstick,
    /// The arm reaches +θ_stop.
    StopPlus,
    /// The arm reaches −θ_stop.
    StopMinus,
    /// The arm leaves the stop it is on.
    StopLeave,
}

#[inline]
fn event_value(l: &Laws, mode: Mode, ev: Event, y: &[f64; N]) -> f64 {
    match ev {
        Event::Engage => y[WC] - if mode.stuck { 0.0 } else { y[WW] },
        Event::Release => -y[TCON],
        Event::Stick => -mode.dir * y[WW],
        Event::Unstick => l.losses.breakaway_margin(-l.steel_spring.torque(y[TCON])),
        Event::StopPlus => y[TC] - l.coil_stop.angle,
        Event::StopMinus => -y[TC] - l.coil_stop.angle,
        Event::StopLeave => l.coil_stop.angle - mode.stop * y[TC],
    }
}

fn active_events(l: &Laws, mode: Mode) -> ([Event; 4], usize) {
    let mut ev = [Event::Engage; 4];
    let mut n = 0;
    match mode.ratchet {
        RatchetState::Free => {
            ev[n] = Event::Engage;
            n += 1;
        }
        RatchetState::Engaged => {
            ev[n] = Event::Release;
            n += 1;
        }
    }
    if mode.stuck {
        if mode.ratchet == RatchetState::Engaged {
            ev[n] = Event::Unstick;
            n += 1;
        }
    } else {
        ev[n] = Event::Stick;
        n += 1;
    }
    if !l.coil_stop.is_present() {
        // No stop (the paper's Eq. 10): nothing to locate.
    } else if mode.stop == 0.0 {
        ev[n] = Event::StopPlus;
        ev[n + 1] = Event::StopMinus;
        n += 2;
    } else {
        ev[n] = Event::StopLeave;
        n += 1;
    }
    (ev, n)
}

/// What a sample counts since t = 0: the ratchet's engaged time (ms) and engagements, the coil's
/// hits on its stop.
#[derive(Debug, Clone, Copy, Default)]
struct Counts {
    t_engaged: f64,
    engagements: u64,
    stop_hits: u64,
}

/// Builds the trace sample for state `y` at time `t` (inlined into the run loop, for its
/// instruction set).
#[inline(always)]
fn sample(l: &Laws, mode: Mode, v_s: f64, t: f64, y: &[f64; N], counts: Counts) -> Sample {
    let engaged = mode.ratchet == RatchetState::Engaged;
    let ww = if mode.stuck { 0.0 } else { y[WW] };
    let theta_con = if engaged { y[TCON].max(0.0) } else { 0.0 };
    l.with_law_channels(Sample {
        t,
        theta_coil: y[TC],
        omega_coil: y[WC],
        theta_con,
        theta_shaft: y[TW] + theta_con,
        theta_wing: y[TW],
        omega_wing: ww,
        engaged: mode.ratchet.as_f64(),
        v_s,
        ratchet_torque: if engaged {
            -l.steel_spring.torque(theta_con)
        } else {
            0.0
        },
        e_in: y[EIN],
        e_heat: y[EHEAT],
        e_aero: y[EAERO],
        e_loss: y[ELOSS],
        e_kinetic: 0.5 * l.i_coil * y[WC] * y[WC] + 0.5 * l.i_wing * ww * ww,
        t_engaged: counts.t_engaged,
        engagements: counts.engagements as f64,
        e_stop: y[ESTOP],
        stop_hits: counts.stop_hits as f64,
        ..Sample::default()
    })
}

/// Simulates the laws `l` with `set`, calling `progress` with the fraction done now and then.
/// The trace's `robot` name is left empty for the caller ([`crate::robot::Robot`]) to fill.
///
/// On an x86-64 processor with AVX2 the run loop is compiled for it (chosen at run time; the
/// baseline build is SSE2): the same IEEE operations in the same order, so the same bits —
/// what changes is the registers and the packing of the stages' 9-component sums (−12 % on
/// the loop alone, more with samples).
pub fn simulate(
    l: &Laws,
    set: &ReducedSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<Trace, ReducedError> {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { simulate_avx2(l, set, progress) };
    }
    run(l, set, progress)
}

/// [`run`] compiled for AVX2: call only where the processor has it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn simulate_avx2(
    l: &Laws,
    set: &ReducedSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<Trace, ReducedError> {
    run(l, set, progress)
}

/// The run loop (see [`simulate`]), always inlined so that each caller compiles it for its own
/// instruction set, with everything it calls in the loop (the stages, the event location).
#[inline(always)]
fn run(
    l: &Laws,
    set: &ReducedSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<Trace, ReducedError> {
    let t_end = set.duration_ms;
    let (mut core, mut samples) = Core::start(l, set);
    while core.t < t_end {
        core.step(l, set, t_end, &mut samples)?;
        if core.steps.is_multiple_of(4096) {
            progress(core.t / t_end);
        }
    }
    progress(1.0);
    Ok(core.trace(l, set, samples))
}

pub(crate) use self::run_loop::{advance, Core};

/// The step after an accepted one of size `h` with error ratio `err`:
/// `min(h·min(0.9·err^−0.2, 5), h_max)`.
///
/// Nearly every step of a run ends at `h_max` (the cap of 32 steps per coil cycle), where the
/// power does not matter: when `err ≤ (0.9·h/h_max)⁵` with a 10⁻⁹ margin, the growth factor is at
/// least h_max/h by far more than its rounding, so the result is `h_max` exactly as the full
/// formula would give it, and the power (on the critical path between steps) is skipped.
#[inline]
pub(super) fn next_step(h: f64, err: f64, h_max: f64) -> f64 {
    if err > 0.0 && h * 5.0 >= h_max {
        let q = 0.9 * h / h_max * (1.0 - 1e-9);
        if err <= q * q * q * q * q {
            return h_max;
        }
    }
    let grow = if err > 0.0 {
        (0.9 * err.powf(-0.2)).min(5.0)
    } else {
        5.0
    };
    (h * grow).min(h_max)
}

mod run_loop;

#[cfg(test)]
#[path = "model_tests.rs"]
mod tests;
