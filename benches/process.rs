//! The user-visible figures: the `spinwing` binary run as a process, start to exit (issue items
//! 1 and 6). Output goes to a temporary folder on the disk the project is on (what a user's
//! `--out` pays, fsync included), except the start-up case, which writes to tmpfs so that it
//! measures the work before and around the first integration step, not the disk.
//!
//! - `version`: `spinwing --version`, the floor (exec, dynamic loading, clap);
//! - `startup`: `simulate --duration 0.0001` (one integration step, a 2-row trace) on tmpfs:
//!   process start → first step, plus a negligible trace and exit (target ≤ 3 ms);
//! - `simulate_reduced_1s`, `simulate_rigid_1s`: `simulate --model … --duration 1`.
//!
//! `SPINWING_BENCH_BASELINE=/path/to/old/spinwing cargo bench --bench process` also runs an
//! older binary under `baseline/…`, so the two are compared from one run on this noisy machine.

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

fn bench_binary(c: &mut Criterion, name: &str, bin: &Path) {
    let disk = tempfile::tempdir().expect("a temporary folder");
    let shm = Path::new("/dev/shm");
    let fast = if shm.is_dir() {
        tempfile::tempdir_in(shm).expect("a folder on tmpfs")
    } else {
        tempfile::tempdir().expect("a temporary folder")
    };
    let mut g = c.benchmark_group(format!("process/{name}"));
    g.sample_size(30);
    g.bench_function("version", |b| {
        b.iter(|| {
            let status = Command::new(bin)
                .arg("--version")
                .stdout(Stdio::null())
                .status()
                .expect("spinwing runs");
            assert!(status.success());
        })
    });
    let startup = ["simulate", "--duration", "0.0001"];
    g.bench_function("startup", |b| {
        b.iter(|| run(bin, &startup, &fast.path().join("startup")))
    });
    let reduced = ["simulate", "--model", "reduced", "--duration", "1"];
    g.bench_function("simulate_reduced_1s", |b| {
        b.iter(|| run(bin, &reduced, &disk.path().join("reduced")))
    });
    g.sample_size(10);
    let rigid = ["simulate", "--model", "rigid", "--duration", "1"];
    g.bench_function("simulate_rigid_1s", |b| {
        b.iter(|| run(bin, &rigid, &disk.path().join("rigid")))
    });
    g.finish();
}

fn process(c: &mut Criterion) {
    bench_binary(c, "spinwing", Path::new(env!("CARGO_BIN_EXE_spinwing")));
    if let Some(old) = std::env::var_os("SPINWING_BENCH_BASELINE") {
        bench_binary(c, "baseline", &PathBuf::from(old));
    }
}

criterion_group!(benches, process);
criterion_main!(benches);
