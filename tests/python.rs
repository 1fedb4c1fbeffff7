//! The Python package (`python/`) as a user gets it: a fresh virtual environment, `pip install`
//! of maturin, numpy and pytest, then of `./python` itself (built in release against this test
//! binary's target folder, so the library is compiled once), then its pytest suite — which
//! checks that every Python result equals the CLI's bytes (this binary's `spinwing`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs a command to completion, failing the test with its whole output if it fails.
fn run(what: &str, cmd: &mut Command) -> String {
    let o = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot start {cmd:?}: {e}"));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.status.success(), "{what} failed ({}):\n{text}", o.status);
    text
}

/// The target folder cargo built this test into (the spinwing binary is in its `release/`).
fn target_dir() -> PathBuf {
    let bin = Path::new(env!("CARGO_BIN_EXE_spinwing"));
    bin.parent()
        .and_then(Path::parent)
        .expect("the binary lives in TARGET/PROFILE/")
        .to_path_buf()
}

#[test]
fn python_package_installs_and_equals_the_cli() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    let tmp = tempfile::tempdir().unwrap();
    let venv = tmp.path().join("venv");
    run(
        "creating the virtual environment",
        Command::new(&python).args(["-m", "venv"]).arg(&venv),
    );
    let bin = venv.join("bin");
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let py = bin.join("python");
    let pip = |what: &str, args: &[&str]| {
        run(
            what,
            Command::new(&py)
                .args([
                    "-m",
                    "pip",
                    "install",
                    "--quiet",
                    "--disable-pip-version-check",
                ])
                .args(args)
                .env("PATH", &path)
                .env("CARGO_TARGET_DIR", target_dir())
                .current_dir(repo),
        )
    };
    pip(
        "installing maturin, numpy, pytest, mypy and rerun-sdk",
        // rerun-sdk: the Python SDK of the `rerun` crate spinwing records with, the same
        // version (Cargo.toml pins it), to read `--record` files back; mypy checks the type
        // stubs under --strict (python/tests/test_types.py).
        &[
            "maturin>=1.5,<2",
            "numpy",
            "pytest",
            "mypy",
            "rerun-sdk==0.36.3",
        ],
    );
    pip(
        "pip install ./python",
        &["--no-build-isolation", "./python"],
    );
    let out = run(
        "pytest python/tests",
        Command::new(&py)
            .args([
                "-m",
                "pytest",
                "-q",
                "-p",
                "no:cacheprovider",
                "python/tests",
            ])
            .env("PATH", &path)
            .env("SPINWING_BIN", env!("CARGO_BIN_EXE_spinwing"))
            .current_dir(repo),
    );
    // The suite ran, and every test in it passed (pytest exits 0 also when it collects
    // nothing: a count says it did not).
    let summary = out.lines().last().unwrap_or_default().to_string();
    let passed: u32 = summary
        .split_whitespace()
        .zip(summary.split_whitespace().skip(1))
        .find(|(_, w)| w.starts_with("passed"))
        .and_then(|(n, _)| n.parse().ok())
        .unwrap_or(0);
    assert!(
        passed >= 70,
        "fewer Python tests ran than python/tests holds (70):\n{out}"
    );
    println!("{out}");
}
