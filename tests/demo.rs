//! Videos from the command line and the end-to-end demo: frame counts read back with ffprobe,
//! strobe phase, bounded memory, a killed render leaves nothing under the final name, and
//! `spinwing demo` writes every file its index lists.

use crate::video::ffprobe;
use spinwing::robot::Robot;
use spinwing::video::{frame_times, Timing};
use std::process::{Command, Stdio};

fn spinwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_spinwing"))
}

fn peak_mib(stdout: &str) -> f64 {
    let tail = stdout
        .split("peak memory ")
        .nth(1)
        .expect("the video command reports its peak memory");
    tail.split_whitespace().next().unwrap().parse().unwrap()
}

#[test]
fn slow_motion_mp4_has_the_expected_frames() {
    //! 4 ms of simulated time at 100× slow motion and 25 fps: a frame every 0.4 ms of simulated
    //! time, both ends included → 11 frames of 320×180, 11/25 s long.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("clip.mp4");
    let o = spinwing()
        .args([
            "video", "--from", "0.3", "--to", "0.304", "--fps", "25", "--slowmo", "100", "--width",
            "320", "--height", "180", "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(ffprobe(&out, "stream=nb_read_frames"), "11");
    assert_eq!(ffprobe(&out, "stream=width,height"), "320,180");
    let d: f64 = ffprobe(&out, "stream=duration").parse().unwrap();
    assert!((d - 0.44).abs() < 0.045, "duration {d}");
}

#[test]
fn strobe_frames_sit_at_the_requested_phase() {
    //! Once the coil has phase-locked to the drive, one frame per coil cycle at a fixed phase
    //! shows the coil at the same angle: consecutive strobe frames agree within 1°.
    let r = Robot::load(
        "calibrated",
        &[
            "simulation.duration_s=1.2".into(),
            "simulation.output_rate_hz=50000".into(),
        ],
    )
    .unwrap();
    let trace = r
        .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
        .unwrap();
    for phase in [0.0, 90.0, 200.0] {
        let times = frame_times(
            Timing::Strobe {
                phase_deg: phase,
                coil_period_ms: trace.coil_period_ms(),
            },
            800.0,
            1200.0,
            &spinwing::params::CLI_ARGS,
        )
        .unwrap();
        // 400 ms of coil cycles: one frame a cycle, one more when the phase puts one on both
        // ends (at 252.5 Hz: 101 or 102).
        let cycles = (400.0 / trace.coil_period_ms()).floor() as usize;
        assert!(
            (cycles..=cycles + 1).contains(&times.len()),
            "{} frames for {cycles} cycles",
            times.len()
        );
        let angles: Vec<f64> = times
            .iter()
            .map(|&t| trace.at(t).theta_coil.to_degrees())
            .collect();
        for w in angles.windows(2) {
            assert!(
                (w[1] - w[0]).abs() < 1.0,
                "phase {phase}: {} then {}",
                w[0],
                w[1]
            );
        }
    }
}

#[test]
fn memory_stays_bounded() {
    //! Rendering 300 frames streams them to the encoder: the peak memory is that of rendering 3
    //! frames (measured here: 124 MiB for both at 640×360), far below the 264 MiB that holding
    //! 300 such frames (0.88 MiB each) would add. Allow 40 MiB of slack for the longer trace.
    let dir = tempfile::tempdir().unwrap();
    let run = |to: &str| {
        let o = spinwing()
            .args([
                "video", "--from", "0.3", "--to", to, "--fps", "25", "--slowmo", "200", "--width",
                "640", "--height", "360", "--out",
            ])
            .arg(dir.path().join(format!("v{to}.mp4")))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let stdout = String::from_utf8_lossy(&o.stdout).to_string();
        assert!(stdout.contains("frames"), "{stdout}");
        peak_mib(&stdout)
    };
    let few = run("0.3004");
    let many = run("0.36");
    assert!(
        many - few < 40.0,
        "300 frames peaked at {many} MiB, 3 frames at {few} MiB"
    );
    assert!(many < few + 0.5 * 264.0);
}

#[test]
fn killed_render_leaves_no_file_under_the_final_name() {
    //! SIGKILL in the middle of a video: only the temporary name exists, never the final one.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("killed.mp4");
    let mut child = spinwing()
        .args([
            "video", "--from", "0.2", "--to", "0.4", "--fps", "30", "--slowmo", "100", "--width",
            "320", "--height", "180", "--out",
        ])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    loop {
        let partial = std::fs::read_dir(dir.path())
            .unwrap()
            .any(|e| e.unwrap().file_name().to_string_lossy().contains("partial"));
        if partial {
            std::thread::sleep(std::time::Duration::from_millis(300));
            break;
        }
        assert!(
            started.elapsed().as_secs() < 60,
            "no temporary file appeared"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before it could be killed"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!out.exists(), "a killed render left {}", out.display());
}

#[test]
fn demo_writes_every_file_its_index_lists() {
    //! `spinwing demo` (shortened to 0.05 s of simulated time: what is checked is the plan, not
    //! the physics, which other tests hold) on a clean folder: the index renders/README.md
    //! links files, and every one exists and is not empty.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("renders");
    let o = spinwing()
        .args(["demo", "--duration", "0.05", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let index = std::fs::read_to_string(out.join("README.md")).unwrap();
    let mut listed = 0;
    for part in index.split("](").skip(1) {
        let link = part.split(')').next().unwrap();
        let p = out.join(link);
        let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
        assert!(len > 0, "the index lists {link}, which is missing or empty");
        listed += 1;
    }
    assert!(listed >= 30, "only {listed} links in the index");
    for must in [
        "video/slowmo",
        "video/strobe-spinup",
        "video/ratchet-debug",
        "video/contact-cycle",
        "compare/compare.md",
        "snapshots/cycle-sheet.png",
        "plots/fig5-dynamics.png",
        "plots/drive.png",
        "resonance/resonance.png",
        "control/control.png",
    ] {
        assert!(index.contains(must), "index does not list {must}");
    }
}
