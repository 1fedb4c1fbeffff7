//! Each command is one library call (`spinwing::commands`): the call writes the command line's
//! files byte for byte, the command line prints the text the call returns, and the warnings the
//! command line prints are the ones the call's report receives.

use spinwing::commands::{self, Report, Runner};
use spinwing::robot::Robot;
use spinwing::trace::ModelKind;
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;
use std::sync::Mutex;

fn spinwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_spinwing"))
}

/// Every file under `dir`, by its path relative to `dir`.
fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

fn assert_same_files(lib: &Path, cli: &Path) {
    let (a, b) = (tree(lib), tree(cli));
    assert!(
        !a.is_empty(),
        "the library call wrote nothing into {}",
        lib.display()
    );
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the library call and the command line wrote different files"
    );
    for (name, bytes) in &a {
        assert!(
            bytes == &b[name],
            "{name}: the library's bytes differ from the CLI's"
        );
    }
}

/// Runs the command line, asserting it succeeds; returns its stdout and its `WARNING: ` lines.
fn cli(args: &[&str], out: &Path) -> (String, Vec<String>) {
    let o = spinwing()
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "spinwing {args:?}: {stderr}");
    let warnings = stderr
        .lines()
        .filter_map(|l| l.strip_prefix("WARNING: "))
        .map(str::to_string)
        .collect();
    (String::from_utf8(o.stdout).unwrap(), warnings)
}

/// A report that keeps the warnings it is given.
#[derive(Default)]
struct Kept(Mutex<Vec<String>>);

impl Report for Kept {
    fn warn(&self, line: &str) {
        self.0.lock().unwrap().push(line.to_string());
    }
}

fn calibrated(seconds: f64) -> Robot {
    Robot::load("calibrated", &[format!("simulation.duration_s={seconds}")]).unwrap()
}

#[test]
fn compare_plot_resonance_and_control_calls_write_the_cli_s_bytes() {
    //! Four commands, each as its library call and as the command line on the same robot (the
    //! CLI's `--duration` is the same override): the same files byte for byte, and the CLI's
    //! stdout is the text the call returns for the CLI's folder.
    let (lib, cli_dir) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let runner = Runner::new(&commands::Quiet);
    let short = calibrated(0.1);

    let (a, b) = (lib.path().join("compare"), cli_dir.path().join("compare"));
    let c = commands::compare::compare(&runner, &short, Some(&a)).unwrap();
    let (printed, _) = cli(&["compare", "--duration", "0.1"], &b);
    assert_same_files(&a, &b);
    assert_eq!(printed, c.text(&b));

    let (a, b) = (lib.path().join("plots"), cli_dir.path().join("plots"));
    let (_, written) = commands::figures::plot(&runner, &short, ModelKind::Reduced, &a).unwrap();
    let (printed, _) = cli(&["plot", "--duration", "0.1"], &b);
    assert_same_files(&a, &b);
    assert_eq!(written.len(), 2 * commands::figures::PLOT_STEMS.len());
    assert_eq!(
        printed,
        commands::wrote(&written).replace(&*a.display().to_string(), &b.display().to_string())
    );

    let (a, b) = (
        lib.path().join("resonance"),
        cli_dir.path().join("resonance"),
    );
    let band = commands::drive::Band {
        from_hz: 500.0,
        to_hz: 506.0,
        step_hz: 3.0,
    };
    let s =
        commands::drive::resonance(&runner, &short, ModelKind::Reduced, band, Some(&a)).unwrap();
    let args = [
        "resonance",
        "--duration",
        "0.1",
        "--from",
        "500",
        "--to",
        "506",
        "--step",
        "3",
    ];
    let (printed, _) = cli(&args, &b);
    assert_same_files(&a, &b);
    assert_eq!(s.found.points.len(), 3);
    assert!(printed.starts_with(&s.found.summary()), "{printed}");

    let (a, b) = (lib.path().join("control"), cli_dir.path().join("control"));
    let kept = Kept::default();
    let c = commands::drive::control(
        &Runner::new(&kept),
        &calibrated(0.3),
        ModelKind::Reduced,
        Some(&a),
    )
    .unwrap();
    let (printed, warnings) = cli(&["control", "--duration", "0.3"], &b);
    assert_same_files(&a, &b);
    assert!(printed.starts_with(&c.text), "{printed}");
    // A 0.3 s run is too short for the steady window: the call's report hears what the CLI
    // prints.
    assert!(!warnings.is_empty());
    assert_eq!(*kept.0.lock().unwrap(), warnings);
}

#[test]
fn snapshots_call_writes_the_cli_s_stills_and_reports_its_warnings() {
    //! The snapshot set at a small size: the library call's PNGs are the CLI's, and the warnings
    //! the CLI prints (a 0.05 s run is too short for steady metrics) are the ones the call
    //! reports.
    let (lib, cli_dir) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let kept = Kept::default();
    let robot = calibrated(0.05);
    let options = commands::snapshots::SnapshotOptions {
        render: spinwing::render::RenderOptions {
            width: 160,
            height: 90,
            ..Default::default()
        },
        exposure_ms: 0.0,
        frames: 4,
        at: None,
        args: &spinwing::params::CLI_ARGS,
    };
    let set = commands::snapshots::snapshots(
        &Runner::new(&kept),
        &robot,
        ModelKind::Reduced,
        &options,
        lib.path(),
    )
    .unwrap();
    let args = [
        "snapshots",
        "--duration",
        "0.05",
        "--width",
        "160",
        "--height",
        "90",
        "--frames",
        "4",
    ];
    let (printed, warnings) = cli(&args, cli_dir.path());
    assert_same_files(lib.path(), cli_dir.path());
    assert_eq!(
        printed,
        set.text(cli_dir.path()).replace(
            &*lib.path().join("cycle-sheet.png").display().to_string(),
            &cli_dir.path().join("cycle-sheet.png").display().to_string()
        )
    );
    assert_eq!(*kept.0.lock().unwrap(), warnings);
    // Out of range, named as the caller's front end names it.
    let e = commands::snapshots::snapshots(
        &Runner::new(&commands::Quiet),
        &robot,
        ModelKind::Reduced,
        &commands::snapshots::SnapshotOptions {
            frames: 1,
            args: &spinwing::params::PYTHON_ARGS,
            ..options
        },
        lib.path(),
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "frames 1: expected 2 to 24");
    assert!(spinwing::InputError::is_input_error(&e));
}
