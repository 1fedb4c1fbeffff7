//! Writing `trace.csv`: 1 s of the calibrated robot (10 001 rows × 27 columns, ≈ 2.2 MB), in
//! bytes per second (issue item 2: ≥ 200 MB/s on these cores).
//!
//! `to_memory` is the formatting alone; `to_file` goes through a `BufWriter` into a new file on
//! the project's disk (page cache; `simulate` also fsyncs the file, which this leaves out);
//! `bytes_to_file` writes the same bytes, already formatted, the same way: the disk's own speed,
//! the ceiling of `to_file`. Each iteration writes a file of a new name and removes the one
//! before, as `simulate` writes into a fresh folder: rewriting one file in place would measure
//! ext4's flush of a file truncated and rewritten (`auto_da_alloc`), which `simulate` never
//! does.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use spinwing::robot::Robot;
use spinwing::trace::ModelKind;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes a new file in `dir` with `write`, removing the one written before it.
fn fresh_file(dir: &Path, n: &mut u64, write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>)) {
    let path = |n: u64| -> PathBuf { dir.join(format!("trace-{n}.csv")) };
    let mut w = std::io::BufWriter::new(std::fs::File::create(path(*n)).unwrap());
    write(&mut w);
    w.flush().unwrap();
    drop(w);
    if *n > 0 {
        std::fs::remove_file(path(*n - 1)).unwrap();
    }
    *n += 1;
}

fn bench(c: &mut Criterion) {
    let robot = Robot::load("calibrated", &["simulation.duration_s=1".into()]).unwrap();
    let trace = robot.simulate(ModelKind::Reduced, &mut |_| {}).unwrap();
    let mut bytes = Vec::new();
    trace.write_csv(&mut bytes).unwrap();
    let mut g = c.benchmark_group("trace_csv");
    g.throughput(Throughput::Bytes(bytes.len() as u64));
    g.sample_size(30);
    g.bench_function("to_memory", |b| {
        b.iter(|| {
            let mut out = Vec::with_capacity(bytes.len());
            trace.write_csv(&mut out).unwrap();
            out
        })
    });
    // On the project's disk (target/), like `simulate`'s output, not a tmpfs /tmp.
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let mut n = 0;
    g.bench_function("to_file", |b| {
        b.iter(|| fresh_file(dir.path(), &mut n, |w| trace.write_csv(w).unwrap()))
    });
    g.bench_function("bytes_to_file", |b| {
        b.iter(|| fresh_file(dir.path(), &mut n, |w| w.write_all(&bytes).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
