//! Why the rigid-body model would not run, or stopped: below both the settings' checks and the
//! contact ratchet's, which each return it.

use crate::laws::CoilOutOfRange;

/// Why the rigid-body model would not run, or stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RigidError {
    /// A setting makes the rigid model unusable; found before any step is taken.
    #[error("key `{key}` = {value}: {reason}")]
    Invalid {
        /// Dotted key path in the robot file.
        key: String,
        /// The value found.
        value: String,
        /// What is wrong, and what would work.
        reason: String,
    },
    /// The coil swung past the end of the B(y) table.
    #[error(transparent)]
    CoilOutOfRange(#[from] CoilOutOfRange),
    /// The free body rose to the top of its arena.
    #[error(
        "the free body rose to the arena's top, {} mm above the table, at t = {t_ms:.3} ms \
         (key `flight.arena_height_mm`): raise it, shorten simulation.duration_s, or lower \
         drive.voltage_v",
        crate::params::fmt_value(*arena_mm)
    )]
    LeftArena {
        /// When.
        t_ms: f64,
        /// The arena's height, mm.
        arena_mm: f64,
    },
    /// The state became non-finite (a step far too large for the parameters).
    #[error("the rigid-body state became non-finite (NaN or infinite) at t = {t_ms:.3} ms")]
    NonFinite {
        /// When.
        t_ms: f64,
    },
}

impl crate::InputError for RigidError {
    fn is_input_error(&self) -> bool {
        // Each follows from the robot's parameters or the step the user chose.
        true
    }
}
