//! 64 design points × 2 s of physical time with the reduced model, in parallel on all cores.
//! Target ≤ 1 s wall on 2 cores (issue 6).

use criterion::{criterion_group, criterion_main, Criterion};
use spinwing::robot::Robot;
use spinwing::study::sweep::{run, Shard, Vary};

fn bench(c: &mut Criterion) {
    let base = Robot::load("calibrated", &[]).unwrap();
    let vary = [
        Vary::parse("drive.voltage_v=2.0:3.5:8").unwrap(),
        Vary::parse("drive.frequency_hz=496:504:8").unwrap(),
    ];
    let runner = |r: &Robot| -> Result<spinwing::trace::Trace, spinwing::robot::SimError> {
        r.simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
    };
    c.bench_function("sweep: 64 points × 2 s, reduced", |b| {
        b.iter(|| run(&base, &vary, Shard::all(), &runner, &|| {}).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
