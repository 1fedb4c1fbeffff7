//! Where frames go: numbered PNGs, MP4 (H.264 through the `ffmpeg` program, raw RGBA on its
//! stdin), or an animated GIF when ffmpeg is missing. Every output is written under a temporary
//! name and renamed when complete; dropping an unfinished sink (an error, Ctrl-C unwinding)
//! removes the temporary file, and a killed process leaves only the temporary name behind.

use crate::output::{temp_path, write_bytes};
use anyhow::{anyhow, bail, Context};
use image::RgbaImage;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;

/// An output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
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
}

/// The ffmpeg program: `$SPINWING_FFMPEG` if set (a path, or a name on PATH), else `ffmpeg`.
#[must_use]
pub fn ffmpeg_program() -> std::ffi::OsString {
    std::env::var_os("SPINWING_FFMPEG").unwrap_or_else(|| "ffmpeg".into())
}

/// Whether the ffmpeg program runs.
#[must_use]
pub fn ffmpeg_available() -> bool {
    Command::new(ffmpeg_program())
        .arg("-version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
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
        dir: PathBuf,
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
    ) -> anyhow::Result<Self> {
        let format = match format {
            Format::Auto if ffmpeg_available() => Format::Mp4,
            Format::Auto => {
                eprintln!("note: `ffmpeg` not found, writing an animated GIF instead of MP4 (install it with: apt-get install -y ffmpeg)");
                Format::Gif
            }
            Format::Mp4 if !ffmpeg_available() => {
                bail!(crate::cli::BadInput("--format mp4 needs the `ffmpeg` program: apt-get install -y ffmpeg (or use --format gif)".into()))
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
                let tmp = temp_path(&path).with_extension("partial.mp4");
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
                    .context("starting ffmpeg")?;
                Inner::Mp4 { child, tmp }
            }
            Format::Gif => {
                let tmp = temp_path(&path);
                let f = std::fs::File::create(&tmp)
                    .with_context(|| format!("creating {}", tmp.display()))?;
                // Speed 10: ~20× faster than the default 1 at a small palette cost (DESIGN.md §7).
                let mut enc =
                    image::codecs::gif::GifEncoder::new_with_speed(std::io::BufWriter::new(f), 10);
                enc.set_repeat(image::codecs::gif::Repeat::Infinite)?;
                Inner::Gif { enc, tmp }
            }
            Format::Png => {
                crate::output::ensure_dir(&path)?;
                Inner::Png { dir: path.clone() }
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
    pub fn push(&mut self, img: &RgbaImage) -> anyhow::Result<()> {
        if (img.width(), img.height()) != self.size {
            bail!(
                "frame {} is {}×{}, the video is {}×{}",
                self.frames,
                img.width(),
                img.height(),
                self.size.0,
                self.size.1
            );
        }
        match &mut self.inner {
            Inner::Mp4 { child, .. } => {
                let stdin = child
                    .stdin
                    .as_mut()
                    .ok_or_else(|| anyhow!("ffmpeg's stdin is closed"))?;
                stdin
                    .write_all(img.as_raw())
                    .context("sending a frame to ffmpeg (did it fail? see its message above)")?;
            }
            Inner::Gif { enc, .. } => {
                let delay =
                    image::Delay::from_numer_denom_ms(1000, self.fps.round().max(1.0) as u32);
                enc.encode_frame(image::Frame::from_parts(img.clone(), 0, 0, delay))?;
            }
            Inner::Png { dir } => {
                let p = dir.join(format!("frame_{:05}.png", self.frames));
                let bytes = crate::render::encode_png(img)?;
                write_bytes(&p, &bytes)?;
            }
            Inner::Done => bail!("video already finished"),
        }
        self.frames += 1;
        Ok(())
    }

    /// Completes the file and renames it into place.
    pub fn finish(mut self) -> anyhow::Result<Written> {
        match std::mem::replace(&mut self.inner, Inner::Done) {
            Inner::Mp4 { mut child, tmp } => {
                drop(child.stdin.take());
                let out = child.wait_with_output().context("waiting for ffmpeg")?;
                if !out.status.success() {
                    let _ = std::fs::remove_file(&tmp);
                    bail!(
                        "ffmpeg failed: {}",
                        String::from_utf8_lossy(&out.stderr).trim()
                    );
                }
                std::fs::rename(&tmp, &self.path)
                    .with_context(|| format!("renaming into {}", self.path.display()))?;
            }
            Inner::Gif { enc, tmp } => {
                // Dropping the encoder writes the GIF trailer and flushes the file.
                drop(enc);
                std::fs::rename(&tmp, &self.path)
                    .with_context(|| format!("renaming into {}", self.path.display()))?;
            }
            Inner::Png { .. } | Inner::Done => {}
        }
        Ok(Written {
            path: self.path.clone(),
            format: self.format,
            frames: self.frames,
        })
    }
}

impl Drop for VideoSink {
    fn drop(&mut self) {
        match std::mem::replace(&mut self.inner, Inner::Done) {
            Inner::Mp4 { mut child, tmp } => {
                let _ = child.kill();
                let _ = child.wait();
                let _ = std::fs::remove_file(tmp);
            }
            Inner::Gif { tmp, .. } => {
                let _ = std::fs::remove_file(tmp);
            }
            _ => {}
        }
    }
}

/// A [`VideoSink`] on its own thread behind a bounded queue: `push` blocks only when the encoder
/// is `depth` frames behind, so memory stays at a few frames however long the video.
pub struct StreamSink {
    tx: Option<mpsc::SyncSender<RgbaImage>>,
    handle: Option<std::thread::JoinHandle<anyhow::Result<Written>>>,
}

impl StreamSink {
    /// Moves `sink` to an encoder thread with a queue of `depth` frames.
    #[must_use]
    pub fn spawn(mut sink: VideoSink, depth: usize) -> Self {
        let (tx, rx) = mpsc::sync_channel::<RgbaImage>(depth.max(1));
        let handle = std::thread::spawn(move || {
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
    pub fn push(&mut self, img: RgbaImage) -> anyhow::Result<()> {
        let tx = self
            .tx
            .as_ref()
            .ok_or_else(|| anyhow!("stream already finished"))?;
        if tx.send(img).is_err() {
            // The encoder stopped: its error says why.
            return Err(self
                .join()
                .err()
                .unwrap_or_else(|| anyhow!("the encoder thread stopped")));
        }
        Ok(())
    }

    fn join(&mut self) -> anyhow::Result<Written> {
        self.tx = None;
        match self.handle.take() {
            Some(h) => h
                .join()
                .map_err(|_| anyhow!("the encoder thread panicked"))?,
            None => bail!("stream already finished"),
        }
    }

    /// Waits for the encoder to finish the file.
    pub fn finish(mut self) -> anyhow::Result<Written> {
        self.join()
    }
}
