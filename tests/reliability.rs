//! Reliability under bad input, faults and concurrency, end to end through the binary: one test
//! per class of issue 13 (non-finite results, unbounded work, meaningless numbers, atomic output,
//! external programs, merges and messages), each asserting the exit code, the message and the
//! files on disk before and after.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn spinwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_spinwing"))
}

fn run(args: &[&str]) -> Output {
    spinwing().args(args).output().unwrap()
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Asserts exit 2, no panic, and every `needle` in stderr.
fn refused(o: &Output, needles: &[&str]) -> String {
    let (_, err) = text(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "stderr should contain `{n}`: {err}");
    }
    err
}

/// Every file under `dir`, relative, sorted (hidden ones included).
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p.clone());
            }
            out.push(p.strip_prefix(dir).unwrap().display().to_string());
        }
    }
    out.sort();
    out
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn non_finite_results_are_errors_naming_the_key_and_write_nothing() {
    //! A parameter that passes its range check but drives the model to NaN/∞ (a coil of 1e-300 Ω:
    //! the current overflows) is an error naming the time and the key, in both models, for
    //! simulate and as a failed sweep point.
    let dir = tempfile::tempdir().unwrap();
    for model in ["reduced", "rigid"] {
        let out = dir.path().join(model);
        let o = run(&[
            "simulate",
            "--model",
            model,
            "--set",
            "coil.resistance_ohm=1e-300",
            "--duration",
            "0.02",
            "--out",
            s(&out),
        ]);
        refused(
            &o,
            &["non-finite", "at t = ", "coil.resistance_ohm = 1e-300"],
        );
        assert!(
            !out.exists(),
            "{model}: the failed run left {:?}",
            files(&out)
        );
    }
    // In a sweep the point fails; the others stand, and the CSV says which failed.
    let out = dir.path().join("sweep");
    let o = run(&[
        "sweep",
        "--vary",
        "coil.resistance_ohm=108,1e-300",
        "--duration",
        "0.05",
        "--out",
        s(&out),
    ]);
    let (stdout, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 3, "{csv}");
    assert!(rows[2].contains("non-finite"), "{csv}");
    assert!(
        !rows[2].contains(",NaN") && !rows[2].contains(",inf"),
        "{csv}"
    );
    assert!(stdout.contains("2 points (1 failed)"), "{stdout}");
    // Every point failing is not a success, and writes nothing.
    let out = dir.path().join("sweep-all");
    let o = run(&[
        "sweep",
        "--vary",
        "coil.resistance_ohm=1e-300,2e-300",
        "--duration",
        "0.05",
        "--out",
        s(&out),
    ]);
    refused(&o, &["every point of the sweep failed", "nothing written"]);
    assert!(!out.exists(), "{:?}", files(&out));
}

