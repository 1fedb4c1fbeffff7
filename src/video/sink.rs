//! Where frames go: numbered PNGs, MP4 (H.264 through the `ffmpeg` program, raw RGBA on its
//! stdin), or an animated GIF when ffmpeg is missing. Every output is written under a temporary
//! name and renamed when complete; dropping an unfinished sink (an error, Ctrl-C unwinding)
//! removes the temporary file, and a killed process leaves only the temporary name behind.

use crate::output::{register_temporary, temp_path, unregister_temporary, FileSet, OutputError};
use image::RgbaImage;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;

/// Why a video could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VideoError {
    /// MP4 was asked for and the ffmpeg program does not run.
    #[error(
        "--format mp4 needs the `ffmpeg` program: apt-get install -y ffmpeg (or use --format gif)"
    )]
    FfmpegMissing,
    /// `SPINWING_FFMPEG` names a program that does not run.
    #[error("SPINWING_FFMPEG={program}: {why}; unset it to use `ffmpeg` from PATH")]
    FfmpegEnv {
        /// What the variable names.
        program: String,
        /// Why it does not run.
        why: String,
    },
    /// The frame times asked for are impossible (bad flags).
    #[error("{0}")]
    Timing(String),
    /// Starting or feeding ffmpeg failed.
    #[error("{what}: {source}")]
    Io {
        /// What was being done.
        what: String,
        /// The cause.
        source: std::io::Error,
    },
    /// ffmpeg exited with an error.
    #[error("ffmpeg failed: {0}")]
    Ffmpeg(String),
    /// A frame of the wrong size was pushed.
    #[error("frame {index} is {got:?}, the video is {want:?}")]
    FrameSize {
        /// Frame index.
        index: usize,
        /// Its (width, height).
        got: (u32, u32),
        /// The video's (width, height).
        want: (u32, u32),
    },
    /// The GIF encoder failed.
    #[error("encoding the GIF: {0}")]
    Gif(#[from] image::ImageError),
    /// Writing a file failed.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Rendering the frames failed.
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    /// The sink was used after it finished, or its encoder thread stopped.
    #[error("{0}")]
    Stopped(&'static str),
}

impl crate::InputError for VideoError {
    fn is_input_error(&self) -> bool {
        match self {
            Self::FfmpegMissing | Self::FfmpegEnv { .. } | Self::Timing(_) => true,
            Self::Output(e) => e.is_input_error(),
            Self::Render(e) => e.is_input_error(),
            _ => false,
        }
    }
}

/// An output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// MP4 if `ffmpeg` is installed, else GIF.
    Auto,
    /// H.264 MP4 through ffmpeg.
    Mp4,
    /// Animated GIF (the image crate; no external program).
    Gif,
    /// A folder of numbered PNGs, `frame_00000.png`….
    Png,
}

/// What a finished sink wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// The file (or folder, for PNG sequences).
    pub path: PathBuf,
    /// The format actually written (`Auto` resolved).
    pub format: Format,
    /// Frames written.
    pub frames: usize,
    /// The run's warnings ([`crate::robot::Robot::run_warnings`]), for the caller to show
    /// before it reports the file (empty from the sink itself).
    pub warnings: Vec<String>,
}

/// The ffmpeg program: `$SPINWING_FFMPEG` if set (a path, or a name on PATH), else `ffmpeg`.
#[must_use]
pub fn ffmpeg_program() -> std::ffi::OsString {
    std::env::var_os("SPINWING_FFMPEG").unwrap_or_else(|| "ffmpeg".into())
}

/// Whether the ffmpeg program runs.
#[must_use]
pub fn ffmpeg_available() -> bool {
    ffmpeg_check().is_ok()
}

/// Runs `ffmpeg -version`: Ok when it runs; an error naming `SPINWING_FFMPEG` when that variable
/// names a program that does not run (a user who set it asked for that program), else
/// [`VideoError::FfmpegMissing`].
pub fn ffmpeg_check() -> Result<(), VideoError> {
    let program = ffmpeg_program();
    let run = Command::new(&program)
        .arg("-version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status();
    let why = match run {
        Ok(s) if s.success() => return Ok(()),
        Ok(s) => format!("`{} -version` exited with {s}", program.to_string_lossy()),
        Err(e) => format!("cannot run it ({e})"),
    };
    match std::env::var_os("SPINWING_FFMPEG") {
        Some(p) => Err(VideoError::FfmpegEnv {
            program: p.to_string_lossy().into_owned(),
            why,
        }),
        None => Err(VideoError::FfmpegMissing),
    }
}

/// ffmpeg's own message after it stopped early: what it printed on stderr, and its exit status.
fn ffmpeg_failure(child: &mut Child) -> VideoError {
    use std::io::Read;
    drop(child.stdin.take());
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_string(&mut err);
    }
    let status = child
        .wait()
        .map_or_else(|e| e.to_string(), |s| s.to_string());
    let err = err.trim();
    VideoError::Ffmpeg(if err.is_empty() {
        format!("it stopped early ({status}) and said nothing")
    } else {
        format!("it stopped early ({status}): {err}")
    })
}

