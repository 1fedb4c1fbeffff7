//! The shared laws against the paper's own numbers (§II-A, §II-B, §II-D) and against what the
//! models do with them: each test compares with a number the code did not produce (the paper's,
//! an independent computation, or a relation between two channels the models integrate apart).

use spinwing::robot::Robot;
use spinwing::trace::{ModelKind, Trace};
use spinwing::units::rad_per_ms_from_rev_per_s;

fn robot() -> Robot {
    Robot::load("calibrated", &[]).unwrap()
}

/// Relative difference.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn reduced(r: &Robot) -> Trace {
    r.simulate(ModelKind::Reduced, &mut |_| {}).unwrap()
}

#[test]
fn aero_matches_paper_at_47_rev_s() {
    //! Eq. (1)–(4) at f_wing = 47 rev/s: F_L 1.40 mN, F_D 1.04 mN, P_aero 2.81 mW (±1 %; the paper
    //! prints them rounded to 1.4 / 1.0 / 2.8, the ±1 % targets are the unrounded values), and the
    //! drag factor of Eq. (12) is DESIGN.md §7's independently computed 109.3 µN·m·ms².
    let l = robot().laws;
    let w = rad_per_ms_from_rev_per_s(47.0);
    assert!(rel(l.aero.lift(w), 1.40) < 0.01, "F_L {}", l.aero.lift(w));
    assert!(
        rel(l.aero.drag_force(w), 1.04) < 0.01,
        "F_D {}",
        l.aero.drag_force(w)
    );
    assert!(
        rel(l.aero.power(w), 2.81) < 0.01,
        "P_aero {}",
        l.aero.power(w)
    );
    assert!(rel(l.aero.b, 109.3) < 0.001, "b {}", l.aero.b);
}

#[test]
fn flywheel_stores_233_uj_at_47_rev_s() {
    //! §II-D: ½·I_wing·(2π·47 rev/s)² = 233 µJ. The reduced model's kinetic-energy channel, read
    //! at steady state where the coil turns round (ω_coil ≈ 0, so all of it is the wings'), scaled
    //! from the model's own wing speed to 47 rev/s, gives the paper's number (±1 µJ of rounding;
    //! the channel is the model's, not this test's arithmetic).
    let r = robot();
    let t = reduced(&r);
    let s = t
        .samples
        .iter()
        .filter(|s| s.t > 1500.0)
        .min_by(|a, b| a.omega_coil.abs().total_cmp(&b.omega_coil.abs()))
        .unwrap();
    let coil = 0.5 * r.laws.i_coil * s.omega_coil * s.omega_coil;
    let f = spinwing::units::rev_per_s_from_rad_per_ms(s.omega_wing);
    let e47 = (s.e_kinetic - coil) * (47.0 / f).powi(2);
    assert!(coil < 1e-3 * s.e_kinetic, "the coil is turning round");
    assert!((e47 - 233.0).abs() < 1.0, "E_kinetic at 47 rev/s: {e47} µJ");
}

#[test]
fn coupling_from_geometry_matches_the_independent_check() {
    //! DESIGN.md §7: with B_r = 1.45 T and the true winding, κ(y) is odd, peaks at 0.369 N/A at
    //! |y| = 1.00 mm, with slope 772 N/(A·m) at y = 0 (an independent computation). ±1 % for the
    //! peak (quadrature and table spacing), ±0.02 mm for where (two table steps).
    let r = Robot::load("calibrated", &["field_fit.b_scale=1.0".into()]).unwrap();
    let k = &r.laws.actuator.coupling;
    let (y_peak, peak) = k.peak();
    assert!(rel(peak, 0.369) < 0.01, "peak {peak}");
    assert!((y_peak - 1.0).abs() < 0.02, "at {y_peak}");
    for y in [0.1, 0.5, 1.3, 2.0, 3.0] {
        assert!(
            (k.eval(y) + k.eval(-y)).abs() < 1e-9 * peak,
            "κ not odd at {y}"
        );
    }
    assert!(k.eval(0.0).abs() < 1e-12, "B(0) must be 0");
    let slope = (k.eval(1e-3) - k.eval(-1e-3)) / 2e-3 * 1000.0; // N/A per mm → N/(A·m)
    assert!(rel(slope, 772.0) < 0.01, "slope {slope}");
}

