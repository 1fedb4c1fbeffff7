//! glTF export: an exported file passes the Khronos glTF validator with zero errors, and the
//! wings node's rotation keyframes are the trace's wing angle at the keyframe times.
//!
//! The validator is npm's `gltf-validator` in `$SPINWING_GLTF_VALIDATOR` (default
//! `/opt/gltf-validator`, where `.ci/run` installs it with `npm install --prefix`); without it
//! the test fails with the install command rather than skipping.

use std::path::Path;

use spinwing::export::{write_glb, GltfWindow};
use spinwing::robot::Robot;
use spinwing::trace::{ModelKind, Trace};

fn exported(window: &GltfWindow) -> (Vec<u8>, Trace) {
    let robot = Robot::load("calibrated", &["simulation.duration_s=1.92".to_string()])
        .expect("the calibrated robot loads");
    let trace = robot
        .simulate(ModelKind::Reduced, &mut |_| {})
        .expect("simulates");
    let glb = write_glb(&robot.geometry, &trace, window).expect("exports");
    (glb, trace)
}

const WINDOW: GltfWindow = GltfWindow {
    from_ms: 1900.0,
    to_ms: 1908.0,
    slowmo: 100.0,
    scale: 1.0,
    looped: None,
};

/// The JSON and BIN chunks of a GLB file.
pub(crate) fn chunks(glb: &[u8]) -> (serde_json::Value, &[u8]) {
    assert_eq!(&glb[0..4], b"glTF");
    let u32_at = |i: usize| u32::from_le_bytes(glb[i..i + 4].try_into().unwrap()) as usize;
    assert_eq!(u32_at(4), 2, "glTF version");
    assert_eq!(u32_at(8), glb.len(), "GLB length");
    let json_len = u32_at(12);
    assert_eq!(&glb[16..20], b"JSON");
    let json: serde_json::Value =
        serde_json::from_slice(&glb[20..20 + json_len]).expect("the JSON chunk parses");
    let bin_at = 20 + json_len;
    let bin_len = u32_at(bin_at);
    assert_eq!(&glb[bin_at + 4..bin_at + 8], b"BIN\0");
    (json, &glb[bin_at + 8..bin_at + 8 + bin_len])
}