enum Inner {
    Mp4 {
        child: Child,
        tmp: PathBuf,
    },
    Gif {
        enc: image::codecs::gif::GifEncoder<std::io::BufWriter<std::fs::File>>,
        tmp: PathBuf,
    },
    Png {
        set: FileSet,
    },
    Done,
}

/// A video being written, frame by frame, on the calling thread.
pub struct VideoSink {
    inner: Inner,
    path: PathBuf,
    format: Format,
    frames: usize,
    size: (u32, u32),
    fps: f64,
}

impl VideoSink {
    /// Starts a video at `path` (for `Png`, a folder) of `width`×`height` at `fps`. `Auto` picks
    /// MP4 when ffmpeg runs, else GIF (saying so on stderr), and fixes the extension.
    pub fn create(
        path: &Path,
        format: Format,
        width: u32,
        height: u32,
        fps: f64,
    ) -> Result<Self, VideoError> {
        let format = match format {
            Format::Auto => match ffmpeg_check() {
                Ok(()) => Format::Mp4,
                Err(VideoError::FfmpegMissing) => {
                    eprintln!("note: `ffmpeg` not found, writing an animated GIF instead of MP4 (install it with: apt-get install -y ffmpeg)");
                    Format::Gif
                }
                Err(e) => return Err(e),
            },
            Format::Mp4 => {
                ffmpeg_check()?;
                Format::Mp4
            }
            f => f,
        };
        let path = match format {
            Format::Mp4 => path.with_extension("mp4"),
            Format::Gif => path.with_extension("gif"),
            _ => path.to_path_buf(),
        };
        let inner = match format {
            Format::Mp4 => {
                let tmp = temp_path(&path);
                register_temporary(&tmp);
                let child = Command::new(ffmpeg_program())
                    .args([
                        "-y",
                        "-loglevel",
                        "error",
                        "-f",
                        "rawvideo",
                        "-pix_fmt",
                        "rgba",
                        "-s",
                    ])
                    .arg(format!("{width}x{height}"))
                    .arg("-r")
                    .arg(format!("{fps}"))
                    .args([
                        "-i",
                        "-",
                        "-vf",
                        "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                        "-c:v",
                        "libx264",
                        "-preset",
                        "veryfast",
                        "-crf",
                        "20",
                    ])
                    .args([
                        "-pix_fmt",
                        "yuv420p",
                        "-movflags",
                        "+faststart",
                        "-f",
                        "mp4",
                    ])
                    .arg(&tmp)
                    .stdin(Stdio::piped())
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .map_err(|source| VideoError::Io {
                        what: "starting ffmpeg".into(),
                        source,
                    })?;
                Inner::Mp4 { child, tmp }
            }
            Format::Gif => {
                let tmp = temp_path(&path);
                register_temporary(&tmp);
                let f = std::fs::File::create(&tmp).map_err(|source| OutputError::Write {
                    path: tmp.display().to_string(),
                    source,
                })?;
                // Speed 10: ~20× faster than the default 1 at a small palette cost (DESIGN.md §7).
                let mut enc =
                    image::codecs::gif::GifEncoder::new_with_speed(std::io::BufWriter::new(f), 10);
                enc.set_repeat(image::codecs::gif::Repeat::Infinite)?;
                Inner::Gif { enc, tmp }
            }
            Format::Png => {
                let mut set = FileSet::begin(&path)?;
                // A new sequence replaces an older one whole: no stale frames past its end.
                set.replace_matching(|n| n.starts_with("frame_") && n.ends_with(".png"));
                Inner::Png { set }
            }
            Format::Auto => unreachable!("resolved above"),
        };
        Ok(Self {
            inner,
            path,
            format,
            frames: 0,
            size: (width, height),
            fps,
        })
    }

    /// Appends a frame (must have the size given at creation).
    pub fn push(&mut self, img: &RgbaImage) -> Result<(), VideoError> {
        if (img.width(), img.height()) != self.size {
            return Err(VideoError::FrameSize {
                index: self.frames,
                got: (img.width(), img.height()),
                want: self.size,
            });
        }
        match &mut self.inner {
            Inner::Mp4 { child, .. } => {
                let stdin = child
                    .stdin
                    .as_mut()
                    .ok_or(VideoError::Stopped("ffmpeg's stdin is closed"))?;
                if stdin.write_all(img.as_raw()).is_err() {
                    // ffmpeg stopped reading: say what it said.
                    return Err(ffmpeg_failure(child));
                }
            }
            Inner::Gif { enc, .. } => {
                let delay =
                    image::Delay::from_numer_denom_ms(1000, self.fps.round().max(1.0) as u32);
                enc.encode_frame(image::Frame::from_parts(img.clone(), 0, 0, delay))?;
            }
            Inner::Png { set } => {
                let name = format!("frame_{:05}.png", self.frames);
                let bytes =
                    crate::output::png::encode_rgba(img).map_err(|source| OutputError::Encode {
                        what: set.final_path(&name).display().to_string(),
                        source,
                    })?;
                set.write_bytes(&name, &bytes)?;
            }
            Inner::Done => return Err(VideoError::Stopped("video already finished")),
        }
        self.frames += 1;
        Ok(())
    }

