//! The robot as data: robot files (`assets/*.toml`) → overrides → a checked [`RobotFile`].
//!
//! This layer knows the file and the range of every value, nothing of the physics built from
//! them ([`crate::laws`]) or of the checked robot that composes both ([`crate::robot::Robot`]).
//!
//! ```
//! use spinwing::params::{read_robot, RobotFile};
//! let (origin, text) = read_robot("calibrated").unwrap();
//! let file = RobotFile::from_toml(&origin, &text, &["drive.voltage_v=2.5".into()]).unwrap();
//! assert_eq!(file.drive.voltage_v, 2.5);
//! ```

mod checker;
pub mod edit;
mod file;
mod keys;
mod load;
pub mod suggest;
mod validate;

pub use self::checker::{
    check_run_length, fmt_sig, fmt_value, run_flags, ArgNames, CLI_ARGS, PYTHON_ARGS,
};
pub use self::file::{
    AeroParams, AutoKeyword, BScale, CoilParams, ContactParams, ControlParams, DriveParams,
    FieldFitParams, FitKeyword, FlightMode, FlightParams, FlywheelParams, GeometryParams,
    HoverParams, LossParams, MagnetParams, RatchetKind, RatchetParams, RigidParams, RigidStep,
    RobotFile, SimulationParams, SteelSpringParams, StructureParams, TitaniumSpringParams,
    WaveformKind,
};
pub use self::keys::{key_table, leaf_keys, resolve_alias, KeyInfo, ALIASES};
pub use self::load::{
    apply_override, check_overrides, check_overrides_in, read_robot, CALIBRATED_TOML,
    MECHANISM_TOML, PRESETS, PRINTED_TOML, RENAMED,
};
pub use self::validate::{
    rules, MAX_DRIVE_HALF_PERIODS, MAX_DRIVE_TABLE_ROWS, MAX_DURATION_S, MAX_TABLE_POINTS,
    MAX_TRACE_SAMPLES, MAX_VOLTAGE_V,
};

/// Why a robot file could not become a checked [`RobotFile`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ParamError {
    /// The file could not be read.
    #[error(
        "cannot read robot file {path}: {cause} (--robot takes a TOML file or a preset: printed, \
         calibrated)"
    )]
    Io {
        /// The file.
        path: String,
        /// The operating system's reason.
        cause: String,
    },
    /// The file is larger than any robot file.
    #[error("robot file {path} is larger than {limit} bytes: it is not a robot file")]
    TooLarge {
        /// The file.
        path: String,
        /// The limit, bytes.
        limit: u64,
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
    /// A key of an earlier robot file that was renamed or removed.
    #[error("{origin}: key `{key}` is no longer a robot-file key: {instead}")]
    Renamed {
        /// The file or preset.
        origin: String,
        /// The gone key.
        key: String,
        /// What replaced it.
        instead: String,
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
    /// A `key=value` override (`--set`, a `--vary` point, a calibration step) is malformed or
    /// names no key. The text is the override as given; the caller says which flag it came from.
    #[error("`{text}`: {message}")]
    Override {
        /// The override as given.
        text: String,
        /// What is wrong.
        message: String,
    },
    /// The parameters could not be written back as TOML.
    #[error("cannot write the robot file as TOML: {0}")]
    Serialize(String),
}

impl crate::InputError for ParamError {
    fn is_input_error(&self) -> bool {
        // Every one names a file, key or override the user gave (a preset cannot fail to parse).
        !matches!(self, Self::Serialize(_))
    }
}
