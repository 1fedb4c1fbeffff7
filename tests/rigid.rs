//! The rigid-body model (rapier3d) against closed-form physics and against the reduced model.
//!
//! The calibrated robot's rigid and reduced runs are shared by several tests (computed once).

use spinwing::rigid::{RigidError, RigidRun, RigidSettings};
use spinwing::robot::Robot;
use spinwing::trace::{Metrics, SampleClock, Trace};

use std::sync::OnceLock;

fn metrics(robot: &Robot, t: &Trace) -> Metrics {
    t.metrics(
        robot.file.simulation.steady_cycles,
        robot.file.structure.max_coil_angle_deg,
    )
}

/// A robot, its reduced run, and its rigid run sampled at every step (so that short ratchet
/// catches show in the trace).
struct Pair {
    robot: Robot,
    reduced: Metrics,
    rigid: Metrics,
    run: RigidRun,
}

fn pair(overrides: &[&str]) -> Pair {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let robot = Robot::load("calibrated", &o).unwrap();
    let reduced = robot
        .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
        .unwrap();
    let mut set = robot.rigid_settings();
    set.clock = SampleClock::uniform(set.dt_ms);
    let run = robot.run_rigid(&set, &mut |_| {}).unwrap();
    Pair {
        reduced: metrics(&robot, &reduced),
        rigid: metrics(&robot, &run.trace),
        robot,
        run,
    }
}

/// The calibrated robot with its preset's small shaft (0.05 mg·mm²), ideal ratchet, 2 s from 0.1°.
fn calibrated() -> &'static Pair {
    static P: OnceLock<Pair> = OnceLock::new();
    P.get_or_init(|| pair(&[]))
}

/// Engaged fraction over the steady window counting only engagements that last longer than the
/// shaft's period on the steel spring. Shorter ones are *chatter*: between the main engagements
/// the small shaft rings on the steel spring (excited at every release, when it leaves the ring
/// at the ring's speed and must jump to the wings'); its backswings touch the ring for about
/// 1/ω_shaft each. Their number per cycle grows as 1/√I_shaft and their length falls as √I_shaft,
/// so their share of time stays ≈ 0.04 however small the shaft — but their torque and energy
/// vanish with it. The reduced model's massless shaft has no such mode.
fn main_engaged_fraction(p: &Pair) -> (f64, f64) {
    let b = p.run.diagnostics.izz;
    let i_shaft = b[1] * b[2] / (b[1] + b[2]);
    let t_shaft = p.robot.laws.steel_spring.period(i_shaft);
    let s = &p.run.trace.samples;
    let t0 = p.rigid.window_start_s * 1000.0;
    let t1 = p.rigid.window_end_s * 1000.0;
    let dt = s[1].t - s[0].t;
    let (mut main, mut all, mut run) = (0.0, 0.0, 0.0);
    for x in s.iter().filter(|x| x.t > t0 && x.t <= t1) {
        if x.engaged > 0.5 {
            run += dt;
            all += dt;
        } else {
            if run > t_shaft {
                main += run;
            }
            run = 0.0;
        }
    }
    if run > t_shaft {
        main += run;
    }
    (main / (t1 - t0), all / (t1 - t0))
}

