//! `demo`: the paper's robot end to end into one folder — both models, the figures, the drive's
//! studies, the mechanism, the snapshots, four videos and the paper's table — with an index
//! (README.md) that lists and shows every output. Each step is another command's library call.

use super::drive::Band;
use super::figures::PaperRobots;
use super::snapshots::SnapshotOptions;
use super::{run_files::write_run, wrote, CommandError, Runner};
use crate::output::{check_dir, ensure_dir, write_bytes, FileSet};
use crate::params::{check_run_length, fmt_value, ArgNames};
use crate::render::{CameraPreset, RenderOptions};
use crate::robot::Robot;
use crate::trace::ModelKind;
use crate::video::{Format, VideoJob};
use std::path::{Path, PathBuf};

/// What the demo makes.
#[derive(Debug, Clone)]
pub struct DemoOptions {
    /// The output folder.
    pub out: PathBuf,
    /// Simulated time of the main runs, s (the paper's figures use the robot files' 2 s;
    /// shorten for a quick look).
    pub duration_s: f64,
    /// How the caller's front end names the arguments (for messages).
    pub args: &'static ArgNames,
}

/// One output of the demo, for the index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// The file.
    pub path: PathBuf,
    /// What it shows.
    pub what: String,
}

/// What the demo wrote.
#[derive(Debug, Clone)]
pub struct Demo {
    /// Every output, in the index's order.
    pub entries: Vec<Entry>,
    /// The index, README.md (written last: a manifest of the run).
    pub index: PathBuf,
}

/// The demo's state as it goes: the options, where it reports, what it wrote.
struct Plan<'r, 'a> {
    o: &'r DemoOptions,
    runner: &'r Runner<'a>,
    entries: Vec<Entry>,
    summary: String,
}

impl Plan<'_, '_> {
    fn note(&self, what: &str) {
        self.runner.report().note(&format!("[demo] {what} …"));
    }

    fn print(&self, text: &str) {
        self.runner.report().print(text);
    }

    fn add(&mut self, path: PathBuf, what: impl Into<String>) {
        self.entries.push(Entry {
            path,
            what: what.into(),
        });
    }

    /// `name` loaded with the demo's run length.
    fn robot(&self, name: &str) -> Result<Robot, CommandError> {
        Ok(Robot::load(
            name,
            &[format!("simulation.duration_s={}", self.o.duration_s)],
        )?)
    }

    /// Simulates `robot` with `model` into `out/name` (trace.csv and metrics.json, described by
    /// `details`), adding its metrics to the index's summary.
    fn record_run(
        &mut self,
        robot: &Robot,
        model: ModelKind,
        name: &str,
        what: &str,
        details: [&str; 2],
    ) -> Result<(), CommandError> {
        let trace = self.runner.simulate(robot, model)?;
        let m = robot.metrics(&trace)?;
        let dir = self.o.out.join(name);
        let mut set = FileSet::begin(&dir)?;
        write_run(&mut set, "", &trace, &m)?;
        set.commit()?;
        self.summary += &format!(
            "### {what}\n\n{}\n\n```text\n{}```\n\n",
            m.provenance.summary(),
            super::metrics_table(&m)
        );
        for (file, detail) in ["trace.csv", "metrics.json"].iter().zip(details) {
            self.add(dir.join(file), format!("{what}: {detail}"));
        }
        Ok(())
    }
}

/// Runs the demo: every step's files under `o.out`, the index last. Progress and each step's
/// printed result go to the runner's report.
pub fn demo(runner: &Runner<'_>, o: &DemoOptions) -> Result<Demo, CommandError> {
    check_run_length(
        &format!("{} {}", o.args.duration, fmt_value(o.duration_s)),
        o.duration_s,
    )
    .map_err(CommandError::Input)?;
    check_dir(&o.out)?;
    let mut p = Plan {
        o,
        runner,
        entries: Vec::new(),
        summary: String::new(),
    };
    models(&mut p)?;
    drive_studies(&mut p)?;
    mechanism(&mut p)?;
    videos(&mut p)?;
    paper(&mut p)?;
    let index = write_index(&p)?;
    for e in &p.entries {
        if !e.path.exists() {
            return Err(CommandError::Missing(e.path.clone()));
        }
    }
    Ok(Demo {
        entries: p.entries,
        index,
    })
}

