//! Argument groups shared by the commands, and the command line's names for the library's enums
//! (clap's `ValueEnum`s live here only; each maps onto a plain library enum).

use spinwing::render::{Backend, CameraPreset, RenderOptions};
use spinwing::robot::Robot;
use spinwing::trace::ModelKind;
use spinwing::video::Format;

/// An error caused by the user's command-line input (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// Which robot to use, and overrides of its file.
#[derive(Debug, Clone, clap::Args)]
pub struct RobotArgs {
    /// `printed` (the paper as printed), `calibrated` (spins up like the paper), or a TOML file.
    #[arg(long, default_value = "calibrated")]
    pub robot: String,
    /// Override any robot-file key, e.g. `--set drive.voltage_v=2.5` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Checks a time flag (seconds) lies in `[lo, hi]` (`lo` excluded when `open_lo`), naming the
/// flag and printing the value short.
pub fn check_seconds(flag: &str, v: f64, lo: f64, open_lo: bool, hi: f64) -> anyhow::Result<()> {
    let low_ok = if open_lo { v > lo } else { v >= lo };
    if v.is_finite() && low_ok && v <= hi {
        Ok(())
    } else {
        anyhow::bail!(BadInput(format!(
            "{flag} {}: expected seconds {}{lo} to {hi}",
            spinwing::params::fmt_value(v),
            if open_lo { "above " } else { "from " },
        )))
    }
}

/// How long a command runs the model, s, and the flags that set it (named when the run would
/// be out of range).
#[derive(Debug, Clone)]
pub struct RunLength {
    /// Seconds of simulated time.
    pub seconds: f64,
    /// The flags it comes from, with their values: `--at 1.9 and --exposure-us 1000`.
    pub from: String,
}

impl RunLength {
    /// A run of `seconds` set by `from`.
    pub fn new(seconds: f64, from: impl Into<String>) -> Self {
        Self {
            seconds,
            from: from.into(),
        }
    }

    /// A run set by `--duration`.
    pub fn duration(seconds: f64) -> Self {
        Self::new(
            seconds,
            format!("--duration {}", spinwing::params::fmt_value(seconds)),
        )
    }
}

impl RobotArgs {
    /// Loads and checks the robot: `--set` first, then `simulation.duration_s` when a run
    /// length is given (its error naming the flags it comes from), then `extra` overrides.
    pub fn load(&self, run: Option<RunLength>, extra: &[String]) -> anyhow::Result<Robot> {
        // The user's --set alone first, so that an override that finds no key names the flag it
        // came from (the file's own errors are reported by the full load below).
        if let Err(spinwing::params::ParamError::Override { text, message }) =
            spinwing::params::check_overrides(&self.robot, &self.set)
        {
            anyhow::bail!(BadInput(format!("--set {text}: {message}")));
        }
        let mut all = self.set.clone();
        let mut from = None;
        if let Some(run) = run {
            spinwing::params::check_run_length(&run.from, run.seconds).map_err(BadInput)?;
            all.push(format!("simulation.duration_s={}", run.seconds));
            from = Some(run.from);
        }
        all.extend_from_slice(extra);
        Robot::load(&self.robot, &all).map_err(|e| {
            if e.names_its_source() {
                return anyhow::Error::new(e);
            }
            // A rule that involves the run length names simulation.duration_s; the user set it
            // with a flag here, so say which.
            let via = match &from {
                Some(f) if e.to_string().contains("simulation.duration_s") => {
                    format!(" (its run length, simulation.duration_s, from {f})")
                }
                _ => String::new(),
            };
            anyhow::Error::new(e).context(format!("loading robot `{}`{via}", self.robot))
        })
    }
}

/// The group every simulating command shares: robot, overrides, model and duration.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Which model.
    #[arg(long, value_enum, default_value_t = ModelArg::Reduced)]
    pub model: ModelArg,
    /// Simulated time, seconds (default: the robot file's simulation.duration_s).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
}

impl RunArgs {
    /// Loads the robot with the duration and `extra` overrides applied (`--duration` checked
    /// first, so its error names the flag).
    pub fn load(&self, extra: &[String]) -> anyhow::Result<Robot> {
        if let Some(d) = self.duration {
            check_seconds(
                "--duration (simulation.duration_s)",
                d,
                0.0,
                true,
                spinwing::params::MAX_DURATION_S,
            )?;
        }
        self.robot
            .load(self.duration.map(RunLength::duration), extra)
    }

    /// The model, as the library names it.
    #[must_use]
    pub fn model(&self) -> ModelKind {
        self.model.into()
    }
}

