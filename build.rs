//! Tabulates the presets' B(y) coupling tables at build time, so that a run of a preset starts
//! without the ≈ 12 ms quadrature of `CouplingTable::compute` (issue: start-up ≤ 3 ms).
//!
//! The build script compiles `src/laws/field.rs` itself and runs the very function the library
//! runs; it reads the presets' winding geometry from `assets/*.toml` with the arithmetic of
//! `laws::winding_geometry`. `src/laws/field_presets.rs` looks the tables up by the geometry's
//! exact bits (a file whose geometry differs computes its table at run time, as before) and its
//! tests recompute every table in the library and compare bit for bit.

use std::fmt::Write as _;

#[allow(dead_code)] // only `WindingGeometry` and `CouplingTable::compute` are used here
#[path = "src/laws/field.rs"]
mod field;

const PRESETS: [&str; 3] = [
    "assets/paper-robot.toml",
    "assets/calibrated-robot.toml",
    "assets/mechanism-robot.toml",
];

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/laws/field.rs");
    for path in PRESETS {
        println!("cargo:rerun-if-changed={path}");
    }
    let mut keys: Vec<[u64; 9]> = Vec::new();
    let mut out =
        String::from("/// Written by build.rs: (WindingGeometry::key, κ(y_i) as f64 bits).\n");
    out.push_str("const PRESET_TABLES: &[([u64; 9], &[u64])] = &[\n");
    for path in PRESETS {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("reading {path}: {e}"));
        let g = geometry(&text, path);
        let key = g.key();
        if keys.contains(&key) {
            continue;
        }
        keys.push(key);
        let table = field::CouplingTable::compute(&g);
        let _ = write!(out, "    // {path}\n    ({key:?}, &[");
        for (i, v) in table.geometric_values().iter().enumerate() {
            let sep = if i % 8 == 0 { "\n        " } else { " " };
            let _ = write!(out, "{sep}{:#018x},", v.to_bits());
        }
        out.push_str("\n    ]),\n");
    }
    out.push_str("];\n");
    let dir = std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR");
    let dest = std::path::Path::new(&dir).join("field_presets.rs");
    std::fs::write(&dest, out).unwrap_or_else(|e| panic!("writing {}: {e}", dest.display()));
}

/// The winding geometry of a robot file, as `laws::winding_geometry` computes it from the parsed
/// file (the test `presets_take_their_build_time_tables` fails if the two ever disagree).
fn geometry(text: &str, path: &str) -> field::WindingGeometry {
    let num = |section: &str, key: &str| -> f64 {
        value(text, section, key)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or_else(|| panic!("{path}: no number [{section}] {key}"))
    };
    let int = |section: &str, key: &str| -> u32 {
        value(text, section, key)
            .and_then(|v| v.parse::<u32>().ok())
            .unwrap_or_else(|| panic!("{path}: no integer [{section}] {key}"))
    };
    field::WindingGeometry {
        magnet_radius: 0.5 * num("magnet", "diameter_mm"),
        magnet_height: num("magnet", "height_mm"),
        remanence: num("magnet", "remanence_t"),
        inner_radius: 0.5 * num("coil", "inner_diameter_mm"),
        outer_radius: 0.5 * num("coil", "outer_diameter_mm"),
        height: num("coil", "height_mm"),
        turns: f64::from(int("coil", "turns_axial")) * f64::from(int("coil", "turns_radial")),
        half_range: num("field_fit", "table_half_range_mm"),
        points: int("field_fit", "table_points") as usize,
    }
}

/// The text of `key = value  # comment` in `[section]` of a flat TOML file (the presets' form).
fn value<'a>(text: &'a str, section: &str, key: &str) -> Option<&'a str> {
    let mut current = "";
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            current = name.trim();
        } else if current == section {
            if let Some((k, v)) = line.split_once('=') {
                if k.trim() == key {
                    return Some(v.trim());
                }
            }
        }
    }
    None
}
