//! Every key of a robot file, findable: its unit, value, accepted range and the comment that
//! cites its source (`spinwing keys`), and the paper's symbols as aliases (`--set k_con=200`).

use super::file::RobotFile;

/// The paper's symbols accepted in place of the keys they stand for: (symbol, key).
pub const ALIASES: &[(&str, &str)] = &[
    ("k_coil", "titanium_spring.stiffness"),
    ("k_con", "steel_spring.stiffness"),
    ("I_wing", "flywheel.inertia_mg_mm2"),
    ("V_max", "drive.voltage_v"),
    ("f_drive", "drive.frequency_hz"),
    ("R", "aero.wing_length_mm"),
    ("A_r", "aero.aspect_ratio"),
    ("alpha", "aero.angle_of_attack_deg"),
    ("p_hat", "aero.center_of_pressure"),
    ("rho_air", "aero.air_density_mg_per_mm3"),
    ("R_coil", "coil.resistance_ohm"),
    ("r", "coil.arm_radius_mm"),
    ("m_coil", "coil.mass_mg"),
    ("y_max", "field_fit.y_max_mm"),
    ("B_r", "magnet.remanence_t"),
    ("P_losses", "losses.power_mw"),
    ("theta_coil_max", "structure.max_coil_angle_deg"),
];

/// The key a paper symbol stands for (case-insensitive), or `name` itself.
#[must_use]
pub fn resolve_alias(name: &str) -> &str {
    ALIASES
        .iter()
        .find(|(a, _)| a.eq_ignore_ascii_case(name))
        .map_or(name, |(_, k)| k)
}

/// One key of a robot file, as `spinwing keys` lists it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct KeyInfo {
    /// Dotted key path.
    pub key: String,
    /// Its unit (from its name's suffix or its meaning).
    pub unit: &'static str,
    /// Its value in this file, as TOML.
    pub value: String,
    /// The range the checks accept (all rules, joined).
    pub range: String,
    /// The comment of its line in the file: where the number comes from.
    pub source: String,
    /// Paper symbols that stand for it.
    pub aliases: Vec<&'static str>,
}

/// The unit of a key, from its name.
#[must_use]
fn unit_of(key: &str) -> &'static str {
    let last = key.rsplit('.').next().unwrap_or(key);
    if last == "rigid_step_us" {
        return "µs, or \"auto\"";
    }
    const SUFFIXES: &[(&str, &str)] = &[
        ("_mg_per_mm3", "mg/mm³"),
        ("_mg_mm2", "mg·mm²"),
        ("_v_per_rev_s", "V/(rev/s)"),
        ("_v_per_rev", "V/rev"),
        ("_rev_s", "rev/s"),
        ("_gpa", "GPa"),
        ("_ohm", "Ω"),
        ("_deg", "°"),
        ("_mm", "mm"),
        ("_mg", "mg"),
        ("_hz", "Hz"),
        ("_mw", "mW"),
        ("_us", "µs"),
        ("_unm", "µN·m"),
        ("_per_ms", "1/ms"),
        ("_mm_per_s", "mm/s"),
        ("_v", "V"),
        ("_s", "s"),
        ("_t", "T"),
    ];
    if let Some((_, u)) = SUFFIXES.iter().find(|(s, _)| last.ends_with(s)) {
        return u;
    }
    match last {
        "stiffness" | "designed_stiffness" => "µN·m/rad",
        "kind" => "ideal | toothed | contact | compliant",
        "b_scale" => "factor, or \"fit\"",
        "name" | "grade" => "text",
        "waveform" => "square | sine | pwm | table",
        "duty" => "fraction of a half-period",
        "table" => "rows [time s, volts]",
        "table_csv" => "path (CSV of time_s,volts)",
        "beams" | "glued_beams" | "turns_axial" | "turns_radial" | "wing_count" | "ring_teeth"
        | "table_points" | "steady_cycles" => "count",
        "fatigue_strain" => "strain",
        "center_of_pressure" => "fraction of R",
        "ring_steep_fraction" => "fraction of a pitch",
        "min_steps_per_spring_period" => "steps",
        "period_cycles" => "coil cycles",
        "mode" => "clamped | free",
        "ground_effect" => "true | false",
        "table_friction" => "coefficient",
        "rtol" => "relative",
        _ => "1",
    }
}

/// The dotted paths of every leaf of a TOML tree, in file order.
#[must_use]
pub fn leaf_keys(value: &toml::Value) -> Vec<String> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
        match v {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v, out);
                }
            }
            _ => out.push(prefix.to_string()),
        }
    }
    let mut out = Vec::new();
    walk("", value, &mut out);
    out
}

/// The comment of each `key = value  # comment` line of a robot file's text, by dotted key.
fn comments(text: &str) -> Vec<(String, String)> {
    let mut section = String::new();
    let mut out = Vec::new();
    for line in text.lines() {
        let l = line.trim();
        if let Some(s) = l.strip_prefix('[').and_then(|s| s.split(']').next()) {
            section = s.trim().to_string();
            continue;
        }
        if l.starts_with('#') || !l.contains('=') {
            continue;
        }
        let key = l.split('=').next().unwrap_or("").trim();
        let comment = l.split_once('#').map_or("", |(_, c)| c.trim());
        let full = if section.is_empty() {
            key.to_string()
        } else {
            format!("{section}.{key}")
        };
        out.push((full, comment.to_string()));
    }
    out
}

/// Every key of `file`, with the comments of `text` (the file's own text) as sources.
#[must_use]
pub fn key_table(file: &RobotFile, text: &str) -> Vec<KeyInfo> {
    let value = toml::Value::try_from(file).unwrap_or(toml::Value::Table(Default::default()));
    let rules = super::rules(file);
    let notes = comments(text);
    leaf_keys(&value)
        .into_iter()
        .map(|key| {
            let mut node = &value;
            for part in key.split('.') {
                node = node.get(part).unwrap_or(node);
            }
            let mut range: Vec<&str> = rules
                .iter()
                .filter(|(k, _)| *k == key)
                .map(|(_, r)| r.as_str())
                .collect();
            range.dedup();
            KeyInfo {
                unit: unit_of(&key),
                value: node.to_string(),
                range: if range.is_empty() {
                    "any".into()
                } else {
                    range.join("; ")
                },
                source: match notes.iter().find(|(k, _)| *k == key) {
                    None => "(not in the file: the default)".into(),
                    Some((_, c)) if c.is_empty() => "(no comment in the file)".into(),
                    Some((_, c)) => c.clone(),
                },
                aliases: ALIASES
                    .iter()
                    .filter(|(_, k)| *k == key)
                    .map(|(a, _)| *a)
                    .collect(),
                key,
            }
        })
        .collect()
}
