//! The rigid-body model (DESIGN §3.3): the robot as rapier3d bodies, joints and user torques.
//!
//! Bodies, all on revolute joints about the spin axis z to a fixed support base (which carries
//! the magnet): the **coil rotor** — coil, dead coil and ratchet ring as *one compound body*
//! (the ring is glued to the rotor; one body moves them exactly together, as Eq. 10 does, where
//! a fixed joint would add a stiff soft-constraint mode and its solver error for nothing); the
//! **ratchet inner shaft**; the **wing assembly** (the flywheel). The ratchet is a one-way limit
//! between ring and shaft ([`ratchet`]); the springs, the Lorentz torque, aero drag and losses are
//! user torques computed from [`crate::laws`] each step. Masses are Table III's; inertias come
//! from the parts' shapes, scaled to the reduced model's (see [`bodies`]).

pub mod bodies;
mod model;
pub mod ratchet;

pub use self::bodies::BodyInertias;
pub use self::model::{
    check, simulate, RigidDiagnostics, RigidError, RigidRun, RigidSettings, Scene,
};
