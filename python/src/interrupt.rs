//! Long work without the GIL, stoppable by Ctrl-C.
//!
//! Python runs signal handlers only on its main thread, when asked. Two ways:
//!
//! - [`run_here`] (one simulation): the work runs on the calling thread, GIL released; the
//!   library calls its progress callback now and then (every 4096 model steps), and at most
//!   every [`POLL`] that takes the GIL back for a moment to let Python run its handlers. The
//!   calling thread, not a new one, so the run costs what the library call costs: a fresh thread
//!   per run (its own malloc arena) paid page faults for the trace's memory, +40 % at the median
//!   on a 2 s reduced run (6.3 → 8.9 ms, measured; python/bench/simulate_overhead.py).
//! - [`run`] (sweeps, whose points run on rayon's threads; renders and videos): the work runs on
//!   a worker thread while the calling thread waits for it and checks for signals every
//!   [`POLL`]; when a handler raises, a flag is set that the work's progress callbacks look at
//!   ([`Stop::check`]).
//!
//! Either way a stop unwinds the work with [`std::panic::resume_unwind`] (no panic message: it is
//! not a bug), so it ends within milliseconds and nothing crosses the FFI boundary but the
//! Python exception (`KeyboardInterrupt`). A genuine panic of the library becomes a
//! `RuntimeError`.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// How often the waiting thread lets Python check for signals (chosen: 50 ms, well under a
/// person's patience, and a negligible cost: the GIL is taken only for the check).
const POLL: Duration = Duration::from_millis(50);

/// The unwinding payload that stops work on request.
struct Stopped;

/// The stop flag the work's progress callbacks look at.
pub struct Stop(AtomicBool);

impl Stop {
    /// Whether a stop was asked for (for work that stops by returning, not by unwinding).
    pub fn requested(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// Unwinds the current thread if a stop was asked for (call from a progress callback).
    pub fn check(&self) {
        if self.0.load(Ordering::Relaxed) {
            resume_unwind(Box::new(Stopped));
        }
    }
}

/// Runs `work` on the calling thread with the GIL released; `work` must call the callback it is
/// given now and then (from this thread), which lets Python handle signals at most every
/// [`POLL`] and unwinds the work when a handler raises (that exception is returned).
pub fn run_here<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&mut dyn FnMut()) -> T + Send,
) -> PyResult<T> {
    let (outcome, interrupted) = py.allow_threads(|| {
        let mut interrupted: Option<PyErr> = None;
        let outcome = {
            let mut last = Instant::now();
            let mut poll = || {
                if last.elapsed() >= POLL {
                    last = Instant::now();
                    if let Err(e) = Python::with_gil(|py| py.check_signals()) {
                        interrupted = Some(e);
                        resume_unwind(Box::new(Stopped));
                    }
                }
            };
            catch_unwind(AssertUnwindSafe(|| work(&mut poll)))
        };
        (outcome, interrupted)
    });
    finish(outcome, interrupted)
}

/// Runs `work` on a worker thread with the GIL released, until it returns or Python raises from
/// a signal handler (then that exception is returned once the worker has stopped).
pub fn run<T: Send>(py: Python<'_>, work: impl FnOnce(&Stop) -> T + Send) -> PyResult<T> {
    let stop = Stop(AtomicBool::new(false));
    let (outcome, interrupted) = py.allow_threads(|| {
        std::thread::scope(|s| {
            let (done_tx, done_rx) = mpsc::channel::<()>();
            let stop = &stop;
            let worker = s.spawn(move || {
                let r = catch_unwind(AssertUnwindSafe(|| work(stop)));
                let _ = done_tx.send(());
                r
            });
            let mut interrupted = None;
            loop {
                match done_rx.recv_timeout(POLL) {
                    Ok(()) | Err(mpsc::RecvTimeoutError::Disconnected) => break,
                    Err(mpsc::RecvTimeoutError::Timeout) => {
                        if interrupted.is_none() {
                            if let Err(e) = Python::with_gil(|py| py.check_signals()) {
                                stop.0.store(true, Ordering::Relaxed);
                                interrupted = Some(e);
                            }
                        }
                    }
                }
            }
            (worker.join(), interrupted)
        })
    });
    finish(outcome.and_then(|r| r), interrupted)
}

/// The work's value, the exception that stopped it, or its panic as a `RuntimeError`.
fn finish<T>(outcome: std::thread::Result<T>, interrupted: Option<PyErr>) -> PyResult<T> {
    match (outcome, interrupted) {
        (Ok(v), None) => Ok(v),
        (Ok(_), Some(e)) => Err(e),
        (Err(payload), Some(e)) if payload.is::<Stopped>() => Err(e),
        (Err(payload), _) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            Err(PyRuntimeError::new_err(format!(
                "spinwing stopped on an internal error (a bug, please report it): {what}"
            )))
        }
    }
}
