//! Image sequences and videos: which instants to draw ([`timing`]) and where frames go
//! ([`sink`]: numbered PNGs, MP4 through the `ffmpeg` program, or an animated GIF fallback),
//! streamed through a bounded queue to an encoder thread so rendering and encoding overlap and
//! memory stays bounded.

pub mod debug_panel;
pub mod job;
pub mod sink;
pub mod timing;

pub use self::job::{VideoJob, VideoJobError};
pub use self::sink::{ffmpeg_available, Format, StreamSink, VideoError, VideoSink, Written};
pub use self::timing::{frame_times, Timing};
