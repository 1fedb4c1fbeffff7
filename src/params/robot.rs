//! Loading, overriding and validating a robot file into a [`Robot`].

use std::path::Path;
use std::sync::Arc;

use super::file::RobotFile;
use super::{validate, ParamError};
use crate::laws::Laws;

/// The paper's robot as printed (`assets/paper-robot.toml`), embedded so the binary runs anywhere.
pub const PRINTED_TOML: &str = include_str!("../../assets/paper-robot.toml");
/// The calibrated robot (`assets/calibrated-robot.toml`).
pub const CALIBRATED_TOML: &str = include_str!("../../assets/calibrated-robot.toml");

/// A validated robot: the file's values, all in range, and the laws built from them.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The parameters, checked.
    pub file: RobotFile,
    /// Where the parameters came from (`printed`, `calibrated` or a path), for reports.
    pub origin: String,
    /// The physical laws with their derived constants (B(y) table, drag factor b, τ_losses).
    pub laws: Arc<Laws>,
}

impl Robot {
    /// Loads a preset name (`printed`, `calibrated`) or a file path, applies `key.path=value`
    /// overrides in order, and validates the result.
    pub fn load(robot: &str, overrides: &[String]) -> Result<Self, ParamError> {
        let (origin, text) = match robot {
            "printed" => ("printed".to_string(), PRINTED_TOML.to_string()),
            "calibrated" => ("calibrated".to_string(), CALIBRATED_TOML.to_string()),
            path => {
                let text =
                    std::fs::read_to_string(Path::new(path)).map_err(|source| ParamError::Io {
                        path: path.to_string(),
                        source,
                    })?;
                (path.to_string(), text)
            }
        };
        Self::from_toml(&origin, &text, overrides)
    }

    /// Parses TOML text, applies overrides and validates.
    pub fn from_toml(origin: &str, text: &str, overrides: &[String]) -> Result<Self, ParamError> {
        let mut value: toml::Value =
            text.parse()
                .map_err(|e: toml::de::Error| ParamError::Syntax {
                    origin: origin.to_string(),
                    message: e.message().to_string()
                        + &e.span()
                            .map(|s| {
                                format!(" (at line {})", 1 + text[..s.start].matches('\n').count())
                            })
                            .unwrap_or_default(),
                })?;
        for o in overrides {
            apply_override(&mut value, o)?;
        }
        let file: RobotFile = serde_path_to_error::deserialize(value).map_err(|e| {
            let key = e.path().to_string();
            ParamError::Key {
                origin: origin.to_string(),
                key: if key == "." {
                    "(top level)".into()
                } else {
                    key
                },
                message: e.inner().to_string(),
            }
        })?;
        Self::from_file(origin, file)
    }

    /// Validates parsed parameters and builds the laws.
    pub fn from_file(origin: &str, file: RobotFile) -> Result<Self, ParamError> {
        validate::check(&file)?;
        let laws = Laws::new(&file)?;
        Ok(Self {
            file,
            origin: origin.to_string(),
            laws: Arc::new(laws),
        })
    }

    /// Returns a copy with more overrides applied (re-validated, laws rebuilt).
    pub fn with_overrides(&self, overrides: &[String]) -> Result<Self, ParamError> {
        let mut value = toml::Value::try_from(&self.file).map_err(|e| ParamError::Override {
            text: overrides.join(" "),
            message: e.to_string(),
        })?;
        for o in overrides {
            apply_override(&mut value, o)?;
        }
        let file: RobotFile =
            serde_path_to_error::deserialize(value).map_err(|e| ParamError::Key {
                origin: self.origin.clone(),
                key: e.path().to_string(),
                message: e.inner().to_string(),
            })?;
        Self::from_file(&self.origin, file)
    }

    /// The robot file as TOML text (what `calibrate` writes and reports embed).
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.file).unwrap_or_default()
    }
}

/// Sets `key.path=value` in a TOML tree. The key must already exist (so a typo is an error, not a
/// silently ignored new key); the value is read as TOML (`2.5`, `"toothed"`, `true`) or, failing
/// that, as a bare string (`toothed`).
pub fn apply_override(root: &mut toml::Value, text: &str) -> Result<(), ParamError> {
    let err = |message: String| ParamError::Override {
        text: text.to_string(),
        message,
    };
    let (path, raw) = text
        .split_once('=')
        .ok_or_else(|| err("expected key.path=value".into()))?;
    let path = path.trim();
    let raw = raw.trim();
    if path.is_empty() {
        return Err(err("empty key".into()));
    }
    let parsed = format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()));
    let mut node = root;
    let parts: Vec<&str> = path.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        let table = node
            .as_table_mut()
            .ok_or_else(|| err(format!("`{}` is not a table", parts[..i].join("."))))?;
        if i + 1 == parts.len() {
            let slot = table
                .get_mut(*part)
                .ok_or_else(|| err(format!("no key `{path}` in the robot file")))?;
            // An integer written where a float is expected (or the reverse) keeps the file's type.
            *slot = match (&*slot, parsed) {
                (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(i as f64),
                (_, v) => v,
            };
            return Ok(());
        }
        node = table.get_mut(*part).ok_or_else(|| {
            err(format!(
                "no table `{}` in the robot file",
                parts[..=i].join(".")
            ))
        })?;
    }
    unreachable!("split always yields at least one part")
}