#[test]
fn work_is_bounded_before_anything_is_allocated() {
    //! Under a 3 GB address-space limit, inputs that would need tens of gigabytes are refused
    //! with exit 2 (an allocation failure would abort with 134 instead), naming the limit and
    //! the keys or flags that multiply into it.
    let dir = tempfile::tempdir().unwrap();
    let limited = |args: &[&str]| -> Output {
        let quoted: Vec<String> = args.iter().map(|a| format!("'{a}'")).collect();
        Command::new("sh")
            .arg("-c")
            .arg(format!(
                "ulimit -v 3000000; exec '{}' {}",
                env!("CARGO_BIN_EXE_spinwing"),
                quoted.join(" ")
            ))
            .output()
            .unwrap()
    };
    let out = dir.path().join("o");
    // samples = duration × output rate: 600 s at 1 MHz is 6e8 samples, ~115 GB.
    let o = limited(&[
        "simulate",
        "--duration",
        "600",
        "--set",
        "simulation.output_rate_hz=1e6",
        "--out",
        s(&out),
    ]);
    refused(
        &o,
        &["simulation.duration_s", "simulation.output_rate_hz", "1e7"],
    );
    // The rigid step against the duration.
    let o = limited(&[
        "simulate",
        "--model",
        "rigid",
        "--duration",
        "600",
        "--set",
        "simulation.rigid_step_us=0.001",
        "--out",
        s(&out),
    ]);
    refused(&o, &["simulation.rigid_step_us", "steps exceeds the limit"]);
    // Drive half-periods against the duration.
    let o = limited(&[
        "simulate",
        "--duration",
        "600",
        "--set",
        "drive.frequency_hz=1e9",
        "--out",
        s(&out),
    ]);
    refused(&o, &["drive.frequency_hz"]);
    // A sweep grid of 10⁸ points is refused before a single robot is built.
    let o = limited(&[
        "sweep",
        "--vary",
        "drive.voltage_v=1:3:10000",
        "--vary",
        "drive.frequency_hz=490:510:10000",
        "--out",
        s(&out),
    ]);
    refused(&o, &["100000000 points", "limit of 100000"]);
    // Video frame counts, computed before the list is built; 1e300 must not overflow to "none".
    for slowmo in ["1e7", "1e300"] {
        let o = limited(&["video", "--slowmo", slowmo, "--out", s(&out.join("v.mp4"))]);
        refused(&o, &["frames requested", "--slowmo", slowmo]);
    }
    // The other limits of the README's table.
    let o = limited(&["simulate", "--duration", "601", "--out", s(&out)]);
    refused(&o, &["--duration", "600"]);
    let o = limited(&[
        "simulate",
        "--set",
        "field_fit.table_points=1000001",
        "--out",
        s(&out),
    ]);
    refused(&o, &["field_fit.table_points", "100000"]);
    let o = limited(&[
        "render",
        "--at",
        "0.1",
        "--width",
        "9000",
        "--out",
        s(&out.join("r.png")),
    ]);
    refused(&o, &["--width 9000", "8192"]);
    // An export of ten minutes would be 6e6 keyframes, a 1.5 GB file and ten minutes of work:
    // refused before the run.
    let o = limited(&[
        "export",
        "--from",
        "0",
        "--to",
        "599",
        "--out",
        s(&out.join("r.glb")),
    ]);
    refused(
        &o,
        &["--from 0 --to 599", "simulation.output_rate_hz", "200000"],
    );
    // At the limit the count is the one the writer makes (both ends sampled): 20 s at 10 kHz
    // is 200 001 samples, refused before the run, not after it.
    let o = limited(&[
        "export",
        "--from",
        "1",
        "--to",
        "21",
        "--out",
        s(&out.join("r.glb")),
    ]);
    let err = refused(&o, &["--from 1 --to 21", "200001 trace samples"]);
    assert!(!err.contains("ms holds"), "refused after the run: {err}");
    // A robot file that never ends (/dev/zero) is read no further than the size limit.
    let o = limited(&["simulate", "--robot", "/dev/zero", "--out", s(&out)]);
    refused(&o, &["/dev/zero", "larger than"]);
    assert!(!out.exists());
}

#[test]
fn a_videos_memory_follows_its_window_not_its_end_time() {
    //! The same 13-frame window at t = 1 s and at t = 300 s: the later one simulates 300 s but
    //! keeps the run before its window at 100 samples per second, so its peak memory is within
    //! 100 MiB of the earlier one (at the old ≥ 50 kHz it was 2.9 GB more).
    let dir = tempfile::tempdir().unwrap();
    let peak = |from: f64| -> f64 {
        let out = dir.path().join(format!("v{from}"));
        let o = run(&[
            "video",
            "--from",
            &from.to_string(),
            "--to",
            &(from + 0.004).to_string(),
            "--slowmo",
            "100",
            "--format",
            "png",
            "--width",
            "96",
            "--height",
            "64",
            "--out",
            s(&out),
        ]);
        let (stdout, err) = text(&o);
        assert!(o.status.success(), "{err}");
        assert_eq!(files(&out).len(), 13, "{:?}", files(&out));
        stdout
            .split("peak memory ")
            .nth(1)
            .and_then(|r| r.split_whitespace().next())
            .and_then(|m| m.parse().ok())
            .unwrap_or_else(|| panic!("no peak memory in {stdout}"))
    };
    let (near, far) = (peak(1.0), peak(300.0));
    assert!(
        far - near < 100.0,
        "peak {near} MiB at 1 s, {far} MiB at 300 s"
    );
}

