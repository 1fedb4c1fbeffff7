//! `spinwing render` (one still at time T from a camera preset) and `spinwing snapshots` (the
//! paper's figures: hero, exploded, ratchet close-ups, and a strip across one coil cycle).

use std::path::{Path, PathBuf};

use anyhow::Context;
use image::RgbaImage;

use super::args::{simulate, BadInput, CameraArg, ImageArgs, ModelArg, RobotArgs, RunLength};
use spinwing::commands::snapshots::SnapshotOptions;
use spinwing::output::{check_file, ensure_parent, write_bytes, OutputError};
use spinwing::render::{CameraPreset, Frame, Overlay, RenderOptions, Renderer};
use spinwing::trace::moment::Moment;
use spinwing::trace::Trace;

/// Arguments of `render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Which model.
    #[arg(long, value_enum, default_value_t = ModelArg::Reduced)]
    pub model: ModelArg,
    /// What to show: a time, seconds (the model is simulated up to it); or what happens, at
    /// steady state (the model runs its whole simulation.duration_s): `engaged` or `free` (the
    /// middle of such a span), `catch` (the ratchet engaging), or the contact ratchet's `slip`,
    /// `tunnel`, `backswing`, `overlap`; `NAME:N` for the Nth (`catch:3`).
    #[arg(long, allow_negative_numbers = true)]
    pub at: String,
    /// Camera preset.
    #[arg(long, value_enum, default_value_t = CameraArg::Hero)]
    pub camera: CameraArg,
    /// Output PNG file.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub image: ImageArgs,
    /// Debug overlays: ratchet engaged/free tint, steel spring coloured by θ_con, HUD, timeline.
    #[arg(long)]
    pub overlay: bool,
    #[command(flatten)]
    pub record: super::args::RecordArgs,
}

/// Arguments of `snapshots`.
#[derive(Debug, clap::Args)]
pub struct SnapshotsArgs {
    #[command(flatten)]
    pub run: super::args::RunArgs,
    /// Output folder.
    #[arg(long, default_value = "renders")]
    pub out: PathBuf,
    #[command(flatten)]
    pub image: ImageArgs,
    /// Frames in the strip across one coil cycle (2 to 24).
    #[arg(long, default_value_t = 8)]
    pub frames: u32,
    /// The coil cycle the strip and the ratchet stills show: the one centred on this moment
    /// (seconds, or `engaged`, `free`, `catch`, `slip`, `tunnel`, `backswing`, `overlap`, with
    /// `:N` for the Nth at steady state, as `render --at`); default: the run's last whole cycle.
    #[arg(long, allow_negative_numbers = true)]
    pub at: Option<String>,
}

/// Opens the renderer for `robot`.
pub(super) fn open_renderer(
    robot: &spinwing::robot::Robot,
    opts: &RenderOptions,
) -> anyhow::Result<Renderer> {
    Ok(Renderer::new(robot, opts)?)
}

/// Encodes an image as PNG, naming `what` if that fails.
fn png_bytes(what: &Path, img: &RgbaImage) -> anyhow::Result<Vec<u8>> {
    spinwing::output::png::encode_rgba(img).map_err(|source| {
        OutputError::Encode {
            what: what.display().to_string(),
            source,
        }
        .into()
    })
}

fn write_png(path: &Path, img: &RgbaImage) -> anyhow::Result<()> {
    Ok(write_bytes(path, &png_bytes(path, img)?)?)
}

/// Checks an image size given on the command line (bad input: exit code 2).
pub(super) fn check_size(width: u32, height: u32) -> anyhow::Result<()> {
    if !(16..=8192).contains(&width) || !(16..=8192).contains(&height) {
        anyhow::bail!(BadInput(format!(
            "--width {width} --height {height}: each must be 16 to 8192 pixels"
        )));
    }
    Ok(())
}

