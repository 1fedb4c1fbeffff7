//! The checked robot, the composition root: a robot file's checked parameters, the laws built
//! from them and the run settings, and the one place that runs a model on them.
//!
//! Like ripgrep's high-level arguments, [`Robot`] sits above what it composes: [`crate::params`]
//! (the file and its checks), [`crate::laws`] (physics from checked numbers) and the models
//! ([`crate::reduced`], [`crate::rigid`]), none of which names it. Everything above it — plots,
//! renders, videos, studies, the command line — starts from a `Robot`.
//!
//! ```
//! use spinwing::robot::Robot;
//! use spinwing::trace::ModelKind;
//! let robot = Robot::load("calibrated", &["simulation.duration_s=0.2".into()]).unwrap();
//! let trace = robot.simulate(ModelKind::Reduced, &mut |_| {}).unwrap();
//! let m = robot.metrics(&trace).unwrap();
//! assert!(m.coil_frequency_hz > 240.0);
//! ```
//!
//! The metrics of a run and the warnings the robot's numbers call for are in `warnings.rs`.

use std::sync::Arc;

mod error;
mod warnings;

pub use self::error::{RobotError, SimError};

use crate::geometry::PartGeometry;
use crate::laws::Laws;
use crate::params::{read_robot, FlightMode, RobotFile};
use crate::reduced::{ReducedError, ReducedSettings};
use crate::rigid::{RigidError, RigidRun, RigidSettings};
use crate::trace::{ModelKind, Provenance, SampleClock, Trace};

/// A robot ready to simulate: its checked parameters, the laws and the part geometry built from
/// them, and where they came from.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The parameters, checked.
    pub file: RobotFile,
    /// Where the parameters came from (`printed`, `calibrated` or a path), for reports.
    pub origin: String,
    /// Every `key=value` override applied to the file, in order, for reports.
    pub overrides: Vec<String>,
    /// The physical laws with their derived constants (B(y) table, drag factor b, τ_losses).
    pub laws: Arc<Laws>,
    /// Every part's dimensions and placement: what the rigid bodies and the meshes are built from.
    pub geometry: Arc<PartGeometry>,
    /// The compliant-pawl law tabulated from the geometry, for a `compliant` or `contact`
    /// ratchet (the reduced model's counterpart of the contact ratchet, the rigid model's
    /// `compliant` one).
    pub pawl: Option<Arc<crate::laws::pawl::PawlLaw>>,
}

impl Robot {
    /// Loads a preset name (`printed`, `calibrated`) or a file path, applies `key.path=value`
    /// overrides in order, checks the result and builds the laws.
    pub fn load(robot: &str, overrides: &[String]) -> Result<Self, RobotError> {
        let (origin, text) = read_robot(robot)?;
        Self::from_toml(&origin, &text, overrides)
    }

    /// Parses TOML text, applies overrides, checks and builds the laws.
    pub fn from_toml(origin: &str, text: &str, overrides: &[String]) -> Result<Self, RobotError> {
        let mut robot = Self::from_file(origin, RobotFile::from_toml(origin, text, overrides)?)?;
        robot.overrides = overrides.to_vec();
        Ok(robot)
    }

    /// Checks parsed parameters and builds the laws.
    pub fn from_file(origin: &str, file: RobotFile) -> Result<Self, RobotError> {
        file.validate()?;
        let laws = Laws::new(&file)?;
        let geometry = PartGeometry::new(&file);
        let pawl = if file.ratchet.kind.is_mechanism() {
            Some(crate::laws::pawl::PawlLaw::shared(&file, &geometry)?)
        } else {
            None
        };
        Ok(Self {
            file,
            origin: origin.to_string(),
            overrides: Vec::new(),
            laws: Arc::new(laws),
            geometry: Arc::new(geometry),
            pawl,
        })
    }

    /// Returns a copy with more overrides applied (checked again, laws rebuilt).
    pub fn with_overrides(&self, overrides: &[String]) -> Result<Self, RobotError> {
        let file = self.file.with_overrides(&self.origin, overrides)?;
        let mut robot = Self::from_file(&self.origin, file)?;
        robot.overrides = self.overrides.clone();
        robot.overrides.extend_from_slice(overrides);
        Ok(robot)
    }