#[test]
fn meaningless_numbers_are_flagged_or_refused() {
    //! Too short a run, too low an output rate, a ratchet kind the reduced model lacks: loud
    //! warnings in the table and in metrics.json, with the fix. A duplicate --vary is an error;
    //! a --vary range keeps full precision; calibrate that misses its targets writes nothing.
    let dir = tempfile::tempdir().unwrap();
    let warned = |args: &[&str], needle: &str| {
        let out = dir.path().join("w");
        let mut all = args.to_vec();
        all.extend(["--out", s(&out)]);
        let o = run(&all);
        let (stdout, err) = text(&o);
        assert!(o.status.success(), "{err}");
        assert!(
            stdout.contains("WARNING") && stdout.contains(needle),
            "{stdout}"
        );
        let m: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("metrics.json")).unwrap()).unwrap();
        assert!(
            m["warnings"]
                .as_array()
                .unwrap()
                .iter()
                .any(|w| w.as_str().unwrap().contains(needle)),
            "{m}"
        );
    };
    warned(
        &["simulate", "--duration", "0.001"],
        "shorter than one coil cycle",
    );
    warned(
        &[
            "simulate",
            "--duration",
            "0.3",
            "--set",
            "simulation.output_rate_hz=300",
        ],
        "samples per coil cycle",
    );
    warned(
        &[
            "simulate",
            "--duration",
            "0.2",
            "--set",
            "ratchet.kind=toothed",
        ],
        "the reduced model uses the ideal clutch",
    );
    // The table never prints a negative zero.
    let o = run(&[
        "simulate",
        "--duration",
        "0.001",
        "--out",
        s(&dir.path().join("z")),
    ]);
    let (stdout, _) = text(&o);
    assert!(!stdout.contains("-0.000 "), "{stdout}");

    let out = dir.path().join("sweep");
    let o = run(&[
        "sweep",
        "--vary",
        "drive.voltage_v=2,3",
        "--vary",
        "V_max=2,3",
        "--out",
        s(&out),
    ]);
    refused(&o, &["drive.voltage_v", "twice"]);
    assert!(!out.exists());
    let o = run(&[
        "sweep",
        "--vary",
        "aero.drag_coefficient_offset=1.000000000001:1.000000000002:2",
        "--duration",
        "0.02",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert!(
        csv.contains("1.000000000001") && csv.contains("1.000000000002"),
        "{csv}"
    );

    let robot = dir.path().join("fitted.toml");
    let o = run(&[
        "calibrate",
        "--fit",
        "drive.voltage_v=2.9:3.0",
        "--target",
        "f_wing_rev_s=200",
        "--duration",
        "0.3",
        "--out",
        s(&robot),
    ]);
    refused(&o, &["did not reach its targets", "nothing written"]);
    assert!(!robot.exists());
}

/// Runs two identical `video` processes into the same file at once.
fn race(out: &Path, format: &str) -> [Output; 2] {
    let start = || {
        spinwing()
            .args([
                "video",
                "--from",
                "0.2",
                "--to",
                "0.202",
                "--slowmo",
                "100",
                "--width",
                "96",
                "--height",
                "64",
                "--format",
                format,
                "--out",
                s(out),
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (start(), start());
    [a.wait_with_output().unwrap(), b.wait_with_output().unwrap()]
}

fn have(program: &str) -> bool {
    Command::new(program)
        .arg("-version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

#[test]
fn outputs_are_atomic_as_a_set_and_safe_side_by_side() {
    let dir = tempfile::tempdir().unwrap();
    // Two identical videos into one --out, three times: both succeed, and the file is whole.
    let (format, name) = if have("ffmpeg") {
        ("mp4", "race.mp4")
    } else {
        ("gif", "race.gif")
    };
    let out = dir.path().join(name);
    for round in 0..3 {
        for o in race(&out, format) {
            assert!(o.status.success(), "round {round}: {}", text(&o).1);
        }
        if format == "mp4" {
            let probe = Command::new("ffprobe")
                .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
                .args(["-show_entries", "stream=nb_read_frames", "-of", "csv=p=0"])
                .arg(&out)
                .output()
                .unwrap();
            let frames = String::from_utf8_lossy(&probe.stdout);
            assert_eq!(frames.trim(), "7", "round {round}: {}", text(&probe).1);
        } else {
            let f = std::fs::File::open(&out).unwrap();
            let d = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(f)).unwrap();
            use image::AnimationDecoder;
            assert_eq!(d.into_frames().count(), 7, "round {round}");
        }
        assert_eq!(files(dir.path()), [name], "round {round}: temporaries left");
    }

    // A PNG sequence into a folder holding an older, longer one leaves no stale frames.
    let seq = dir.path().join("seq");
    let frames = |to: &str| {
        let o = run(&[
            "video",
            "--from",
            "0.2",
            "--to",
            to,
            "--slowmo",
            "100",
            "--width",
            "64",
            "--height",
            "48",
            "--format",
            "png",
            "--out",
            s(&seq),
        ]);
        assert!(o.status.success(), "{}", text(&o).1);
        files(&seq)
    };
    assert_eq!(frames("0.204").len(), 13);
    let short = frames("0.202");
    assert_eq!(short.len(), 7, "{short:?}");
    assert_eq!(short.last().unwrap(), "frame_00006.png");

    // A failed run leaves no --out folder it created; an existing folder named as an output
    // file, and a name too long for its temporary name, are refused before any work.
    let fresh = dir.path().join("fresh").join("deeper");
    let o = run(&[
        "simulate",
        "--set",
        "coil.resistance_ohm=1e-300",
        "--duration",
        "0.01",
        "--out",
        s(&fresh),
    ]);
    refused(&o, &["non-finite"]);
    assert!(!dir.path().join("fresh").exists());
    let o = run(&["render", "--at", "0.1", "--out", s(dir.path())]);
    refused(&o, &["folder"]);
    let long = dir.path().join(format!("{}.png", "x".repeat(240)));
    let o = run(&["render", "--at", "0.1", "--out", s(&long)]);
    refused(&o, &["too long"]);

    // Commands write their files before printing: `paper | head -1` still writes everything.
    let paper = dir.path().join("paper");
    let status = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "'{}' paper --out '{}' | head -1 > /dev/null",
            env!("CARGO_BIN_EXE_spinwing"),
            s(&paper)
        ))
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(files(&paper), ["paper.json", "paper.md"]);
}

#[test]
fn sigint_and_sigterm_remove_temporary_files() {
    //! A video interrupted while it encodes: exit 128 + the signal, a message, and nothing left
    //! in its folder (neither the temporary file nor a half-written video).
    for (signal, code) in [("TERM", 143), ("INT", 130)] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("long.gif");
        let child = spinwing()
            .args([
                "video", "--from", "0.2", "--to", "0.3", "--slowmo", "200", "--width", "96",
                "--height", "64", "--format", "gif", "--out",
            ])
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Wait for the temporary file to appear (the frames are being encoded).
        let t0 = std::time::Instant::now();
        while files(dir.path()).is_empty() {
            assert!(t0.elapsed().as_secs() < 120, "no temporary file appeared");
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        let status = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(code), "{}", text(&o).1);
        assert!(
            text(&o).1.contains("temporary files removed"),
            "{}",
            text(&o).1
        );
        assert!(
            files(dir.path()).is_empty(),
            "{signal}: left {:?}",
            files(dir.path())
        );
    }
}

fn script(dir: &Path, name: &str, body: &str) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let p = dir.join(name);
    std::fs::write(&p, format!("#!/bin/sh\n{body}\n")).unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    p
}

#[test]
fn external_programs_fail_loudly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("v.mp4");
    let video = |env: &[(&str, &str)]| {
        let mut c = spinwing();
        c.args([
            "video", "--from", "0.2", "--to", "0.202", "--slowmo", "100", "--width", "64",
            "--height", "48", "--format", "mp4", "--out",
        ])
        .arg(&out);
        for (k, v) in env {
            c.env(k, v);
        }
        c.output().unwrap()
    };
    // An ffmpeg that answers -version but exits at once on the real job (a bad encoder):
    // its own stderr is reported, the exit is non-zero and not SIGPIPE's 141.
    let fake = script(
        dir.path(),
        "fakeff",
        "if [ \"$1\" = -version ]; then echo 'ffmpeg version fake'; exit 0; fi\n\
         echo \"Unknown encoder 'libx264'\" >&2; exit 1",
    );
    let o = video(&[("SPINWING_FFMPEG", s(&fake))]);
    let (_, err) = text(&o);
    assert!(
        !o.status.success() && o.status.code() != Some(141),
        "{:?}",
        o.status
    );
    assert!(err.contains("Unknown encoder 'libx264'"), "{err}");
    assert_eq!(files(dir.path()), ["fakeff"], "left a partial video");
    // SPINWING_FFMPEG naming a missing file says so.
    let o = video(&[("SPINWING_FFMPEG", "/no/such/ffmpeg")]);
    refused(&o, &["SPINWING_FFMPEG=/no/such/ffmpeg"]);
    // WGPU_BACKEND=nonsense names the variable.
    let o = run(&[
        "render",
        "--at",
        "0.1",
        "--width",
        "160",
        "--height",
        "96",
        "--out",
        s(&dir.path().join("r.png")),
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let o = spinwing()
        .args([
            "render",
            "--at",
            "0.1",
            "--width",
            "160",
            "--height",
            "96",
            "--out",
            s(&dir.path().join("r2.png")),
        ])
        .env("WGPU_BACKEND", "nonsense")
        .output()
        .unwrap();
    refused(&o, &["WGPU_BACKEND", "nonsense"]);
    // Mesa's runtime-folder warning never shows on a successful run.
    let o = spinwing()
        .args([
            "render",
            "--at",
            "0.1",
            "--width",
            "160",
            "--height",
            "96",
            "--out",
            s(&dir.path().join("r3.png")),
        ])
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(!text(&o).1.contains("XDG_RUNTIME_DIR"), "{}", text(&o).1);
}

#[test]
fn merges_and_messages_tell_the_truth() {
    let dir = tempfile::tempdir().unwrap();
    let shard = |i: usize, duration: &str| {
        let out = dir.path().join(format!("s{i}-{duration}"));
        let o = run(&[
            "sweep",
            "--vary",
            "drive.voltage_v=2.5,3,3.5",
            "--duration",
            duration,
            "--shard",
            &format!("{i}/2"),
            "--out",
            s(&out),
        ]);
        assert!(o.status.success(), "{}", text(&o).1);
        out.join(format!("sweep-shard-{i}-of-2.csv"))
    };
    let (a, b) = (shard(0, "0.05"), shard(1, "0.05"));
    let other = shard(1, "0.06");
    let merged = dir.path().join("merged.csv");
    let merge = |inputs: &[&Path], out: &Path| {
        let mut c = spinwing();
        c.arg("sweep-merge");
        for i in inputs {
            c.arg(i);
        }
        c.arg("--out").arg(out).output().unwrap()
    };
    assert!(merge(&[&a, &b], &merged).status.success());
    let o = merge(&[&a], &dir.path().join("m1.csv"));
    refused(&o, &["shards missing: 1/2"]);
    let o = merge(&[&a, &other], &dir.path().join("m2.csv"));
    refused(&o, &["duration"]);
    let cut = dir.path().join("cut.csv");
    let t = std::fs::read_to_string(&b).unwrap();
    std::fs::write(&cut, &t[..t.len() - 7]).unwrap();
    let o = merge(&[&a, &cut], &dir.path().join("m3.csv"));
    refused(&o, &["row"]);
    let o = merge(&[&a, &b], &a);
    refused(&o, &["--out"]);
    assert!(!dir.path().join("m1.csv").exists() && !dir.path().join("m3.csv").exists());

    // Messages: no flag the user did not give, no 309-digit number, no serde jargon, the presets
    // when --robot names no file, --at -1 refused as a value.
    let out = dir.path().join("o");
    let err = refused(
        &run(&[
            "simulate",
            "--set",
            "drive.voltage_v=1e308",
            "--out",
            s(&out),
        ]),
        &["drive.voltage_v", "1e308"],
    );
    assert!(!err.contains("00000000000000000000"), "{err}");
    let err = refused(
        &run(&["simulate", "--set", "ratchet.kind=3", "--out", s(&out)]),
        &["ratchet.kind"],
    );
    assert!(
        !err.contains("untagged") && !err.contains("variant"),
        "{err}"
    );
    refused(
        &run(&[
            "simulate",
            "--robot",
            "no-such-robot.toml",
            "--out",
            s(&out),
        ]),
        &["printed", "calibrated"],
    );
    refused(
        &run(&["render", "--at", "-1", "--out", s(&out)]),
        &["--at -1"],
    );
    // A run a command derives from its flags (a still 1 ms past --at plus half its exposure,
    // a video or export past --to) names those flags, not simulation.duration_s, which the
    // user never set, and prints the length short; computed numbers print short too.
    let png = dir.path().join("late.png");
    for (args, needles) in [
        (
            vec![
                "render",
                "--at",
                "599.99",
                "--exposure-us",
                "100000",
                "--out",
                s(&png),
            ],
            vec!["--at 599.99 and --exposure-us 100000", "600.041 s", "600 s"],
        ),
        (
            vec![
                "video",
                "--from",
                "599.9",
                "--to",
                "599.9999",
                "--slowmo",
                "1",
                "--fps",
                "30",
                "--exposure-us",
                "1000",
                "--format",
                "png",
                "--out",
                s(&out),
            ],
            vec!["--to 599.9999 and --exposure-us 1000", "600.0009 s"],
        ),
        (
            vec!["compare", "--duration", "700", "--out", s(&out)],
            vec!["--duration", "700"],
        ),
        (
            vec![
                "video",
                "--from",
                "1",
                "--to",
                "1.01",
                "--exposure-us",
                "333",
                "--format",
                "png",
                "--out",
                s(&out),
            ],
            vec!["--exposure-us 333", "166.7 µs"],
        ),
    ] {
        let err = refused(&run(&args), &needles);
        assert!(!err.contains("simulation.duration_s ="), "{err}");
        assert!(!err.contains("0000000"), "{err}");
        assert!(!err.contains("6666666"), "{err}");
    }
    assert!(!png.exists() && !out.exists());
    let empty = dir.path().join("empty.toml");
    std::fs::write(&empty, "").unwrap();
    let err = refused(
        &run(&[
            "simulate",
            "--robot",
            s(&empty),
            "--duration",
            "0.1",
            "--out",
            s(&out),
        ]),
        &["name"],
    );
    assert!(!err.contains("--set"), "{err}");
    // A key of an optional table the file omits can still be set.
    let no_rigid: String = spinwing::params::CALIBRATED_TOML
        .split("\n[")
        .filter(|t| !t.starts_with("rigid]") && !t.starts_with("geometry]"))
        .collect::<Vec<_>>()
        .join("\n[");
    let f = dir.path().join("no-rigid.toml");
    std::fs::write(&f, no_rigid).unwrap();
    let o = run(&[
        "simulate",
        "--robot",
        s(&f),
        "--set",
        "rigid.min_steps_per_spring_period=25",
        "--duration",
        "0.02",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
}

#[test]
fn messages_blame_the_key_that_causes_them() {
    // Each error names the key (or keys) a user changes to fix it, shows that key's own value,
    // speaks of tables and whole numbers rather than Rust types, and names the robot once.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    for (set, needles, absent) in [
        // One sample spans no time: the run is refused, naming both keys of the product.
        (
            vec!["--set", "simulation.output_rate_hz=1e-9"],
            vec![
                "simulation.output_rate_hz",
                "simulation.duration_s",
                "two samples",
            ],
            vec!["0.000 ms"],
        ),
        (
            vec!["--duration", "1e-9"],
            vec![
                "simulation.output_rate_hz",
                "1e-9 s",
                "two samples",
                "simulation.duration_s, from --duration 1e-9",
            ],
            vec!["0.000 ms"],
        ),
        // A swing too small to fit against is the swing's fault, not the field's.
        (
            vec!["--set", "field_fit.y_max_mm=1e-300"],
            vec!["field_fit.y_max_mm", "field_fit.b_scale"],
            vec!["e-1 N/A", "magnet.remanence_t"],
        ),
        // The arm's clearance shows the arm's value and the two keys its bound comes from.
        (
            vec!["--set", "coil.outer_diameter_mm=1000"],
            vec![
                "coil.arm_radius_mm` = 4",
                "coil.outer_diameter_mm / 2",
                "ratchet.ring_outer_diameter_mm / 2",
                "502",
            ],
            vec!["-49"],
        ),
        // A step too large for both springs names the one whose bound it must meet.
        (
            vec![
                "--model",
                "rigid",
                "--set",
                "simulation.rigid_step_us=1000",
                "--duration",
                "0.01",
            ],
            vec!["simulation.rigid_step_us", "steel spring", "10.93 µs"],
            vec!["titanium"],
        ),
        // NaN as Rust and Python print it (TOML spells it `nan`) is a non-finite number,
        // refused by the key's range, not a string of the wrong type.
        (
            vec!["--set", "drive.voltage_v=NaN"],
            vec!["drive.voltage_v` = NaN is out of range", "finite"],
            vec!["string"],
        ),
        (
            vec!["--set", "drive.voltage_v=-Infinity"],
            vec!["drive.voltage_v` = -inf is out of range"],
            vec!["string"],
        ),
        // A label is one line: a newline in it would break every CSV's `# robot:` comment.
        (
            vec!["--set", "name=evil\nname,x"],
            vec!["key `name`", "control characters", "\\n at byte 4"],
            vec![],
        ),
        // Rules whose bound comes from several keys name the one changed among them.
        (
            vec!["--set", "aero.drag_coefficient_amplitude=1500"],
            vec!["aero.drag_coefficient_amplitude (1500)", "-748.1)"],
            vec!["0000000"],
        ),
        (
            vec!["--set", "coil.resistance_ohm=108000"],
            vec!["coil.resistance_ohm", "field_fit.b_scale", "0.0128 mW"],
            vec![],
        ),
        (
            vec!["--set", "coil.arm_radius_mm=4000"],
            vec![
                "field_fit.table_half_range_mm",
                "coil.arm_radius_mm",
                "±0.0573°",
                "simulation.initial_coil_angle_deg",
            ],
            vec!["swung"],
        ),
        // A section given a value, a count given as a float.
        (
            vec!["--set", "drive=3"],
            vec!["table of keys", "spinwing keys drive"],
            vec![
                "struct",
                "calibrated: calibrated",
                "`calibrated`: calibrated",
            ],
        ),
        (
            vec!["--set", "coil.turns_axial=1e9"],
            vec![
                "coil.turns_axial",
                "whole number",
                "without a point or an exponent",
            ],
            vec!["u32", "`calibrated`: calibrated"],
        ),
    ] {
        let mut args = vec!["simulate"];
        args.extend(&set);
        args.extend(["--out", s(&out)]);
        let err = refused(&run(&args), &needles);
        for a in absent {
            assert!(!err.contains(a), "stderr should not contain `{a}`: {err}");
        }
    }
    assert!(!out.exists());
    // A file that lacks a key or a table names it in full and says where it goes.
    let base = spinwing::params::CALIBRATED_TOML;
    let no_drive: String = base
        .split("\n[")
        .filter(|t| !t.starts_with("drive]"))
        .collect::<Vec<_>>()
        .join("\n[");
    let no_length = base.replacen("beam_length_mm", "# beam_length_mm", 1);
    for (text, needles) in [
        (
            no_drive,
            vec!["key `drive`", "no `[drive]` table", "spinwing keys drive"],
        ),
        (
            no_length,
            vec![
                "key `titanium_spring.beam_length_mm`",
                "under `[titanium_spring]`",
            ],
        ),
    ] {
        let f = dir.path().join("lacking.toml");
        std::fs::write(&f, text).unwrap();
        let err = refused(
            &run(&["simulate", "--robot", s(&f), "--out", s(&out)]),
            &needles,
        );
        assert!(
            !err.contains("field") && !err.contains("top level"),
            "{err}"
        );
    }
    // A scaled robot out of range names the factor that put it there.
    for (args, needles) in [
        (
            vec!["--mass-factor", "1e300"],
            vec!["--mass-factor 1e300", "aero.wing_length_mm"],
        ),
        (
            vec!["--voltage-exponent", "nan"],
            vec!["--voltage-exponent", "finite"],
        ),
    ] {
        let mut all = vec!["scale"];
        all.extend(&args);
        all.extend(["--out", s(&out)]);
        refused(&run(&all), &needles);
    }
    // A `keys` filter that matches nothing is a typo: exit 2 with the nearest keys.
    refused(
        &run(&["keys", "stifnes"]),
        &["keys stifnes", "steel_spring.stiffness"],
    );
    // The same rule holds where a run length comes from a command's own flags.
    refused(
        &run(&[
            "sweep",
            "--vary",
            "drive.voltage_v=3,3.5",
            "--set",
            "simulation.output_rate_hz=0.1",
            "--duration",
            "1",
            "--out",
            s(&out),
        ]),
        &["simulation.output_rate_hz"],
    );
}

#[test]
fn tables_hold_numbers_or_nothing() {
    // A comparison of runs too short to spin up: no t95, wings at rest. Its tables leave the
    // missing value's cells empty (CSV) or "—" (Markdown), never NaN, and print a tiny number
    // with an exponent, not fifty zeros.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    let o = run(&["compare", "--duration", "0.001", "--out", s(&out)]);
    assert!(o.status.success(), "{}", text(&o).1);
    let csv = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    let md = std::fs::read_to_string(out.join("compare.md")).unwrap();
    for t in [&csv, &md, &text(&o).0] {
        assert!(!t.contains("NaN") && !t.contains("inf"), "{t}");
        assert!(!t.contains("0000000000"), "{t}");
    }
    let t95 = csv.lines().find(|l| l.starts_with("t95_s,")).unwrap();
    assert_eq!(t95, "t95_s,,,,", "{csv}");
    assert!(md.contains("| t95_s | — | — | — | — |"), "{md}");
    // Every other cell reads back as a finite number.
    for line in csv.lines().filter(|l| !l.starts_with('#')).skip(1) {
        for cell in line.split(',').skip(1).filter(|c| !c.is_empty()) {
            let v: f64 = cell.parse().unwrap_or_else(|_| panic!("{line}"));
            assert!(v.is_finite(), "{line}");
        }
    }
}

#[test]
fn links_that_lead_nowhere_are_named_as_such() {
    // An --out that is (or runs through) a symbolic link loop or a link to nothing is refused
    // naming the link, not with the bare "File exists" that creating the folder would give.
    let dir = tempfile::tempdir().unwrap();
    let a_loop = dir.path().join("loop");
    std::os::unix::fs::symlink(&a_loop, &a_loop).unwrap();
    let dangling = dir.path().join("dangling");
    std::os::unix::fs::symlink(dir.path().join("no-such-target"), &dangling).unwrap();
    for out in [a_loop.clone(), dangling.clone(), dangling.join("sub")] {
        let err = refused(
            &run(&["simulate", "--duration", "0.01", "--out", s(&out)]),
            &["symbolic link whose target cannot be reached"],
        );
        assert!(!err.contains("File exists"), "{err}");
    }
    assert!(!dir.path().join("no-such-target").exists());
}