/// `--model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelArg {
    /// The paper's reduced ODE model, Eq. (10)–(13).
    Reduced,
    /// The rigid-body model in rapier3d.
    Rigid,
}

impl From<ModelArg> for ModelKind {
    fn from(m: ModelArg) -> Self {
        match m {
            ModelArg::Reduced => Self::Reduced,
            ModelArg::Rigid => Self::Rigid,
        }
    }
}

impl std::fmt::Display for ModelArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        ModelKind::from(*self).fmt(f)
    }
}

/// `--camera`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CameraArg {
    /// Three-quarter view of the whole robot from above, like the paper's Fig. 1.
    Hero,
    /// Along the spin axis from below: the wings turn anticlockwise here (§II).
    Bottom,
    /// Close-up of the ratchet from below, parts in front of it hidden (like Fig. 4).
    Ratchet,
    /// Close-up of the steel spring between the shaft and the wing hub, from the side.
    SteelSpring,
    /// Parts separated along the spin axis, labelled (like Fig. 2).
    Exploded,
    /// The whole robot from the side, level with it.
    Side,
    /// The robot on a table beside a US quarter dollar, for scale (like the paper's Fig. 1).
    Scale,
    /// The free body (flight.mode = "free") from the side, the camera rising with it: the table,
    /// a height scale, the wake's arrow and the flight HUD.
    Flight,
}

impl From<CameraArg> for CameraPreset {
    fn from(c: CameraArg) -> Self {
        match c {
            CameraArg::Hero => Self::Hero,
            CameraArg::Bottom => Self::Bottom,
            CameraArg::Ratchet => Self::Ratchet,
            CameraArg::SteelSpring => Self::SteelSpring,
            CameraArg::Exploded => Self::Exploded,
            CameraArg::Side => Self::Side,
            CameraArg::Scale => Self::Scale,
            CameraArg::Flight => Self::Flight,
        }
    }
}

/// `--backend`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendArg {
    /// `WGPU_BACKEND` if set, else every available one; a GPU is preferred over a CPU driver.
    Auto,
    /// Vulkan (on a machine without a GPU: Mesa's lavapipe).
    Vulkan,
    /// OpenGL / GLES (on a machine without a GPU: Mesa's llvmpipe).
    Gl,
    /// Metal (Apple only).
    Metal,
    /// Direct3D 12 (Windows only).
    Dx12,
}

impl From<BackendArg> for Backend {
    fn from(b: BackendArg) -> Self {
        match b {
            BackendArg::Auto => Self::Auto,
            BackendArg::Vulkan => Self::Vulkan,
            BackendArg::Gl => Self::Gl,
            BackendArg::Metal => Self::Metal,
            BackendArg::Dx12 => Self::Dx12,
        }
    }
}

/// `--format` of a video.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// MP4 if `ffmpeg` is installed, else GIF.
    Auto,
    /// H.264 MP4 through ffmpeg.
    Mp4,
    /// Animated GIF (the image crate; no external program).
    Gif,
    /// A folder of numbered PNGs, `frame_00000.png`….
    Png,
}

impl From<FormatArg> for Format {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Auto => Self::Auto,
            FormatArg::Mp4 => Self::Mp4,
            FormatArg::Gif => Self::Gif,
            FormatArg::Png => Self::Png,
        }
    }
}

/// Image size and graphics API, shared by `render`, `snapshots` and `video`.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct ImageArgs {
    /// Image width, pixels (a video's `--debug` view gives the 3D view the left half).
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Image height, pixels.
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Graphics API (`auto` honours WGPU_BACKEND).
    #[arg(long, value_enum, default_value_t = BackendArg::Auto)]
    pub backend: BackendArg,
    /// Camera exposure, µs of simulated time, centred on each frame's instant: the poses seen
    /// while the shutter is open are averaged into a motion blur (1000: a 1/1000 s still shows
    /// the wings as a blurred sector). 0 = an instant.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure_us: f64,
}

impl ImageArgs {
    /// The renderer's options for these flags.
    #[must_use]
    pub fn render_options(&self) -> RenderOptions {
        RenderOptions {
            width: self.width,
            height: self.height,
            backend: self.backend.into(),
        }
    }

    /// The checked `--exposure-us`, in ms (the trace's unit).
    pub fn exposure_ms(&self) -> anyhow::Result<f64> {
        spinwing::render::exposure_ms_from_us("--exposure-us", self.exposure_us)
            .map_err(|e| BadInput(e).into())
    }
}

impl Default for ImageArgs {
    fn default() -> Self {
        Self {
            width: 1280,
            height: 720,
            backend: BackendArg::Auto,
            exposure_us: 0.0,
        }
    }
}

