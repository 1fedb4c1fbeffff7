//! The reduced model (Eq. 10–13) against the paper's §II-F results.

use spinwing::robot::Robot;
use spinwing::trace::Metrics;

fn run(robot: &str, set: &[&str]) -> Metrics {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let r = Robot::load(robot, &set).unwrap();
    let t = r
        .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
        .unwrap();
    t.metrics(
        r.file.simulation.steady_cycles,
        r.file.structure.max_coil_angle_deg,
    )
}

#[test]
fn calibrated_robot_reproduces_section_ii_f() {
    //! 2 s from θ_coil(0) = 0.1° at §III's 505 Hz drive: coil locked at the drive (±0.05 Hz);
    //! f_wing 47 ± 1 rev/s (§III); ripple ±1.0–2.5 % (the paper's ±2 %: with half the losses on
    //! the coil the free wheel slows less, ±1.3 %); engaged 0.50–0.70 of a cycle; θ_coil,max
    //! 26 ± 1.5° (§III) with |θ_min| larger by 1–5° (the paper's asymmetry, §II-F) and the coil
    //! never on its 30° stop; lift ≥ 1.35 mN (§III); 2.2–2.8 g/W; the ledger closes within
    //! 0.1 % over the steady window (the integrator's error, nothing physical).
    let m = run("calibrated", &[]);
    assert!(
        (m.coil_frequency_hz - 252.5).abs() < 0.05,
        "f_coil {}",
        m.coil_frequency_hz
    );
    assert!(m.phase_locked, "phase spread {}", m.coil_phase_spread_deg);
    assert!(
        (m.f_wing_rev_s - 47.0).abs() < 1.0,
        "f_wing {}",
        m.f_wing_rev_s
    );
    assert!(
        (1.0..=2.5).contains(&m.ripple_pct),
        "ripple {}",
        m.ripple_pct
    );
    assert!(
        (0.50..=0.70).contains(&m.engaged_fraction),
        "engaged {}",
        m.engaged_fraction
    );
    assert!(
        (24.5..=27.5).contains(&m.theta_coil_max_deg),
        "θ_max {}",
        m.theta_coil_max_deg
    );
    assert!(!m.coil_hits_stop && m.stop_hits_per_s == 0.0);
    assert!(
        m.theta_coil_min_deg > -30.0,
        "θ_min {}",
        m.theta_coil_min_deg
    );
    let asym = m.theta_coil_min_deg.abs() - m.theta_coil_max_deg;
    assert!((1.0..=5.0).contains(&asym), "asymmetry {asym}");
    assert!(m.lift_mn >= 1.35, "lift {}", m.lift_mn);
    assert!(
        (2.2..=2.8).contains(&m.lift_to_power_g_per_w),
        "g/W {}",
        m.lift_to_power_g_per_w
    );
    assert!(m.ledger.residual_relative < 1e-3, "ledger {:?}", m.ledger);
    // Power balance at steady state: P_mech = P_aero + P_loss (+ nothing stored over whole cycles).
    let balance = (m.p_mech_mw - m.p_aero_mw - m.p_loss_mw).abs() / m.p_mech_mw;
    assert!(
        balance < 1e-3,
        "P_mech {} vs aero {} + loss {}",
        m.p_mech_mw,
        m.p_aero_mw,
        m.p_loss_mw
    );
    let t95 = m.t95_s.expect("spins up");
    assert!(t95 > 0.1 && t95 < 1.0, "t95 {t95}");
}

#[test]
fn printed_robot_does_not_spin_up() {
    //! With the paper's numbers as printed (k_coil = 1100) our model, like the independent check of
    //! DESIGN.md §7, does not spin the wings: the steel spring's load lifts the coil's loaded
    //! resonance to ≈ 266 Hz (measured here from the coil's zero crossings) and the open-loop
    //! 250 Hz drive cannot pump it, so the coil stays within a fraction of a degree.
    let m = run("printed", &[]);
    assert!(!m.spun_up);
    assert!(m.f_wing_rev_s.abs() < 0.01, "f_wing {}", m.f_wing_rev_s);
    assert!(m.theta_coil_max_deg < 1.0, "θ_max {}", m.theta_coil_max_deg);
    assert!(!m.phase_locked);
    assert!(
        (m.coil_frequency_hz - 266.0).abs() < 3.0,
        "loaded resonance {}",
        m.coil_frequency_hz
    );
    assert!(m.t95_s.is_none());
    // Driving at the loaded resonance instead spins it up (DESIGN.md §7: ≈ 267 Hz with 1100) —
    // the paper's model, without the coil's stop (Eq. 10): its coil swings to ≈ 33°.
    let m = run(
        "printed",
        &["drive.frequency_hz=534", "structure.stop_stiffness=0"],
    );
    assert!(
        m.spun_up && (m.f_wing_rev_s - 47.3).abs() < 1.0,
        "f_wing at 267 Hz {}",
        m.f_wing_rev_s
    );
}

#[test]
fn tolerance_convergence() {
    //! Tightening the integrator tolerance tenfold changes steady f_wing by < 0.01 %.
    let base = run("calibrated", &[]);
    let tight = run("calibrated", &["simulation.rtol=1e-7"]);
    let d = (tight.f_wing_rev_s - base.f_wing_rev_s).abs() / base.f_wing_rev_s;
    assert!(d < 1e-4, "Δf_wing {d}");
}

#[test]
fn theta_con_never_negative_and_engagement_follows_eq_13() {
    //! Eq. (13): θ_con ≥ 0 always, θ_con = 0 whenever the ratchet is free, and the ring never runs
    //! ahead of the shaft while free.
    let r = Robot::load("calibrated", &["simulation.duration_s=0.5".into()]).unwrap();
    let t = r
        .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
        .unwrap();
    for s in &t.samples {
        assert!(s.theta_con >= 0.0, "θ_con {} at {}", s.theta_con, s.t);
        if s.engaged == 0.0 {
            assert_eq!(s.theta_con, 0.0);
            assert!(
                s.omega_coil <= s.omega_wing + 1e-9,
                "free but ring faster at {}",
                s.t
            );
        }
        assert!(s.omega_wing >= 0.0);
    }
}

#[test]
fn from_exact_rest_nothing_moves() {
    //! B(0) = 0 (the coupling is odd): a coil at exactly θ = 0 feels no force, so nothing moves.
    let m = run(
        "calibrated",
        &[
            "simulation.initial_coil_angle_deg=0.0",
            "simulation.duration_s=0.2",
        ],
    );
    assert_eq!(m.theta_coil_max_deg, 0.0);
    assert_eq!(m.f_wing_rev_s, 0.0);
}

#[test]
fn determinism() {
    //! Same input, identical trace (bit for bit).
    let r = Robot::load("calibrated", &["simulation.duration_s=0.3".into()]).unwrap();
    let a = r
        .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
        .unwrap();
    let b = r
        .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
        .unwrap();
    assert_eq!(a.samples, b.samples);
}