/// Runs `render`.
pub fn run_render(a: &RenderArgs) -> anyhow::Result<()> {
    let moment: Moment =
        a.at.parse()
            .map_err(|e: String| BadInput(format!("--at {e}")))?;
    let at_s = match moment {
        Moment::Seconds(s) => s,
        Moment::Named { .. } => 0.0,
    };
    // The run goes 1 ms past --at (so the sample is interior): --at is bounded by that.
    super::args::check_seconds(
        "--at",
        at_s,
        0.0,
        false,
        spinwing::params::MAX_DURATION_S - 0.002,
    )?;
    check_size(a.image.width, a.image.height)?;
    let exposure_ms = a.image.exposure_ms()?;
    check_file(&a.out)?;
    if a.out.extension().and_then(|e| e.to_str()) != Some("png") {
        anyhow::bail!(BadInput(format!(
            "--out {}: expected a .png file",
            a.out.display()
        )));
    }
    // Simulate a little past T (and the exposure's second half) so the samples are interior; a
    // named moment, the whole run (it is found at steady state).
    let run = match moment {
        Moment::Seconds(at) => {
            let duration_s = at.max(0.001) + 0.001 + 0.5e-3 * exposure_ms;
            let from =
                spinwing::params::run_flags("--at", at, "--exposure-us", a.image.exposure_us);
            Some(RunLength::new(duration_s, from))
        }
        Moment::Named { .. } => None,
    };
    let robot = a.robot.load(run, &[])?;
    let model: spinwing::trace::ModelKind = a.model.into();
    robot.check(model)?;
    check_file(&a.out)?;
    a.record.check(&robot)?;
    let note_at = match moment {
        Moment::Seconds(at) => at,
        Moment::Named { .. } => robot.file.simulation.duration_s,
    };
    if let Some(note) = robot.contact_window_note(model, note_at) {
        eprintln!("{note}");
    }
    let trace = simulate(&robot, model)?;
    let t = locate_moment("--at", &robot, &trace, moment)?;
    super::args::print_warnings(&robot.run_warnings(&trace));
    super::args::print_warnings(robot.drawn_tips_warning(&trace, &[t]).as_slice());
    let at_s = t / 1000.0;
    let mut renderer = open_renderer(&robot, &a.image.render_options())?;
    let overlay = if a.overlay {
        Overlay::still(&trace, t)
    } else {
        Overlay::default()
    };
    let camera = CameraPreset::from(a.camera);
    let shutter = renderer.shutter();
    let frame = Frame {
        subframes: shutter.poses(&trace, t, exposure_ms),
        ..Frame::of_trace(&trace, t, camera.view(renderer.geometry()), overlay)
    };
    let img = renderer.render(&frame).context("rendering")?;
    ensure_parent(&a.out)?;
    write_png(&a.out, &img)?;
    a.record
        .write(&robot, &trace, &robot.run_warnings(&trace))?;
    println!(
        "wrote {} ({}×{}, camera {}, t = {:.4} s, {})",
        a.out.display(),
        a.image.width,
        a.image.height,
        camera,
        at_s,
        renderer.adapter_name()
    );
    Ok(())
}

/// The instant (ms) `moment` names in `trace` (a named one at the robot's steady state), or
/// bad input naming `flag`.
pub(super) fn locate_moment(
    flag: &str,
    robot: &spinwing::robot::Robot,
    trace: &Trace,
    moment: Moment,
) -> anyhow::Result<f64> {
    Ok(spinwing::commands::snapshots::locate_moment(
        flag, robot, trace, moment,
    )?)
}

/// Runs `snapshots`; returns the files written.
pub fn run_snapshots(a: &SnapshotsArgs) -> anyhow::Result<Vec<PathBuf>> {
    check_size(a.image.width, a.image.height)?;
    let exposure_ms = a.image.exposure_ms()?;
    let moment: Option<Moment> =
        a.at.as_deref()
            .map(str::parse)
            .transpose()
            .map_err(|e: String| BadInput(format!("--at {e}")))?;
    let robot = a.run.load(&[])?;
    let set = spinwing::commands::snapshots::snapshots(
        super::args::runner(),
        &robot,
        a.run.model(),
        &SnapshotOptions {
            render: a.image.render_options(),
            exposure_ms,
            frames: a.frames as usize,
            at: moment,
            args: &spinwing::params::CLI_ARGS,
        },
        &a.out,
    )?;
    print!("{}", set.text(&a.out));
    Ok(set.written)
}
