//! A whole video of a robot in one call: the frames' instants, the simulation sampled finely
//! around them, the renderer, the debug panel and the encoder (what `spinwing video` runs, and
//! the Python module's `spinwing.video`).

use super::debug_panel::{side_by_side, DebugPanel};
use super::{frame_times, Format, StreamSink, Timing, VideoError, VideoSink, Written};
use crate::render::{CameraPreset, Frame, Overlay, RenderError, RenderOptions, Renderer, Timeline};
use crate::robot::{Robot, SimError};
use crate::trace::{FineWindow, ModelKind, SampleClock};
use std::path::PathBuf;

/// Why a video was not made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VideoJobError {
    /// The frame times or the frame rate asked for are impossible (the message names the flag).
    #[error("{0}")]
    Timing(String),
    /// The simulation would not run, or stopped.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The renderer could not be opened (no adapter, a bad size).
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A frame could not be rendered or handed to the encoder.
    #[error("rendering frames")]
    Frames(#[source] RenderError),
    /// The output could not be created or encoded.
    #[error(transparent)]
    Video(#[from] VideoError),
    /// The recording of the window could not be written.
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
    /// The frame callback asked to stop (a Python Ctrl-C); the encoder still closes the file
    /// with the frames it was given.
    #[error("stopped before the last frame")]
    Stopped,
}

impl crate::InputError for VideoJobError {
    fn is_input_error(&self) -> bool {
        match self {
            Self::Timing(_) => true,
            Self::Sim(e) => e.is_input_error(),
            Self::Render(e) | Self::Frames(e) => e.is_input_error(),
            Self::Video(e) => e.is_input_error(),
            Self::Record(e) => e.is_input_error(),
            Self::Stopped => false,
        }
    }
}

/// What video to make: the flags of `spinwing video` as plain values.
#[derive(Debug, Clone)]
pub struct VideoJob {
    /// Which model.
    pub model: ModelKind,
    /// Camera preset (the debug view always shows the ratchet close-up).
    pub camera: CameraPreset,
    /// Start of the window, seconds of simulated time.
    pub from_s: f64,
    /// End of the window, seconds.
    pub to_s: f64,
    /// Video frame rate, Hz (0 < fps ≤ 240).
    pub fps: f64,
    /// Slow-motion factor (200: a 4 ms coil cycle lasts 0.8 s).
    pub slowmo: f64,
    /// Stroboscopic sampling instead: one frame per coil cycle at this phase, degrees.
    pub strobe_deg: Option<f64>,
    /// Split frame: ratchet close-up with overlays beside live plots.
    pub debug: bool,
    /// Debug overlays on the 3D view.
    pub overlay: bool,
    /// Camera exposure, ms of simulated time centred on each frame's instant (0: an instant;
    /// otherwise sub-frames are averaged, [`crate::render::Shutter`]). At most the time between
    /// two frames, and 0 for the debug view.
    pub exposure_ms: f64,
    /// Output format.
    pub format: Format,
    /// Whole frame size and graphics API (the debug view gives the 3D view the left half).
    pub options: RenderOptions,
    /// Output file, or folder for [`Format::Png`].
    pub out: PathBuf,
    /// How the caller names these settings in its errors ([`crate::params::CLI_ARGS`],
    /// [`crate::params::PYTHON_ARGS`]).
    pub args: &'static crate::params::ArgNames,
    /// Also record the window's run for the Rerun viewer (`--record`).
    pub record: Option<crate::record::RecordTo>,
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
/// inside it a whole fraction of the frame spacing, so every frame falls on a sample; the fine
/// window reaches half an exposure either side, where sub-frames fall.
fn video_clock(times: &[f64], file_interval_ms: f64, exposure_ms: f64) -> SampleClock {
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

impl VideoJob {
    /// The simulated time the video's run needs, seconds: a little past the window's end, so the
    /// last frame's sample is interior. Load the robot for [`VideoJob::render`] with it.
    #[must_use]
    pub fn duration_s(&self) -> f64 {
        self.to_s + 0.0005 + 0.5e-3 * self.exposure_ms
    }

    /// Computes the frames' instants (ms) for `robot` (its drive sets a strobe's period),
    /// checking the window, the rates and the frame count.
    pub fn frame_times(&self, robot: &Robot) -> Result<Vec<f64>, VideoJobError> {
        let coil_period_ms = 2000.0 / robot.file.drive.frequency_hz;
        let timing = match self.strobe_deg {
            Some(phase_deg) => Timing::Strobe {
                phase_deg,
                coil_period_ms,
            },
            None => Timing::SlowMotion {
                fps: self.fps,
                slowmo: self.slowmo,
            },
        };
        let times = frame_times(timing, self.from_s * 1000.0, self.to_s * 1000.0, self.args)
            .map_err(VideoJobError::Timing)?;
        if !(self.fps.is_finite() && self.fps > 0.0 && self.fps <= 240.0) {
            return Err(VideoJobError::Timing(format!(
                "{} {}: need 0 < fps ≤ 240",
                self.args.fps, self.fps
            )));
        }
        self.check_exposure(&times)?;
        Ok(times)
    }

    /// Checks the exposure against the video: a shutter cannot stay open longer than the time
    /// between two frames (in simulated time), and the debug view shows instants.
    fn check_exposure(&self, times: &[f64]) -> Result<(), VideoJobError> {
        let e = self.exposure_ms;
        if e == 0.0 {
            return Ok(());
        }
        if self.debug {
            return Err(VideoJobError::Timing(format!(
                "{} with {}: the debug view stays sharp (its plots and tints are of one instant); \
                 drop one of them",
                self.args.exposure_us, self.args.debug
            )));
        }
        if !(e.is_finite() && e > 0.0) {
            return Err(VideoJobError::Timing(format!(
                "{} {}: expected a duration ≥ 0",
                self.args.exposure_us,
                crate::params::fmt_sig(e * 1000.0)
            )));
        }
        if let [a, b, ..] = times {
            let spacing = b - a;
            if e > spacing + 1e-9 {
                return Err(VideoJobError::Timing(format!(
                    "{} {}: longer than the {} µs of simulated time between two frames (a \
                     shutter closes before the next frame; at {} 1 and {} 30, 1/60 s is 16667)",
                    self.args.exposure_us,
                    crate::params::fmt_sig(e * 1000.0),
                    crate::params::fmt_sig(spacing * 1000.0),
                    self.args.slowmo,
                    self.args.fps
                )));
            }
        }
        Ok(())
    }

    /// Simulates `robot` (loaded with [`VideoJob::duration_s`]) sampled for the frames `times`
    /// (from [`VideoJob::frame_times`]), renders them and streams them to the encoder.
    /// `simulating` gets the simulation's fraction done; `framed` each frame's count and the
    /// total, and stops the video early by returning `false`.
    pub fn render(
        &self,
        robot: &Robot,
        times: &[f64],
        simulating: &mut dyn FnMut(f64),
        framed: &mut dyn FnMut(usize, usize) -> bool,
    ) -> Result<Written, VideoJobError> {
        let (from_ms, to_ms) = (self.from_s * 1000.0, self.to_s * 1000.0);
        robot.check(self.model)?;
        let clock = video_clock(
            times,
            robot.file.simulation.sample_interval_ms(),
            self.exposure_ms,
        );
        let trace = robot.simulate_sampled(self.model, clock, simulating)?;
        // What the frames show: the run from the window's first pose on (the lead before it is
        // sampled too coarsely to judge, or to record).
        let shown = trace.since(from_ms - 0.5 * self.exposure_ms);
        let warnings: Vec<String> = robot
            .run_warnings(&shown)
            .into_iter()
            .chain(robot.drawn_tips_warning(&trace, times))
            .collect();
        if let Some(r) = &self.record {
            r.write(&robot.geometry, &shown, &warnings)?;
        }
        let (width, height) = (self.options.width, self.options.height);
        let view_w = if self.debug { width / 2 } else { width };
        let mut renderer = Renderer::new(
            robot,
            &RenderOptions {
                width: view_w,
                ..self.options
            },
        )?;
        let camera = if self.debug {
            CameraPreset::Ratchet
        } else {
            self.camera
        };
        let view = camera.view(&robot.geometry);
        let panel = self
            .debug
            .then(|| DebugPanel::new(&trace, from_ms, to_ms, width - view_w, height));
        let sink = VideoSink::create(&self.out, self.format, width, height, self.fps)?;
        let mut stream = StreamSink::spawn(sink, 3);
        let show_overlay = self.overlay || self.debug;
        let shutter = renderer.shutter();
        let frames = times.iter().enumerate().map(|(i, &t)| {
            let overlay = if show_overlay {
                // Every event since the frame before is marked (a frame MARK_MS at least).
                let since = i
                    .checked_sub(1)
                    .map_or(t, |j| times[j])
                    .min(t - crate::trace::events::MARK_MS);
                Overlay {
                    timeline: (!self.debug)
                        .then(|| Timeline::from_trace(&trace, from_ms, to_ms, t)),
                    marks: Overlay::marks_at(&trace, since, t),
                    ..Overlay::all()
                }
            } else {
                Overlay::default()
            };
            Frame {
                subframes: shutter.poses(&trace, t, self.exposure_ms),
                ..Frame::of_trace(&trace, t, view.clone(), overlay)
            }
        });
        let mut stopped = false;
        renderer
            .render_stream(frames, |i, img| {
                let img = match &panel {
                    Some(p) => side_by_side(&img, &p.at(&trace.at(times[i]))),
                    None => img,
                };
                stream.push(img).map_err(|e| format!("{e:#}"))?;
                if !framed(i + 1, times.len()) {
                    stopped = true;
                    return Err("stopped".into());
                }
                Ok(())
            })
            .map_err(|e| {
                if stopped {
                    VideoJobError::Stopped
                } else {
                    VideoJobError::Frames(e)
                }
            })?;
        Ok(Written {
            warnings,
            ..stream.finish()?
        })
    }
}
