//! Robot files as text → overrides → a checked [`RobotFile`]: the presets, reading a file,
//! `key.path=value` overrides, and deserialisation with the failing key named.

use std::path::Path;

use super::file::RobotFile;
use super::{validate, ParamError};

/// The paper's robot as printed (`assets/paper-robot.toml`), embedded so the binary runs anywhere.
pub const PRINTED_TOML: &str = include_str!("../../assets/paper-robot.toml");
/// The calibrated robot (`assets/calibrated-robot.toml`).
pub const CALIBRATED_TOML: &str = include_str!("../../assets/calibrated-robot.toml");

/// The largest robot file [`read_robot`] reads, bytes (chosen: 1 MiB; the presets are 12 KiB).
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// The calibrated robot with its ratchet resolved as the mechanism, on Table III's shaft
/// (`assets/mechanism-robot.toml`; rigid model).
pub const MECHANISM_TOML: &str = include_str!("../../assets/mechanism-robot.toml");

/// The preset names [`read_robot`] accepts besides a file path, with their embedded text.
pub const PRESETS: [(&str, &str); 3] = [
    ("printed", PRINTED_TOML),
    ("calibrated", CALIBRATED_TOML),
    ("mechanism", MECHANISM_TOML),
];

/// Keys of earlier robot files that are gone, each with what replaced it: a file (or a `--set`)
/// that still uses one gets this instead of a bare "unknown field".
pub const RENAMED: &[(&str, &str)] = &[
    (
        "ratchet.teeth",
        "it set both the toothed ratchet's catches and the drawn beams; it is now two keys, \
         `ratchet.beams` (the Kapton beams, §II-E: 10) and `ratchet.ring_teeth` (the ring's \
         teeth); a toothed ratchet catches every 2π/lcm(beams, ring_teeth)",
    ),
    ("geometry.ring_teeth", "use `ratchet.ring_teeth`"),
    (
        "geometry.ring_tooth_tip_diameter_mm",
        "use `ratchet.ring_tooth_tip_diameter_mm`",
    ),
    (
        "geometry.ring_tooth_root_diameter_mm",
        "use `ratchet.ring_tooth_root_diameter_mm`",
    ),
    (
        "geometry.ring_steep_fraction",
        "use `ratchet.ring_steep_fraction`",
    ),
    (
        "geometry.ring_outer_diameter_mm",
        "use `ratchet.ring_outer_diameter_mm`",
    ),
    ("geometry.ring_height_mm", "use `ratchet.ring_height_mm`"),
    ("geometry.shaft_height_mm", "use `ratchet.shaft_height_mm`"),
    (
        "geometry.kapton_beam_lean_deg",
        "use `ratchet.beam_lean_deg`",
    ),
    (
        "geometry.kapton_beam_height_mm",
        "use `ratchet.beam_height_mm`",
    ),
    (
        "rigid.shaft_length_mm",
        "use `ratchet.shaft_height_mm` (one shaft, drawn and simulated)",
    ),
    (
        "rigid.ring_height_mm",
        "use `ratchet.ring_height_mm` (one ring, drawn and simulated)",
    ),
];

/// The replacement of a gone key, if `key` is one.
fn renamed(key: &str) -> Option<&'static str> {
    RENAMED.iter().find(|(k, _)| *k == key).map(|(_, r)| *r)
}

/// Fails on the first gone key present in a parsed file, naming what replaced it.
fn check_renamed(origin: &str, value: &toml::Value) -> Result<(), ParamError> {
    for (key, instead) in RENAMED {
        let mut node = Some(value);
        for part in key.split('.') {
            node = node.and_then(|n| n.get(part));
        }
        if node.is_some() {
            return Err(ParamError::Renamed {
                origin: origin.to_string(),
                key: (*key).to_string(),
                instead: (*instead).to_string(),
            });
        }
    }
    Ok(())
}