/// Asserts the agreement of the brief at one design point; prints the table.
fn assert_agrees(p: &Pair, label: &str) {
    let (a, b) = (&p.reduced, &p.rigid);
    let rel = |x: f64, y: f64| (y - x) / x.abs();
    let (main, all) = main_engaged_fraction(p);
    println!("{label}: metric reduced rigid");
    println!(
        "  f_wing   {:.4} {:.4} rev/s",
        a.f_wing_rev_s, b.f_wing_rev_s
    );
    println!(
        "  θ_max    {:.3} {:.3} °",
        a.theta_coil_max_deg, b.theta_coil_max_deg
    );
    println!(
        "  θ_min    {:.3} {:.3} °",
        a.theta_coil_min_deg, b.theta_coil_min_deg
    );
    println!(
        "  engaged  {:.4} {:.4} (main engagements; {all:.4} with chatter)",
        a.engaged_fraction, main
    );
    println!("  ripple   {:.4} {:.4} %", a.ripple_pct, b.ripple_pct);
    println!("  t95      {:?} {:?} s", a.t95_s, b.t95_s);
    println!("  P_mech/heat/net/aero/loss  {:.4}/{:.4}/{:.4}/{:.4}/{:.4}  {:.4}/{:.4}/{:.4}/{:.4}/{:.4} mW",
        a.p_mech_mw, a.p_heat_mw, a.p_net_mw, a.p_aero_mw, a.p_loss_mw,
        b.p_mech_mw, b.p_heat_mw, b.p_net_mw, b.p_aero_mw, b.p_loss_mw);
    // 0.2 %: what is left of the shaft's inertia (it scales as ≈ I_shaft^1.2: 1.0 → 2.5 %,
    // 0.25 → 0.45 %, 0.05 → 0.06 %) plus the first-order explicit Lorentz and drag torques
    // (≈ 1e-4 at 800 steps per coil cycle).
    assert!(
        rel(a.f_wing_rev_s, b.f_wing_rev_s).abs() < 2e-3,
        "{label}: f_wing"
    );
    // 0.2°: the same shaft effect on the coil's stroke (≈ 0.12° at 0.05 mg·mm²).
    assert!(
        (a.theta_coil_max_deg - b.theta_coil_max_deg).abs() < 0.2,
        "{label}: θ_max"
    );
    assert!(
        (a.theta_coil_min_deg - b.theta_coil_min_deg).abs() < 0.2,
        "{label}: θ_min"
    );
    // 0.02 of a cycle on the main engagements (the reduced model's only kind); the chatter
    // between them is physics the massless shaft lacks (see main_engaged_fraction) and is
    // asserted to be present and small in torque, not in time.
    assert!(
        (a.engaged_fraction - main).abs() < 0.02,
        "{label}: engaged fraction"
    );
    assert!(
        all > main,
        "{label}: a shaft with inertia chatters on the ring"
    );
    // 0.1 percentage point of ripple: ripple is set by k_con·θ_con on I_wing, which agree.
    assert!((a.ripple_pct - b.ripple_pct).abs() < 0.1, "{label}: ripple");
    // 3 % on t95: spin-up is read from cycle means crossing 95 %, a slope-limited quantity.
    let (ta, tb) = (a.t95_s.unwrap(), b.t95_s.unwrap());
    assert!(rel(ta, tb).abs() < 0.03, "{label}: t95");
    // 0.5 % on each mean power: P_heat and P_net agree to < 0.1 %; P_mech = P_net − P_heat is
    // their small difference and carries both errors.
    for (n, x, y) in [
        ("P_mech", a.p_mech_mw, b.p_mech_mw),
        ("P_heat", a.p_heat_mw, b.p_heat_mw),
        ("P_net", a.p_net_mw, b.p_net_mw),
        ("P_aero", a.p_aero_mw, b.p_aero_mw),
        ("P_loss", a.p_loss_mw, b.p_loss_mw),
    ] {
        assert!(rel(x, y).abs() < 5e-3, "{label}: {n} {x} vs {y}");
    }
}

