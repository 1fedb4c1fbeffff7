//! The rigid-body model's cost, as shipped: 1 s of the calibrated robot at its `"auto"` step
//! (10.9 µs, from its fastest spring mode), laws and trace included. Target: ≤ 0.33 s (3× real
//! time).
//!
//! `bare_scene_1s` steps the same rapier scene ([`spinwing::rigid::RapierScene`]) at the same step
//! with a user torque set on each body every step and nothing else: the floor the model sits on.
//!
//! The contact ratchet (`ratchet.kind = "contact"`): `contact_1s_from_rest`, 1 s of
//! contact-resolved motion from rest (goal ≤ 3 s), and `contact_window_50ms`, 50 ms of contacts
//! at t = 1.9 s after the ideal clutch's warm start from 0 to 1.9 s (goal ≤ 1.5 s, warm start
//! included).
//!
//! `compliant_1s_mechanism`: 1 s of the mechanism preset from rest with the compliant-pawl law
//! (`ratchet.kind = "compliant"`, no beam bodies) at its auto step. Target ≥ 3× real time
//! (≤ 0.33 s).
//!
//! `free_rotor_2s`: 2 s of the calibrated robot let go on its table (`flight.mode = "free"`,
//! ideal clutch) with its base held in yaw, so that it spins up, lifts off and climbs (issue
//! "Untethered"). Target ≤ 2 s.

use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
use spinwing::rigid::ratchet::RatchetLimit;
use spinwing::rigid::{check, RapierScene};
use spinwing::robot::Robot;
use spinwing::trace::ModelKind;

fn robot(overrides: &[&str]) -> Robot {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Robot::load("calibrated", &o).expect("the calibrated preset loads")
}

fn rigid_one_second(c: &mut Criterion) {
    let robot = robot(&["simulation.duration_s=1"]);
    let mut g = c.benchmark_group("rigid");
    g.sample_size(10);
    g.bench_function("calibrated_1s_as_shipped", |b| {
        b.iter(|| {
            robot
                .simulate(ModelKind::Rigid, &mut |_| {})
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
    g.bench_function("bare_scene_1s", |b| {
        b.iter(|| {
            let mut scene = RapierScene::new(&inertias, &set, &ratchet, None);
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
    let compliant = Robot::load(
        "mechanism",
        &[
            "simulation.duration_s=1".into(),
            "ratchet.kind=compliant".into(),
        ],
    )
    .expect("the mechanism preset loads");
    g.bench_function("compliant_1s_mechanism", |b| {
        b.iter(|| {
            compliant
                .simulate(ModelKind::Rigid, &mut |_| {})
                .expect("the compliant ratchet runs")
        })
    });
    g.finish();
}

fn contact(c: &mut Criterion) {
    let mut g = c.benchmark_group("contact");
    g.sample_size(10);
    let from_rest = robot(&["simulation.duration_s=1", "ratchet.kind=contact"]);
    g.bench_function("contact_1s_from_rest", |b| {
        b.iter(|| {
            from_rest
                .simulate(ModelKind::Rigid, &mut |_| {})
                .expect("the contact ratchet runs")
        })
    });
    let window = robot(&[
        "simulation.duration_s=1.95",
        "ratchet.kind=contact",
        "contact.start_s=1.9",
    ]);
    g.bench_function("contact_window_50ms", |b| {
        b.iter(|| {
            window
                .simulate(ModelKind::Rigid, &mut |_| {})
                .expect("the contact ratchet runs")
        })
    });
    g.finish();
}

fn flight(c: &mut Criterion) {
    let mut g = c.benchmark_group("flight");
    g.sample_size(10);
    let free = robot(&[
        "simulation.duration_s=2",
        "flight.mode=free",
        "flight.base_yaw_inertia_mg_mm2=1e7",
        "flight.arena_height_mm=1e5",
    ]);
    g.bench_function("free_rotor_2s", |b| {
        b.iter(|| {
            free.simulate(ModelKind::Rigid, &mut |_| {})
                .expect("the free rotor runs")
        })
    });
    g.finish();
}

criterion_group!(benches, rigid_one_second, contact, flight);
criterion_main!(benches);
