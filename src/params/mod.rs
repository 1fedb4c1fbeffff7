//! The robot as data: robot files (`assets/*.toml`) → overrides → validation → a checked [`Robot`].
//!
//! ```
//! let robot = spinwing::params::Robot::load("calibrated", &["drive.voltage_v=2.5".into()]).unwrap();
//! assert_eq!(robot.file.drive.voltage_v, 2.5);
//! ```

mod file;
mod robot;
mod validate;

pub use self::file::{
    AeroParams, BScale, CoilParams, DriveParams, FieldFitParams, FitKeyword, FlywheelParams,
    GeometryParams, LossParams, MagnetParams, RatchetKind, RatchetParams, RigidParams, RobotFile,
    SimulationParams, SteelSpringParams, StructureParams, TitaniumSpringParams,
};
pub use self::robot::{apply_override, Robot, CALIBRATED_TOML, PRINTED_TOML};

/// Why a robot file could not become a [`Robot`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ParamError {
    /// The file could not be read.
    #[error("cannot read robot file {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The text is not valid TOML.
    #[error("{origin} is not valid TOML: {message}")]
    Syntax {
        /// The file or preset.
        origin: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A key is unknown, missing, or of the wrong type.
    #[error("{origin}: key `{key}`: {message}")]
    Key {
        /// The file or preset.
        origin: String,
        /// Dotted key path.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A value is out of its physical range.
    #[error("key `{key}` = {value} is out of range: expected {expected}")]
    OutOfRange {
        /// Dotted key path.
        key: String,
        /// The value found.
        value: String,
        /// The accepted range.
        expected: String,
    },
    /// A `--set key=value` override is malformed or names no key.
    #[error("--set {text}: {message}")]
    Override {
        /// The override as given.
        text: String,
        /// What is wrong.
        message: String,
    },
    /// The B(y) calibration cannot reach its target.
    #[error("key `field_fit.p_mech_mw`: {0}")]
    Fit(String),
}