#[test]
fn rigid_free_coil_keeps_period_and_amplitude() {
    //! The coil rotor alone on the titanium spring (no drive, no ratchet) is a harmonic
    //! oscillator: period 2π√(I_coil/k_coil) within 0.1 %, amplitude kept within 0.1 % over 1000
    //! cycles (user-torque springs with one solver iteration are symplectic Euler, DESIGN §7).
    // The shaft from its shape: its slow steel-spring mode allows the 10 µs step.
    // Without the coil's share of the losses (a damper) the free coil keeps its energy.
    let robot = Robot::load(
        "calibrated",
        &[
            "rigid.shaft_inertia_mg_mm2=-1".into(),
            "losses.coil_power_mw=0".into(),
        ],
    )
    .unwrap();
    let l = &robot.laws;
    let period = l.titanium_spring.period(l.i_coil);
    let set = RigidSettings {
        duration_ms: 1001.0 * period,
        dt_ms: 0.01,
        clock: SampleClock::uniform(0.01),
        initial_coil_angle: 10f64.to_radians(),
        drive: false,
        ratchet: false,
    };
    let run = robot.run_rigid(&set, &mut |_| {}).unwrap();
    let s = &run.trace.samples;
    let mut ups = Vec::new();
    let mut peaks = Vec::new();
    for w in s.windows(3) {
        if w[0].theta_coil < 0.0 && w[1].theta_coil >= 0.0 {
            let u = w[0].theta_coil / (w[0].theta_coil - w[1].theta_coil);
            ups.push(w[0].t + u * (w[1].t - w[0].t));
        }
        let (a, b, c) = (w[0].theta_coil, w[1].theta_coil, w[2].theta_coil);
        if b > a && b >= c {
            // Parabolic refinement through the three samples around the peak.
            peaks.push(b + 0.125 * (a - c) * (a - c) / (2.0 * b - a - c));
        }
    }
    let measured = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    let drift = (peaks[peaks.len() - 1] - set.initial_coil_angle) / set.initial_coil_angle;
    println!(
        "period {measured:.6} ms vs {period:.6} ms; {} cycles; amplitude drift {drift:e}",
        ups.len() - 1
    );
    assert!(ups.len() >= 1000, "1000 cycles observed");
    // 0.1 %: symplectic Euler's frequency error is (ω·dt)²/24 ≈ 1e-5 at 415 steps per period.
    assert!((measured - period).abs() / period < 1e-3);
    // 0.1 %: a symplectic step keeps a modified energy exactly, so the amplitude cannot drift;
    // it deviates from the start by O((ω·dt)²) ≈ 1e-4 at most.
    assert!(drift.abs() < 1e-3);
    assert!(peaks.len() >= 1000);
}

#[test]
fn rigid_matches_reduced_on_the_calibrated_robot() {
    //! With a small shaft the rigid-body model is the reduced model (Eq. 10–13) built of bodies
    //! and a constraint: same f_wing, stroke, engagement, ripple, spin-up and powers.
    assert_agrees(calibrated(), "calibrated");
}

#[test]
fn rigid_matches_reduced_at_a_second_design_point() {
    //! Away from the preset — a lower drive (2.4 V) and a softer titanium spring than the
    //! calibrated one (990 vs 995 µN·m/rad): the wings spin up to ≈ 43 rev/s on a 4° shorter
    //! stroke, and the two models still agree as tightly.
    let p = pair(&["drive.voltage_v=2.4", "titanium_spring.stiffness=990"]);
    assert!(
        p.rigid.spun_up && p.rigid.f_wing_rev_s > 25.0,
        "it spins up"
    );
    assert_agrees(&p, "2.4 V, k_coil 990");
}

#[test]
fn table_iii_shaft_is_slower_than_the_massless_one() {
    //! With the Table III shaft (7 mg, a Ø2.8 mm cylinder: ½·7·1.4² = 6.86 mg·mm²) the shaft on
    //! the steel spring rings at 1/(2π√(6.86/150)) ≈ 745 Hz, only 3× f_coil, where §II-F requires
    //! ≫ 250 Hz for the spring to act quasi-statically. At each release the shaft leaves the ring
    //! at the ring's speed (≈ 1 rad/ms slower than the wings) and rings with ≈ Δω·√(I/k) ≈ 12° of
    //! swing: the ring then catches it early, on its backswing, and the steel spring's stroke and
    //! the wing's share of each cycle's work shrink. Measured: f_wing ≈ 9 % below the reduced
    //! model (43.4 vs 47.6 rev/s; 20 % with the earlier calibration's 6 mW on the flywheel), the
    //! coil's stroke ≈ 2° shorter. The reduced model set beside it is the paper's Eq. (13) with
    //! its massless shaft; carrying the same shaft, the reduced model agrees with the rigid one
    //! (tests/contact.rs, the reduced model carries Table III's shaft).
    // Its slow steel-spring mode allows the 10 µs step.
    let robot = Robot::load(
        "calibrated",
        &[
            "rigid.shaft_inertia_mg_mm2=-1".into(),
            "simulation.rigid_step_us=10".into(),
        ],
    )
    .unwrap();
    let run = robot
        .run_rigid(&robot.rigid_settings(), &mut |_| {})
        .unwrap();
    assert!((run.diagnostics.izz[1] - 6.86).abs() < 1e-9);
    let massless = Robot::load("calibrated", &[]).unwrap();
    let reduced = metrics(
        &massless,
        &massless
            .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
            .unwrap(),
    );
    let m = metrics(&robot, &run.trace);
    let drop = 1.0 - m.f_wing_rev_s / reduced.f_wing_rev_s;
    println!(
        "Table III shaft: f_wing {:.3} vs massless (reduced) {:.3} rev/s ({:.1} % lower); θ_max {:.2}° vs {:.2}°",
        m.f_wing_rev_s,
        reduced.f_wing_rev_s,
        100.0 * drop,
        m.theta_coil_max_deg,
        reduced.theta_coil_max_deg
    );
    // The measured 9 % with room either side: the claim is "markedly slower, still spinning".
    assert!(drop > 0.05 && drop < 0.3, "drop {drop}");
    assert!(m.theta_coil_max_deg < reduced.theta_coil_max_deg - 1.0);
}

