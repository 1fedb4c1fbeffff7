//! Writing `trace.csv`: 1 s of the calibrated robot (10 001 rows × 27 columns, ≈ 2.3 MB), in
//! bytes per second (issue item 2: ≥ 200 MB/s on these cores).
//!
//! `to_memory` is the formatting alone; `to_file` goes through a `BufWriter` into a file on the
//! project's disk (page cache; `simulate` also fsyncs the file, which this leaves out).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use spinwing::robot::Robot;
use spinwing::trace::ModelKind;
use std::io::Write;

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
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("trace.csv");
    g.bench_function("to_file", |b| {
        b.iter(|| {
            let file = std::fs::File::create(&path).unwrap();
            let mut w = std::io::BufWriter::new(file);
            trace.write_csv(&mut w).unwrap();
            w.flush().unwrap();
            w
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