/// The f32 values of accessor `i`.
pub(crate) fn floats(json: &serde_json::Value, bin: &[u8], i: usize) -> Vec<f32> {
    let a = &json["accessors"][i];
    let v = &json["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
    let start = v["byteOffset"].as_u64().unwrap_or(0) as usize
        + a["byteOffset"].as_u64().unwrap_or(0) as usize;
    let len = v["byteLength"].as_u64().unwrap() as usize;
    bin[start..start + len]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

#[test]
fn export_wing_keyframes_follow_the_trace() {
    //! The wings node's keyframe k, at animation time τ_k, must turn the wings by θ_wing at
    //! t = T0 + τ_k / slowmo (read back from the file, compared with the trace directly): the
    //! rotation is about glTF's −y (spinwing's +z), angle 2·atan2(−q_y, q_w), modulo 2π; f32
    //! storage keeps it within 1e-5 rad.
    let (glb, trace) = exported(&WINDOW);
    let (json, bin) = chunks(&glb);
    let nodes = json["nodes"].as_array().expect("nodes");
    let wings = nodes
        .iter()
        .position(|n| n["name"] == "wings")
        .expect("a node named wings");
    let anim = &json["animations"][0];
    let channel = anim["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["target"]["node"] == wings && c["target"]["path"] == "rotation")
        .expect("a rotation channel on the wings");
    let sampler = &anim["samplers"][channel["sampler"].as_u64().unwrap() as usize];
    let times = floats(&json, bin, sampler["input"].as_u64().unwrap() as usize);
    let quats = floats(&json, bin, sampler["output"].as_u64().unwrap() as usize);
    assert_eq!(quats.len(), 4 * times.len());
    assert!(
        times.len() >= 80,
        "8 ms at 0.1 ms a sample: {}",
        times.len()
    );
    let mut swept = 0.0;
    let mut last: Option<f64> = None;
    for (k, &tau) in times.iter().enumerate() {
        let q = &quats[4 * k..4 * k + 4];
        assert!(
            q[0].abs() < 1e-7 && q[2].abs() < 1e-7,
            "a turn about the spin axis only"
        );
        let angle = 2.0 * f64::from(-q[1]).atan2(f64::from(q[3]));
        let t = WINDOW.from_ms + f64::from(tau) * 1000.0 / WINDOW.slowmo;
        let want = trace.at(t).theta_wing;
        let d = (angle - want).rem_euclid(std::f64::consts::TAU);
        let d = d.min(std::f64::consts::TAU - d);
        assert!(
            d < 1e-5,
            "keyframe {k} at t = {t} ms: {angle} vs θ_wing {want} (off {d})"
        );
        if let Some(l) = last {
            swept += want - l;
        }
        last = Some(want);
    }
    // The window is 8 ms at ~47 rev/s: the wings turn ~0.38 rev, so the check spans real motion.
    assert!(swept > 2.0, "the wings turned {swept} rad over the window");
    let end = f64::from(*times.last().unwrap());
    assert!(
        (end - 0.8).abs() < 1e-3,
        "8 ms at 100× slow motion lasts 0.8 s: {end}"
    );
}

/// The Khronos validator's error count for `glb` (its messages on failure).
pub(crate) fn validator_errors(glb: &[u8]) -> u64 {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("robot.glb");
    std::fs::write(&file, glb).expect("writes");
    let prefix = std::env::var("SPINWING_GLTF_VALIDATOR")
        .unwrap_or_else(|_| "/opt/gltf-validator".to_string());
    assert!(
        Path::new(&prefix)
            .join("node_modules/gltf-validator")
            .exists(),
        "the Khronos glTF validator is missing: npm install --prefix {prefix} gltf-validator \
         (or set SPINWING_GLTF_VALIDATOR to its prefix); .ci/run installs it"
    );
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf_validate.js");
    let o = std::process::Command::new("node")
        .arg(&script)
        .arg(&file)
        .arg(&prefix)
        .output()
        .expect("node runs (Node.js is needed for the glTF validator)");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let issues: serde_json::Value = serde_json::from_slice(&o.stdout).expect("a JSON report");
    let errors = issues["numErrors"].as_u64().expect("numErrors");
    if errors > 0 {
        eprintln!(
            "the validator found errors: {}",
            serde_json::to_string_pretty(&issues["messages"]).unwrap_or_default()
        );
    }
    errors
}

#[test]
fn export_passes_the_khronos_gltf_validator() {
    let (glb, _) = exported(&WINDOW);
    assert_eq!(validator_errors(&glb), 0, "the validator found errors");
    // Something was validated: six body nodes and ten beam links, each with its mesh, all but
    // the base animated.
    let (json, _) = chunks(&glb);
    assert_eq!(json["meshes"].as_array().map(Vec::len), Some(16));
    assert_eq!(
        json["animations"][0]["channels"].as_array().map(Vec::len),
        Some(15)
    );
}

#[test]
fn export_contact_beams_are_links_on_the_shaft_turning_as_simulated() {
    //! With the contact ratchet each beam's link is a child node of the shaft at its pivot,
    //! whose rotation keys are the beam's simulated deflection; the file still validates.
    let robot = Robot::load(
        "calibrated",
        &[
            "ratchet.kind=contact".to_string(),
            "simulation.duration_s=0.1".to_string(),
        ],
    )
    .expect("loads");
    let trace = robot
        .simulate(ModelKind::Rigid, &mut |_| {})
        .expect("simulates");
    let window = GltfWindow {
        from_ms: 94.0,
        to_ms: 98.0,
        slowmo: 100.0,
        scale: 1.0,
        looped: None,
    };
    let glb = write_glb(&robot.geometry, &trace, &window).expect("exports");
    assert_eq!(validator_errors(&glb), 0, "the validator found errors");
    let (json, bin) = chunks(&glb);
    let nodes = json["nodes"].as_array().expect("nodes");
    let shaft = nodes.iter().position(|n| n["name"] == "shaft").unwrap();
    let anim = &json["animations"][0];
    let mut moved = 0.0_f64;
    for i in 0..robot.geometry.beams.count as usize {
        let name = format!("beam {i}");
        let b = nodes
            .iter()
            .position(|n| n["name"] == name.as_str())
            .expect(&name);
        assert!(
            nodes[shaft]["children"]
                .as_array()
                .unwrap()
                .iter()
                .any(|c| c.as_u64() == Some(b as u64)),
            "{name} is not a child of the shaft"
        );
        let channel = anim["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["target"]["node"] == b)
            .expect("a channel for the beam");
        let sampler = &anim["samplers"][channel["sampler"].as_u64().unwrap() as usize];
        let times = floats(&json, bin, sampler["input"].as_u64().unwrap() as usize);
        let quats = floats(&json, bin, sampler["output"].as_u64().unwrap() as usize);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (k, &tau) in times.iter().enumerate() {
            let q = &quats[4 * k..4 * k + 4];
            let angle = 2.0 * f64::from(-q[1]).atan2(f64::from(q[3]));
            let t = window.from_ms + f64::from(tau) * 1000.0 / window.slowmo;
            let want = f64::from(trace.beams_at(t).unwrap()[i].deflection);
            assert!(
                (angle - want).abs() < 1e-5,
                "{name} at {t} ms: {angle} vs {want}"
            );
            (lo, hi) = (lo.min(want), hi.max(want));
        }
        moved = moved.max(hi - lo);
    }
    assert!(moved > 0.01, "no beam moved over the window ({moved} rad)");
}

#[test]
fn export_cli_writes_a_glb_and_refuses_bad_input() {
    let dir = tempfile::tempdir().expect("temp dir");
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_spinwing"))
            .args(args)
            .output()
            .expect("runs")
    };
    let out = dir.path().join("robot.glb");
    let out_s = out.to_str().unwrap();
    let o = run(&["export", "--from", "0.1", "--to", "0.104", "--out", out_s]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let glb = std::fs::read(&out).expect("a file");
    assert_eq!(&glb[0..4], b"glTF");
    for (args, needle) in [
        (
            vec!["export", "--from", "0.05", "--to", "0.1", "--out", "x.gltf"],
            "--out",
        ),
        (
            vec!["export", "--from", "0.2", "--to", "0.1", "--out", "x.glb"],
            "--from",
        ),
        (
            vec![
                "export", "--slowmo", "0", "--from", "0.05", "--to", "0.1", "--out", "x.glb",
            ],
            "--slowmo",
        ),
    ] {
        let o = run(&args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

#[test]
fn the_file_says_what_produced_it_and_how_big_the_robot_is() {
    //! The asset's extras carry the run's provenance, the window and the units; the robot's
    //! node names its size; `scale` scales it (a valid file either way).
    let robot = Robot::load(
        "calibrated",
        &["simulation.duration_s=0.1".into(), "k_con=185".into()],
    )
    .expect("loads");
    let trace = robot
        .simulate(ModelKind::Reduced, &mut |_| {})
        .expect("simulates");
    for scale in [1.0, 25.0] {
        let window = GltfWindow {
            from_ms: 90.0,
            to_ms: 94.0,
            slowmo: 100.0,
            scale,
            looped: None,
        };
        let glb = write_glb(&robot.geometry, &trace, &window).expect("exports");
        assert_eq!(validator_errors(&glb), 0, "the validator found errors");
        let (json, _) = chunks(&glb);
        let s = &json["asset"]["extras"]["spinwing"];
        assert_eq!(s["provenance"]["robot_origin"], "calibrated");
        assert!(s["provenance"]["overrides"]
            .as_array()
            .unwrap()
            .iter()
            .any(|o| o == "k_con=185"));
        assert_eq!(s["window_s"][0], 0.09);
        let nodes = json["nodes"].as_array().unwrap();
        let root = nodes
            .iter()
            .find(|n| {
                n["name"]
                    .as_str()
                    .unwrap_or("")
                    .starts_with("spinwing robot")
            })
            .unwrap();
        let cm = 4.0 * scale;
        assert!(
            root["name"]
                .as_str()
                .unwrap()
                .contains(&format!("{cm:.1} cm across")),
            "{}",
            root["name"]
        );
        if scale == 1.0 {
            assert!(root.get("scale").is_none());
        } else {
            assert_eq!(root["scale"][0], 25.0);
        }
    }
    assert!(spinwing::export::check_scale("--scale", 0.0).is_err());
    assert!(spinwing::export::check_scale("--scale", f64::NAN).is_err());
}

#[test]
fn export_loop_meets_itself() {
    //! `--loop` cuts the window to the whole coil cycles whose seam is smallest: the first and
    //! last keyframes of the coil are the same pose (steady state), the wings' differ by a whole
    //! half turn to within the seam the choice reports, which is the least over every cycle
    //! count the window holds; both ends are keyed at exactly their times.
    let robot = Robot::load("calibrated", &["simulation.duration_s=1.95".to_string()])
        .expect("the calibrated robot loads");
    let trace = robot
        .simulate(ModelKind::Reduced, &mut |_| {})
        .expect("simulates");
    let mut window = GltfWindow {
        from_ms: 1900.03,
        to_ms: 1940.0,
        ..WINDOW
    };
    let period =
        spinwing::export::coil_period_ms(&spinwing::params::CLI_ARGS, &robot.laws.actuator.drive)
            .unwrap();
    let c = spinwing::export::choose_loop(
        &spinwing::params::CLI_ARGS,
        &robot.geometry,
        &trace,
        period,
        &mut window,
    )
    .expect("a loop fits");
    assert!((period - 2000.0 / 505.0).abs() < 1e-12, "{period}");
    assert_eq!(window.to_ms, 1900.03 + c.cycles as f64 * period);
    assert!(c.cycles >= 1 && c.cycles <= 10, "{c:?}");
    assert_eq!(c.symmetry_deg, 180.0);
    // The least seam over every count: each recomputed from the trace directly.
    let first = trace.at(1900.03);
    for n in 1..=10 {
        let last = trace.at(1900.03 + n as f64 * period);
        let turn = (last.theta_wing - first.theta_wing).to_degrees();
        let wing = (turn - 180.0 * (turn / 180.0).round()).abs();
        let coil = (last.theta_coil - first.theta_coil).abs().to_degrees();
        assert!(
            coil + wing >= c.coil_seam_deg + c.wing_seam_deg - 1e-9,
            "{n} cycles seam {coil} + {wing}° beats the choice {c:?}"
        );
    }
    // At 1.9 s the coil is at its periodic steady state: its pose repeats each cycle to well
    // under a degree (its swing is under ±30°). The wings turn ≈ 67.7° a coil cycle (47.5 rev/s over
    // 252.5 Hz), so among 1–10 cycles 8 come within ≈ 3° of three half turns: 10° bounds it
    // with the speed's ripple to spare.
    assert!(c.coil_seam_deg < 0.5, "steady state repeats: {c:?}");
    assert!(c.wing_seam_deg < 10.0, "10 cycles hold a good loop: {c:?}");
    let glb = write_glb(&robot.geometry, &trace, &window).expect("exports");
    assert_eq!(validator_errors(&glb), 0, "the validator found errors");
    let (json, bin) = chunks(&glb);
    let looped = &json["asset"]["extras"]["spinwing"]["loop"];
    assert_eq!(looped["cycles"], c.cycles);
    let nodes = json["nodes"].as_array().unwrap();
    let anim = &json["animations"][0];
    let keys = |name: &str| {
        let node = nodes.iter().position(|n| n["name"] == name).unwrap();
        let ch = anim["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["target"]["node"] == node)
            .unwrap();
        let s = &anim["samplers"][ch["sampler"].as_u64().unwrap() as usize];
        let times = floats(&json, bin, s["input"].as_u64().unwrap() as usize);
        let q = floats(&json, bin, s["output"].as_u64().unwrap() as usize);
        let angle = |k: usize| 2.0 * f64::from(-q[4 * k + 1]).atan2(f64::from(q[4 * k + 3]));
        let n = times.len();
        (times, angle(0), angle(n - 1))
    };
    let (times, w0, w1) = keys("wings");
    assert_eq!(times[0], 0.0);
    let span = (c.cycles as f64 * period * 1e-3 * WINDOW.slowmo) as f32;
    // Times are f32: about 3 s of animation to f32's 1.2e-7 relative rounding.
    assert!((times[times.len() - 1] - span).abs() < 1e-5, "{times:?}");
    // Rotations are f32 quaternions: an angle read back to ≈ 1e-5°; 1e-3° leaves margin.
    let d = (w1 - w0).to_degrees().rem_euclid(180.0);
    let seam = d.min(180.0 - d);
    assert!(
        (seam - c.wing_seam_deg).abs() < 1e-3,
        "the wings' keyed seam {seam}° against the reported {}°",
        c.wing_seam_deg
    );
    let (_, c0, c1) = keys("coil rotor + ring");
    assert!(
        ((c1 - c0).to_degrees().abs() - c.coil_seam_deg).abs() < 1e-3,
        "coil {c0} → {c1}"
    );
    // Without a loop: no loop in the extras, keyframes on the trace's samples.
    let (plain, _) = exported(&WINDOW);
    assert!(chunks(&plain).0["asset"]["extras"]["spinwing"]
        .get("loop")
        .is_none());
    // A chirp has no period to loop over.
    let chirp = Robot::load(
        "calibrated",
        &[
            "drive.chirp_s=0.5".to_string(),
            "drive.chirp_end_hz=520".to_string(),
        ],
    )
    .unwrap();
    let e =
        spinwing::export::coil_period_ms(&spinwing::params::CLI_ARGS, &chirp.laws.actuator.drive)
            .unwrap_err();
    assert!(e.contains("chirp"), "{e}");
    // A window shorter than a cycle is refused with the period.
    let mut short = GltfWindow {
        from_ms: 1900.0,
        to_ms: 1902.0,
        ..WINDOW
    };
    let e = spinwing::export::choose_loop(
        &spinwing::params::CLI_ARGS,
        &robot.geometry,
        &trace,
        period,
        &mut short,
    )
    .unwrap_err();
    assert!(e.contains("shorter than one coil cycle"), "{e}");
}
