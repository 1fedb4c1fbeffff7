//! Property-based fuzzing of everything that reads user text into a robot: the robot-file
//! loader (the calibrated preset mutated line by line), `--set key=value` overrides and
//! `--vary` specs. 10⁵ generated inputs in all (35 000 + 35 000 + 30 000); none may panic, and
//! every error must name the key it is about (or, for text that is not TOML at all, the line).
//! The seed is fixed; `PROPTEST_RNG_SEED=<u64> cargo test --release --test tests fuzz` tries
//! others.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use spinwing::params::{leaf_keys, ALIASES, CALIBRATED_TOML};
use spinwing::robot::Robot;
use spinwing::study::sweep::Vary;
use std::sync::OnceLock;

/// Every dotted key of the calibrated preset, its tables, and the aliases.
fn known_keys() -> &'static Vec<String> {
    static KEYS: OnceLock<Vec<String>> = OnceLock::new();
    KEYS.get_or_init(|| {
        let value: toml::Value = CALIBRATED_TOML.parse().unwrap();
        let mut keys = leaf_keys(&value);
        let tables: Vec<String> = keys
            .iter()
            .filter_map(|k| k.split_once('.').map(|(t, _)| t.to_string()))
            .collect();
        keys.extend(tables);
        keys.extend(ALIASES.iter().map(|(a, _)| a.to_string()));
        keys.sort();
        keys.dedup();
        keys
    })
}

fn base() -> &'static Robot {
    static BASE: OnceLock<Robot> = OnceLock::new();
    BASE.get_or_init(|| Robot::load("calibrated", &[]).unwrap())
}

/// A value as it might be typed: numbers of every size and sign (and ones that are not
/// numbers), words, booleans, arrays, inline tables and junk.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => any::<f64>().prop_map(|v| format!("{v:?}")),
        2 => any::<f64>().prop_map(|v| format!("{v:e}")),
        8 => (-1e3..1e3f64).prop_map(|v| format!("{v}")),
        4 => (-20..20i32, -1.0..1.0f64).prop_map(|(e, m)| format!("{m}e{e}")),
        2 => any::<i64>().prop_map(|v| v.to_string()),
        2 => (-3..1000i64).prop_map(|v| v.to_string()),
        1 => Just("nan".to_string()),
        1 => Just("inf".to_string()),
        1 => Just("-inf".to_string()),
        1 => Just("1e308".to_string()),
        1 => Just("-0.0".to_string()),
        1 => Just("0".to_string()),
        1 => Just("true".to_string()),
        1 => Just("\"fit\"".to_string()),
        1 => Just("\"toothed\"".to_string()),
        1 => Just("\"contact\"".to_string()),
        1 => Just("[]".to_string()),
        1 => Just("[1, 2]".to_string()),
        1 => Just("{ a = 1 }".to_string()),
        1 => "[a-z]{0,8}".prop_map(|s| s),
        1 => "\"[ -~]{0,12}\"".prop_map(|s| s),
        1 => "[ -~]{0,16}".prop_map(|s| s),
    ]
}

/// A key as it might be typed: a real one, a real table, an alias, a near-miss, or junk.
fn key() -> impl Strategy<Value = String> {
    let keys = known_keys().clone();
    let n = keys.len();
    prop_oneof![
        4 => (0..n).prop_map(move |i| keys[i].clone()),
        1 => ((0..known_keys().len()), "[a-z_]{1,3}").prop_map(|(i, s)| {
            let k = &known_keys()[i];
            format!("{k}{s}")
        }),
        1 => "[a-z_.]{0,24}".prop_map(|s| s),
        1 => "[ -~]{0,20}".prop_map(|s| s),
    ]
}

/// Does this error text name a key (or, for text that does not parse, its line)?
fn names_a_key(message: &str) -> bool {
    message.contains("(at line")
        || message.contains("(top level)")
        || known_keys()
            .iter()
            .any(|k| message.contains(&format!("`{k}")))
        || message.contains("key `")
        || message.contains("no key `")
        || message.contains("no table `")
}

/// The error and its causes, as the binary prints them.
fn text_of(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cause = c.source();
    }
    s
}