/// Reads a preset name (`printed`, `calibrated`) or a file path: returns (origin, TOML text).
pub fn read_robot(robot: &str) -> Result<(String, String), ParamError> {
    if let Some((name, text)) = PRESETS.iter().find(|(n, _)| *n == robot) {
        return Ok(((*name).to_string(), (*text).to_string()));
    }
    // Read at most a little more than any robot file could be (a path like /dev/zero or a
    // mistaken multi-gigabyte file must not be read whole).
    use std::io::Read;
    let io = |e: std::io::Error| ParamError::Io {
        path: robot.to_string(),
        cause: e.to_string(),
    };
    let file = std::fs::File::open(Path::new(robot)).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ParamError::TooLarge {
            path: robot.to_string(),
            limit: MAX_FILE_BYTES,
        });
    }
    let text = String::from_utf8(bytes).map_err(|e| ParamError::Syntax {
        origin: robot.to_string(),
        message: format!("not UTF-8 text ({e})"),
    })?;
    Ok((robot.to_string(), text))
}

/// Applies `overrides` to the robot file `robot` (a preset or path) without checking the result:
/// the first override that is malformed or finds no key is the error ([`ParamError::Override`]);
/// a file that does not read or parse is that error.
pub fn check_overrides(robot: &str, overrides: &[String]) -> Result<(), ParamError> {
    let (origin, text) = read_robot(robot)?;
    check_overrides_in(origin, &text, overrides)
}

/// [`check_overrides`] on a robot file's text (`origin` names it in errors).
pub fn check_overrides_in(
    origin: String,
    text: &str,
    overrides: &[String],
) -> Result<(), ParamError> {
    let mut value: toml::Value = text
        .parse()
        .map_err(|e: toml::de::Error| ParamError::Syntax {
            origin,
            message: e.message().to_string(),
        })?;
    fill_optional_tables(&mut value);
    for o in overrides {
        apply_override(&mut value, o)?;
    }
    Ok(())
}

impl RobotFile {
    /// Parses TOML text, applies `key.path=value` overrides in order, and checks every value.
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
        check_renamed(origin, &value)?;
        fill_optional_tables(&mut value);
        if overrides.is_empty() {
            let mut file = deserialize(origin, value)?;
            read_table_csv(origin, &mut file)?;
            file.validate()?;
            return Ok(file);
        }
        // The file's own structure first (every table and key present, of its type), so that a
        // file missing a table is reported as such, not as an override that finds no table.
        deserialize(origin, value.clone())?;
        for o in overrides {
            apply_override(&mut value, o)?;
        }
        let mut file = deserialize(origin, value)?;
        read_table_csv(origin, &mut file)?;
        file.validate()?;
        Ok(file)
    }

    /// Returns a copy with more overrides applied, checked again.
    pub fn with_overrides(&self, origin: &str, overrides: &[String]) -> Result<Self, ParamError> {
        let mut value = toml::Value::try_from(self).map_err(|e| ParamError::Override {
            text: overrides.join(" "),
            message: e.to_string(),
        })?;
        for o in overrides {
            apply_override(&mut value, o)?;
        }
        let file = deserialize(origin, value)?;
        file.validate()?;
        Ok(file)
    }

    /// Checks every value's range and that the parts fit together; the first failure names its
    /// key.
    pub fn validate(&self) -> Result<(), ParamError> {
        validate::check(self)
    }

    /// The file as TOML text (what `calibrate` writes and reports embed).
    pub fn to_toml(&self) -> Result<String, ParamError> {
        toml::to_string(self).map_err(|e| ParamError::Serialize(e.to_string()))
    }
}

/// The TOML tree as a robot file; an error names the key (or says the top level).
fn deserialize(origin: &str, value: toml::Value) -> Result<RobotFile, ParamError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let key = e.path().to_string();
        let inner = e.inner().to_string();
        // A missing key is named in full (serde names its table and the field apart), with
        // where it goes and how to see the presets' value.
        if let Some(name) = inner
            .strip_prefix("missing field `")
            .and_then(|r| r.split('`').next())
        {
            let top = key == ".";
            let full = if top {
                name.to_string()
            } else {
                format!("{key}.{name}")
            };
            let message = if top && name != "name" {
                format!(
                    "missing: the file has no `[{name}]` table; add it with its keys \
                     (`spinwing keys {name}` lists them with the presets' values)"
                )
            } else if top {
                format!("missing: add `{name} = \"…\"` at the top of the file")
            } else {
                format!(
                    "missing: add `{name} = …` under `[{key}]` (`spinwing keys {full}` shows \
                     the presets' value)"
                )
            };
            return ParamError::Key {
                origin: origin.to_string(),
                key: full,
                message,
            };
        }
        ParamError::Key {
            origin: origin.to_string(),
            message: plain_message(&key, &inner),
            key: if key == "." {
                "(top level)".into()
            } else {
                key
            },
        }
    })
}

