//! `spinwing video`: a simulation as an image sequence or video — slow motion or stroboscopic,
//! any camera, optionally the split-screen ratchet debug view — streamed to the encoder.

use super::args::{CameraArg, FormatArg, ImageArgs, ModelArg, RobotArgs};
use super::render::check_size;
use spinwing::video::{VideoJob, Written};
use std::path::PathBuf;

/// Arguments of `video`.
#[derive(Debug, Clone, clap::Args)]
pub struct VideoArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Which model.
    #[arg(long, value_enum, default_value_t = ModelArg::Reduced)]
    pub model: ModelArg,
    /// Camera preset (the debug view always shows the ratchet close-up).
    #[arg(long, value_enum, default_value_t = CameraArg::Hero)]
    pub camera: CameraArg,
    /// Start of the window, seconds of simulated time.
    #[arg(long, default_value_t = 1.9, allow_negative_numbers = true)]
    pub from: f64,
    /// End of the window, seconds.
    #[arg(long, default_value_t = 1.912, allow_negative_numbers = true)]
    pub to: f64,
    /// Video frame rate, Hz.
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    pub fps: f64,
    /// Slow-motion factor (200: a 4 ms coil cycle lasts 0.8 s).
    #[arg(long, default_value_t = 200.0, allow_negative_numbers = true)]
    pub slowmo: f64,
    /// Stroboscopic sampling instead: one frame per coil cycle at this phase (degrees).
    #[arg(long, allow_negative_numbers = true)]
    pub strobe: Option<f64>,
    /// Split frame: ratchet close-up with overlays beside live plots of θ_con, engaged, θ_coil, f_wing.
    #[arg(long)]
    pub debug: bool,
    /// Debug overlays on the 3D view (ratchet tint, spring colour, HUD, timeline).
    #[arg(long)]
    pub overlay: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Auto)]
    pub format: FormatArg,
    #[command(flatten)]
    pub image: ImageArgs,
    /// Output file (extension set by the format) or, for `--format png`, folder.
    #[arg(long, default_value = "renders/video/slowmo.mp4")]
    pub out: PathBuf,
    #[command(flatten)]
    pub record: super::args::RecordArgs,
    /// Centre the window on this moment instead, its length --to − --from (12 ms by default):
    /// seconds, or what happens at steady state as `render --at` takes it (`slip`, `catch:3`,
    /// `engaged`, …; the model first runs its whole simulation.duration_s to find it).
    #[arg(long, allow_negative_numbers = true)]
    pub at: Option<String>,
}

impl VideoArgs {
    /// The video these flags ask for, as the library describes it (`--exposure-us` checked).
    pub fn job(&self) -> anyhow::Result<VideoJob> {
        Ok(VideoJob {
            model: self.model.into(),
            camera: self.camera.into(),
            from_s: self.from,
            to_s: self.to,
            fps: self.fps,
            slowmo: self.slowmo,
            strobe_deg: self.strobe,
            debug: self.debug,
            overlay: self.overlay,
            exposure_ms: self.image.exposure_ms()?,
            format: self.format.into(),
            options: self.image.render_options(),
            out: self.out.clone(),
            args: &spinwing::params::CLI_ARGS,
            record: self.record.target(),
        })
    }
}

/// `a` with its window centred on `--at` (its length kept), or `a` itself without one.
fn centred(a: &VideoArgs) -> anyhow::Result<VideoArgs> {
    let Some(text) = &a.at else {
        return Ok(a.clone());
    };
    let moment: spinwing::trace::moment::Moment = text
        .parse()
        .map_err(|e: String| super::BadInput(format!("--at {e}")))?;
    let t_s = match moment {
        spinwing::trace::moment::Moment::Seconds(s) => s,
        spinwing::trace::moment::Moment::Named { .. } => {
            let robot = a.robot.load(None, &[])?;
            let model = a.model.into();
            robot.check(model)?;
            let trace = super::args::simulate(&robot, model)?;
            super::render::locate_moment("--at", &robot, &trace, moment)? / 1000.0
        }
    };
    let span = a.to - a.from;
    let from = (t_s - 0.5 * span).max(0.0);
    Ok(VideoArgs {
        from,
        to: from + span,
        ..a.clone()
    })
}

/// Renders a video; returns what was written.
pub fn render_video(a: &VideoArgs) -> anyhow::Result<Written> {
    check_size(a.image.width, a.image.height)?;
    let a = &centred(a)?;
    let job = a.job()?;
    let robot = a.robot.load(None, &[])?;
    Ok(spinwing::commands::video::video(
        super::args::runner(),
        &robot,
        &job,
    )?)
}

/// The peak resident memory of this process so far, MiB (Linux; `None` elsewhere).
#[must_use]
pub fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// Runs `video`.
pub fn run(a: &VideoArgs) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    let w = render_video(a)?;
    super::args::print_warnings(&w.warnings);
    println!(
        "wrote {} ({:?}, {} frame{}, {}×{}) in {:.1} s, peak memory {} MiB",
        w.path.display(),
        w.format,
        w.frames,
        if w.frames == 1 { "" } else { "s" },
        a.image.width,
        a.image.height,
        started.elapsed().as_secs_f64(),
        peak_memory_mib().map_or("?".into(), |m| format!("{m:.0}"))
    );
    Ok(())
}