#[test]
fn prescribed_kinematics_after_calibration() {
    //! §II-B: y = 1.8 mm·sin 2π·250t, ±2.75 V: after fitting the one B scale, P_mech = 8.80 mW
    //! (±0.5 %), and P_heat, P_net come out near the paper's 51 and 59.8 mW (48–52, 57–61: no
    //! B(y) gives all three together for a square drive, DESIGN.md §7); the fitted factor is the
    //! independent check's ≈ 0.89 (±2 %: a different quadrature). The printed robot fits §II-B's
    //! 8.8 mW (the calibrated one's target is 9.3, README "Calibration").
    let r = Robot::load("printed", &[]).unwrap();
    let p = r.laws.prescribed;
    assert!(rel(p.p_mech, 8.80) < 0.005, "P_mech {}", p.p_mech);
    assert!((48.0..=52.0).contains(&p.p_heat), "P_heat {}", p.p_heat);
    assert!((57.0..=61.0).contains(&p.p_net), "P_net {}", p.p_net);
    let s = r.laws.actuator.coupling.scale();
    assert!(rel(s, 0.89) < 0.02, "scale {s}");
}

#[test]
fn the_loss_torque_drains_6_mw_at_47_rev_s() {
    //! §II-B/§II-F: τ_losses drains 6 mW at 47 rev/s, so a constant torque drains 6·f/47 mW at the
    //! model's steady mean speed f. The loss power is the model's integrated loss energy over the
    //! steady window; the speed comes from the wing angle advanced. ±1e-6: the two are integrated
    //! by different quadratures of the same step. All 6 mW on the flywheel here (Eq. 11 as
    //! printed; the calibrated robot puts half on the coil, checked below).
    let r = Robot::load(
        "calibrated",
        &["losses.power_mw=6".into(), "losses.coil_power_mw=0".into()],
    )
    .unwrap();
    let m = r.metrics(&reduced(&r)).unwrap();
    let expected = 6.0 * m.f_wing_rev_s / 47.0;
    assert!(
        rel(m.p_loss_mw, expected) < 1e-6,
        "P_loss {} vs {expected}",
        m.p_loss_mw
    );
}

#[test]
fn the_stick_rule_holds_the_wings_of_a_robot_that_does_not_spin() {
    //! The printed robot's coil stays near its 0.1° start (README "Calibration"): the steel
    //! spring never pushes the wings harder than τ_losses. Both models' shared stick rule must
    //! then hold them at exactly zero speed; without it, the constant loss torque would drive
    //! them backwards.
    let r = Robot::load("printed", &["simulation.duration_s=0.3".into()]).unwrap();
    for model in [ModelKind::Reduced, ModelKind::Rigid] {
        let t = r.simulate(model, &mut |_| {}).unwrap();
        let worst = t
            .samples
            .iter()
            .map(|s| s.omega_wing.abs())
            .fold(0.0, f64::max);
        let theta = t.samples.last().unwrap().theta_wing;
        println!("{model}: |ω_wing| ≤ {worst:e} rad/ms, θ_wing(end) = {theta:e} rad");
        assert_eq!(worst, 0.0, "{model}: the wings moved");
    }
}

