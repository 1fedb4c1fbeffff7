//! The robot let go (the issue "Untethered"): `[flight] mode = "free"` in the rigid model — the
//! support base a free body on a table, rising and yawing. Clamped runs are untouched (the
//! byte-identity of every clamped output was checked against the build before it); these
//! tests hold what the free body does and how it refuses what it cannot do.

use spinwing::robot::Robot;
use spinwing::trace::ModelKind;
use std::process::Command;

fn spinwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_spinwing"))
}

fn free(extra: &[&str]) -> (Robot, spinwing::trace::Trace, spinwing::trace::Metrics) {
    let mut o: Vec<String> = vec!["flight.mode=free".into()];
    o.extend(extra.iter().map(|s| s.to_string()));
    let robot = Robot::load("calibrated", &o).unwrap();
    let trace = robot.simulate(ModelKind::Rigid, &mut |_| {}).unwrap();
    let m = robot.metrics(&trace).unwrap();
    (robot, trace, m)
}

/// A `[flight]` table that says "clamped" (with its other keys changed) is the clamped robot:
/// the same trace to the last bit.
#[test]
fn clamped_is_the_robot_without_the_table() {
    let run = |o: &[&str]| {
        let o: Vec<String> = o.iter().map(|s| s.to_string()).collect();
        let r = Robot::load("calibrated", &o).unwrap();
        r.simulate(ModelKind::Rigid, &mut |_| {}).unwrap()
    };
    let plain = run(&["simulation.duration_s=0.05"]);
    let clamped = run(&[
        "simulation.duration_s=0.05",
        "flight.mode=clamped",
        "flight.table_friction=0.9",
        "flight.base_yaw_inertia_mg_mm2=1e6",
        "flight.ground_effect=false",
    ]);
    assert!(clamped.flight.is_none());
    assert_eq!(plain.samples.len(), clamped.samples.len());
    for (a, b) in plain.samples.iter().zip(&clamped.samples) {
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
    }
}

/// With its base held in yaw (a yaw inertia far above the coil's), the free robot spins up as
/// clamped, its lift passes its 133 mg weight (Table III) in ground effect, and it lifts off and
/// climbs; the energy ledger, now with the body's rise and its kinetic and potential energy,
/// still closes.
#[test]
fn a_base_held_in_yaw_lifts_off_and_climbs() {
    let (_, trace, m) = free(&[
        "flight.base_yaw_inertia_mg_mm2=1e7",
        "simulation.duration_s=0.5",
    ]);
    let f = m.flight.expect("a free run has flight metrics");
    let samples = trace.flight.as_ref().unwrap();
    assert_eq!(samples.len(), trace.samples.len());
    // Table III: 133 mg.
    let weight_mg = spinwing::units::milligrams_force_from_mn(samples[0].weight_mn);
    assert!((weight_mg - 133.0).abs() < 1e-6, "{weight_mg}");
    // Lift grows as f_wing², so it passes the weight well into the flywheel's spin-up (t95
    // ≈ 0.3 s clamped; measured 0.211 s) and not in its first 50 ms, when the wings have barely
    // started: a band that holds the physics, not the digits.
    let t = f.liftoff_s.expect("it lifts off");
    assert!(t > 0.05 && t < 0.4, "liftoff at {t} s");
    assert!(
        f.max_lift_to_weight > 1.0 && f.final_height_mm > 1.0,
        "{f:?}"
    );
    // On the table before liftoff: the table (a joint limit) holds the base to within a few
    // nanometres of its top under the coil's vibration.
    let before = samples.iter().filter(|s| s.t_ms < 1000.0 * t - 1.0);
    assert!(before
        .clone()
        .all(|s| s.on_table == 1.0 && s.height_mm.abs() < 1e-5));
    // Ground effect: 4/3 on the table (the rotor within half a radius of it), less as it rises.
    assert!((samples[1].ground_factor - 4.0 / 3.0).abs() < 1e-12);
    assert!(samples.last().unwrap().ground_factor < samples[1].ground_factor);
    // The clamped rigid ledgers close to 3–9e-5 of the input with this step (README, "The
    // rigid-body model"); the free body's booking must not open it further (measured 1.4e-5).
    assert!(
        m.ledger.residual_relative.abs() < 1e-4,
        "ledger residual {} of the input",
        m.ledger.residual_relative
    );
}

