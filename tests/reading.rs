//! What a user reads is true, traceable and findable (issue 16): the plots' reference lines, one
//! definition of "engaged", arithmetic labelled as such, steady-state warnings, absolute
//! differences near zero, provenance in every output, `keys`, `--where/--best`, and calibrate's
//! file keeping its source's comments.

use spinwing::robot::Robot;
use spinwing::study::sweep::csv_cells;
use spinwing::trace::ModelKind;
use std::path::Path;
use std::process::Command;

fn spinwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_spinwing"))
}

fn ok(c: &mut Command) -> String {
    let o = c.output().unwrap();
    assert!(
        o.status.success(),
        "{:?}: {}",
        c,
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn sweep(dir: &Path, extra: &[&str]) -> String {
    let mut c = spinwing();
    c.args([
        "sweep",
        "--vary",
        "drive.voltage_v=2.2:3.4:4",
        "--vary",
        "drive.frequency_hz=498,500,502",
        "--duration",
        "0.6",
    ])
    .args(extra)
    .arg("--out")
    .arg(dir);
    ok(&mut c)
}

#[test]
fn the_g_per_w_lines_are_drawn_at_their_slopes() {
    //! In the SVG of lift against power, the five lines of constant lift-to-power (1, 1.5, 2,
    //! 2.5, 3 g/W) start at the plot's origin and rise at slopes in the ratio of their g/W (to
    //! pixel rounding, 1 %): each is drawn at its own slope and clipped to the plot, not to the
    //! same corner.
    let dir = tempfile::tempdir().unwrap();
    sweep(dir.path(), &[]);
    let svg = std::fs::read_to_string(dir.path().join("lift-vs-power.svg")).unwrap();
    // The iso-lines: the two-point, 2-px-wide polylines that rise across the plot (the legend's
    // samples are short and flat, the axes and grid 1 px wide).
    let mut slopes: Vec<f64> = Vec::new();
    let mut starts = Vec::new();
    for chunk in svg.split("<polyline").skip(1) {
        let tag = chunk.split('>').next().unwrap_or("");
        if !tag.contains("stroke-width=\"2\"") {
            continue;
        }
        let Some(pts) = tag
            .split("points=\"")
            .nth(1)
            .and_then(|p| p.split('"').next())
        else {
            continue;
        };
        let xy: Vec<(f64, f64)> = pts
            .split_whitespace()
            .filter_map(|p| {
                let (x, y) = p.split_once(',')?;
                Some((x.parse().ok()?, y.parse().ok()?))
            })
            .collect();
        if let [a, b] = xy[..] {
            // SVG y grows downwards.
            if b.0 - a.0 > 50.0 && a.1 - b.1 > 50.0 {
                slopes.push((a.1 - b.1) / (b.0 - a.0));
                starts.push(a);
            }
        }
    }
    assert!(
        starts.windows(2).all(|w| w[0] == w[1]),
        "one origin: {starts:?}"
    );
    assert_eq!(slopes.len(), 5, "iso-lines found: {slopes:?}");
    for (s, gw) in slopes.iter().zip([1.0, 1.5, 2.0, 2.5, 3.0]) {
        let ratio = s / slopes[0];
        assert!(
            (ratio - gw).abs() < 0.01 * gw,
            "{gw} g/W: slope ratio {ratio} ({slopes:?})"
        );
    }
}

#[test]
fn engaged_has_one_definition_in_metrics_and_plots() {
    //! The rigid model's shaft chatters at k_con = 200: its sampled 0/1 `engaged` channel
    //! aliases with catches shorter than a sample. The metric and the compare plot's whole-run
    //! panel both use the time engaged (the cumulative `t_engaged`): over the steady window the
    //! plot's per-cycle shares average to the metric exactly.
    let r = Robot::load(
        "calibrated",
        &[
            "steel_spring.stiffness=200".into(),
            "simulation.rigid_step_us=4".into(),
            "simulation.duration_s=1".into(),
        ],
    )
    .unwrap();
    let t = r.simulate(ModelKind::Rigid, &mut |_| {}).unwrap();
    let m = r.metrics(&t).unwrap();
    let shares = spinwing::plot::engaged_share_per_cycle(&t);
    let window: Vec<f64> = shares
        .iter()
        .filter(|(mid, _)| *mid > m.window_start_s * 1000.0 && *mid < m.window_end_s * 1000.0)
        .map(|s| s.1)
        .collect();
    let mean = window.iter().sum::<f64>() / window.len() as f64;
    // 2e-6: at 252.5 Hz a coil cycle (3.9604 ms) is no whole number of 0.1 ms samples, so the
    // per-cycle shares' edges and the window's differ by a fraction of a sample's engaged time.
    assert!(
        (mean - m.engaged_fraction).abs() < 2e-6,
        "plot {mean} vs metric {}",
        m.engaged_fraction
    );
    assert!(
        m.engagements_per_cycle > 1.0,
        "chatter is counted: {}",
        m.engagements_per_cycle
    );
}

#[test]
fn the_papers_own_arithmetic_is_labelled_and_sits_beside_the_model() {
    let dir = tempfile::tempdir().unwrap();
    ok(spinwing()
        .args(["paper", "--no-mechanism", "--out"])
        .arg(dir.path()));
    let rows: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("paper.json")).unwrap()).unwrap();
    let find = |q: &str| {
        rows.as_array()
            .unwrap()
            .iter()
            .find(|r| r["quantity"].as_str().unwrap().contains(q))
            .unwrap_or_else(|| panic!("no row {q}"))
            .clone()
    };
    let arith = find("260 mg: lift-to-power, the paper's arithmetic");
    assert_eq!(arith["verdict"], "arithmetic");
    // The model's row is the scaled robot simulated: a verdict of its own, never "arithmetic"
    // (3.54 g/W for the calibrated robot: the paper's 3.6 within its rounding).
    let model = find("260 mg: lift-to-power, spinwing's model");
    assert_ne!(model["verdict"], "arithmetic");
    assert!(
        model["spinwing"].as_str().unwrap().starts_with("3.5"),
        "{model}"
    );
    // No row that is arithmetic says "match".
    assert_eq!(find("I_wing = (1/12)")["verdict"], "arithmetic");
}