#[test]
fn the_reduced_model_obeys_the_ratchet_law() {
    //! Eq. (13) as an invariant of the reduced model's trace: θ_con is never negative; while the
    //! ratchet is free, θ_con = 0 and the coil runs no faster than the wings (it would catch
    //! them); while it is engaged, θ_con grows at ω_coil − ω_wing (checked by finite differences
    //! of the sampled θ_con against the sampled speeds, to the trapezoid rule's error bound).
    let r = Robot::load("calibrated", &["simulation.duration_s=0.6".into()]).unwrap();
    let t = reduced(&r);
    let mut engaged_pairs = 0;
    for w in t.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        assert!(a.theta_con >= 0.0, "θ_con < 0 at {} ms", a.t);
        if a.engaged == 0.0 {
            assert_eq!(a.theta_con, 0.0, "free with θ_con ≠ 0 at {} ms", a.t);
            assert!(
                a.omega_coil <= a.omega_wing + 1e-9,
                "free while the coil overtakes the wings at {} ms",
                a.t
            );
        }
        if a.engaged == 1.0 && b.engaged == 1.0 {
            let dt = b.t - a.t;
            let rate = (b.theta_con - a.theta_con) / dt;
            let law = 0.5 * ((a.omega_coil - a.omega_wing) + (b.omega_coil - b.omega_wing));
            // The trapezoid rule's error: Δt²/12 of the second derivative of the relative speed,
            // the coil's jerk, at most A·ω³ = 0.52 rad·(2π·0.25 /ms)³ ≈ 2.0 rad/ms³ for a 30°
            // swing at 250 Hz (the wings' speed is nearly constant); margin ×2.
            let jerk = 30f64.to_radians() * (std::f64::consts::TAU * 0.25).powi(3);
            assert!(
                (rate - law).abs() < 2.0 * dt * dt / 12.0 * jerk + 1e-9,
                "θ̇_con {rate} vs ω_coil − ω_wing {law} at {} ms",
                a.t
            );
            engaged_pairs += 1;
        }
    }
    assert!(engaged_pairs > 1000, "only {engaged_pairs} engaged samples");
}

#[test]
fn the_coils_share_of_the_losses_drains_its_power_on_the_section_ii_b_swing() {
    //! `losses.coil_power_mw` is viscous damping sized so that the prescribed motion of §II-B
    //! (±1.8 mm at 250 Hz) loses exactly that power: checked here by a quadrature of c·ω² over
    //! that motion written out in the test (independent of the law's closed form), and in a
    //! calibrated run by the ledger's loss line: flywheel τ·ω̄ plus the coil's c·⟨ω_coil²⟩
    //! from the trace's samples (1 % covers the trapezoidal sum at 40 samples a cycle).
    let r = robot();
    let c = r.laws.losses.coil_damping;
    let amp = r.file.field_fit.y_max_mm / r.file.coil.arm_radius_mm;
    let w = std::f64::consts::TAU * r.file.field_fit.coil_frequency_hz / 1000.0;
    let n = 10_000;
    let mean: f64 = (0..n)
        .map(|i| {
            let om = amp * w * (std::f64::consts::TAU * i as f64 / n as f64).cos();
            c * om * om
        })
        .sum::<f64>()
        / n as f64;
    assert!(rel(mean, r.file.losses.coil_power_mw) < 1e-9, "{mean}");
    let t = reduced(&r);
    let m = r.metrics(&t).unwrap();
    let s = &t.samples;
    let i0 = s.partition_point(|x| x.t < 1000.0 * m.window_start_s);
    let mut coil = 0.0;
    for p in s[i0..].windows(2) {
        let (a, b) = (p[0].omega_coil, p[1].omega_coil);
        coil += 0.5 * c * (a * a + b * b) * (p[1].t - p[0].t);
    }
    let coil = coil / (s[s.len() - 1].t - s[i0].t);
    let fly = r.file.losses.power_mw * m.f_wing_rev_s / r.file.losses.reference_speed_rev_s;
    assert!(
        rel(m.p_loss_mw, fly + coil) < 0.01,
        "P_loss {} vs {fly} + {coil}",
        m.p_loss_mw
    );
}