    /// What a run of `model` on this robot records about itself.
    #[must_use]
    pub fn provenance(&self, model: ModelKind) -> Provenance {
        let s = &self.file.simulation;
        let (model_name, step) = match model {
            ModelKind::Reduced => (
                "reduced".to_string(),
                format!("adaptive step, rtol {:e}", s.rtol),
            ),
            ModelKind::Rigid if self.file.ratchet.kind == crate::params::RatchetKind::Contact => {
                let c = &self.file.contact;
                let warm = if c.start_s > 0.0 {
                    format!(
                        "ideal clutch at {} to {} s, then ",
                        self.rigid_step_text(),
                        c.start_s
                    )
                } else {
                    String::new()
                };
                (
                    "rigid (contact ratchet)".to_string(),
                    format!(
                        "{warm}contacts at {} µs × {} substeps",
                        c.step_us, c.substeps
                    ),
                )
            }
            ModelKind::Rigid => (
                format!("rigid ({} ratchet)", self.file.ratchet.kind.name()),
                format!("{} step", self.rigid_step_text()),
            ),
        };
        Provenance {
            spinwing_version: Provenance::version(),
            robot_name: self.file.name.clone(),
            robot_origin: self.origin.clone(),
            overrides: self.overrides.clone(),
            model: model_name,
            step,
            duration_s: s.duration_s,
            output_rate_hz: s.output_rate_hz,
        }
    }

    /// A note for a picture of the contact ratchet at `first_s` seconds and later (render,
    /// snapshots, video, export): with `contact.start_s = 0` the contacts run from rest, seconds of
    /// work per simulated second, where a warm start a few coil cycles before the first frame
    /// shows the same mechanism for a fraction of it. `None` for other models and ratchets, an
    /// explicit warm start, or a first frame within the first 0.2 s.
    #[must_use]
    pub fn contact_window_note(&self, model: ModelKind, first_s: f64) -> Option<String> {
        let c = &self.file.contact;
        let contact = self.file.ratchet.kind == crate::params::RatchetKind::Contact;
        (model == ModelKind::Rigid && contact && c.start_s == 0.0 && first_s > 0.2).then(|| {
            let start = first_s - 0.02;
            let cycles = 20.0 * self.file.drive.frequency_hz / 2000.0;
            format!(
                "NOTE: the contact ratchet runs from rest to {first_s:.3} s here (seconds of work \
                 per simulated second); for a quicker look `--set contact.start_s={start:.3}` starts \
                 its contacts 20 ms ({cycles:.0} coil cycles) before, from the ideal clutch's state: \
                 its flywheel then starts at the ideal clutch's speed, not the contact ratchet's \
                 own"
            )
        })
    }

    /// The rigid step as a report says it: `5 µs`, or `10.9 µs (auto)`.
    fn rigid_step_text(&self) -> String {
        let us = self.rigid_settings().dt_ms * 1000.0;
        match self.file.simulation.rigid_step_ms() {
            Some(_) => format!("{us} µs"),
            None => format!("{us:.3} µs (auto)"),
        }
    }

    /// The robot file as TOML text (what `calibrate` writes and reports embed).
    pub fn to_toml(&self) -> Result<String, RobotError> {
        Ok(self.file.to_toml()?)
    }

    /// The reduced model's settings from the robot file's `[simulation]`.
    #[must_use]
    pub fn reduced_settings(&self) -> ReducedSettings {
        ReducedSettings::from_file(&self.file)
    }

    /// The rigid model's settings from the robot file's `[simulation]`.
    #[must_use]
    pub fn rigid_settings(&self) -> RigidSettings {
        RigidSettings::new(&self.file, &self.laws, &self.geometry)
    }