#[test]
fn an_unsteady_run_is_flagged_and_a_steady_one_is_not() {
    //! A toothed ratchet catching 10 times a turn, driven at 2.4 V, wanders from cycle to cycle
    //! between its catch locks (at 2.75 V it locks at one 36° pitch a cycle, 25.25 rev/s, and is
    //! steady); the calibrated ideal clutch at 2 s is steady.
    let toothed = Robot::load(
        "calibrated",
        &[
            "ratchet.kind=toothed".into(),
            "ratchet.ring_teeth=10".into(),
            "drive.voltage_v=2.4".into(),
        ],
    )
    .unwrap();
    let m = toothed
        .metrics(&toothed.simulate(ModelKind::Rigid, &mut |_| {}).unwrap())
        .unwrap();
    assert!(!m.steady_state.steady, "{:?}", m.steady_state);
    assert!(
        m.warnings.iter().any(|w| w.contains("not at steady state")),
        "{:?}",
        m.warnings
    );
    let cal = Robot::load("calibrated", &[]).unwrap();
    let m = cal
        .metrics(&cal.simulate(ModelKind::Reduced, &mut |_| {}).unwrap())
        .unwrap();
    assert!(m.steady_state.steady, "{:?}", m.steady_state);
    assert!(
        m.warnings.iter().all(|w| !w.contains("steady")),
        "{:?}",
        m.warnings
    );
}

#[test]
fn every_output_records_what_produced_it_and_near_zero_differences_are_absolute() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(spinwing()
        .args([
            "simulate",
            "--set",
            "k_con=160",
            "--duration",
            "0.5",
            "--out",
        ])
        .arg(d.join("sim")));
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("sim/metrics.json")).unwrap()).unwrap();
    let p = &m["provenance"];
    assert_eq!(p["robot_origin"], "calibrated");
    assert_eq!(p["model"], "reduced");
    assert!(p["spinwing_version"]
        .as_str()
        .is_some_and(|v| !v.is_empty()));
    let sets: Vec<&str> = p["overrides"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(
        sets.contains(&"k_con=160") && sets.contains(&"simulation.duration_s=0.5"),
        "{sets:?}"
    );
    ok(spinwing()
        .args(["compare", "--duration", "0.3", "--out"])
        .arg(d.join("cmp")));
    let md = std::fs::read_to_string(d.join("cmp/compare.md")).unwrap();
    assert!(
        md.contains("robot calibrated") && md.contains("spinwing "),
        "{md}"
    );
    let csv = std::fs::read_to_string(d.join("cmp/compare.csv")).unwrap();
    assert!(csv.starts_with("# written by spinwing"));
    let residual = csv
        .lines()
        .find(|l| l.starts_with("ledger_residual_relative,"))
        .unwrap();
    assert!(
        residual.ends_with(','),
        "no relative difference of a ~0 quantity: {residual}"
    );
    assert!(!md.contains("ledger_residual_relative | 0.000000 | 0.0000") || md.contains("| — |"));
    sweep(&d.join("sw"), &[]);
    let sw = std::fs::read_to_string(d.join("sw/sweep.csv")).unwrap();
    assert!(sw.contains("# robot: paper robot, calibrated") && sw.contains("# grid: --vary"));
    let svg = std::fs::read_to_string(d.join("sw/lift-vs-power.svg")).unwrap();
    assert!(svg.contains("robot calibrated"), "plot caption");
    ok(spinwing()
        .args(["plot", "--duration", "0.3", "--out"])
        .arg(d.join("plots")));
    let svg = std::fs::read_to_string(d.join("plots/fig5-dynamics.svg")).unwrap();
    assert!(
        svg.contains("robot calibrated") && svg.contains("spinwing "),
        "Fig. 5 caption"
    );
}