#[test]
fn rigid_toothed_ratchet_approaches_ideal_with_more_teeth() {
    //! A toothed ratchet catches only where a beam meets a valley: after each free phase the ring
    //! must swing back to the next catch, up to one pitch 2π/n (n = lcm(beams, ring teeth); with
    //! the 10 beams and n ring teeth, n catches a turn), before it drives the shaft again. That
    //! lost stroke is a lost part of each cycle's work on the steel spring (plus an inelastic
    //! catch at non-zero relative speed), so f_wing falls as n falls; with 5 catches the 72°
    //! pitch exceeds the coil's whole stroke and the wings never start. As n grows the backlash
    //! vanishes and f_wing tends to the ideal clutch's.
    let ideal = {
        let robot = Robot::load("calibrated", &["simulation.duration_s=1".into()]).unwrap();
        metrics(
            &robot,
            &robot
                .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
                .unwrap(),
        )
        .f_wing_rev_s
    };
    let mut f = Vec::new();
    for n in [10u32, 20, 40, 80] {
        let robot = Robot::load(
            "calibrated",
            &[
                "simulation.duration_s=1".into(),
                "ratchet.kind=toothed".into(),
                format!("ratchet.ring_teeth={n}"),
            ],
        )
        .unwrap();
        let m = metrics(
            &robot,
            &robot
                .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
                .unwrap(),
        );
        println!(
            "{n:>3} catches a turn: f_wing {:.3} rev/s (ideal {ideal:.3})",
            m.f_wing_rev_s
        );
        f.push(m.f_wing_rev_s);
    }
    for w in f.windows(2) {
        assert!(w[1] > w[0], "more teeth, faster wings: {f:?}");
    }
    assert!(f[0] < 0.8 * ideal, "10 catches lose much: {f:?}");
    // Within 2 % of ideal at 80 catches (4.5° pitch, ≈ 8 % of the stroke's 60°; measured 1 %).
    assert!(
        (ideal - f[3]) / ideal < 0.02 && f[3] < ideal,
        "{f:?} vs {ideal}"
    );
}

#[test]
fn rigid_energy_ledger_closes() {
    //! Electrical energy in = heat + aero + losses + Δkinetic + Δspring over the steady window,
    //! within 0.5 %: what remains is the ratchet's inelastic catches and the symplectic step's
    //! bounded spring-energy error, both ≪ 0.5 % of the ≈ 23 mJ drawn.
    let p = calibrated();
    let l = &p.rigid.ledger;
    println!(
        "ledger {l:?}; ratchet absorbed {:.3} µJ in 2 s",
        p.run.diagnostics.e_ratchet_uj
    );
    assert!(l.e_in_uj > 1e4, "the window draws energy");
    assert!(l.residual_relative < 5e-3);
}

#[test]
fn rigid_spin_axis_stays_put() {
    //! Gravity along the spin axis, centres of mass on it and revolute joints: no body tilts
    //! (< 1e-9 rad) or leaves the axis (< 1e-6 mm) over 2 s.
    let d = calibrated().run.diagnostics;
    println!(
        "tilt {:e} rad, off-axis {:e} mm, axial {:e} mm",
        d.max_tilt_rad, d.max_off_axis_mm, d.max_axial_mm
    );
    assert!(d.max_tilt_rad < 1e-9);
    assert!(d.max_off_axis_mm < 1e-6);
    let robot = Robot::load("calibrated", &[]).unwrap();
    let set = robot.rigid_settings();
    assert_eq!(d.steps, (set.duration_ms / set.dt_ms).round() as u64);
}