    /// Checks, before any work or file is touched, that `model` accepts this robot (the rigid
    /// model's step and ratchet settings; the reduced model needs nothing beyond the file's own
    /// checks).
    pub fn check(&self, model: ModelKind) -> Result<(), SimError> {
        if model == ModelKind::Reduced && self.file.flight.mode == FlightMode::Free {
            return Err(SimError::Reduced(ReducedError::FreeFlight));
        }
        if model == ModelKind::Rigid {
            crate::rigid::check(
                &self.file,
                &self.laws,
                &self.geometry,
                &self.rigid_settings(),
            )?;
        }
        Ok(())
    }

    /// Runs `model` with the settings of the robot file, calling `progress` with the fraction
    /// done now and then.
    pub fn simulate(
        &self,
        model: ModelKind,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Trace, SimError> {
        let clock = SampleClock::uniform(self.file.simulation.sample_interval_ms());
        self.simulate_sampled(model, clock, progress)
    }

    /// Runs `model` with the settings of the robot file but samples recorded at `clock`'s
    /// instants (a video's fine window), after checking that their number is bounded.
    pub fn simulate_sampled(
        &self,
        model: ModelKind,
        clock: SampleClock,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Trace, SimError> {
        self.check_clock(&clock)?;
        let result = match model {
            ModelKind::Reduced => self
                .run_reduced(
                    &ReducedSettings {
                        clock,
                        ..self.reduced_settings()
                    },
                    progress,
                )
                .map_err(SimError::from),
            ModelKind::Rigid => self
                .run_rigid(
                    &RigidSettings {
                        clock,
                        ..self.rigid_settings()
                    },
                    progress,
                )
                .map(|r| r.trace)
                .map_err(SimError::from),
        };
        let trace = result.map_err(|e| self.explain(e))?;
        // A model checks its state; a derived channel (heat, lift, an energy) can still overflow.
        if let Some((t, column)) = trace.first_non_finite() {
            return Err(SimError::NonFinite {
                what: format!("the trace channel `{column}`"),
                at: format!(" at t = {t:.3} ms"),
                likely: self.suspects(),
            });
        }
        Ok(trace)
    }

    /// Refuses a clock that would record more than [`crate::params::MAX_TRACE_SAMPLES`] samples
    /// over the robot's run (the file's own rate is checked with the file; this catches a fine
    /// window).
    pub fn check_clock(&self, clock: &SampleClock) -> Result<(), SimError> {
        let fmt = crate::params::fmt_value;
        let n = clock.count(self.file.simulation.duration_ms());
        let bad_interval = |dt: f64| !(dt.is_finite() && dt > 0.0);
        if bad_interval(clock.interval_ms)
            || clock.fine.is_some_and(|w| bad_interval(w.interval_ms))
            || !n.is_finite()
            || n > crate::params::MAX_TRACE_SAMPLES
        {
            let what = match clock.fine {
                Some(w) => format!(
                    "simulation.duration_s {} s at one per {} ms, and {} ms to {} ms at one per \
                     {} ms",
                    fmt(self.file.simulation.duration_s),
                    fmt(clock.interval_ms),
                    fmt(w.from_ms),
                    fmt(w.to_ms),
                    fmt(w.interval_ms)
                ),
                None => format!(
                    "simulation.duration_s {} s × simulation.output_rate_hz {} Hz",
                    fmt(self.file.simulation.duration_s),
                    fmt(1000.0 / clock.interval_ms)
                ),
            };
            return Err(SimError::TooManySamples {
                samples: fmt(n),
                what,
                limit: fmt(crate::params::MAX_TRACE_SAMPLES),
                fix: "shorten the run, narrow the window or lower the rate".into(),
            });
        }
        Ok(())
    }

    /// Turns a model's non-finite state into [`SimError::NonFinite`] naming the likely keys.
    fn explain(&self, e: SimError) -> SimError {
        let t = match &e {
            SimError::Reduced(ReducedError::NonFinite { t_ms })
            | SimError::Rigid(RigidError::NonFinite { t_ms }) => *t_ms,
            _ => return e,
        };
        SimError::NonFinite {
            what: "the model's state".into(),
            at: format!(" at t = {t:.3} ms"),
            likely: self.suspects(),
        }
    }

    /// The keys furthest from the calibrated preset's values (more than ×100 or ÷100 off, or of
    /// the other sign), worst first: where a NaN most likely comes from.
    #[must_use]
    pub fn suspects(&self) -> String {
        let reference = crate::params::read_robot("calibrated")
            .ok()
            .and_then(|(o, t)| RobotFile::from_toml(&o, &t, &[]).ok());
        let (Some(reference), Ok(mine)) = (reference, toml::Value::try_from(&self.file)) else {
            return "check the parameters".into();
        };
        let Ok(theirs) = toml::Value::try_from(&reference) else {
            return "check the parameters".into();
        };
        let mut far: Vec<(f64, String)> = Vec::new();
        for key in crate::params::leaf_keys(&mine) {
            let get = |v: &toml::Value| {
                key.split('.')
                    .try_fold(v, |n, p| n.get(p))
                    .and_then(|n| n.as_float().or(n.as_integer().map(|i| i as f64)))
            };
            let (Some(a), Some(b)) = (get(&mine), get(&theirs)) else {
                continue;
            };
            let off = if a == b {
                0.0
            } else if b == 0.0 || a == 0.0 || a.signum() != b.signum() {
                f64::INFINITY
            } else {
                (a / b).abs().ln().abs()
            };
            if off > 100f64.ln() {
                far.push((
                    off,
                    format!(
                        "{key} = {} (calibrated: {})",
                        crate::params::fmt_value(a),
                        crate::params::fmt_value(b)
                    ),
                ));
            }
        }
        far.sort_by(|x, y| y.0.total_cmp(&x.0));
        if far.is_empty() {
            "no key is more than ×100 from the calibrated robot's; check the overrides and the \
             step"
                .into()
        } else {
            format!(
                "likely {}",
                far.into_iter()
                    .take(3)
                    .map(|f| f.1)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    }

    /// The inner shaft's spin inertia, mg·mm²: `rigid.shaft_inertia_mg_mm2`, or with a negative
    /// value the shaft's own Table III mass on its drawn cylinder (½·m·r²).
    #[must_use]
    pub fn shaft_inertia(&self) -> f64 {
        let i = self.file.rigid.shaft_inertia_mg_mm2;
        if i < 0.0 {
            let r = self.geometry.shaft.radius;
            0.5 * self.file.ratchet.shaft_mass_mg * r * r
        } else {
            i
        }
    }

    /// The shaft the reduced model carries as a body of its own, or `None` for the paper's
    /// two-body Eq. (10)–(13) (a massless shaft): it carries it with the compliant-pawl law
    /// (`ratchet.kind = "compliant"` or `"contact"`) and with Table III's shaft
    /// (`rigid.shaft_inertia_mg_mm2 < 0`).
    #[must_use]
    pub fn reduced_shaft(&self) -> Option<crate::reduced::shafted::Shaft<'_>> {
        let law = self.pawl.as_deref();
        (law.is_some() || self.file.rigid.shaft_inertia_mg_mm2 < 0.0).then(|| {
            crate::reduced::shafted::Shaft {
                inertia: self.shaft_inertia(),
                law,
            }
        })
    }

    /// Runs the reduced model with explicit settings.
    pub fn run_reduced(
        &self,
        settings: &ReducedSettings,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Trace, ReducedError> {
        if self.file.flight.mode == FlightMode::Free {
            return Err(ReducedError::FreeFlight);
        }
        let mut trace = match self.reduced_shaft() {
            Some(shaft) => {
                crate::reduced::shafted::simulate(&self.laws, &shaft, settings, progress)?
            }
            None => crate::reduced::simulate(&self.laws, settings, progress)?,
        };
        trace.provenance = self.provenance(ModelKind::Reduced);
        Ok(trace)
    }

    /// Runs the rigid-body model with explicit settings; returns its trace and diagnostics.
    pub fn run_rigid(
        &self,
        settings: &RigidSettings,
        progress: &mut dyn FnMut(f64),
    ) -> Result<RigidRun, RigidError> {
        let mut run =
            crate::rigid::simulate(&self.file, &self.laws, &self.geometry, settings, progress)?;
        run.trace.provenance = self.provenance(ModelKind::Rigid);
        Ok(run)
    }
}
