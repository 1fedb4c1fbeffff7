//! The rigid-body model's cost: 1 s of physical time at a 10 µs step (100 000 rapier steps), laws
//! and trace included. Target: ≤ 0.33 s.
//!
//! The Table III shaft is used because the preset's 0.05 mg·mm² shaft needs a 5 µs step; the cost
//! per step does not depend on the shaft's inertia.

use criterion::{criterion_group, criterion_main, Criterion};
use spinwing::params::Robot;

fn rigid_one_second(c: &mut Criterion) {
    let robot = Robot::load(
        "calibrated",
        &[
            "simulation.duration_s=1".into(),
            "simulation.rigid_step_us=10".into(),
            "rigid.shaft_inertia_mg_mm2=-1".into(),
        ],
    )
    .expect("the calibrated preset loads");
    let mut g = c.benchmark_group("rigid");
    g.sample_size(10);
    g.bench_function("calibrated_1s_at_10us", |b| {
        b.iter(|| spinwing::rigid::simulate(&robot).expect("the rigid model runs"))
    });
    g.finish();
}

criterion_group!(benches, rigid_one_second);
criterion_main!(benches);