/// The calibrated and the printed robot in the reduced model, the rigid model beside the
/// reduced one, and the figures.
fn models(p: &mut Plan<'_, '_>) -> Result<(), CommandError> {
    let cal = p.robot("calibrated")?;
    for (name, robot, what) in [
        ("reduced", "calibrated", "calibrated robot, reduced model"),
        (
            "printed",
            "printed",
            "robot as printed, reduced model (does not spin up)",
        ),
    ] {
        p.note(&format!("simulating the {what}"));
        let r = p.robot(robot)?;
        p.record_run(
            &r,
            ModelKind::Reduced,
            name,
            what,
            [
                "every channel at 10 kHz",
                "steady-state metrics and energy ledger",
            ],
        )?;
    }

    p.note("rigid-body model (rapier) against the reduced model");
    let cmp_dir = p.o.out.join("compare");
    let c = super::compare::compare(p.runner, &cal, Some(&cmp_dir))?;
    p.print(&c.text(&cmp_dir));
    for (f, what) in [
        (
            "compare.md",
            "rigid-body (rapier) against reduced model: every metric side by side",
        ),
        ("compare.csv", "the same comparison as CSV"),
        (
            "compare.png",
            "overlay of θ_coil, f_wing, θ_con and engaged for both models",
        ),
        (
            "rigid/trace.csv",
            "calibrated robot, rigid-body model: every channel",
        ),
        (
            "rigid/metrics.json",
            "calibrated robot, rigid-body model: metrics and energy ledger",
        ),
    ] {
        p.add(cmp_dir.join(f), what);
    }

    p.note("plotting");
    let (_, plots) =
        super::figures::plot(p.runner, &cal, ModelKind::Reduced, &p.o.out.join("plots"))?;
    p.print(&wrote(&plots));
    for path in plots {
        let name = path.to_string_lossy();
        let what = if name.contains("fig5") {
            "Fig. 5: θ_coil, f_wing, θ_con over the run and the last 3 coil cycles"
        } else if name.contains("drive") {
            "The drive: supply V_s and coil current i over the run and the last 3 coil cycles"
        } else {
            "Fig. 3: back-emf and coil current over a quarter cycle of the prescribed kinematics"
        };
        p.add(path, what);
    }
    Ok(())
}

/// The drive's studies on the calibrated robot: §III's resonance search (51 reduced runs from
/// rest, 480–530 Hz) and the PI loop holding 40 rev/s.
fn drive_studies(p: &mut Plan<'_, '_>) -> Result<(), CommandError> {
    let cal = p.robot("calibrated")?;
    p.note("resonance search (the drive stepped 480–530 Hz, as §III did)");
    let res = p.o.out.join("resonance");
    let found = super::drive::resonance(
        p.runner,
        &cal,
        ModelKind::Reduced,
        Band::default(),
        Some(&res),
    )?;
    p.print(&format!(
        "{}{}",
        found.found.summary(),
        wrote(&found.written)
    ));
    p.note("holding f_wing at 40 rev/s with a PI loop on the voltage");
    let ctl = p.o.out.join("control");
    let c = super::drive::control(p.runner, &cal, ModelKind::Reduced, Some(&ctl))?;
    p.print(&format!("{}{}", c.text, wrote(&c.written)));
    for (path, what) in [
        (
            res.join("resonance.csv"),
            "the drive frequency stepped 480–530 Hz: the coil's swing and f_wing at each",
        ),
        (
            res.join("resonance.png"),
            "the loaded coil resonance and the drive of peak f_wing (§III: 252.5 Hz)",
        ),
        (
            ctl.join("control.csv"),
            "a PI loop on the drive voltage holding f_wing at 40 rev/s: each update",
        ),
        (
            ctl.join("control.png"),
            "the closed loop: f_wing against its target, the voltage set, the coil's swing",
        ),
    ] {
        p.add(path, what);
    }
    Ok(())
}

