//! `spinwing render` (one still at time T from a camera preset) and `spinwing snapshots` (the
//! paper's figures: hero, exploded, ratchet close-ups, and a strip across one coil cycle).

use std::path::PathBuf;

use super::args::{BadInput, CameraArg, ImageArgs, ModelArg, RobotArgs};
use spinwing::commands::render::StillSpec;
use spinwing::commands::snapshots::SnapshotOptions;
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
    check_size(a.image.width, a.image.height)?;
    let spec = StillSpec {
        render: a.image.render_options(),
        camera: a.camera.into(),
        exposure_ms: a.image.exposure_ms()?,
        overlay: a.overlay,
        args: &spinwing::params::CLI_ARGS,
    };
    let robot = a.robot.load(None, &[])?;
    let model: spinwing::trace::ModelKind = a.model.into();
    // The recording's size is checked against the run's before the run.
    a.record.check(&spinwing::commands::render::run_robot(
        &robot, moment, &spec,
    )?)?;
    let still = spinwing::commands::render::render(
        super::args::runner(),
        &robot,
        model,
        moment,
        &spec,
        Some(&a.out),
    )?;
    a.record.write(
        &still.robot,
        &still.trace,
        &still.robot.run_warnings(&still.trace),
    )?;
    println!(
        "wrote {} ({}×{}, camera {}, t = {:.4} s, {})",
        a.out.display(),
        a.image.width,
        a.image.height,
        spec.camera,
        still.t_ms / 1000.0,
        still.adapter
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
