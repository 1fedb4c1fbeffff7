//! # spinwing
//!
//! A headless simulator of the first insect-scale spinning-wing robot (Bhushan & Tomlin): a 250 Hz
//! resonant electromagnetic coil drives a one-way ratchet and a steel torsion spring that spin two
//! wings as a flywheel at ~47 rev/s.
//!
//! A run passes through these layers, each using only the ones before it:
//! [`params`] (robot files → a checked [`params::RobotFile`]) → [`laws`] (aero, actuator, B(y),
//! springs, losses, ratchet; shared by both models) → the models ([`reduced`], the paper's ODE,
//! and [`rigid`], the same robot as rapier3d bodies and joints) → [`robot::Robot`], the
//! composition root that holds the checked file and its laws and runs a model on them
//! ([`robot::Robot::simulate`]) → a [`trace::Trace`] and its [`trace::Metrics`] → [`output`]
//! files, [`plot`]s, [`study`] sweeps and fits. For pictures, [`geometry`] builds every part's
//! mesh from the robot file and [`render::Renderer`] draws trace samples off-screen with wgpu
//! (Mesa's CPU drivers where there is no GPU); [`video`] turns streams of them into image
//! sequences and videos. [`commands`] sits above them all: each command's work as one library
//! call (checked, run, written as one set of files, typed results back), which the command line
//! (`src/main.rs`, `src/cli/`, the only place that knows clap or anyhow) and the Python module
//! call alike.
//!
//! ## Units
//! Everything inside is in the mm–mg–ms house system: millimetre, milligram, millisecond, radian;
//! so force mN, torque µN·m, energy µJ, power mW, inertia mg·mm², stiffness µN·m/rad, angular
//! speed rad/ms; electrical quantities V, Ω, mA. See [`units`] for the conversions at the edges.
//!
//! ## Example
//! ```
//! use spinwing::robot::Robot;
//! use spinwing::trace::ModelKind;
//! let robot = Robot::load("calibrated", &["simulation.duration_s=0.2".into()]).unwrap();
//! let trace = robot.simulate(ModelKind::Reduced, &mut |_| {}).unwrap();
//! let m = robot.metrics(&trace).unwrap();
//! assert!(m.coil_frequency_hz > 240.0);
//! ```
#![warn(missing_docs)]

pub mod commands;
pub mod export;
pub mod font;
pub mod geometry;
pub mod laws;
pub mod output;
pub mod paper;
pub mod params;
pub mod plot;
pub mod record;
pub mod reduced;
pub mod render;
pub mod rigid;
pub mod robot;
pub mod sim;
pub mod study;
pub mod trace;
pub mod units;
pub mod video;

/// Whether an error was caused by the user's input — a malformed or out-of-range robot file, a
/// flag, a parameter that makes a model unusable, an unusable output folder, no graphics adapter
/// for the asked backend — rather than by something else. The command line exits with 2 for the
/// first kind and 1 for the second; every library error type answers for itself, once.
pub trait InputError {
    /// True when the user's input caused this error.
    fn is_input_error(&self) -> bool;
}
