//! Debugging a ratchet for real: events.csv and `--events`, the run's warnings on every command
//! that shows a run, and moments picked by what happens (`--at catch:2`, `--at slip`).

use spinwing::robot::Robot;
use spinwing::trace::moment::{instants, Happening};
use spinwing::trace::ModelKind;
use std::process::Command;

fn spinwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_spinwing"))
}

/// The design that cannot lock (tips leading their roots), a short run: it slips from ≈ 54 ms.
const LEADING: [&str; 4] = [
    "--set",
    "ratchet.beam_lean_deg=55",
    "--set",
    "simulation.duration_s=0.12",
];

#[test]
fn a_slipping_design_writes_its_events_and_every_command_warns_first() {
    //! `simulate` writes events.csv beside trace.csv: every slip with its time and beam, as
    //! many as the trace's tunnelling counter steps; `--events` prints them counted. `render`
    //! of the same run prints the same run warnings (on stderr, before it reports its file),
    //! and `render --at slip` shows a slip (its printed time is the first slip of the steady
    //! window in events.csv).
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sim");
    let o = spinwing()
        .args([
            "simulate",
            "--robot",
            "mechanism",
            "--model",
            "rigid",
            "--events",
        ])
        .args(LEADING)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout.contains("WARNING") && stdout.contains("the design lets go"),
        "{stdout}"
    );
    assert!(
        stdout.contains("events: ") && stdout.contains("  slip at "),
        "{stdout}"
    );
    let events = std::fs::read_to_string(out.join("events.csv")).unwrap();
    assert!(events.starts_with("# written by spinwing"), "{events}");
    let rows: Vec<Vec<&str>> = events
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let slips: Vec<&Vec<&str>> = rows.iter().filter(|r| r[1] == "slip").collect();
    assert!(slips.len() > 100, "{} slips", slips.len());
    assert!(slips
        .iter()
        .all(|r| r[2].parse::<u32>().is_ok_and(|b| b < 10)));
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let header = trace.lines().find(|l| !l.starts_with('#')).unwrap();
    let col = header
        .split(',')
        .position(|c| c == "tunnelling_events")
        .unwrap();
    let last = trace.lines().last().unwrap().split(',').nth(col).unwrap();
    let crossings = rows
        .iter()
        .filter(|r| r[1] == "slip" || r[1] == "tunnel")
        .count();
    assert_eq!(last.parse::<f64>().unwrap() as usize, crossings);
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(
        m["contact"]["events"]["slip"].as_u64(),
        Some(slips.len() as u64)
    );
    let window_ms = m["window_start_s"].as_f64().unwrap() * 1000.0;

    let png = dir.path().join("slip.png");
    let o = spinwing()
        .args([
            "render",
            "--robot",
            "mechanism",
            "--model",
            "rigid",
            "--at",
            "slip",
        ])
        .args(LEADING)
        .args([
            "--camera",
            "ratchet",
            "--overlay",
            "--width",
            "320",
            "--height",
            "180",
        ])
        .arg("--out")
        .arg(&png)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stderr}");
    assert!(
        stderr.contains("WARNING: the contact ratchet slipped"),
        "{stderr}"
    );
    assert!(
        stderr.contains("WARNING: the wings turn backwards"),
        "{stderr}"
    );
    assert!(png.exists());
    let first: f64 = slips
        .iter()
        .map(|r| r[0].parse::<f64>().unwrap())
        .find(|&t| t >= window_ms)
        .unwrap();
    assert!(
        stdout.contains(&format!("t = {:.4} s", first / 1000.0)),
        "{stdout} (the first slip in the window at {first} ms)"
    );
}

#[test]
fn a_moment_the_run_lacks_and_events_of_a_run_without_beams_are_bad_input() {
    //! `--at slip` of the reduced model, `--at catch:100000`, `--at nothing` and `simulate
    //! --events` of a run without beams: exit 2, a message naming the flag, nothing written.
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("x.png");
    for (at, says) in [
        ("slip", "contact ratchet"),
        ("catch:100000", "the steady window"),
        ("nothing", "expected seconds or one of"),
        ("catch:0", "whole number"),
    ] {
        let o = spinwing()
            .args([
                "render",
                "--robot",
                "calibrated",
                "--set",
                "simulation.duration_s=0.3",
            ])
            .args(["--at", at, "--out"])
            .arg(&png)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--at {at}: {stderr}");
        assert!(
            stderr.contains("--at") && stderr.contains(says),
            "--at {at}: {stderr}"
        );
        assert!(!png.exists(), "--at {at} wrote a file");
    }
    let out = dir.path().join("sim");
    let o = spinwing()
        .args(["simulate", "--robot", "mechanism", "--events", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--events") && stderr.contains("reduced"),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn render_at_a_catch_shows_the_nth_engagement_of_the_steady_window() {
    //! `render --at catch:2` renders the instant the ratchet engages for the second time in the
    //! steady window, as the library finds it from the trace's engaged channel (the reduced
    //! model: every model has catches).
    let r = Robot::load("calibrated", &["simulation.duration_s=0.4".into()]).unwrap();
    let trace = r.simulate(ModelKind::Reduced, &mut |_| {}).unwrap();
    let m = r.metrics(&trace).unwrap();
    let catches = instants(
        &trace,
        Happening::Catch,
        m.window_start_s * 1000.0,
        trace.end_time(),
    );
    assert!(catches.len() > 10);
    let s = trace.at(catches[1]);
    let before = trace.at(catches[1] - 0.2);
    assert!(s.engaged > 0.5 && before.engaged < 0.5);
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("catch.png");
    let o = spinwing()
        .args([
            "render",
            "--robot",
            "calibrated",
            "--set",
            "simulation.duration_s=0.4",
        ])
        .args([
            "--at", "catch:2", "--width", "64", "--height", "48", "--out",
        ])
        .arg(&png)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout.contains(&format!("t = {:.4} s", catches[1] / 1000.0)),
        "{stdout}: expected {} ms",
        catches[1]
    );
}

#[test]
fn a_tip_drawn_inside_a_tooth_is_warned_of_and_a_clear_pose_is_not() {
    //! The renderer poses the ideal clutch's beams clear of the teeth: no warning. A contact
    //! trace whose beams are bent outwards, into the ring, draws their tips inside the teeth:
    //! the warning names the beam, the depth and the instant.
    use spinwing::trace::{BeamSample, ContactChannels, ContactSample};
    let r = Robot::load(
        "mechanism",
        &[
            "ratchet.kind=ideal".into(),
            "simulation.duration_s=0.05".into(),
        ],
    )
    .unwrap();
    let mut trace = r.simulate(ModelKind::Reduced, &mut |_| {}).unwrap();
    let times: Vec<f64> = (1..10).map(|k| f64::from(k) * 5.0).collect();
    assert_eq!(r.drawn_tips_warning(&trace, &times), None);
    let n = r.geometry.beams.count as usize;
    let outward = -r.geometry.beams.inward() as f32 * 0.3;
    let mut c = ContactChannels::new(n, 0.0);
    for _ in &trace.samples {
        let beams = vec![
            BeamSample {
                deflection: outward,
                ..BeamSample::default()
            };
            n
        ];
        c.push(&beams, ContactSample::default());
    }
    trace.contact = Some(c);
    let w = r.drawn_tips_warning(&trace, &times).expect("a warning");
    assert!(
        w.contains("inside a tooth") && w.contains("in 9 of 9 pictures"),
        "{w}"
    );
}