/// Puts the defaults of the optional tables (`[rigid]`, `[geometry]`, `[contact]`) into a file
/// that omits them, so their keys can be overridden and listed like any other.
fn fill_optional_tables(value: &mut toml::Value) {
    let Some(root) = value.as_table_mut() else {
        return;
    };
    use super::file::{ControlParams, FlightParams, GeometryParams, HoverParams, RigidParams};
    for (name, default) in [
        ("rigid", toml::Value::try_from(RigidParams::default())),
        ("geometry", toml::Value::try_from(GeometryParams::default())),
        ("control", toml::Value::try_from(ControlParams::default())),
        ("flight", toml::Value::try_from(FlightParams::default())),
        ("hover", toml::Value::try_from(HoverParams::default())),
    ] {
        if let (false, Ok(d)) = (root.contains_key(name), default) {
            root.insert(name.to_string(), d);
        }
    }
    // The drive's optional waveform keys, at their defaults (a square wave).
    if let Some(drive) = root.get_mut("drive").and_then(toml::Value::as_table_mut) {
        let minimal: toml::Table = [
            ("voltage_v".to_string(), toml::Value::Float(0.0)),
            ("frequency_hz".to_string(), toml::Value::Float(0.0)),
        ]
        .into_iter()
        .collect();
        if let Ok(Ok(toml::Value::Table(d))) = toml::Value::Table(minimal)
            .try_into::<super::file::DriveParams>()
            .map(toml::Value::try_from)
        {
            for (k, v) in d {
                drive.entry(k).or_insert(v);
            }
        }
    }
    // The contact ratchet's table: the calibrated preset's (its numbers, with their citations,
    // live in the asset, not in code).
    if !root.contains_key("contact") {
        if let Some(t) = CALIBRATED_TOML
            .parse::<toml::Table>()
            .ok()
            .and_then(|mut t| t.remove("contact"))
        {
            root.insert("contact".to_string(), t);
        }
    }
}

/// Says what a key expects in words, instead of serde's and the TOML parser's ("untagged enum",
/// "unit variant", "u32", a repeated "in `key`").
fn plain_message(key: &str, message: &str) -> String {
    // The TOML deserialiser appends "\nin `key`": the error names the key already.
    let message = message.split("\nin `").next().unwrap_or(message).trim();
    let expected = match key {
        "field_fit.b_scale" => Some("a number (the factor on the geometric B(y)) or \"fit\""),
        "simulation.rigid_step_us" => Some("a number of µs, or \"auto\""),
        "ratchet.kind" => Some("one of \"ideal\", \"toothed\", \"contact\", \"compliant\""),
        _ => None,
    };
    let found = message
        .split_once("invalid type: ")
        .map(|(_, rest)| rest.split(',').next().unwrap_or(rest).trim().to_string());
    if let Some(expected) = expected {
        return match found {
            Some(f) if !f.contains("variant") => format!("expected {expected}, found {f}"),
            _ => format!("expected {expected}"),
        };
    }
    let mut plain = message
        .replace("unknown field", "not a robot-file key:")
        .replace("expected u32", "expected a whole number ≥ 0")
        .replace("expected f64", "expected a number")
        .replace("expected a boolean", "expected true or false")
        .replace("invalid type: map", "invalid type: a table")
        .replace("invalid type: sequence", "invalid type: an array");
    // A section given a value (`--set drive=3`): serde names the Rust struct it wanted.
    if let Some((head, rest)) = plain.split_once("expected struct ") {
        let tail = rest.trim_start_matches(|c: char| c.is_alphanumeric() || c == '_');
        plain = format!(
            "{head}expected a table of keys (`[{key}]` in a file; set its keys one by one, \
             e.g. `{key}.<key>=…`; `spinwing keys {key}` lists them){tail}"
        );
    }
    // TOML reads `1e9` and `48.0` as floats, which a count refuses: say how to write one.
    if plain.contains("whole number") && plain.contains("floating point") {
        plain.push_str(" (write the digits without a point or an exponent, e.g. 48)");
    }
    plain
}

