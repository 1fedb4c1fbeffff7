//! Step by step: a run you advance in calls, setting the drive between them — what a
//! controller needs (MuJoCo's `mj_step` with `ctrl`, Drake's `AdvanceTo` with input ports).
//!
//! ```
//! use spinwing::robot::Robot;
//! use spinwing::sim::Simulation;
//! use spinwing::trace::ModelKind;
//! let robot = Robot::load("calibrated", &["simulation.duration_s=0.2".into()]).unwrap();
//! let mut sim = Simulation::new(&robot, ModelKind::Reduced).unwrap();
//! sim.advance_to(0.1).unwrap();
//! sim.set_voltage(2.0).unwrap();
//! sim.step(0.05).unwrap();
//! assert!((sim.time_s() - 0.15).abs() < 1e-12);
//! assert!(sim.state().omega_wing > 0.0);
//! ```
//!
//! **Exactness.** Without input changes a run through any sequence of calls is the same bits
//! as [`Robot::simulate`]: the reduced model takes the steps its tolerance chooses and a call
//! that ends inside one takes it whole (the state at the call's time is read from the step
//! re-taken to it). An input set at time t acts from exactly t: the step that crossed t is
//! taken again to end there, and the run goes on with the new supply. The located events (the
//! ratchet's catches and releases, the stick rule, the coil stop) carry across calls. The rigid
//! model steps at its fixed step: a call ends at the last step boundary at or before its time,
//! and an input acts from that boundary.
//!
//! **Bounds.** A simulation runs to the robot file's `simulation.duration_s` at most (its
//! samples are that run's); a call past it is an error naming the key.

pub mod control;
mod error;
pub mod hover;
mod read;

pub use self::error::StepError;

use crate::laws::{Laws, Shape, Waveform};
use crate::reduced::model::Core;
use crate::reduced::ReducedSettings;
use crate::robot::Robot;
use crate::trace::{ModelKind, Sample, Trace};
use crate::units::per_ms_from_hz;
use std::sync::Arc;

/// The reduced model in progress.
#[derive(Clone)]
struct ReducedRun {
    laws: Laws,
    set: ReducedSettings,
    core: Core,
    samples: Vec<Sample>,
    /// The run before the step that crossed the current time, and its sample count: where an
    /// input set now takes the step again from.
    before: Option<(Core, usize)>,
}

/// The reduced model's three-body form in progress (the compliant-pawl law, Table III's shaft).
#[derive(Clone)]
struct ShaftedRun {
    laws: Laws,
    set: ReducedSettings,
    pawl: Option<Arc<crate::laws::pawl::PawlLaw>>,
    inertia: f64,
    core: crate::reduced::shafted::Core,
    samples: Vec<Sample>,
    before: Option<(crate::reduced::shafted::Core, usize)>,
}

impl ShaftedRun {
    fn shaft(&self) -> crate::reduced::shafted::Shaft<'_> {
        crate::reduced::shafted::Shaft {
            inertia: self.inertia,
            law: self.pawl.as_deref(),
        }
    }
}

#[derive(Clone)]
enum Saveable {
    Reduced(Box<ReducedRun>),
    Shafted(Box<ShaftedRun>),
}

enum Inner {
    Reduced(Box<ReducedRun>),
    Shafted(Box<ShaftedRun>),
    Rigid(Box<crate::rigid::run::Run>),
}

/// A snapshot of a reduced-model run ([`Simulation::save`]), to go on from again.
#[derive(Clone)]
pub struct Saved {
    run: Saveable,
    now: f64,
}

/// A run advanced call by call, with the drive set between calls.
pub struct Simulation {
    robot: Robot,
    model: ModelKind,
    inner: Inner,
    /// The time the caller has reached, ms.
    now: f64,
    /// The end of the run, ms (`simulation.duration_s`).
    horizon: f64,
}

impl Simulation {
    /// A run of `model` on `robot` at t = 0, to `simulation.duration_s` at most.
    pub fn new(robot: &Robot, model: ModelKind) -> Result<Self, StepError> {
        robot.check(model)?;
        robot.check_clock(&crate::trace::SampleClock::uniform(
            robot.file.simulation.sample_interval_ms(),
        ))?;
        Ok(Self {
            robot: robot.clone(),
            model,
            inner: Self::start(robot, model, Arc::clone(&robot.laws))?,
            now: 0.0,
            horizon: robot.file.simulation.duration_ms(),
        })
    }

