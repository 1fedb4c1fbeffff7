//! `spinwing hover` (the issue "Untethered", item 5, for the one rotor there is): the free robot
//! held at a height by its drive voltage alone. These tests hold that the cascade holds the
//! height it is asked for with the lift it needs, that its feed-forward is the lift law's, that
//! a robot that cannot hover runs and says why, and that bad gains are refused before any work.

use spinwing::robot::Robot;
use std::process::Command;

fn spinwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_spinwing"))
}

/// The robot with its base held in yaw (the coil's reaction taken up, README "Let go") is held
/// at the default 40 mm: it leaves the table, settles inside the band and stays there, with the
/// lift equal to its weight and the wings at the lift law's hover speed.
#[test]
fn the_cascade_holds_the_held_robot_at_its_height() {
    let robot = Robot::load(
        "calibrated",
        &[
            "flight.mode=free".into(),
            "flight.base_yaw_inertia_mg_mm2=1e7".into(),
            "simulation.duration_s=5".into(),
        ],
    )
    .unwrap();
    let run = spinwing::sim::hover::hold_height(&robot, &mut |_| {}).unwrap();
    let s = run.summary;
    let k = &robot.file.hover;
    // From rest the wings spin up for ≈ 0.2 s before the lift passes the weight (the flight
    // study's liftoff at 2.75 V is 0.211 s; the loop starts at its voltage limit).
    let liftoff = s.liftoff_s.expect("lifts off");
    assert!(liftoff > 0.05 && liftoff < 0.6, "{s:?}");
    let settle = s.settle_s.expect("settles");
    assert!(settle < 4.5, "{s:?}");
    assert!(
        (s.final_height_mm - k.target_height_mm).abs() < k.band_mm,
        "{s:?}"
    );
    assert!(s.final_error_rms_mm < k.band_mm, "{s:?}");
    // Holding a height is lift = weight on average: the last tenth's lift/weight is 1 within
    // the ratchet's ripple of the lift (≈ 1 % at 250 Hz, averaged over 50 updates).
    let tail = &run.rows[run.rows.len() * 9 / 10..];
    let ltw = tail.iter().map(|r| r.lift_to_weight).sum::<f64>() / tail.len() as f64;
    assert!((ltw - 1.0).abs() < 0.01, "lift/weight {ltw}");
    // The wings turn at the law's hover speed, less what the ground factor at 2 R (1.016:
    // 0.8 % of speed) and the body's yaw against them take off (within 3 %).
    assert!(
        (s.final_f_wing_rev_s / s.hover_f_wing_rev_s - 1.0).abs() < 0.03,
        "{s:?}"
    );
    // Within the voltage the loop may use, and not pinned at a limit once held.
    assert!(s.final_voltage_v > k.voltage_min_v && s.final_voltage_v < k.voltage_max_v);
    assert!(tail
        .iter()
        .all(|r| r.voltage_v > k.voltage_min_v && r.voltage_v < k.voltage_max_v));
    // One rotor has no yaw authority: the body turns against the wings' drag.
    assert!(s.final_yaw_rate_rev_s < 0.0, "{s:?}");
}

/// The feed-forward is the lift law's: at f_h Eq. (1)'s lift is the weight, and τ is the
/// flywheel's inertia over the drag torque's slope there.
#[test]
fn the_hover_point_is_the_lift_laws() {
    let robot = Robot::load("calibrated", &["flight.mode=free".into()]).unwrap();
    let weight = 1.33; // mN, any weight
    let (f_h, tau) = spinwing::sim::hover::hover_point(&robot, weight);
    let omega = f_h * 2.0 * std::f64::consts::PI / 1000.0;
    let aero = &robot.laws.aero;
    assert!((aero.lift(omega) / weight - 1.0).abs() < 1e-12);
    let slope = (aero.drag_torque(omega * (1.0 + 1e-6)) - aero.drag_torque(omega * (1.0 - 1e-6)))
        / (2e-6 * omega);
    assert!((tau * 1000.0 * slope / robot.laws.i_wing - 1.0).abs() < 1e-6);
}

/// A robot that cannot hover runs and says why (exit 0, a warning naming the limit): the
/// driver's ceiling below the voltage that carries the weight.
#[test]
fn a_robot_that_cannot_hover_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("low");
    let o = spinwing()
        .args(["hover", "--duration", "0.6"])
        .args(["--set", "flight.base_yaw_inertia_mg_mm2=1e7"])
        .args(["--set", "hover.voltage_max_v=2"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stdout.contains("liftoff       never"), "{stdout}");
    assert!(
        stderr.contains("never left the table") && stderr.contains("hover.voltage_max_v = 2 V"),
        "{stderr}"
    );
    for f in [
        "hover.csv",
        "hover.png",
        "hover.svg",
        "flight.csv",
        "metrics.json",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("hover.csv")).unwrap();
    assert!(
        csv.contains("t_s,height_mm,target_mm,reference_mm,climb_m_per_s"),
        "{csv:.400}"
    );
}

/// Bad gains, a target outside the arena, a voltage range upside down: exit 2 naming the key,
/// nothing written.
#[test]
fn bad_hover_keys_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    for (set, key) in [
        (
            "hover.natural_frequency_hz=nan",
            "hover.natural_frequency_hz",
        ),
        ("hover.damping_ratio=inf", "hover.damping_ratio"),
        ("hover.kp_v_per_rev_s=-1", "hover.kp_v_per_rev_s"),
        ("hover.target_height_mm=5000", "hover.target_height_mm"),
        ("hover.voltage_max_v=-1", "hover.voltage_max_v"),
        ("hover.period_cycles=0", "hover.period_cycles"),
        ("hover.gain=1", "hover.gain"),
    ] {
        let out = dir.path().join("refused");
        let o = spinwing()
            .args(["hover", "--duration", "0.2", "--set", set])
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{set}: {stderr}");
        assert!(stderr.contains(key), "{set}: {stderr}");
        assert!(!out.exists(), "{set} wrote {}", out.display());
    }
}
