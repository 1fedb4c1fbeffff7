//! `spinwing video`: a simulation as an image sequence or video — slow motion or stroboscopic,
//! any camera, optionally the split-screen ratchet debug view — streamed to the encoder.

use super::args::{progress_bar, BadInput, CameraArg, FormatArg, ImageArgs, ModelArg, RobotArgs};
use super::render::{check_size, open_renderer};
use anyhow::Context;
use spinwing::output::ensure_parent;
use spinwing::render::{CameraPreset, Frame, Overlay, RenderOptions, Timeline};
use spinwing::robot::Robot;
use spinwing::trace::{FineWindow, ModelKind, SampleClock, Trace};
use spinwing::video::debug_panel::{side_by_side, DebugPanel};
use spinwing::video::{frame_times, StreamSink, Timing, VideoSink, Written};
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
}

/// Samples inside a video's window at most (chosen: 2e6, ≈ 400 MB of trace; a strobe video over
/// a long window gets fewer samples per frame rather than more memory).
const MAX_WINDOW_SAMPLES: f64 = 2.0e6;

/// Poses are interpolated linearly between samples: inside the window, keep them ≤ 20 µs apart
/// (θ_coil within ~0.005°) where the budget allows (chosen).
const POSE_INTERVAL_MS: f64 = 0.02;

/// Samples before the window, ms (chosen: 10 ms, 100 a second, so a window at t = 500 s costs
/// 50 000 samples (10 MB) more than one at t = 1 s; nothing before the window is drawn).
const LEAD_INTERVAL_MS: f64 = 10.0;

/// The sample clock for a video of frames `times` (evenly spaced): coarse up to the window,
/// inside it a whole fraction of the frame spacing, so every frame falls on a sample.
fn video_clock(times: &[f64], file_interval_ms: f64, exposure_ms: f64) -> SampleClock {
    // Sub-frames reach half an exposure either side of a frame's instant.
    let (first, last) = (
        times[0] - 0.5 * exposure_ms,
        times[times.len() - 1] + 0.5 * exposure_ms,
    );
    let spacing = if times.len() > 1 {
        times[1] - times[0]
    } else {
        POSE_INTERVAL_MS
    };
    let per_frame = (spacing / POSE_INTERVAL_MS)
        .ceil()
        .min((MAX_WINDOW_SAMPLES / times.len() as f64).floor())
        .max(1.0);
    SampleClock {
        interval_ms: file_interval_ms.max(LEAD_INTERVAL_MS),
        fine: Some(FineWindow {
            from_ms: first,
            to_ms: last,
            interval_ms: spacing / per_frame,
        }),
    }
}

/// Simulates up to the last frame, sampled by [`video_clock`].
fn trace_for(
    robot_args: &RobotArgs,
    model: ModelKind,
    to_s: f64,
    times: &[f64],
    exposure_ms: f64,
) -> anyhow::Result<(Robot, Trace)> {
    let robot = robot_args.load(Some(to_s + 0.0005 + 0.5e-3 * exposure_ms), &[])?;
    robot.check(model)?;
    let clock = video_clock(
        times,
        robot.file.simulation.sample_interval_ms(),
        exposure_ms,
    );
    let pb = progress_bar(1000, &format!("{model}"));
    let trace = robot.simulate_sampled(model, clock, &mut |f| {
        pb.set_position((f * 1000.0) as u64);
    })?;
    pb.finish_and_clear();
    Ok((robot, trace))
}

/// Checks `--exposure-us` (ms here) against the video: a shutter cannot stay open longer than
/// the time between two frames (in simulated time), and the debug view shows instants.
fn check_exposure(exposure_ms: f64, times: &[f64], debug: bool) -> anyhow::Result<()> {
    if exposure_ms == 0.0 {
        return Ok(());
    }
    if debug {
        anyhow::bail!(BadInput(
            "--exposure-us with --debug: the debug view stays sharp (its plots and tints are \
             of one instant); drop one of them"
                .into()
        ));
    }
    if let [a, b, ..] = times {
        let spacing = b - a;
        if exposure_ms > spacing + 1e-9 {
            anyhow::bail!(BadInput(format!(
                "--exposure-us {}: longer than the {} µs of simulated time between two frames \
                 (a shutter closes before the next frame; at --slowmo 1 and --fps 30, 1/60 s is \
                 16667)",
                spinwing::params::fmt_value(exposure_ms * 1000.0),
                spinwing::params::fmt_value(spacing * 1000.0)
            )));
        }
    }
    Ok(())
}

