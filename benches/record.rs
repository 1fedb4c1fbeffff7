//! What `--record` costs on top of the run it records: writing the Rerun recording of 1 s of
//! the calibrated robot (10 001 samples, every channel, the meshes and poses) beside the runs
//! it would record — the reduced model's (milliseconds) and the rigid model's (the ideal
//! clutch at its automatic step). Target: ≤ 20 % on top of the run.

use criterion::{criterion_group, criterion_main, Criterion};
use spinwing::robot::Robot;
use spinwing::trace::ModelKind;

fn bench(c: &mut Criterion) {
    let robot = Robot::load("calibrated", &["simulation.duration_s=1".into()]).unwrap();
    let trace = robot.simulate(ModelKind::Reduced, &mut |_| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bench.rrd");
    let to = spinwing::record::RecordTo {
        path: path.clone(),
        every: None,
    };
    let mut g = c.benchmark_group("record");
    g.sample_size(10);
    g.bench_function("record: 1 s of the calibrated robot's trace", |b| {
        b.iter(|| to.write(&robot.geometry, &trace, &[]).unwrap())
    });
    g.bench_function("reduced: the run it records (1 s)", |b| {
        b.iter(|| robot.simulate(ModelKind::Reduced, &mut |_| {}).unwrap())
    });
    g.bench_function("rigid: the run it records (1 s, ideal clutch)", |b| {
        b.iter(|| robot.simulate(ModelKind::Rigid, &mut |_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
