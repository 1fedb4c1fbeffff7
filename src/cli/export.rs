//! `spinwing export`: the animated robot as a binary glTF 2.0 file for Blender, three.js or any
//! glTF viewer.

use std::path::PathBuf;

use super::args::{simulate, BadInput, ModelArg, RobotArgs, RunLength};
use spinwing::export::{write_glb, GltfWindow};
use spinwing::output::{check_file, ensure_parent, write_bytes};

/// Arguments of `export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Which model.
    #[arg(long, value_enum, default_value_t = ModelArg::Reduced)]
    pub model: ModelArg,
    /// Start of the window, seconds of simulated time (the animation's time 0).
    #[arg(long, default_value_t = 1.9, allow_negative_numbers = true)]
    pub from: f64,
    /// End of the window, seconds.
    #[arg(long, default_value_t = 1.912, allow_negative_numbers = true)]
    pub to: f64,
    /// Slow-motion factor of the animation (100: a 4 ms coil cycle plays in 0.4 s; 1: real time,
    /// where 47 rev/s aliases at a viewer's frame rate).
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub slowmo: f64,
    /// Output file (.glb).
    #[arg(long, default_value = "renders/robot.glb")]
    pub out: PathBuf,
}

/// Runs `export`.
pub fn run(a: &ExportArgs) -> anyhow::Result<()> {
    super::args::check_seconds(
        "--to",
        a.to,
        0.0,
        true,
        spinwing::params::MAX_DURATION_S - 0.001,
    )?;
    super::args::check_seconds("--from", a.from, 0.0, false, a.to)?;
    if a.to - a.from < 1e-4 {
        anyhow::bail!(BadInput(format!(
            "--from {} --to {}: the window must hold at least 0.1 ms",
            a.from, a.to
        )));
    }
    if !(a.slowmo.is_finite() && (1e-3..=1e6).contains(&a.slowmo)) {
        anyhow::bail!(BadInput(format!(
            "--slowmo {}: expected 0.001 to 1e6",
            a.slowmo
        )));
    }
    if a.out.extension().and_then(|e| e.to_str()) != Some("glb") {
        anyhow::bail!(BadInput(format!(
            "--out {}: expected a .glb file",
            a.out.display()
        )));
    }
    check_file(&a.out)?;
    let robot = a.robot.load(
        Some(RunLength::new(
            a.to + 0.0005,
            format!("--to {}", spinwing::params::fmt_value(a.to)),
        )),
        &[],
    )?;
    // Bounded before the run: the window's samples are the animation's keyframes.
    let keyframes = (a.to - a.from) * robot.file.simulation.output_rate_hz;
    if keyframes > spinwing::export::MAX_EXPORT_SAMPLES as f64 {
        anyhow::bail!(BadInput(format!(
            "--from {} --to {}: the window holds {} trace samples at simulation.output_rate_hz = \
             {} Hz, more than the {} an export animates (≈ 250 bytes and ≈ 0.1 ms of work \
             each); shorten the window or lower simulation.output_rate_hz (the keyframe rate)",
            spinwing::params::fmt_value(a.from),
            spinwing::params::fmt_value(a.to),
            spinwing::params::fmt_sig(keyframes),
            spinwing::params::fmt_value(robot.file.simulation.output_rate_hz),
            spinwing::export::MAX_EXPORT_SAMPLES
        )));
    }
    let model: spinwing::trace::ModelKind = a.model.into();
    robot.check(model)?;
    if let Some(note) = robot.contact_window_note(model, a.from) {
        eprintln!("{note}");
    }
    let trace = simulate(&robot, model)?;
    let window = GltfWindow {
        from_ms: a.from * 1000.0,
        to_ms: a.to * 1000.0,
        slowmo: a.slowmo,
    };
    let bytes = write_glb(&robot.geometry, &trace, &window)?;
    ensure_parent(&a.out)?;
    write_bytes(&a.out, &bytes)?;
    println!(
        "wrote {} ({} kB: {} nodes, {:.3}–{:.3} s at {}× slow motion, {} model)",
        a.out.display(),
        bytes.len() / 1024,
        spinwing::export::NODES.len() + robot.geometry.beams.count as usize,
        a.from,
        a.to,
        a.slowmo,
        model
    );
    Ok(())
}
