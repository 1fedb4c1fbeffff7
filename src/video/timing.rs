//! Which instants of a simulation become frames: slow motion at a frame rate, or stroboscopic
//! (one frame per coil cycle at a fixed phase), since 47 rev/s aliases at video rates.

use crate::params::ArgNames;

/// How simulated time maps to frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Timing {
    /// `fps` frames per second of video, the simulation slowed `slowmo` times:
    /// frame k shows t = from + k / (fps · slowmo).
    SlowMotion {
        /// Video frame rate, Hz.
        fps: f64,
        /// Slow-motion factor (200 → a 4 ms coil cycle lasts 0.8 s).
        slowmo: f64,
    },
    /// One frame per coil cycle at `phase_deg` of the drive's coil period: frame k shows
    /// t = (k₀ + k + phase/360)·T_coil for every cycle inside [from, to].
    Strobe {
        /// Phase within the coil cycle, degrees.
        phase_deg: f64,
        /// Coil period 2/f_drive, ms.
        coil_period_ms: f64,
    },
}

/// The most frames one video may have (chosen: 1e5 frames is 55 minutes at 30 fps; at 1280×720
/// that is ~100 GB of raw frames through the encoder, hours of rendering on a CPU).
pub const MAX_FRAMES: f64 = 1.0e5;

/// Returns the frame times (ms) in [from_ms, to_ms]; an error names the bad argument as `a`
/// names it. The count is computed, and bounded by [`MAX_FRAMES`], before any list is built.
pub fn frame_times(
    timing: Timing,
    from_ms: f64,
    to_ms: f64,
    a: &ArgNames,
) -> Result<Vec<f64>, String> {
    let fmt = crate::params::fmt_value;
    let window = format!("{}/{}", a.from, a.to);
    if !(from_ms.is_finite() && to_ms.is_finite() && from_ms >= 0.0 && to_ms > from_ms) {
        return Err(format!(
            "{window}: need 0 ≤ from < to (got {} s to {} s)",
            fmt(from_ms / 1000.0),
            fmt(to_ms / 1000.0)
        ));
    }
    let too_many = |n: f64, flags: &str| {
        format!(
            "{} frames requested: more than {}; {flags}",
            fmt(n.floor()),
            fmt(MAX_FRAMES)
        )
    };
    // The frame count, and the time of frame k.
    let (n, time): (f64, Box<dyn Fn(usize) -> f64>) = match timing {
        Timing::SlowMotion { fps, slowmo } => {
            if !(fps.is_finite() && fps > 0.0 && fps <= 240.0) {
                return Err(format!("{} {}: need 0 < fps ≤ 240", a.fps, fmt(fps)));
            }
            if !(slowmo.is_finite() && slowmo > 0.0) {
                return Err(format!("{} {}: need a factor > 0", a.slowmo, fmt(slowmo)));
            }
            let dt = 1000.0 / (fps * slowmo);
            let n = ((to_ms - from_ms) / dt + 1e-9).floor() + 1.0;
            if !(n.is_finite() && n <= MAX_FRAMES) {
                return Err(too_many(
                    n,
                    &format!(
                        "{} {} × {} {} over {window} ({} s): lower {} or {}, or narrow {window}",
                        a.fps,
                        fmt(fps),
                        a.slowmo,
                        fmt(slowmo),
                        fmt((to_ms - from_ms) / 1000.0),
                        a.fps,
                        a.slowmo
                    ),
                ));
            }
            (n, Box::new(move |k| from_ms + k as f64 * dt))
        }
        Timing::Strobe {
            phase_deg,
            coil_period_ms,
        } => {
            if !phase_deg.is_finite() {
                return Err(format!(
                    "{}: the phase must be a number of degrees",
                    a.strobe
                ));
            }
            if !(coil_period_ms.is_finite() && coil_period_ms > 0.0) {
                return Err(format!(
                    "{}: the coil period {} ms (2 / drive.frequency_hz) is not a positive number",
                    a.strobe,
                    fmt(coil_period_ms)
                ));
            }
            let frac = phase_deg.rem_euclid(360.0) / 360.0;
            let k0 = ((from_ms / coil_period_ms) - frac).ceil().max(0.0);
            let first = (k0 + frac) * coil_period_ms;
            let n = if first > to_ms + 1e-9 {
                0.0
            } else {
                ((to_ms + 1e-9 - first) / coil_period_ms).floor() + 1.0
            };
            if !(n.is_finite() && n <= MAX_FRAMES) {
                return Err(too_many(
                    n,
                    &format!(
                        "one per coil cycle ({} ms) over {window} ({} s): narrow {window}",
                        fmt(coil_period_ms),
                        fmt((to_ms - from_ms) / 1000.0)
                    ),
                ));
            }
            (
                n,
                Box::new(move |k| (k0 + k as f64 + frac) * coil_period_ms),
            )
        }
    };
    if n < 1.0 {
        return Err(format!(
            "no frame falls between {} {} s and {} {} s: widen the window",
            a.from,
            fmt(from_ms / 1000.0),
            a.to,
            fmt(to_ms / 1000.0)
        ));
    }
    Ok((0..n as usize).map(time).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::CLI_ARGS;

    #[test]
    fn slow_motion_spacing() {
        let t = frame_times(
            Timing::SlowMotion {
                fps: 25.0,
                slowmo: 200.0,
            },
            100.0,
            104.0,
            &CLI_ARGS,
        )
        .unwrap();
        assert_eq!(t.len(), 21);
        assert!((t[1] - t[0] - 0.2).abs() < 1e-12);
    }

    #[test]
    fn strobe_at_phase() {
        let t = frame_times(
            Timing::Strobe {
                phase_deg: 90.0,
                coil_period_ms: 4.0,
            },
            0.0,
            20.0,
            &CLI_ARGS,
        )
        .unwrap();
        assert_eq!(t, vec![1.0, 5.0, 9.0, 13.0, 17.0]);
        assert!(frame_times(
            Timing::Strobe {
                phase_deg: 0.0,
                coil_period_ms: 4.0
            },
            5.0,
            5.5,
            &CLI_ARGS
        )
        .is_err());
    }
}
