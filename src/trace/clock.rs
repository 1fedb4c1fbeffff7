//! When a model records a sample: every `interval_ms` from t = 0, and, inside an optional fine
//! window, every `fine.interval_ms` from the window's start. A video needs poses every few
//! microseconds inside its window and nothing much before it, so its memory follows the window,
//! not the time at which the window ends.

/// A finer sampling inside `[from_ms, to_ms]`: samples at `from_ms + j · interval_ms`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FineWindow {
    /// Start of the window, ms (its first sample).
    pub from_ms: f64,
    /// End of the window, ms.
    pub to_ms: f64,
    /// Interval between samples inside the window, ms.
    pub interval_ms: f64,
}

/// The instants a model records: a uniform clock, or one with a fine window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleClock {
    /// Interval between samples outside the fine window, ms (samples at `k · interval_ms`).
    pub interval_ms: f64,
    /// The fine window, if any.
    pub fine: Option<FineWindow>,
}

/// `floor(x / dt + 1e-9)`: the last whole multiple of `dt` at or (by rounding) just above `x`.
fn steps_in(x: f64, dt: f64) -> f64 {
    (x / dt + 1e-9).floor()
}

impl SampleClock {
    /// Samples every `interval_ms` from t = 0.
    #[must_use]
    pub fn uniform(interval_ms: f64) -> Self {
        Self {
            interval_ms,
            fine: None,
        }
    }

    /// The three runs of samples: coarse before the window (`k · interval` with k < `before`),
    /// fine inside (`from + j · fine` with j < `inside`), coarse after (`k · interval` from
    /// k = `after_k`). Counts are f64 so that they can be bounded before anything is allocated.
    fn runs(&self) -> Option<(f64, f64, f64, FineWindow)> {
        let w = self.fine?;
        let c = self.interval_ms;
        // Coarse samples strictly before the window's first sample.
        let before = if w.from_ms > 0.0 {
            (w.from_ms / c - 1e-9).ceil().max(0.0)
        } else {
            0.0
        };
        let inside = steps_in(w.to_ms - w.from_ms, w.interval_ms).max(0.0) + 1.0;
        let after_k = steps_in(w.to_ms, c) + 1.0;
        Some((before, inside, after_k, w))
    }

    /// How many samples fall in `[0, t_end_ms]` (as f64, for bounds).
    #[must_use]
    pub fn count(&self, t_end_ms: f64) -> f64 {
        let uniform = |dt: f64| steps_in(t_end_ms, dt).max(0.0) + 1.0;
        let Some((before, inside, after_k, w)) = self.runs() else {
            return uniform(self.interval_ms);
        };
        let coarse_to_end = uniform(self.interval_ms);
        if t_end_ms < w.from_ms {
            return coarse_to_end.min(before);
        }
        let inside_to_end = (steps_in(t_end_ms - w.from_ms, w.interval_ms) + 1.0).min(inside);
        let after = (coarse_to_end - after_k).max(0.0);
        before + inside_to_end + after
    }

    /// The time of sample `i`, ms.
    #[must_use]
    pub fn time(&self, i: usize) -> f64 {
        let Some((before, inside, after_k, w)) = self.runs() else {
            return i as f64 * self.interval_ms;
        };
        let x = i as f64;
        if x < before {
            x * self.interval_ms
        } else if x < before + inside {
            w.from_ms + (x - before) * w.interval_ms
        } else {
            (after_k + (x - before - inside)) * self.interval_ms
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn times(c: &SampleClock, t_end: f64) -> Vec<f64> {
        (0..c.count(t_end) as usize).map(|i| c.time(i)).collect()
    }

    #[test]
    fn uniform_is_every_interval_to_the_end() {
        let c = SampleClock::uniform(0.1);
        assert_eq!(
            c.count(300.0),
            3001.0,
            "300 / 0.1 rounds below 3000 but 300 is a sample"
        );
        assert_eq!(c.count(0.0), 1.0);
        assert_eq!(times(&c, 0.35), vec![0.0, 0.1, 0.2, 0.30000000000000004]);
    }

    #[test]
    fn fine_window_inside_a_coarse_run() {
        let c = SampleClock {
            interval_ms: 10.0,
            fine: Some(FineWindow {
                from_ms: 25.0,
                to_ms: 26.0,
                interval_ms: 0.25,
            }),
        };
        let t = times(&c, 50.0);
        assert_eq!(
            t,
            vec![0.0, 10.0, 20.0, 25.0, 25.25, 25.5, 25.75, 26.0, 30.0, 40.0, 50.0]
        );
        assert!(t.windows(2).all(|w| w[1] > w[0]));
        // The run ending inside the window, before it, at it.
        assert_eq!(times(&c, 25.6), vec![0.0, 10.0, 20.0, 25.0, 25.25, 25.5]);
        assert_eq!(times(&c, 15.0), vec![0.0, 10.0]);
        assert_eq!(times(&c, 26.0).len(), 8);
        // A window starting on a coarse sample does not repeat it.
        let c = SampleClock {
            interval_ms: 10.0,
            fine: Some(FineWindow {
                from_ms: 20.0,
                to_ms: 30.0,
                interval_ms: 5.0,
            }),
        };
        assert_eq!(times(&c, 40.0), vec![0.0, 10.0, 20.0, 25.0, 30.0, 40.0]);
        let c = SampleClock {
            interval_ms: 10.0,
            fine: Some(FineWindow {
                from_ms: 0.0,
                to_ms: 1.0,
                interval_ms: 0.5,
            }),
        };
        assert_eq!(times(&c, 20.0), vec![0.0, 0.5, 1.0, 10.0, 20.0]);
    }

    #[test]
    fn counts_do_not_depend_on_the_end_beyond_the_window() {
        //! A window at 500 s holds as many samples as one at 1 s, and the coarse run costs 100
        //! samples per second.
        let at = |from: f64| SampleClock {
            interval_ms: 10.0,
            fine: Some(FineWindow {
                from_ms: from,
                to_ms: from + 12.0,
                interval_ms: 0.02,
            }),
        };
        let near = at(1000.0).count(1012.0);
        let far = at(500_000.0).count(500_012.0);
        assert!((far - near - 49_900.0).abs() < 2.0, "{near} {far}");
    }
}