/// One edit of a robot file's lines.
#[derive(Debug, Clone)]
enum Edit {
    /// Replace the value of the `i`th `key = value` line.
    Value(usize, String),
    /// Rename the key of the `i`th `key = value` line.
    Key(usize, String),
    /// Delete line `i`.
    Delete(usize),
    /// Repeat line `i`.
    Repeat(usize),
    /// Insert a line of junk before line `i`.
    Insert(usize, String),
    /// Keep only the first `i` characters.
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        12 => (any::<usize>(), value()).prop_map(|(i, v)| Edit::Value(i, v)),
        1 => (any::<usize>(), "[a-z_]{0,10}").prop_map(|(i, k)| Edit::Key(i, k)),
        1 => any::<usize>().prop_map(Edit::Delete),
        1 => any::<usize>().prop_map(Edit::Repeat),
        1 => (any::<usize>(), "[ -~]{0,30}").prop_map(|(i, s)| Edit::Insert(i, s)),
        1 => any::<usize>().prop_map(Edit::Truncate),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let assignments = |lines: &[String]| -> Vec<usize> {
        lines
            .iter()
            .enumerate()
            .filter(|(_, l)| !l.trim_start().starts_with('#') && l.contains(" = "))
            .map(|(i, _)| i)
            .collect()
    };
    for e in edits {
        if lines.is_empty() {
            break;
        }
        let n = lines.len();
        match e {
            Edit::Value(i, v) => {
                let a = assignments(&lines);
                if let Some(&j) = a.get(i % a.len().max(1)) {
                    let k = lines[j].split(" = ").next().unwrap_or("").to_string();
                    lines[j] = format!("{k} = {v}");
                }
            }
            Edit::Key(i, k) => {
                let a = assignments(&lines);
                if let Some(&j) = a.get(i % a.len().max(1)) {
                    let rest = lines[j]
                        .split_once(" = ")
                        .map_or("", |(_, r)| r)
                        .to_string();
                    lines[j] = format!("{k} = {rest}");
                }
            }
            Edit::Delete(i) => {
                lines.remove(i % n);
            }
            Edit::Repeat(i) => {
                let l = lines[i % n].clone();
                lines.insert(i % n, l);
            }
            Edit::Insert(i, s) => lines.insert(i % n, s.clone()),
            Edit::Truncate(i) => {
                let all = lines.join("\n");
                let cut: String = all.chars().take(i % (all.chars().count() + 1)).collect();
                lines = cut.lines().map(str::to_string).collect();
            }
        }
    }
    lines.join("\n")
}

fn run(cases: u32, name: &str, strategy: impl Strategy<Value = String>, check: impl Fn(&str)) {
    // A fixed seed, so a failure in CI reproduces; PROPTEST_RNG_SEED=<u64> explores others.
    let seed = std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed_2026);
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    });
    runner
        .run(&strategy, |input| {
            check(&input);
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{name}: {e}"));
}

#[test]
fn robot_files_never_panic_and_errors_name_a_key() {
    //! 35 000 mutated robot files (1–4 edits of the calibrated preset each).
    let files = proptest::collection::vec(edit(), 1..5).prop_map(|e| apply(CALIBRATED_TOML, &e));
    run(35_000, "robot file", files, |text| {
        let r = Robot::from_toml("fuzz.toml", text, &[]);
        if let Err(e) = r {
            let m = text_of(&e);
            assert!(
                names_a_key(&m),
                "error names no key: {m}\n--- file ---\n{text}"
            );
        }
    });
}

#[test]
fn set_overrides_never_panic_and_errors_name_a_key() {
    //! 35 000 `--set key=value` overrides on the calibrated robot.
    let sets = (key(), value(), 0..4u8).prop_map(|(k, v, form)| match form {
        0 => format!("{k}={v}"),
        1 => format!(" {k} = {v} "),
        2 => k,
        _ => format!("{k}=={v}"),
    });
    run(35_000, "--set", sets, |set| {
        if let Err(e) = base().with_overrides(&[set.to_string()]) {
            let m = text_of(&e);
            assert!(
                names_a_key(&m) || m.contains("expected key.path=value") || m.contains("empty key"),
                "error names no key: {m} (for --set {set})"
            );
        }
    });
}

#[test]
fn vary_specs_never_panic_and_errors_name_the_key() {
    //! 30 000 `--vary` specs: lists and ranges of every kind, then the first point applied.
    let specs =
        (key(), value(), value(), any::<u32>(), 0..3u8).prop_map(|(k, a, b, n, form)| match form {
            0 => format!("{k}={a}:{b}:{}", n % 50),
            1 => format!("{k}={a},{b}"),
            _ => format!("{k}{a}"),
        });
    run(30_000, "--vary", specs, |spec| match Vary::parse(spec) {
        Err(e) => {
            let m = e.to_string();
            assert!(m.starts_with("--vary "), "{m}");
        }
        Ok(v) => {
            assert!(!v.values.is_empty());
            let first = format!("{}={}", v.key, v.values[0]);
            if let Err(e) = base().with_overrides(std::slice::from_ref(&first)) {
                let m = text_of(&e);
                assert!(
                    names_a_key(&m)
                        || m.contains("expected key.path=value")
                        || m.contains("empty key"),
                    "error names no key: {m} (for --vary {spec})"
                );
            }
        }
    });
}
