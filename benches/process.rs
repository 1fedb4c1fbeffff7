//! The user-visible figures: the `spinwing` binary run as a process, start to exit (issue items
//! 1 and 6). Output goes to a temporary folder on the disk the project is on (what a user's
//! `--out` pays, fsync included), except the start-up case, which writes to tmpfs so that it
//! measures the work before and around the first integration step, not the disk.
//!
//! - `version`: `spinwing --version`, the floor (exec, dynamic loading, clap);
//! - `startup`: `simulate --duration 0.0001` (0.1 ms: a few steps, a 2-row trace) on tmpfs:
//!   process start → first step, plus a negligible trace and exit (target ≤ 3 ms);
//! - `simulate_reduced_1s`, `simulate_rigid_1s`: `simulate --model … --duration 1`.
//!
//! `SPINWING_BENCH_BASELINE=/path/to/old/spinwing cargo bench --bench process` also times an
//! older binary (`process/CASE/baseline`), right after this one case by case, so that the two
//! are compared from one run on this noisy machine.

use criterion::{criterion_group, criterion_main, Criterion};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn run(bin: &Path, args: &[&str], out: &Path) {
    let status = Command::new(bin)
        .args(args)
        .arg("--out")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("spinwing runs");
    assert!(status.success(), "{} {args:?} failed", bin.display());
}

/// The binaries to time: this build's, and `SPINWING_BENCH_BASELINE` if set.
fn binaries() -> Vec<(&'static str, PathBuf)> {
    let mut bins = vec![("spinwing", PathBuf::from(env!("CARGO_BIN_EXE_spinwing")))];
    if let Some(old) = std::env::var_os("SPINWING_BENCH_BASELINE") {
        bins.push(("baseline", PathBuf::from(old)));
    }
    bins
}

fn process(c: &mut Criterion) {
    let disk = tempfile::tempdir().expect("a temporary folder");
    let shm = Path::new("/dev/shm");
    let fast = if shm.is_dir() {
        tempfile::tempdir_in(shm).expect("a folder on tmpfs")
    } else {
        tempfile::tempdir().expect("a temporary folder")
    };
    let cases: [(&str, &[&str], &Path, usize); 4] = [
        ("version", &["--version"], fast.path(), 30),
        (
            "startup",
            &["simulate", "--duration", "0.0001"],
            fast.path(),
            30,
        ),
        (
            "simulate_reduced_1s",
            &["simulate", "--model", "reduced", "--duration", "1"],
            disk.path(),
            30,
        ),
        (
            "simulate_rigid_1s",
            &["simulate", "--model", "rigid", "--duration", "1"],
            disk.path(),
            10,
        ),
    ];
    // Case by case, each binary right after the other, so both see the same spell of the
    // machine's load.
    for (name, args, dir, samples) in cases {
        let mut g = c.benchmark_group(format!("process/{name}"));
        g.sample_size(samples);
        for (which, bin) in binaries() {
            let out = dir.join(format!("{name}-{which}"));
            g.bench_function(which, |b| {
                b.iter(|| {
                    if args == ["--version"] {
                        run_plain(&bin, args);
                    } else {
                        run(&bin, args, &out);
                    }
                })
            });
        }
        g.finish();
    }
}

/// Runs `bin args` with no `--out`.
fn run_plain(bin: &Path, args: &[&str]) {
    let status = Command::new(bin)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("spinwing runs");
    assert!(status.success(), "{} {args:?} failed", bin.display());
}

criterion_group!(benches, process);
criterion_main!(benches);