    /// The run of `model` at t = 0 on `robot` with `laws` (the robot's, or with a drive set
    /// before the first step, so that t = 0's sample is the new drive's too).
    fn start(robot: &Robot, model: ModelKind, laws: Arc<Laws>) -> Result<Inner, StepError> {
        Ok(match model {
            ModelKind::Reduced if robot.reduced_shaft().is_some() => {
                let laws = (*laws).clone();
                let set = robot.reduced_settings();
                let (pawl, inertia) = (robot.pawl.clone(), robot.shaft_inertia());
                let shaft = crate::reduced::shafted::Shaft {
                    inertia,
                    law: pawl.as_deref(),
                };
                let (core, samples) = crate::reduced::shafted::Core::start(&laws, &shaft, &set);
                Inner::Shafted(Box::new(ShaftedRun {
                    laws,
                    set,
                    pawl,
                    inertia,
                    core,
                    samples,
                    before: None,
                }))
            }
            ModelKind::Reduced => {
                let laws = (*laws).clone();
                let set = robot.reduced_settings();
                let (core, samples) = Core::start(&laws, &set);
                Inner::Reduced(Box::new(ReducedRun {
                    laws,
                    set,
                    core,
                    samples,
                    before: None,
                }))
            }
            ModelKind::Rigid => Inner::Rigid(Box::new(crate::rigid::run::Run::new(
                Arc::new(robot.file.clone()),
                laws,
                Arc::clone(&robot.geometry),
                robot.rigid_settings(),
            )?)),
        })
    }

    /// Back to t = 0 with the robot file's drive.
    pub fn reset(&mut self) -> Result<(), StepError> {
        *self = Self::new(&self.robot, self.model)?;
        Ok(())
    }

    /// The model.
    #[must_use]
    pub fn model(&self) -> ModelKind {
        self.model
    }