#[test]
fn rigid_is_deterministic() {
    //! The same input gives the identical trace (every sample, bit for bit).
    let robot = Robot::load("calibrated", &["simulation.duration_s=0.2".into()]).unwrap();
    let a = robot
        .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
        .unwrap();
    let b = robot
        .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
        .unwrap();
    assert_eq!(a.samples.len(), b.samples.len());
    assert!(a.samples == b.samples);
}

#[test]
fn rigid_rejects_bad_input_before_running() {
    //! A step too large for the stiffest spring mode, or a toothless toothed ratchet, is a clear
    //! error naming the key, with exit code 2, before any step is taken.
    let robot = Robot::load("calibrated", &["simulation.rigid_step_us=20".into()]).unwrap();
    // "Before running": the run reports progress from its first step on; a refusal reports none.
    let mut progress_calls = 0;
    let set = robot.rigid_settings();
    let e = robot
        .run_rigid(&set, &mut |_| progress_calls += 1)
        .unwrap_err();
    assert_eq!(progress_calls, 0, "refused before running");
    let text = e.to_string();
    println!("{text}");
    assert!(matches!(e, RigidError::Invalid { .. }));
    assert!(text.contains("simulation.rigid_step_us") && text.contains("steel spring"));
    assert!(spinwing::InputError::is_input_error(&e));

    // The titanium spring limits the step too (shaft from its shape on a soft steel spring: the
    // steel mode is slow; without the coil's stop, whose contact mode is faster still).
    let slow = |more: &[&str]| {
        let mut o: Vec<String> = vec![
            "rigid.shaft_inertia_mg_mm2=-1".into(),
            "steel_spring.stiffness=1".into(),
            "simulation.rigid_step_us=500".into(),
        ];
        o.extend(more.iter().map(|s| s.to_string()));
        let robot = Robot::load("calibrated", &o).unwrap();
        robot
            .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
            .unwrap_err()
            .to_string()
    };
    let text = slow(&["structure.stop_stiffness=0"]);
    assert!(text.contains("titanium spring"), "{text}");
    // With the stop, its 5 kHz contact mode on the rotor is the one to resolve.
    let text = slow(&[]);
    assert!(text.contains("structure.stop_stiffness"), "{text}");

    let e = Robot::load(
        "calibrated",
        &["ratchet.kind=toothed".into(), "ratchet.ring_teeth=0".into()],
    )
    .unwrap_err();
    assert!(e.to_string().contains("ratchet.ring_teeth"), "{e}");
    assert!(spinwing::InputError::is_input_error(&e));
}

#[test]
fn both_models_stop_alike_when_the_coil_leaves_the_field_table() {
    //! A B(y) table that ends at 2 mm (28.6° on the 4 mm arm) is passed by the calibrated coil
    //! driven at 3.5 V (it swings to its 30° stop): both models stop with the one shared error,
    //! naming the key, exit code 2.
    let robot = Robot::load(
        "calibrated",
        &[
            "field_fit.table_half_range_mm=2.0".into(),
            "drive.voltage_v=3.5".into(),
            "simulation.duration_s=0.6".into(),
        ],
    )
    .unwrap();
    let reduced = robot
        .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
        .unwrap_err();
    let rigid = robot
        .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
        .unwrap_err();
    for (what, text) in [
        ("reduced", reduced.to_string()),
        ("rigid", rigid.to_string()),
    ] {
        println!("{what}: {text}");
        assert!(
            text.contains("field_fit.table_half_range_mm") && text.contains("±28.65°"),
            "{what}: {text}"
        );
    }
    use spinwing::reduced::ReducedError;
    use spinwing::robot::SimError;
    let (
        SimError::Reduced(ReducedError::CoilOutOfRange(a)),
        SimError::Rigid(RigidError::CoilOutOfRange(b)),
    ) = (&reduced, &rigid)
    else {
        panic!("both must be CoilOutOfRange: {reduced:?} / {rigid:?}");
    };
    // The same growing swing trips both, in the same or the next coil cycle: the swing grows by
    // a small fraction of a degree a cycle as it nears the table's end, so the models' 0.1 %
    // difference can move the crossing by one cycle.
    assert!(a.angle_deg.abs() > 28.6 && b.angle_deg.abs() > 28.6);
    let period = 2000.0 / robot.file.drive.frequency_hz;
    assert!(
        (a.t_ms - b.t_ms).abs() < 1.5 * period,
        "{} vs {} ms",
        a.t_ms,
        b.t_ms
    );
    assert!(spinwing::InputError::is_input_error(&reduced));
    assert!(spinwing::InputError::is_input_error(&rigid));
}

