//! Video outputs: MP4 through ffmpeg (checked with ffprobe), the GIF fallback, PNG sequences,
//! and that nothing appears under the final name until a video is complete.

use image::{Rgba, RgbaImage};
use spinwing::video::{Format, StreamSink, VideoSink};
use std::process::Command;

fn frame(k: u32, w: u32, h: u32) -> RgbaImage {
    RgbaImage::from_fn(w, h, |x, y| {
        Rgba([
            ((x + 7 * k) % 256) as u8,
            (y % 256) as u8,
            (k * 9 % 256) as u8,
            255,
        ])
    })
}

/// Reads `entries` of the first video stream with ffprobe (frames counted by decoding).
pub(crate) fn ffprobe(path: &std::path::Path, entries: &str) -> String {
    let o = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-select_streams",
            "v:0",
            "-count_frames",
            "-show_entries",
            entries,
            "-of",
            "csv=p=0",
        ])
        .arg(path)
        .output()
        .expect("ffprobe runs (apt-get install -y ffmpeg; .ci/run installs it)");
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

#[test]
fn mp4_has_the_expected_frames_size_and_duration() {
    //! 45 frames of 322×180 at 30 fps → an H.264 MP4 of 45 frames, 322×180, 1.5 s long, and no
    //! file under the final name until it is complete.
    assert!(
        spinwing::video::ffmpeg_available(),
        "ffmpeg is needed for this test: apt-get install -y ffmpeg"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("clip.mp4");
    let mut s = StreamSink::spawn(
        VideoSink::create(&path, Format::Mp4, 322, 180, 30.0).unwrap(),
        4,
    );
    for k in 0..45 {
        s.push(frame(k, 322, 180)).unwrap();
        if k == 10 {
            assert!(
                !path.exists(),
                "the final name must not exist before the video is complete"
            );
        }
    }
    let w = s.finish().unwrap();
    assert_eq!(w.frames, 45);
    assert_eq!(ffprobe(&path, "stream=nb_read_frames"), "45");
    assert_eq!(ffprobe(&path, "stream=width,height"), "322,180");
    let dur: f64 = ffprobe(&path, "stream=duration").parse().unwrap();
    assert!((dur - 1.5).abs() < 0.05, "duration {dur}");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "temporary files left: {leftovers:?}");
}

#[test]
fn gif_fallback_decodes_with_the_expected_frame_count() {
    use image::AnimationDecoder;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("clip.gif");
    let mut s = VideoSink::create(&path, Format::Gif, 64, 48, 20.0).unwrap();
    for k in 0..12 {
        s.push(&frame(k, 64, 48)).unwrap();
    }
    assert!(!path.exists());
    s.finish().unwrap();
    let dec = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
        std::fs::File::open(&path).unwrap(),
    ))
    .unwrap();
    let frames = dec.into_frames().collect_frames().unwrap();
    assert_eq!(frames.len(), 12);
    assert_eq!(frames[0].buffer().dimensions(), (64, 48));
}

#[test]
fn png_sequence_and_aborted_video() {
    let dir = tempfile::tempdir().unwrap();
    let seq = dir.path().join("frames");
    let mut s = VideoSink::create(&seq, Format::Png, 40, 30, 10.0).unwrap();
    for k in 0..3 {
        s.push(&frame(k, 40, 30)).unwrap();
    }
    s.finish().unwrap();
    for k in 0..3 {
        let img = image::open(seq.join(format!("frame_{k:05}.png")))
            .unwrap()
            .to_rgba8();
        assert_eq!(img, frame(k, 40, 30));
    }
    // A sink dropped before finish (an error mid-render) leaves nothing behind.
    let gif = dir.path().join("aborted.gif");
    let mut s = VideoSink::create(&gif, Format::Gif, 40, 30, 10.0).unwrap();
    s.push(&frame(0, 40, 30)).unwrap();
    assert!(
        s.push(&frame(1, 41, 30)).is_err(),
        "a frame of the wrong size is an error"
    );
    drop(s);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("frames")], "{names:?}");
}