    /// Completes the file and renames it into place.
    pub fn finish(mut self) -> Result<Written, VideoError> {
        let rename = |tmp: &Path, path: &Path| {
            std::fs::rename(tmp, path).map_err(|source| OutputError::Write {
                path: path.display().to_string(),
                source,
            })
        };
        match std::mem::replace(&mut self.inner, Inner::Done) {
            Inner::Mp4 { mut child, tmp } => {
                drop(child.stdin.take());
                let out = child.wait_with_output().map_err(|source| VideoError::Io {
                    what: "waiting for ffmpeg".into(),
                    source,
                });
                let done = match out {
                    Ok(o) if o.status.success() => rename(&tmp, &self.path).map_err(Into::into),
                    Ok(o) => Err(VideoError::Ffmpeg(format!(
                        "it exited with {}: {}",
                        o.status,
                        String::from_utf8_lossy(&o.stderr).trim()
                    ))),
                    Err(e) => Err(e),
                };
                if done.is_err() {
                    let _ = std::fs::remove_file(&tmp);
                }
                unregister_temporary(&tmp);
                done?;
            }
            Inner::Gif { enc, tmp } => {
                // Dropping the encoder writes the GIF trailer and flushes the file.
                drop(enc);
                let done = rename(&tmp, &self.path);
                if done.is_err() {
                    let _ = std::fs::remove_file(&tmp);
                }
                unregister_temporary(&tmp);
                done?;
            }
            Inner::Png { set } => {
                set.commit()?;
            }
            Inner::Done => {}
        }
        Ok(Written {
            path: self.path.clone(),
            format: self.format,
            frames: self.frames,
            warnings: Vec::new(),
        })
    }
}

impl Drop for VideoSink {
    fn drop(&mut self) {
        match std::mem::replace(&mut self.inner, Inner::Done) {
            Inner::Mp4 { mut child, tmp } => {
                let _ = child.kill();
                let _ = child.wait();
                let _ = std::fs::remove_file(&tmp);
                unregister_temporary(&tmp);
            }
            Inner::Gif { tmp, .. } => {
                let _ = std::fs::remove_file(&tmp);
                unregister_temporary(&tmp);
            }
            _ => {}
        }
    }
}

/// Blocks SIGPIPE for the calling thread: writing to an encoder that stopped then fails with
/// EPIPE (reported with the encoder's own message) instead of killing a process whose SIGPIPE
/// disposition is the default (the command line's, so that `spinwing … | head` ends quietly).
fn block_sigpipe() {
    #[cfg(unix)]
    // SAFETY: manipulating this thread's own signal mask with a properly initialised set.
    unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        libc::sigaddset(&mut set, libc::SIGPIPE);
        libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut());
    }
}

/// A [`VideoSink`] on its own thread behind a bounded queue: `push` blocks only when the encoder
/// is `depth` frames behind, so memory stays at a few frames however long the video.
pub struct StreamSink {
    tx: Option<mpsc::SyncSender<RgbaImage>>,
    handle: Option<std::thread::JoinHandle<Result<Written, VideoError>>>,
}

impl StreamSink {
    /// Moves `sink` to an encoder thread with a queue of `depth` frames.
    #[must_use]
    pub fn spawn(mut sink: VideoSink, depth: usize) -> Self {
        let (tx, rx) = mpsc::sync_channel::<RgbaImage>(depth.max(1));
        let handle = std::thread::spawn(move || {
            block_sigpipe();
            for img in rx {
                sink.push(&img)?;
            }
            sink.finish()
        });
        Self {
            tx: Some(tx),
            handle: Some(handle),
        }
    }

    /// Queues a frame for encoding.
    pub fn push(&mut self, img: RgbaImage) -> Result<(), VideoError> {
        let tx = self
            .tx
            .as_ref()
            .ok_or(VideoError::Stopped("stream already finished"))?;
        if tx.send(img).is_err() {
            // The encoder stopped: its error says why.
            return Err(self
                .join()
                .err()
                .unwrap_or(VideoError::Stopped("the encoder thread stopped")));
        }
        Ok(())
    }

    fn join(&mut self) -> Result<Written, VideoError> {
        self.tx = None;
        match self.handle.take() {
            Some(h) => h
                .join()
                .map_err(|_| VideoError::Stopped("the encoder thread panicked"))?,
            None => Err(VideoError::Stopped("stream already finished")),
        }
    }

    /// Waits for the encoder to finish the file.
    pub fn finish(mut self) -> Result<Written, VideoError> {
        self.join()
    }
}