#[test]
fn a_toothed_ratchet_locks_the_wings_to_whole_catch_pitches_per_coil_cycle() {
    //! The mechanism's speed is quantised (issue "The contact ratchet is the robot the paper
    //! measured", README "Why the contact ratchet is slower"): a ratchet that can catch only
    //! every p = 2π/lcm(beams, teeth) lets each coil stroke advance the shaft by a whole number n
    //! of catch pitches, so where the coil's stroke and the flywheel's load allow, the wings
    //! lock to f_wing = n·p·f_coil/2π exactly, whatever the loads in detail. Here 10 beams on 20
    //! teeth (p = 18°) on Table III's shaft, driven as §III did at 505 Hz: the predicted lock
    //! n = 3 is 37.875 rev/s — 20 % below the ideal clutch's 47, which no lock of this pitch can
    //! give (n = 4 would be 50.5).
    let o: Vec<String> = [
        "ratchet.kind=toothed",
        "rigid.shaft_inertia_mg_mm2=-1",
        "simulation.rigid_step_us=5",
        "drive.frequency_hz=505",
        "titanium_spring.stiffness=1000",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let robot = Robot::load("calibrated", &o).unwrap();
    let t = robot
        .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
        .unwrap();
    let m = metrics(&robot, &t);
    let pitch_deg = 360.0 / f64::from(robot.geometry.catches_per_turn());
    assert_eq!(pitch_deg, 18.0);
    let f_coil = 0.5 * robot.file.drive.frequency_hz;
    let lock = 3.0 * pitch_deg / 360.0 * f_coil;
    // A lock holds the mean speed to the cycle: 2e-4 covers the window's edges (100 cycles,
    // one 0.1 ms sample of 4 ms at each end, sampled angles).
    assert!(
        (m.f_wing_rev_s - lock).abs() < 2e-4 * lock,
        "f_wing {} against the lock {lock}",
        m.f_wing_rev_s
    );
    assert!(m.steady_state.steady);
}

#[test]
fn a_run_that_never_reaches_the_stop_is_the_run_without_one() {
    //! The coil's stop acts only past ±30°: a drive too weak to swing the coil there (2.2 V,
    //! θ_coil within ±26°) gives every channel bit for bit as with no stop at all
    //! (`structure.stop_stiffness = 0`), in both models (the stop's events are located but never
    //! fire; its rigid mode does not shorten the step).
    for model in [
        spinwing::trace::ModelKind::Reduced,
        spinwing::trace::ModelKind::Rigid,
    ] {
        let run = |stop: &str| {
            let r = Robot::load(
                "calibrated",
                &[
                    "drive.voltage_v=2.2".into(),
                    "simulation.duration_s=1".into(),
                    format!("structure.stop_stiffness={stop}"),
                ],
            )
            .unwrap();
            r.simulate(model, &mut |_| {}).unwrap()
        };
        let (with, without) = (run("4e5"), run("0"));
        assert!(with
            .samples
            .iter()
            .all(|s| s.stop_torque == 0.0 && s.stop_hits == 0.0));
        let m = metrics(&Robot::load("calibrated", &[]).unwrap(), &with);
        assert!(
            m.theta_coil_min_deg > -28.0,
            "{model:?}: θ_min {}",
            m.theta_coil_min_deg
        );
        assert!(with.samples == without.samples, "{model:?}");
    }
}