/// The robot as the paper built it, let go on the table: the coil's reaction turns the base
/// (its 24 mg magnet 4 mm out gives it about the coil's yaw inertia), the coil's resonance
/// moves off the drive, the wings do not spin up, and the warning says why with the numbers.
#[test]
fn the_paper_base_turns_with_the_coil_and_says_why() {
    let (_, _, m) = free(&["simulation.duration_s=0.5"]);
    assert!(!m.spun_up, "f_wing {}", m.f_wing_rev_s);
    // Clamped, the coil swings to ≈ 25°; detuned by the recoiling base it stays a few degrees
    // (measured 2.5°), and the base yaws at up to ≈ 5 rev/s.
    assert!(
        m.theta_coil_abs_max_deg < 10.0,
        "{}",
        m.theta_coil_abs_max_deg
    );
    let f = m.flight.unwrap();
    assert!(
        f.liftoff_s.is_none() && f.max_abs_yaw_rate_rev_s > 0.1,
        "{f:?}"
    );
    assert!(
        m.warnings[0].contains("the free base turns with the coil's reaction")
            && m.warnings[0].contains("flight.base_yaw_inertia_mg_mm2"),
        "{:?}",
        m.warnings
    );
}

/// The CLI writes flight.csv beside trace.csv and prints the liftoff; what the free body cannot
/// do is refused with the key, exit 2 and nothing written.
#[test]
fn the_cli_writes_flight_csv_and_refuses_what_it_cannot_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("free");
    let o = spinwing()
        .args(["simulate", "--model", "rigid", "--duration", "0.3"])
        .args(["--set", "flight.mode=free"])
        .args(["--set", "flight.base_yaw_inertia_mg_mm2=1e7"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("liftoff         at 0."), "{stdout}");
    let csv = std::fs::read_to_string(out.join("flight.csv")).unwrap();
    assert!(
        csv.contains("t_ms,height_mm,climb_m_per_s,yaw_deg"),
        "{csv:.300}"
    );
    let metrics = std::fs::read_to_string(out.join("metrics.json")).unwrap();
    assert!(metrics.contains("\"liftoff_s\""));

    for (args, key) in [
        (vec!["--set", "flight.mode=free"], "flight.mode"),
        (
            vec!["--model", "rigid", "--set", "flight.table_friction=-1"],
            "flight.table_friction",
        ),
        (
            vec![
                "--model",
                "rigid",
                "--set",
                "flight.base_yaw_inertia_mg_mm2=0",
            ],
            "flight.base_yaw_inertia_mg_mm2",
        ),
        (
            vec!["--model", "rigid", "--set", "flight.mode=hovering"],
            "flight.mode",
        ),
        (
            vec![
                "--model",
                "rigid",
                "--set",
                "flight.mode=free",
                "--set",
                "flight.base_yaw_inertia_mg_mm2=1e7",
                "--set",
                "flight.arena_height_mm=2",
            ],
            "flight.arena_height_mm",
        ),
        (
            vec![
                "--model",
                "rigid",
                "--robot",
                "mechanism",
                "--set",
                "flight.mode=free",
            ],
            "flight.mode",
        ),
    ] {
        let out = dir.path().join("refused");
        let o = spinwing()
            .args(["simulate", "--duration", "0.3"])
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(key), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

/// `spinwing flight`: §V's robots at two voltages, clamped and free. The clamped lift does not
/// depend on the body's mass (the flywheel is the same), so the margins differ by the mass
/// changes exactly; the lighter body leaves the table sooner; the robot let go as built does
/// not start its wings. Bad input exits 2 and writes nothing.
#[test]
fn the_flight_study_weighs_s5s_robots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("flight");
    let o = spinwing()
        .args(["flight", "--voltages", "2.75:3.0:2", "--duration", "0.5"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["flight.md", "flight.csv", "flight.png", "flight.svg"] {
        assert!(out.join(f).is_file(), "{f} missing: {stdout}");
    }
    let csv = std::fs::read_to_string(out.join("flight.csv")).unwrap();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    // Three held robots at two voltages, and the robot let go at the file's 2.75 V.
    assert_eq!(rows.len(), 7, "{csv}");
    let num = |r: &[String], c: &str| r[col(c)].parse::<f64>().ok();
    let row = |robot: &str, v: f64| {
        rows.iter()
            .find(|r| r[col("robot")] == robot && num(r, "voltage_v") == Some(v))
            .unwrap_or_else(|| panic!("no {robot} at {v} V: {csv}"))
    };
    for v in [2.75, 3.0] {
        let (a, l, u) = (
            row("as-built", v),
            row("lighter-wing", v),
            row("untethered", v),
        );
        for r in [a, l, u] {
            assert_eq!(r[col("status")], "ok", "{r:?}");
        }
        let lift = |r: &[String]| num(r, "clamped_lift_mg").unwrap();
        assert_eq!(lift(a), lift(l), "the clamped lift depends on the mass");
        assert_eq!(lift(a), lift(u));
        let margin = |r: &[String]| num(r, "margin_mg").unwrap();
        assert_eq!(num(a, "weight_mg"), Some(133.0));
        assert_eq!(num(l, "weight_mg"), Some(103.0));
        assert_eq!(num(u, "weight_mg"), Some(131.0));
        assert!((margin(l) - margin(a) - 30.0).abs() < 1e-9);
        assert!((margin(l) - margin(u) - 28.0).abs() < 1e-9);
        // All three carry their weight at these voltages and leave the table; the 30 mg lighter
        // body sooner (its flywheel spins up the same, its lift passes its weight earlier).
        assert!(margin(a) > 0.0 && margin(u) > 0.0, "{a:?} {u:?}");
        let liftoff = |r: &[String]| num(r, "liftoff_s").expect("lifts off");
        assert!(liftoff(l) < liftoff(a), "{l:?} against {a:?}");
        assert!(liftoff(u) < liftoff(a), "{u:?} against {a:?}");
        // The body turns against the wings' drag reaction.
        assert!(num(a, "final_yaw_rate_rev_s").unwrap() < 0.0);
    }
    // More drive, more margin.
    assert!(
        num(row("as-built", 3.0), "margin_mg").unwrap()
            > num(row("as-built", 2.75), "margin_mg").unwrap()
    );
    let let_go = rows.iter().find(|r| r[col("robot")] == "let-go").unwrap();
    assert_eq!(let_go[col("held")], "false");
    assert!(let_go[col("liftoff_s")].is_empty(), "{let_go:?}");
    assert!(
        num(let_go, "free_f_wing_rev_s").unwrap() < 1.0,
        "{let_go:?}"
    );
    let md = std::fs::read_to_string(out.join("flight.md")).unwrap();
    assert!(md.contains("## Let go as built"), "{md}");
    assert!(md.contains("13.3 mg"), "§V's wing budget: {md}");

    for (args, key) in [
        (vec!["--voltages", "3:2:2"], "--voltages"),
        (vec!["--duration", "-1"], "--duration"),
        (vec!["--robot", "mechanism"], "flight.mode"),
        (
            vec!["--set", "flywheel.assembly_mass_mg=20"],
            "flywheel.assembly_mass_mg",
        ),
    ] {
        let out = dir.path().join("refused");
        let o = spinwing()
            .arg("flight")
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(key), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

/// The step API reads the free body as it goes: on the table until the lift passes the weight,
/// then rising, and the same body the trace records; a clamped run has none.
#[test]
fn the_step_api_reads_the_free_body() {
    let robot = Robot::load(
        "calibrated",
        &[
            "flight.mode=free".into(),
            "flight.base_yaw_inertia_mg_mm2=1e7".into(),
            "simulation.duration_s=0.3".into(),
        ],
    )
    .unwrap();
    let mut sim = spinwing::sim::Simulation::new(&robot, ModelKind::Rigid).unwrap();
    let mut heights = Vec::new();
    for k in 1..=30 {
        sim.advance_to(0.01 * f64::from(k)).unwrap();
        let f = sim.flight().expect("a free run has a body");
        // The body at the last step boundary, as `state()` reads the rest: the rigid model's
        // fixed ≈ 11 µs step puts it within a step of the call's time.
        assert!(
            f.t_ms == sim.state().t && (f.t_ms - 10.0 * f64::from(k)).abs() < 0.02,
            "the body read at {} ms after advancing to {} ms (state at {} ms)",
            f.t_ms,
            10 * k,
            sim.state().t
        );
        heights.push(f.height_mm);
    }
    assert!(heights[0].abs() < 1e-6 && heights[29] > 1.0, "{heights:?}");
    let trace = sim.finish().unwrap();
    let recorded = trace.flight.unwrap();
    // The last step boundary is within one 11 µs step of the trace's last sample (climbing at
    // < 1 m/s: < 0.011 mm apart).
    assert!((recorded.last().unwrap().height_mm - heights[29]).abs() < 0.011);
    let clamped = Robot::load("calibrated", &["simulation.duration_s=0.01".into()]).unwrap();
    let sim = spinwing::sim::Simulation::new(&clamped, ModelKind::Rigid).unwrap();
    assert!(sim.flight().is_none());
}
