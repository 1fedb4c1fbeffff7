//! Which instants of a simulation become frames: slow motion at a frame rate, or stroboscopic
//! (one frame per coil cycle at a fixed phase), since 47 rev/s aliases at video rates.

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

/// Returns the frame times (ms) in [from_ms, to_ms]; an error names the bad flag.
pub fn frame_times(timing: Timing, from_ms: f64, to_ms: f64) -> Result<Vec<f64>, String> {
    if !(from_ms.is_finite() && to_ms.is_finite() && from_ms >= 0.0 && to_ms > from_ms) {
        return Err(format!(
            "--from/--to: need 0 ≤ from < to (got {} s to {} s)",
            from_ms / 1000.0,
            to_ms / 1000.0
        ));
    }
    let times: Vec<f64> = match timing {
        Timing::SlowMotion { fps, slowmo } => {
            if !(fps.is_finite() && fps > 0.0 && fps <= 240.0) {
                return Err(format!("--fps {fps}: need 0 < fps ≤ 240"));
            }
            if !(slowmo.is_finite() && slowmo > 0.0) {
                return Err(format!("--slowmo {slowmo}: need a factor > 0"));
            }
            let dt = 1000.0 / (fps * slowmo);
            let n = ((to_ms - from_ms) / dt + 1e-9).floor() as usize + 1;
            (0..n).map(|k| from_ms + k as f64 * dt).collect()
        }
        Timing::Strobe {
            phase_deg,
            coil_period_ms,
        } => {
            if !phase_deg.is_finite() {
                return Err("--strobe: the phase must be a number of degrees".into());
            }
            let frac = phase_deg.rem_euclid(360.0) / 360.0;
            let k0 = ((from_ms / coil_period_ms) - frac).ceil().max(0.0) as u64;
            let mut v = Vec::new();
            let mut k = k0;
            loop {
                let t = (k as f64 + frac) * coil_period_ms;
                if t > to_ms + 1e-9 {
                    break;
                }
                if t >= from_ms - 1e-9 {
                    v.push(t);
                }
                k += 1;
            }
            v
        }
    };
    if times.is_empty() {
        return Err("no frame falls between --from and --to: widen the window".into());
    }
    if times.len() > 100_000 {
        return Err(format!(
            "{} frames requested: more than 100000; lower --fps/--slowmo or narrow --from/--to",
            times.len()
        ));
    }
    Ok(times)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slow_motion_spacing() {
        let t = frame_times(
            Timing::SlowMotion {
                fps: 25.0,
                slowmo: 200.0,
            },
            100.0,
            104.0,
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
        )
        .unwrap();
        assert_eq!(t, vec![1.0, 5.0, 9.0, 13.0, 17.0]);
        assert!(frame_times(
            Timing::Strobe {
                phase_deg: 0.0,
                coil_period_ms: 4.0
            },
            5.0,
            5.5
        )
        .is_err());
    }
}
