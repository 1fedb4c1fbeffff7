//! # spinwing
//!
//! A headless simulator of the first insect-scale spinning-wing robot (Bhushan & Tomlin): a 250 Hz
//! resonant electromagnetic coil drives a one-way ratchet and a steel torsion spring that spin two
//! wings as a flywheel at ~47 rev/s.
//!
//! A run passes through these stages:
//! [`params`] (robot files → checked [`params::Robot`]) → [`laws`] (aero, actuator, B(y),
//! losses, ratchet; shared by both models) → a model ([`reduced`], the paper's ODE, or
//! [`rigid`], the same robot as rapier3d bodies and joints) → a
//! [`trace::Trace`] and its [`trace::Metrics`] → [`output`] files and [`plot`]s. For pictures,
//! [`geometry::Scene`] builds every part's mesh from the robot file and [`render::Renderer`]
//! draws trace samples off-screen with wgpu (Mesa's CPU drivers where there is no GPU); [`video`]
//! turns streams of them into image sequences and videos.
//!
//! ## Units
//! Everything inside is in the mm–mg–ms house system: millimetre, milligram, millisecond, radian;
//! so force mN, torque µN·m, energy µJ, power mW, inertia mg·mm², stiffness µN·m/rad, angular
//! speed rad/ms; electrical quantities V, Ω, mA. See [`units`] for the conversions at the edges.
//!
//! ## Example
//! ```
//! use spinwing::params::Robot;
//! let robot = Robot::load("calibrated", &["simulation.duration_s=0.2".into()]).unwrap();
//! let trace = spinwing::reduced::simulate(&robot).unwrap();
//! let m = trace.metrics(robot.file.simulation.steady_cycles, robot.file.structure.max_coil_angle_deg);
//! assert!(m.coil_frequency_hz > 240.0);
//! ```
#![warn(missing_docs)]

pub mod cli;
pub mod geometry;
pub mod laws;
pub mod output;
pub mod paper;
pub mod params;
pub mod plot;
pub mod reduced;
pub mod render;
pub mod rigid;
pub mod study;
pub mod trace;
pub mod units;
pub mod video;
