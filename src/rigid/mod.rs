//! The rigid-body model (DESIGN §3.3): the robot as rapier3d (f64) bodies, joints and user torques.
//!
//! Bodies, all on revolute joints about the spin axis to a fixed support base (which carries the
//! magnet): the **coil rotor** — coil, dead coil and ratchet ring as *one compound body* (the ring
//! is glued to the rotor; one body moves them exactly together, as Eq. 10 does, where a fixed
//! joint would add a stiff soft-constraint mode and its solver error for nothing); the **ratchet
//! inner shaft**; the **wing assembly** (the flywheel). The ratchet is a one-way limit between
//! ring and shaft ([`ratchet`]); the springs, the Lorentz torque, aero drag and losses are user
//! torques computed from [`crate::laws`] each step ([`simulate`]). Masses are Table III's;
//! inertias come from the parts' shapes and placements in the one part geometry, scaled to the
//! reduced model's (see [`bodies`]).
//!
//! Frame: the robot frame of [`crate::geometry::part_geometry`] — the spin axis is +z pointing
//! down the robot (wings → base), so every angle about +z is "anticlockwise seen from below" of
//! the paper, the sign convention of [`crate::trace::Sample`]; gravity is +z (the robot stands on
//! its base with its spin axis vertical). Gravity pulls along the axis, on bodies whose centres
//! of mass lie on it, so it loads the joints and never the spin.
//!
//! The shaft's inertia is the one physical difference from the reduced model (whose shaft is
//! massless, §II-F): at each release the shaft leaves the ring at the ring's speed and rings on
//! the steel spring, and the ring catches its backswings (brief "chatter" engagements). Both
//! models agree as the inertia falls (`rigid.shaft_inertia_mg_mm2`: 1.0 → f_wing −2.5 %,
//! 0.05 → −0.06 %); the Table III shaft (6.86 mg·mm²) rings at ≈ 745 Hz and costs ≈ 20 %.

pub mod bodies;
pub mod contact;
mod error;
pub mod ratchet;
pub(crate) mod run;
mod scene;
mod settings;
mod state;

pub use self::bodies::BodyInertias;
pub use self::run::{simulate, RigidDiagnostics, RigidRun};
pub use self::scene::{FreeBase, RapierScene};
pub use self::settings::{check, RigidError, RigidSettings};

/// Index of the coil rotor among the moving bodies.
const ROTOR: usize = 0;
/// Index of the ratchet's inner shaft.
const SHAFT: usize = 1;
/// Index of the wing assembly.
const WINGS: usize = 2;