/// `NaN`, `Inf`, `-infinity`, … in any case (as Rust, Python and C print them; TOML spells only
/// `nan` and `inf`) as the float they name, so that a non-finite number is refused by the key's
/// range ("expected a finite number"), not taken for a string.
fn non_finite(raw: &str) -> Option<f64> {
    match raw.to_ascii_lowercase().as_str() {
        "nan" | "+nan" | "-nan" => Some(f64::NAN),
        "inf" | "+inf" | "infinity" | "+infinity" => Some(f64::INFINITY),
        "-inf" | "-infinity" => Some(f64::NEG_INFINITY),
        _ => None,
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
    let path = super::keys::resolve_alias(path.trim());
    let raw = raw.trim();
    if path.is_empty() {
        return Err(err("empty key".into()));
    }
    if let Some(instead) = renamed(path) {
        return Err(err(format!(
            "`{path}` is no longer a robot-file key: {instead}"
        )));
    }
    let parsed = non_finite(raw)
        .map(toml::Value::Float)
        .or_else(|| {
            format!("v = {raw}")
                .parse::<toml::Table>()
                .ok()
                .and_then(|mut t| t.remove("v"))
        })
        .unwrap_or_else(|| toml::Value::String(raw.to_string()));
    let known = super::keys::leaf_keys(root);
    let near = || {
        super::suggest::did_you_mean(
            path,
            known
                .iter()
                .map(String::as_str)
                .chain(super::keys::ALIASES.iter().map(|(a, _)| *a)),
        )
    };
    let mut node = root;
    let parts: Vec<&str> = path.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        let table = node
            .as_table_mut()
            .ok_or_else(|| err(format!("`{}` is not a table", parts[..i].join("."))))?;
        if i + 1 == parts.len() {
            let slot = table.get_mut(*part).ok_or_else(|| {
                err(format!(
                    "no key `{path}` in the robot file{}; `spinwing keys` lists them all",
                    near()
                ))
            })?;
            // An integer written where a float is expected (or the reverse) keeps the file's type.
            *slot = match (&*slot, parsed) {
                (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(i as f64),
                (_, v) => v,
            };
            return Ok(());
        }
        node = table.get_mut(*part).ok_or_else(|| {
            err(format!(
                "no table `{}` in the robot file{}; `spinwing keys` lists every key",
                parts[..=i].join("."),
                near()
            ))
        })?;
    }
    unreachable!("split always yields at least one part")
}

/// Reads `drive.table_csv` (relative to the robot file `origin`, or to the working directory
/// for a preset) into `drive.table` when the table is empty; a table already given is kept.
fn read_table_csv(origin: &str, file: &mut RobotFile) -> Result<(), ParamError> {
    let d = &mut file.drive;
    if d.table_csv.is_empty() || !d.table.is_empty() {
        return Ok(());
    }
    let key = |message: String| ParamError::Key {
        origin: origin.to_string(),
        key: "drive.table_csv".into(),
        message,
    };
    let base = if PRESETS.iter().any(|(n, _)| *n == origin) {
        None
    } else {
        Path::new(origin).parent()
    };
    let path = base.map_or_else(
        || Path::new(&d.table_csv).to_path_buf(),
        |b| b.join(&d.table_csv),
    );
    let text = std::fs::read_to_string(&path)
        .map_err(|e| key(format!("cannot read {}: {e}", path.display())))?;
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        let nums: Option<Vec<f64>> = cells.iter().map(|c| c.parse::<f64>().ok()).collect();
        match nums.as_deref() {
            Some([t, v]) => rows.push([*t, *v]),
            // A header line (words) before the first row is allowed.
            None if rows.is_empty() && i == 0 => {}
            _ => {
                return Err(key(format!(
                    "{} line {}: expected two numbers `time_s,volts`, found `{l}`",
                    path.display(),
                    i + 1
                )))
            }
        }
        if rows.len() > super::validate::MAX_DRIVE_TABLE_ROWS {
            return Err(key(format!(
                "{} has more than {} rows",
                path.display(),
                super::validate::MAX_DRIVE_TABLE_ROWS
            )));
        }
    }
    d.table = rows;
    Ok(())
}