#[test]
fn keys_lists_every_key_of_the_robot_file() {
    let out = ok(spinwing().args(["keys", "--json"]));
    let keys: serde_json::Value = serde_json::from_str(&out).unwrap();
    let listed: Vec<&str> = keys
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k["key"].as_str().unwrap())
        .collect();
    let file: toml::Value = spinwing::params::CALIBRATED_TOML.parse().unwrap();
    let all = spinwing::params::leaf_keys(&file);
    assert!(all.len() > 100, "{} keys", all.len());
    for k in &all {
        assert!(listed.contains(&k.as_str()), "`keys` misses {k}");
    }
    for k in keys.as_array().unwrap() {
        for field in ["unit", "range", "source"] {
            assert!(!k[field].as_str().unwrap().is_empty(), "{k}: empty {field}");
        }
    }
    // The paper's symbols are found and accepted.
    let k_con = ok(spinwing().args(["keys", "k_con"]));
    assert!(k_con.contains("steel_spring.stiffness"), "{k_con}");
    let r = Robot::load("calibrated", &["k_con=200".into(), "V_max=2.5".into()]).unwrap();
    assert_eq!(r.file.steel_spring.stiffness, 200.0);
    assert_eq!(r.file.drive.voltage_v, 2.5);
    // A typo gets the nearest keys.
    let e = Robot::load("calibrated", &["steel_spring.stifness=200".into()]).unwrap_err();
    assert!(
        e.to_string()
            .contains("did you mean `steel_spring.stiffness`"),
        "{e}"
    );
}

#[test]
fn where_and_best_pick_what_a_brute_force_pick_of_the_csv_does() {
    let dir = tempfile::tempdir().unwrap();
    let out = sweep(
        dir.path(),
        &[
            "--where",
            "lift_mg>100",
            "--where",
            "p_net_mw<=70",
            "--best",
            "lift_to_power_g_per_w",
        ],
    );
    let csv = std::fs::read_to_string(dir.path().join("sweep.csv")).unwrap();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header = csv_cells(lines.next().unwrap());
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let (lift, power, gw) = (
        col("lift_mg"),
        col("p_net_mw"),
        col("lift_to_power_g_per_w"),
    );
    let mut best: Option<(f64, String)> = None;
    let mut passing = 0;
    for l in lines {
        let c = csv_cells(l);
        let v = |i: usize| c[i].parse::<f64>().unwrap();
        if v(lift) > 100.0 && v(power) <= 70.0 {
            passing += 1;
            if best.as_ref().is_none_or(|b| v(gw) > b.0) {
                best = Some((v(gw), c[0].clone()));
            }
        }
    }
    let (_, index) = best.expect("some point passes");
    assert!(
        out.contains(&format!("{passing} of 12 points meet")),
        "{out}"
    );
    assert!(out.contains(&format!("point {index} with")), "{out}");
}

