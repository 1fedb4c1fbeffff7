//! The rigid-body model's cost: 1 s of physical time at a 10 µs step (100 000 rapier steps), laws
//! and trace included. Target: ≤ 0.33 s.
//!
//! `bare_scene_1s_at_10us` steps the same rapier scene ([`spinwing::rigid::RapierScene`]) with a user
//! torque set on each body every step and nothing else: the floor the model sits on. The gap
//! between the two is what the laws, the ratchet's limit, the energy bookkeeping and the trace
//! cost.
//!
//! The Table III shaft is used because the preset's 0.05 mg·mm² shaft needs a 5 µs step; the cost
//! per step does not depend on the shaft's inertia.

use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
use spinwing::rigid::ratchet::RatchetLimit;
use spinwing::rigid::{check, RapierScene};
use spinwing::robot::Robot;

fn robot() -> Robot {
    Robot::load(
        "calibrated",
        &[
            "simulation.duration_s=1".into(),
            "simulation.rigid_step_us=10".into(),
            "rigid.shaft_inertia_mg_mm2=-1".into(),
        ],
    )
    .expect("the calibrated preset loads")
}

fn rigid_one_second(c: &mut Criterion) {
    let robot = robot();
    let mut g = c.benchmark_group("rigid");
    g.sample_size(10);
    g.bench_function("calibrated_1s_at_10us", |b| {
        b.iter(|| {
            robot
                .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
                .expect("the rigid model runs")
        })
    });
    let set = robot.rigid_settings();
    let inertias = check(&robot.file, &robot.laws, &robot.geometry, &set).expect("valid settings");
    let f = &robot.file;
    let ratchet = RatchetLimit::new(
        f.ratchet.kind,
        robot.geometry.catches_per_turn(),
        -set.initial_coil_angle,
    );
    let n_steps = (set.duration_ms / set.dt_ms).round() as usize;
    g.bench_function("bare_scene_1s_at_10us", |b| {
        b.iter(|| {
            let mut scene = RapierScene::new(&inertias, &set, &ratchet);
            let k = robot.laws.titanium_spring.stiffness;
            for _ in 0..n_steps {
                for &h in &scene.bodies {
                    if let Some(rb) = scene.world.bodies.get_mut(h) {
                        let torque = -k * rb.position().rotation.z;
                        rb.reset_torques(false);
                        rb.add_torque(DVec3::new(0.0, 0.0, torque), false);
                    }
                }
                scene.world.step();
            }
            scene
        })
    });
    g.finish();
}

criterion_group!(benches, rigid_one_second);
criterion_main!(benches);