/// A progress bar on stderr, hidden when stderr is not a terminal.
#[must_use]
pub fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    let pb = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(len)
    } else {
        indicatif::ProgressBar::hidden()
    };
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg:>12} [{bar:40}] {percent:>3}% {elapsed}/{duration}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

/// `--record FILE.rrd` and `--record-every N`, on the commands that run the model.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct RecordArgs {
    /// Also write the run as a Rerun recording (`rerun FILE.rrd` opens it): the parts' meshes
    /// and poses, the beams, tip forces, every trace channel, the events and warnings.
    #[arg(long, value_name = "FILE.rrd")]
    pub record: Option<std::path::PathBuf>,
    /// Record every Nth sample (default: every one, or the least N that keeps the recording
    /// within its 40 000 samples).
    #[arg(long, value_name = "N", requires = "record")]
    pub record_every: Option<usize>,
}

impl RecordArgs {
    /// Where to record, if asked.
    #[must_use]
    pub fn target(&self) -> Option<spinwing::record::RecordTo> {
        self.record.clone().map(|path| spinwing::record::RecordTo {
            path,
            every: self.record_every,
        })
    }

    /// Checks the path and the decimation for `robot`'s run (before it), as bad input.
    pub fn check(&self, robot: &Robot) -> anyhow::Result<()> {
        if let Some(t) = self.target() {
            let s = &robot.file.simulation;
            let samples = (s.duration_s * s.output_rate_hz).ceil() as usize + 1;
            t.check(samples)?;
        }
        Ok(())
    }

    /// Writes the recording of `trace` (with `warnings`), printing what it wrote.
    pub fn write(
        &self,
        robot: &Robot,
        trace: &spinwing::trace::Trace,
        warnings: &[String],
    ) -> anyhow::Result<()> {
        if let Some(t) = self.target() {
            let r = t.write(&robot.geometry, trace, warnings)?;
            println!(
                "wrote {} (Rerun recording: {} samples{}, {} events; open it with `rerun {}`)",
                t.path.display(),
                r.samples,
                if r.every > 1 {
                    format!(", every {}th of the run's", r.every)
                } else {
                    String::new()
                },
                r.events,
                t.path.display()
            );
        }
        Ok(())
    }
}

/// Prints a run's warnings on stderr, one `WARNING: …` line each (what `simulate` puts at the
/// top of its table), before a command reports its files.
pub fn print_warnings(warnings: &[String]) {
    for w in warnings {
        eprintln!("WARNING: {w}");
    }
}

/// The command line's [`Report`](spinwing::commands::Report): a progress bar on stderr for the
/// stage at work (hidden when stderr is not a terminal), notes and `WARNING: …` lines on stderr,
/// results on stdout.
#[derive(Default)]
pub struct CliReport {
    bar: std::sync::Mutex<Option<(String, indicatif::ProgressBar)>>,
}

impl spinwing::commands::Report for CliReport {
    fn progress(&self, what: &str, done: u64, total: u64) {
        let Ok(mut bar) = self.bar.lock() else {
            return;
        };
        if bar.as_ref().is_none_or(|(w, _)| w != what) {
            if let Some((_, old)) = bar.take() {
                old.finish_and_clear();
            }
            *bar = Some((what.to_string(), progress_bar(total, what)));
        }
        if let Some((_, pb)) = bar.as_ref() {
            pb.set_position(done);
        }
    }

    fn finished(&self, what: &str) {
        if let Ok(mut bar) = self.bar.lock() {
            if bar.as_ref().is_some_and(|(w, _)| w == what) {
                if let Some((_, pb)) = bar.take() {
                    pb.finish_and_clear();
                }
            }
        }
    }

    fn note(&self, line: &str) {
        eprintln!("{line}");
    }

    fn print(&self, text: &str) {
        print!("{text}");
    }

    fn warn(&self, line: &str) {
        eprintln!("WARNING: {line}");
    }
}

/// The process's runner: it reports to a [`CliReport`] and keeps the last contact-ratchet run
/// for every command of this process (the demo's paper table, snapshots and records of the
/// mechanism ask for the same one).
pub fn runner() -> &'static spinwing::commands::Runner<'static> {
    static REPORT: std::sync::LazyLock<CliReport> = std::sync::LazyLock::new(CliReport::default);
    static RUNNER: std::sync::LazyLock<spinwing::commands::Runner<'static>> =
        std::sync::LazyLock::new(|| spinwing::commands::Runner::new(&*REPORT));
    &RUNNER
}

/// Runs `model` on `robot` with a progress bar.
pub fn simulate(robot: &Robot, model: ModelKind) -> anyhow::Result<spinwing::trace::Trace> {
    Ok(runner().simulate(robot, model)?)
}
