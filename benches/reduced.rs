//! 1 s of physical time of the calibrated robot with the reduced model, at the accuracy the tests
//! check (rtol of the robot file, 10 kHz trace). Target ≤ 1.65 ms (1000× scipy's DOP853 at rtol
//! 1e-9), not reached with outputs byte-identical: see the README's benchmark table.
//!
//! `reduced: 1 s of the mechanism on the compliant law`: the mechanism preset's reduced model
//! (the shaft a body of its own, the compliant-pawl law), 1 s from rest with its trace. Target
//! ≤ 10 ms.

use criterion::{criterion_group, criterion_main, Criterion};
use spinwing::robot::Robot;

fn bench(c: &mut Criterion) {
    let robot = Robot::load("calibrated", &["simulation.duration_s=1".into()]).unwrap();
    c.bench_function("reduced: 1 s of the calibrated robot (incl. trace)", |b| {
        b.iter(|| {
            robot
                .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
                .unwrap()
        })
    });
    let mechanism = Robot::load("mechanism", &["simulation.duration_s=1".into()]).unwrap();
    c.bench_function("reduced: 1 s of the mechanism on the compliant law", |b| {
        b.iter(|| {
            mechanism
                .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
                .unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = bench
}
criterion_main!(benches);