/// What each snapshot shows, for the index.
fn snapshot_caption(name: &str) -> String {
    match name {
        "hero.png" => "hero still, three-quarter view like Fig. 1".into(),
        "bottom.png" => "view along the spin axis from below: the wings turn anticlockwise".into(),
        "side.png" => "side view".into(),
        "scale.png" => {
            "on a table beside a US quarter dollar (24.26 mm), for scale, like Fig. 1".into()
        }
        "hero-blurred.png" => {
            "hero still through a 1/1000 s exposure: the wings a blurred sector".into()
        }
        "exploded.png" => "exploded view with part labels, like Fig. 2".into(),
        "ratchet-engaged.png" => {
            "ratchet close-up (like Fig. 4) while engaged: ring tinted green".into()
        }
        "ratchet-free.png" => "ratchet close-up while free: ring tinted red".into(),
        "steel-spring.png" => "steel spring close-up, coloured by its deflection θ_con".into(),
        "cycle-sheet.png" => {
            "one coil cycle in 8 labelled frames, engaged and free (like Fig. 7)".into()
        }
        n => format!("frame {n} of the coil-cycle strip"),
    }
}

/// The measured robot as the mechanism (the contact ratchet on Table III's shaft, rigid
/// model), from rest to its own steady state, and the snapshots of it: the snapshots, the
/// contact video's robot and the paper table's mechanism rows share this one run (the runner
/// keeps it).
fn mechanism(p: &mut Plan<'_, '_>) -> Result<(), CommandError> {
    let mech = p.robot("mechanism")?;
    p.note("simulating the mechanism (contact ratchet, rigid model; about a minute)");
    p.record_run(
        &mech,
        ModelKind::Rigid,
        "mechanism",
        "the calibrated mechanism (contact ratchet on Table III's shaft), rigid model",
        [
            "every channel, per-beam tip forces included",
            "metrics, tip forces, energy ledger",
        ],
    )?;
    p.note("snapshots like the paper's figures (the mechanism)");
    let dir = p.o.out.join("snapshots");
    let snaps = super::snapshots::snapshots(
        p.runner,
        &mech,
        ModelKind::Rigid,
        &SnapshotOptions {
            render: RenderOptions::default(),
            exposure_ms: 0.0,
            frames: 8,
            at: None,
            args: p.o.args,
        },
        &dir,
    )?;
    p.print(&snaps.text(&dir));
    for path in snaps.written {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        p.add(path, snapshot_caption(&name));
    }
    Ok(())
}

/// A video of `robot`'s reduced model from the hero camera at 30 fps, 200× slow motion and the
/// default size: the `video` command's defaults.
fn video_job(o: &DemoOptions, name: &str, from_s: f64, to_s: f64) -> VideoJob {
    VideoJob {
        model: ModelKind::Reduced,
        camera: CameraPreset::Hero,
        from_s,
        to_s,
        fps: 30.0,
        slowmo: 200.0,
        strobe_deg: None,
        debug: false,
        overlay: false,
        exposure_ms: 0.0,
        format: Format::Auto,
        options: RenderOptions::default(),
        out: o.out.join("video").join(name),
        args: o.args,
        record: None,
    }
}