#[test]
fn calibrate_keeps_every_comment_of_its_source_and_marks_the_fitted_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fit.toml");
    let stdout = ok(spinwing()
        .args([
            "calibrate",
            "--robot",
            "printed",
            // The paper's model without the coil's stop (Eq. 10): with it, 6 mW on the
            // flywheel caps the speed below 47 rev/s (README "Calibration").
            "--set",
            "structure.stop_stiffness=0",
            "--fit",
            "titanium_spring.stiffness=900:1100",
            "--target",
            "f_wing_rev_s=47",
            "--duration",
            "1",
            "--out",
        ])
        .arg(&out));
    assert!(
        stdout.contains("the fitted robot:") && stdout.contains("WARNING"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&out).unwrap();
    for line in spinwing::params::PRINTED_TOML.lines() {
        let comment = line.split_once('#').map_or("", |(_, c)| c.trim());
        if !comment.is_empty() {
            assert!(text.contains(comment), "lost comment: {comment}");
        }
    }
    let fitted = text
        .lines()
        .find(|l| l.starts_with("stiffness = 9"))
        .unwrap();
    assert!(
        fitted.contains("FITTED by spinwing calibrate") && fitted.contains("was 1100"),
        "{fitted}"
    );
    // And it loads back as the fitted robot.
    let r = Robot::load(out.to_str().unwrap(), &[]).unwrap();
    assert!((r.file.titanium_spring.stiffness - 954.0).abs() < 2.0);
}

#[test]
fn a_robot_that_does_not_spin_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok(spinwing()
        .args([
            "simulate",
            "--robot",
            "printed",
            "--duration",
            "0.3",
            "--out",
        ])
        .arg(dir.path()));
    let line = out
        .lines()
        .find(|l| l.contains("do not spin up"))
        .expect(&out);
    assert!(
        line.contains("resonance") && line.contains("250.00 Hz"),
        "{line}"
    );
}

#[test]
fn the_no_spin_warning_sets_different_numbers_against_each_other() {
    //! With k_coil = 1026 at 500 Hz the coil's resonance alone (249.95 Hz) all but equals the
    //! drive (250 Hz), while the steel spring lifts the loaded one to 267.6 Hz: the warning
    //! must print the two it compares with the digits that tell them apart, say where the
    //! drive sits, and suggest a stiffness the model computes (below 1026: the loaded
    //! resonance must come down towards the drive).
    let r = Robot::load("printed", &["titanium_spring.stiffness=1026".into()]).unwrap();
    let m = r
        .metrics(&r.simulate(ModelKind::Reduced, &mut |_| {}).unwrap())
        .unwrap();
    let w = m
        .warnings
        .iter()
        .find(|w| w.contains("do not spin up"))
        .expect("the warning");
    assert!(
        w.contains("250.00 Hz") && w.contains("249.95 Hz") && w.contains("267.59 Hz"),
        "{w}"
    );
    assert!(w.contains("just above the coil's resonance alone"), "{w}");
    let k: f64 = w
        .split("titanium_spring.stiffness ≈ ")
        .nth(1)
        .and_then(|x| x.split(' ').next())
        .and_then(|x| x.parse().ok())
        .expect(w);
    assert!(k < 1026.0 && k > 900.0, "{w}");
}

#[test]
fn a_spring_past_its_limit_is_a_warning() {
    //! A soft steel spring (30 µN·m/rad) twists past Table II's 48° before failure: the run
    //! says so, naming the key of the limit; the calibrated robot's spring stays well inside.
    let warned = |set: &[&str]| {
        let o: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let r = Robot::load("calibrated", &o).unwrap();
        let m = r
            .metrics(&r.simulate(ModelKind::Reduced, &mut |_| {}).unwrap())
            .unwrap();
        (m.theta_con_max_deg, m.warnings)
    };
    let (theta, w) = warned(&["steel_spring.stiffness=30"]);
    assert!(theta > 48.0, "θ_con {theta}");
    assert!(
        w.iter()
            .any(|x| x.contains("steel_spring.max_rotation_deg") && x.contains("48°")),
        "{w:?}"
    );
    let (theta, w) = warned(&[]);
    assert!(theta < 48.0);
    assert!(!w.iter().any(|x| x.contains("max_rotation_deg")), "{w:?}");
}

#[test]
fn keys_print_ranges_as_rules_not_as_failures() {
    //! `keys` prints each key's accepted range: for a robot whose every value is in range, no
    //! range may read as a refusal ("exceeds the limit"), as the work bounds once did.
    for robot in ["printed", "calibrated", "mechanism"] {
        let out = ok(spinwing().args(["keys", "--robot", robot]));
        for line in out.lines().filter(|l| l.trim_start().starts_with("range:")) {
            assert!(
                !line.contains("exceeds") && !line.contains("is out of range"),
                "{robot}: {line}"
            );
        }
    }
}
