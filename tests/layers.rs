//! Layers point one way (DESIGN.md §3.5, STYLE.md): every library module imports only modules of
//! a lower layer (or its own), read from the sources; clap and anyhow appear only in the binary.

use std::collections::BTreeSet;
use std::path::Path;

/// The library's layers, lowest first. A module may use modules of lower layers only (not even
/// its own layer's others).
const LAYERS: &[&[&str]] = &[
    &["units", "font", "output"],
    &["params", "trace"],
    // The part geometry below the laws: the compliant-pawl law (laws/pawl.rs) is computed from
    // the very profile and beams the contact ratchet's colliders are built from.
    &["geometry"],
    &["laws"],
    &["reduced", "rigid"],
    &["robot"],
    // The step API runs the models call by call (and the closed loop on it).
    &["sim"],
    &["study", "paper"],
    &["render", "plot"],
    &["export"],
    // The Rerun recording: the export's nodes and the render's colours; videos record their
    // window.
    &["record"],
    &["video"],
    // Each command's work as one library call (the CLI and Python call them): above everything.
    &["commands"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// Each library source file's top-level module and the `crate::` modules it names (comments
/// stripped).
fn imports() -> Vec<(String, String, BTreeSet<String>)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = Vec::new();
    let mut stack = vec![src.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path
                .strip_prefix(&src)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            let top = rel
                .split('/')
                .next()
                .unwrap()
                .trim_end_matches(".rs")
                .to_string();
            if top == "main" || top == "cli" || top == "lib" {
                continue;
            }
            let text: String = std::fs::read_to_string(&path)
                .unwrap()
                .lines()
                .map(|l| l.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            let mut used = BTreeSet::new();
            for (i, _) in text.match_indices("crate::") {
                let rest = &text[i + 7..];
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                    .collect();
                if !name.is_empty() && name != top {
                    used.insert(name);
                }
            }
            out.push((rel, top, used));
        }
    }
    out
}

#[test]
fn no_module_imports_a_layer_above_it() {
    let mut checked = 0;
    for (file, top, used) in imports() {
        let own = layer_of(&top).unwrap_or_else(|| panic!("{file}: module `{top}` has no layer"));
        for u in &used {
            let theirs = layer_of(u).unwrap_or_else(|| panic!("{file}: uses unknown `{u}`"));
            assert!(
                theirs < own,
                "{file} (`{top}`, layer {own}) uses `{u}` (layer {theirs}): layers point one way"
            );
            checked += 1;
        }
    }
    assert!(checked > 50, "only {checked} imports found");
}

#[test]
fn clap_and_anyhow_live_only_in_the_binary() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    for (file, _, _) in imports() {
        let text = std::fs::read_to_string(src.join(&file)).unwrap();
        for word in ["clap::", "anyhow::", "use clap", "use anyhow"] {
            assert!(!text.contains(word), "{file} names {word}");
        }
    }
}

/// Every source file (the binary's too) over 500 lines says at its top why it is long.
#[test]
fn long_files_say_why() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut stack = vec![src.clone()];
    let mut files = 0;
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files += 1;
                let text = std::fs::read_to_string(&path).unwrap();
                let lines = text.lines().count();
                let header: Vec<&str> = text.lines().take_while(|l| l.starts_with("//!")).collect();
                assert!(
                    lines <= 500 || header.iter().any(|l| l.contains("Long file:")),
                    "{} has {lines} lines and no `//! Long file: <reason>` in its header",
                    path.display()
                );
            }
        }
    }
    assert!(files > 50, "only {files} source files found");
}