    /// The time reached, s.
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.now / 1000.0
    }

    /// The end of the run, s (`simulation.duration_s`).
    #[must_use]
    pub fn duration_s(&self) -> f64 {
        self.horizon / 1000.0
    }

    /// Advances by `dt_s` seconds.
    pub fn step(&mut self, dt_s: f64) -> Result<(), StepError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(StepError::Argument {
                name: "dt",
                value: format!("{dt_s}"),
                expected: "a finite time > 0 s".into(),
            });
        }
        self.advance_to(self.time_s() + dt_s)
    }

    /// Advances to `t_s` seconds (at or after the time reached, at most `duration_s`).
    pub fn advance_to(&mut self, t_s: f64) -> Result<(), StepError> {
        let t = t_s * 1000.0;
        // A target within rounding of the end is the end (a sum of steps that should land on it).
        let t = if (t - self.horizon).abs() <= 1e-9 * self.horizon {
            self.horizon
        } else {
            t
        };
        if !(t.is_finite() && t >= self.now) {
            return Err(StepError::Argument {
                name: "t",
                value: format!("{t_s}"),
                expected: format!(
                    "a finite time at or after the time reached, {} s",
                    self.time_s()
                ),
            });
        }
        if t > self.horizon {
            return Err(StepError::Argument {
                name: "t",
                value: format!("{t_s}"),
                expected: format!(
                    "at most the run's end, simulation.duration_s = {} s (set it longer when \
                     the robot is loaded)",
                    self.duration_s()
                ),
            });
        }
        match &mut self.inner {
            Inner::Reduced(r) => {
                crate::reduced::model::advance(
                    &mut r.core,
                    &r.laws,
                    &r.set,
                    t,
                    self.horizon,
                    &mut r.samples,
                    &mut r.before,
                )?;
                if r.core.t == t {
                    r.before = None;
                }
            }
            Inner::Shafted(r) => {
                let shaft = crate::reduced::shafted::Shaft {
                    inertia: r.inertia,
                    law: r.pawl.as_deref(),
                };
                crate::reduced::shafted::advance(
                    &mut r.core,
                    &r.laws,
                    &shaft,
                    &r.set,
                    t,
                    self.horizon,
                    &mut r.samples,
                    &mut r.before,
                )?;
                if r.core.t == t {
                    r.before = None;
                }
            }
            Inner::Rigid(run) => {
                // The last step boundary at or before t (within a millionth of a step); at the
                // run's end, every step (the last may end a fraction of a step past it, as in
                // `simulate`).
                while run.n < run.n_steps {
                    let end = run.step_end(run.n);
                    let dt = end - run.now_ms();
                    if t < self.horizon && end > t + 1e-6 * dt {
                        break;
                    }
                    run.step()?;
                }
            }
        }
        self.now = t;
        Ok(())
    }

    /// Ends the step that crossed the time reached there, so an input acts from it.
    fn settle(&mut self) -> Result<(), StepError> {
        match &mut self.inner {
            Inner::Reduced(r) => {
                if let Some((core, len)) = r.before.take() {
                    r.core = core;
                    r.samples.truncate(len);
                    while r.core.t < self.now {
                        r.core.step(&r.laws, &r.set, self.now, &mut r.samples)?;
                    }
                }
            }
            Inner::Shafted(r) => {
                if let Some((core, len)) = r.before.take() {
                    let shaft = crate::reduced::shafted::Shaft {
                        inertia: r.inertia,
                        law: r.pawl.as_deref(),
                    };
                    r.core = core;
                    r.samples.truncate(len);
                    while r.core.t < self.now {
                        r.core
                            .step(&r.laws, &shaft, &r.set, self.now, &mut r.samples)?;
                    }
                }
            }
            Inner::Rigid(_) => {}
        }
        Ok(())
    }

    /// The drive now (its waveform, voltage and frequency).
    #[must_use]
    pub fn drive(&self) -> &Waveform {
        match &self.inner {
            Inner::Reduced(r) => &r.laws.actuator.drive,
            Inner::Shafted(r) => &r.laws.actuator.drive,
            Inner::Rigid(run) => &run.l.actuator.drive,
        }
    }

    /// Sets the whole drive from now on (a waveform is a function of the run's time).
    pub fn set_drive(&mut self, drive: Waveform) -> Result<(), StepError> {
        check_finite("voltage", drive.voltage)?;
        if !(drive.frequency.is_finite() && drive.frequency > 0.0) {
            return Err(StepError::Argument {
                name: "frequency_hz",
                value: format!("{}", drive.frequency * 1000.0),
                expected: "a finite frequency > 0 Hz".into(),
            });
        }
        if self.now == 0.0 {
            // Before the first step: t = 0's sample is the new drive's as well.
            let mut laws = (*self.robot.laws).clone();
            laws.actuator.drive = drive;
            self.inner = Self::start(&self.robot, self.model, Arc::new(laws))?;
            return Ok(());
        }
        self.settle()?;
        match &mut self.inner {
            Inner::Reduced(r) => {
                r.laws.actuator.drive = drive;
                r.core.input_changed(&r.laws);
            }
            Inner::Shafted(r) => {
                r.laws.actuator.drive = drive;
                let shaft = crate::reduced::shafted::Shaft {
                    inertia: r.inertia,
                    law: r.pawl.as_deref(),
                };
                r.core.input_changed(&r.laws, &shaft);
            }
            Inner::Rigid(run) => Arc::make_mut(&mut run.l).actuator.drive = drive,
        }
        Ok(())
    }

    /// Sets the drive's amplitude V_max (V) from now on.
    pub fn set_voltage(&mut self, volts: f64) -> Result<(), StepError> {
        self.set_inputs(Some(volts), None, None)
    }

    /// Sets the drive's carrier shape from now on, its amplitude, frequency and phase kept (a
    /// square wave becomes a sine of the same phase): `Pwm(duty)` with `duty` in (0, 1);
    /// `Table` only where the drive already holds a table (its knots are the run's).
    pub fn set_shape(&mut self, shape: Shape) -> Result<(), StepError> {
        self.set_inputs(None, None, Some(shape))
    }

    /// Sets the drive's frequency (Hz, 2·f_coil) from now on, its phase going on without a
    /// jump (a chirp in progress ends).
    pub fn set_frequency_hz(&mut self, hz: f64) -> Result<(), StepError> {
        self.set_inputs(None, Some(hz), None)
    }

    /// Sets any of the drive's amplitude (V), frequency (Hz) and shape from now on, as
    /// [`Self::set_voltage`], [`Self::set_frequency_hz`] and [`Self::set_shape`] do, in one
    /// change of the run: every one is checked before any is set, so a refusal changes nothing.
    pub fn set_inputs(
        &mut self,
        volts: Option<f64>,
        hz: Option<f64>,
        shape: Option<Shape>,
    ) -> Result<(), StepError> {
        if let Some(v) = volts {
            check_finite("voltage", v)?;
            if v.abs() > crate::params::MAX_VOLTAGE_V {
                return Err(StepError::Argument {
                    name: "voltage",
                    value: format!("{v}"),
                    expected: format!(
                        "within ±{} V (drive.voltage_v's range)",
                        crate::params::MAX_VOLTAGE_V
                    ),
                });
            }
        }
        if let Some(f) = hz {
            if !(f.is_finite() && f > 0.0 && f <= MAX_FREQUENCY_HZ) {
                return Err(StepError::Argument {
                    name: "frequency_hz",
                    value: format!("{f}"),
                    expected: "a finite frequency in (0, 1e6] Hz".into(),
                });
            }
        }
        match shape {
            Some(Shape::Pwm(d)) if !(d > 0.0 && d < 1.0) => {
                return Err(StepError::Argument {
                    name: "duty",
                    value: format!("{d}"),
                    expected: "a duty cycle in (0, 1) (drive.duty's range)".into(),
                })
            }
            Some(Shape::Table) if self.drive().table.is_empty() => {
                return Err(StepError::Argument {
                    name: "waveform",
                    value: "table".into(),
                    expected: "this robot's drive has no table (drive.table or \
                               drive.table_csv in the robot file)"
                        .into(),
                })
            }
            _ => {}
        }
        let mut drive = self.drive().clone();
        if let Some(shape) = shape {
            drive.shape = shape;
        }
        if let Some(f) = hz {
            drive = drive.retuned(self.now, per_ms_from_hz(f));
        }
        if let Some(v) = volts {
            drive.voltage = v;
        }
        self.set_drive(drive)
    }

    /// Finishes the run to its end and returns its trace, exactly what [`Robot::simulate`]
    /// gives for the same inputs (the rigid model's contact channels included).
    pub fn finish(mut self) -> Result<Trace, StepError> {
        self.advance_to(self.duration_s())?;
        let provenance = self.robot.provenance(self.model);
        let mut trace = match self.inner {
            Inner::Reduced(r) => r.core.trace(&r.laws, &r.set, r.samples),
            Inner::Shafted(r) => r.core.trace(&r.laws, &r.set, r.samples),
            Inner::Rigid(run) => run.finish().trace,
        };
        trace.provenance = provenance;
        Ok(trace)
    }

    /// A copy of the run now, to [`Self::restore`] later (reduced model).
    pub fn save(&self) -> Result<Saved, StepError> {
        match &self.inner {
            Inner::Reduced(r) => Ok(Saved {
                run: Saveable::Reduced(r.clone()),
                now: self.now,
            }),
            Inner::Shafted(r) => Ok(Saved {
                run: Saveable::Shafted(r.clone()),
                now: self.now,
            }),
            Inner::Rigid(_) => Err(StepError::Unsupported(
                "saving a rigid run is not supported (rapier's world is not copied); run it \
                 again from reset() with the same inputs, which gives the same bits"
                    .into(),
            )),
        }
    }

    /// Goes back to a run saved by [`Self::save`] on this simulation.
    pub fn restore(&mut self, saved: &Saved) {
        self.inner = match &saved.run {
            Saveable::Reduced(r) => Inner::Reduced(r.clone()),
            Saveable::Shafted(r) => Inner::Shafted(r.clone()),
        };
        self.now = saved.now;
    }
}

/// The highest drive frequency an input takes, Hz (chosen: 1 MHz, 2000× the paper's 505 Hz: a
/// bound that catches a typo, not a design limit).
const MAX_FREQUENCY_HZ: f64 = 1.0e6;

fn check_finite(name: &'static str, v: f64) -> Result<(), StepError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(StepError::Argument {
            name,
            value: format!("{v}"),
            expected: "a finite number".into(),
        })
    }
}