/// Four videos: slow motion, the stroboscopic spin-up, the ratchet debug view and the
/// mechanism's contact cycle.
fn videos(p: &mut Plan<'_, '_>) -> Result<(), CommandError> {
    let o = p.o;
    let end = o.duration_s;
    let cal = Robot::load("calibrated", &[])?;
    let mech = Robot::load("mechanism", &[])?;
    let period = 2.0 / cal.file.drive.frequency_hz;
    for (what, robot, job) in [
        (
            "slow motion (200×) of the last 3 coil cycles, hero view",
            &cal,
            video_job(o, "slowmo", (end - 3.0 * period).max(0.0), end),
        ),
        (
            "stroboscopic spin-up from rest: one frame per coil cycle at 90°, bottom view with overlays",
            &cal,
            VideoJob {
                strobe_deg: Some(90.0),
                camera: CameraPreset::Bottom,
                overlay: true,
                options: RenderOptions {
                    width: 960,
                    height: 540,
                    ..RenderOptions::default()
                },
                ..video_job(o, "strobe-spinup", 0.0, end)
            },
        ),
        (
            "ratchet debug video: close-up with engaged/free tint beside live θ_con, engaged, θ_coil, ring − shaft, ratchet torque, f_wing (and per-beam tip forces with the contact ratchet)",
            &cal,
            VideoJob {
                slowmo: 300.0,
                debug: true,
                ..video_job(o, "ratchet-debug", (end - 2.0 * period).max(0.0), end)
            },
        ),
        (
            "the calibrated mechanism (contact ratchet, rigid model, beams as simulated, from rest) through its last coil cycle at 250× slow motion: close-up with tip-force arrows beside the strips, per-beam tip forces included",
            &mech,
            VideoJob {
                model: ModelKind::Rigid,
                camera: CameraPreset::Ratchet,
                slowmo: 250.0,
                debug: true,
                ..video_job(o, "contact-cycle", (end - period).max(0.0), end)
            },
        ),
    ] {
        p.note(&format!("video: {what}"));
        let w = super::video::video(p.runner, robot, &job)?;
        let note = match w.format {
            Format::Gif => " (GIF: ffmpeg not installed)",
            _ => "",
        };
        p.add(w.path, format!("{what}, {} frames{note}", w.frames));
    }
    Ok(())
}

/// Every number in the paper's text beside spinwing's (a shortened demo shortens the paper's
/// runs too, the mechanism's among them).
fn paper(p: &mut Plan<'_, '_>) -> Result<(), CommandError> {
    p.note("the paper's numbers");
    let default_s = Robot::load("calibrated", &[])?.file.simulation.duration_s;
    let set = if p.o.duration_s == default_s {
        Vec::new()
    } else {
        vec![format!("simulation.duration_s={}", p.o.duration_s)]
    };
    let table = super::figures::paper(p.runner, &PaperRobots::load(&set, true)?, Some(&p.o.out))?;
    p.print(&table.printed());
    for path in table.written {
        p.add(path, "every number in the paper's text beside spinwing's");
    }
    Ok(())
}

fn rel(out: &Path, p: &Path) -> String {
    p.strip_prefix(out).unwrap_or(p).display().to_string()
}

/// Writes the index, README.md: every file with what it shows, the pictures, the metrics.
fn write_index(p: &Plan<'_, '_>) -> Result<PathBuf, CommandError> {
    let out = &p.o.out;
    let mut md = format!(
        "# spinwing demo outputs\n\nWritten by `cargo run --release -- demo --duration {}` with \
         spinwing {} (the paper's robot, calibrated preset, unless stated; every run's robot, \
         overrides, model and step are in its metrics.json and in the Metrics section below). \
         Regenerate with the same command.\n\n## Files\n\n| file | what it shows |\n|---|---|\n",
        p.o.duration_s,
        crate::trace::Provenance::version()
    );
    for e in &p.entries {
        let r = rel(out, &e.path);
        md += &format!("| [{r}]({r}) | {} |\n", e.what);
    }
    md += "\n## Pictures\n\n";
    for e in p
        .entries
        .iter()
        .filter(|e| e.path.extension().is_some_and(|x| x == "png" || x == "gif"))
    {
        let r = rel(out, &e.path);
        md += &format!("### {}\n\n![{r}]({r})\n\n", e.what);
    }
    md += "## Metrics\n\n";
    md += &p.summary;
    let index = out.join("README.md");
    ensure_dir(out)?;
    write_bytes(&index, md.as_bytes())?;
    Ok(index)
}
