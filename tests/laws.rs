//! The shared laws against the paper's own numbers (§II-A, §II-B, §II-D).

use spinwing::robot::Robot;
use spinwing::units::rad_per_ms_from_rev_per_s;

fn robot() -> Robot {
    Robot::load("calibrated", &[]).unwrap()
}

/// Relative difference.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn aero_matches_paper_at_47_rev_s() {
    //! Eq. (1)–(4) at f_wing = 47 rev/s: F_L 1.40 mN, F_D 1.04 mN, P_aero 2.81 mW (±1 %; the paper
    //! prints them rounded to 1.4 / 1.0 / 2.8, the ±1 % targets are the unrounded values).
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
    // Eq. (12): b·ω² = p̂R·F_D, and DESIGN.md §7's 109.3 µN·m·ms².
    assert!(
        rel(
            l.aero.b * w * w,
            l.aero.pressure_radius * l.aero.drag_force(w)
        ) < 1e-12
    );
    assert!(rel(l.aero.b, 109.3) < 0.001, "b {}", l.aero.b);
}

#[test]
fn flywheel_kinetic_energy_is_233_uj() {
    //! §II-D: E_kinetic = ½·I_wing·(2π·47)² = 233 µJ (±1 µJ).
    let l = robot().laws;
    let w = rad_per_ms_from_rev_per_s(47.0);
    let e = 0.5 * l.i_wing * w * w;
    assert!((e - 233.0).abs() < 1.0, "E_kinetic {e}");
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
    //! B(y) gives all three together for a square drive, DESIGN.md §7).
    let r = robot();
    let p = r.laws.prescribed;
    assert!(rel(p.p_mech, 8.80) < 0.005, "P_mech {}", p.p_mech);
    assert!((48.0..=52.0).contains(&p.p_heat), "P_heat {}", p.p_heat);
    assert!((57.0..=61.0).contains(&p.p_net), "P_net {}", p.p_net);
    // The fitted factor: ≈ 0.89 by the independent check (±2 %: a different quadrature).
    let s = r.laws.actuator.coupling.scale();
    assert!(rel(s, 0.89) < 0.02, "scale {s}");
    // Eq. (9): P_net = P_mech + P_heat.
    assert!(rel(p.p_net, p.p_mech + p.p_heat) < 1e-12);
}

#[test]
fn loss_torque_drains_6_mw_at_47_rev_s_and_sticks_at_rest() {
    //! §II-B/§II-F: τ_losses drains 6 mW at 47 rev/s; at rest it holds the wheel against any
    //! smaller torque instead of spinning it backwards.
    let l = robot().laws;
    let w = rad_per_ms_from_rev_per_s(47.0);
    assert!(rel(l.losses.power(w), 6.0) < 1e-12);
    assert!(l.losses.sticks(0.99 * l.losses.torque));
    assert!(!l.losses.sticks(1.01 * l.losses.torque));
    assert_eq!(l.losses.moving_torque(0.0), 0.0);
    assert!(l.losses.moving_torque(w) < 0.0);
}

#[test]
fn ratchet_law_is_one_way() {
    //! Eq. (13): θ_con evolves iff θ_con > 0 or ω_coil > ω_wing.
    use spinwing::laws::RatchetState;
    assert_eq!(RatchetState::from_law(0.0, 0.3, 0.2), RatchetState::Engaged);
    assert_eq!(RatchetState::from_law(0.0, 0.1, 0.2), RatchetState::Free);
    assert_eq!(
        RatchetState::from_law(0.01, 0.1, 0.2),
        RatchetState::Engaged
    );
    assert_eq!(RatchetState::Free.theta_con_rate(0.5, 0.2), 0.0);
    assert!((RatchetState::Engaged.theta_con_rate(0.5, 0.2) - 0.3).abs() < 1e-15);
}