/// Renders a video; returns what was written.
pub fn render_video(a: &VideoArgs) -> anyhow::Result<Written> {
    check_size(a.image.width, a.image.height)?;
    let (from_ms, to_ms) = (a.from * 1000.0, a.to * 1000.0);
    let probe = a.robot.load(None, &[])?;
    let coil_period_ms = 2000.0 / probe.file.drive.frequency_hz;
    let timing = match a.strobe {
        Some(phase_deg) => Timing::Strobe {
            phase_deg,
            coil_period_ms,
        },
        None => Timing::SlowMotion {
            fps: a.fps,
            slowmo: a.slowmo,
        },
    };
    let times = frame_times(timing, from_ms, to_ms).map_err(BadInput)?;
    if !(a.fps.is_finite() && a.fps > 0.0 && a.fps <= 240.0) {
        anyhow::bail!(BadInput(format!("--fps {}: need 0 < fps ≤ 240", a.fps)));
    }
    let exposure_ms = a.image.exposure_ms()?;
    check_exposure(exposure_ms, &times, a.debug)?;
    ensure_parent(&a.out)?;
    let (robot, trace) = trace_for(&a.robot, a.model.into(), a.to, &times, exposure_ms)?;
    let view_w = if a.debug {
        a.image.width / 2
    } else {
        a.image.width
    };
    let mut renderer = open_renderer(
        &robot,
        &RenderOptions {
            width: view_w,
            ..a.image.render_options()
        },
    )?;
    let layout = robot.geometry.clone();
    let camera = if a.debug {
        CameraPreset::Ratchet
    } else {
        a.camera.into()
    };
    let view = camera.view(&layout);
    let panel = a.debug.then(|| {
        DebugPanel::new(
            &trace,
            from_ms,
            to_ms,
            a.image.width - view_w,
            a.image.height,
        )
    });
    let sink = VideoSink::create(
        &a.out,
        a.format.into(),
        a.image.width,
        a.image.height,
        a.fps,
    )?;
    let mut stream = StreamSink::spawn(sink, 3);
    let pb = progress_bar(times.len() as u64, "render");
    let show_overlay = a.overlay || a.debug;
    let shutter = renderer.shutter();
    let frames = times.iter().map(|&t| {
        let overlay = if show_overlay {
            Overlay {
                timeline: (!a.debug).then(|| Timeline::from_trace(&trace, from_ms, to_ms, t)),
                ..Overlay::all()
            }
        } else {
            Overlay::default()
        };
        Frame {
            subframes: shutter.samples(&trace, t, exposure_ms),
            ..Frame::from_trace(&trace, t, view.clone(), overlay)
        }
    });
    renderer
        .render_stream(frames, |i, img| {
            let img = match &panel {
                Some(p) => side_by_side(&img, &p.at(&trace.at(times[i]))),
                None => img,
            };
            stream.push(img).map_err(|e| format!("{e:#}"))?;
            pb.set_position(i as u64 + 1);
            Ok(())
        })
        .context("rendering frames")?;
    pb.finish_and_clear();
    Ok(stream.finish()?)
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
    println!(
        "wrote {} ({:?}, {} frames, {}×{}) in {:.1} s, peak memory {} MiB",
        w.path.display(),
        w.format,
        w.frames,
        a.image.width,
        a.image.height,
        started.elapsed().as_secs_f64(),
        peak_memory_mib().map_or("?".into(), |m| format!("{m:.0}"))
    );
    Ok(())
}
