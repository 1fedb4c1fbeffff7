//! Why a robot could not be built or a model would not run.

use crate::laws::LawError;
use crate::params::ParamError;
use crate::reduced::ReducedError;
use crate::rigid::RigidError;

/// Why a robot could not be built: its file, or the physics its numbers imply.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RobotError {
    /// The file is unreadable, malformed or out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The laws cannot be built from the numbers.
    #[error(transparent)]
    Law(#[from] LawError),
    /// The compliant-pawl law cannot represent the ratchet's geometry.
    #[error(transparent)]
    Pawl(#[from] crate::laws::pawl::PawlError),
}

/// Why a model would not run, or stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The reduced model.
    #[error(transparent)]
    Reduced(#[from] ReducedError),
    /// The rigid-body model.
    #[error(transparent)]
    Rigid(#[from] RigidError),
    /// A robot of a study's point could not be built.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// A model's state, or a metric, became NaN or infinite: parameters far outside the range
    /// the robot can have. Nothing is reported as a result.
    #[error("{what} became non-finite (NaN or infinite){at}: {likely}")]
    NonFinite {
        /// What: the model's state, or which metric.
        what: String,
        /// When, if a time is known (" at t = … ms").
        at: String,
        /// The keys most likely at fault.
        likely: String,
    },
    /// A sample clock asks for more trace samples than one run may hold.
    #[error(
        "{samples} trace samples requested ({what}): more than the limit of {limit} \
         (≈ 200 bytes each); {fix}"
    )]
    TooManySamples {
        /// How many, formatted.
        samples: String,
        /// What multiplies into it.
        what: String,
        /// The limit, formatted.
        limit: String,
        /// How to bring it down.
        fix: String,
    },
}

impl RobotError {
    /// Whether the message already begins with the file or preset it is about (`calibrated:
    /// key …`, `cannot read robot file …`), so a caller adding "loading robot `x`" would say the
    /// name twice.
    pub fn names_its_source(&self) -> bool {
        matches!(
            self,
            Self::Param(
                ParamError::Key { .. }
                    | ParamError::Renamed { .. }
                    | ParamError::Syntax { .. }
                    | ParamError::Io { .. }
                    | ParamError::TooLarge { .. }
            )
        )
    }
}

impl crate::InputError for RobotError {
    fn is_input_error(&self) -> bool {
        match self {
            Self::Param(e) => e.is_input_error(),
            Self::Law(e) => e.is_input_error(),
            Self::Pawl(_) => true,
        }
    }
}

impl crate::InputError for SimError {
    fn is_input_error(&self) -> bool {
        match self {
            Self::Reduced(e) => e.is_input_error(),
            Self::Rigid(e) => e.is_input_error(),
            Self::Robot(e) => e.is_input_error(),
            Self::NonFinite { .. } | Self::TooManySamples { .. } => true,
        }
    }
}
