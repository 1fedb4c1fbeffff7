//! The checker the robot file's rules are written with ([`Checker`]: each rule recorded with its
//! key, the first failure kept), and the formatting every range message shares: numbers printed
//! short ([`fmt_value`], [`fmt_sig`]) and run lengths named by the flags they come from.

/// The longest run, s (chosen: 600, ten minutes of simulated time): the bound of every run's
/// length, the robot file's (`simulation.duration_s`) and a command's (`--duration`, `--at`).
pub const MAX_DURATION_S: f64 = 600.0;

use super::ParamError;

/// Checks the length of a run that a command derives from its own arguments (a still at
/// `--at` needs the model run 1 ms past it, an exposure half its length more): `from` names
/// those arguments as the user gave them (`--at 599.99 and --exposure-us 100000`), so the error
/// names them rather than `simulation.duration_s`, which the user never set.
pub fn check_run_length(from: &str, seconds: f64) -> Result<(), String> {
    if seconds.is_finite() && seconds > 0.0 && seconds <= MAX_DURATION_S {
        return Ok(());
    }
    // To the µs: 600.0409999 reads 600.041, and is not rounded to the limit it exceeds.
    let shown = if seconds.is_finite() && seconds.abs() < 1e9 {
        fmt_value((seconds * 1e6).round() / 1e6)
    } else {
        fmt_value(seconds)
    };
    Err(if seconds > MAX_DURATION_S {
        format!(
            "{from}: needs a run of {shown} s, longer than the {MAX_DURATION_S} s a run may last \
             (simulation.duration_s)"
        )
    } else {
        format!("{from}: needs a run of {shown} s; a run lasts more than 0 s")
    })
}

/// The arguments a picture's run length comes from, as [`check_run_length`] names them: the
/// time (`--at 1.9`, `to 1.912`), then the exposure when there is one (`and --exposure-us
/// 1000`), each named as the caller spells its options.
#[must_use]
pub fn run_flags(time_name: &str, time: f64, exposure_name: &str, exposure_us: f64) -> String {
    if exposure_us > 0.0 {
        format!(
            "{time_name} {} and {exposure_name} {}",
            fmt_value(time),
            fmt_value(exposure_us)
        )
    } else {
        format!("{time_name} {}", fmt_value(time))
    }
}

/// What a caller calls the arguments of a picture's or an animation's window, so that one set
/// of checks (the video's frame times, the export's window) names them as the user typed them:
/// `--from` on the command line, `from_` in Python.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArgNames {
    /// The window's start.
    pub from: &'static str,
    /// The window's end.
    pub to: &'static str,
    /// The slow-motion factor.
    pub slowmo: &'static str,
    /// The video frame rate.
    pub fps: &'static str,
    /// The stroboscopic phase.
    pub strobe: &'static str,
    /// The exposure, µs.
    pub exposure_us: &'static str,
    /// The ratchet debug view.
    pub debug: &'static str,
    /// The export's seamless loop.
    pub looped: &'static str,
    /// The moment a still or a snapshot set shows.
    pub at: &'static str,
    /// The frames of the snapshots' coil-cycle strip.
    pub frames: &'static str,
    /// A run's simulated time.
    pub duration: &'static str,
    /// A sweep's slice of its grid.
    pub shard: &'static str,
    /// The sweep points re-run with the contact ratchet.
    pub contact_check: &'static str,
    /// A calibration's fitted keys and their bounds.
    pub fit: &'static str,
    /// A calibration's relative tolerance.
    pub tolerance: &'static str,
    /// A calibration's grid points per key.
    pub grid: &'static str,
    /// An export's scale.
    pub scale: &'static str,
    /// An output file or folder.
    pub out: &'static str,
}

/// The command line's names.
pub const CLI_ARGS: ArgNames = ArgNames {
    from: "--from",
    to: "--to",
    slowmo: "--slowmo",
    fps: "--fps",
    strobe: "--strobe",
    exposure_us: "--exposure-us",
    debug: "--debug",
    looped: "--loop",
    at: "--at",
    frames: "--frames",
    duration: "--duration",
    shard: "--shard",
    contact_check: "--contact-check",
    fit: "--fit",
    tolerance: "--tolerance",
    grid: "--grid",
    scale: "--scale",
    out: "--out",
};

/// Python's names (the keyword arguments of `spinwing.video` and `spinwing.export`).
pub const PYTHON_ARGS: ArgNames = ArgNames {
    from: "from_",
    to: "to",
    slowmo: "slowmo",
    fps: "fps",
    strobe: "strobe",
    exposure_us: "exposure_us",
    debug: "debug",
    looped: "loop",
    at: "at",
    frames: "frames",
    duration: "duration",
    shard: "shard",
    contact_check: "contact_check",
    fit: "fit",
    tolerance: "tolerance",
    grid: "grid",
    scale: "scale",
    out: "out",
};

/// Formats a value for a message: short, with an exponent when very large or small (never a
/// 309-digit number).
#[must_use]
pub fn fmt_value(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// Formats a value for a message to 4 significant digits (114.7, 2.434e-12).
#[must_use]
pub fn fmt_sig(v: f64) -> String {
    let rounded: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    fmt_value(rounded)
}

/// `a > b` is false (so true for NaN: the finiteness rules catch NaN, these only bound).
pub(super) fn not_above(a: f64, b: f64) -> bool {
    !matches!(a.partial_cmp(&b), Some(std::cmp::Ordering::Greater))
}

/// `a ≥ b` is false.
pub(super) fn not_at_least(a: f64, b: f64) -> bool {
    !matches!(
        a.partial_cmp(&b),
        Some(std::cmp::Ordering::Greater | std::cmp::Ordering::Equal)
    )
}

/// Collects the first failure, and every rule applied, with its dotted key path.
#[derive(Default)]
pub(super) struct Checker {
    /// The first rule broken.
    pub(super) error: Option<ParamError>,
    /// Every rule applied, (key, expected), in order.
    pub(super) rules: Vec<(String, String)>,
}

impl Checker {
    /// Records the rule `expected` of `key` and fails when `ok` is false.
    pub(super) fn require(
        &mut self,
        ok: bool,
        key: &str,
        value: impl FnOnce() -> String,
        expected: &str,
    ) {
        self.rules.push((key.to_string(), expected.to_string()));
        if !ok && self.error.is_none() {
            self.error = Some(ParamError::OutOfRange {
                key: key.to_string(),
                value: value(),
                expected: expected.to_string(),
            });
        }
    }

    /// Requires a finite value strictly above zero.
    pub(super) fn positive(&mut self, key: &str, v: f64) {
        self.require(
            v.is_finite() && v > 0.0,
            key,
            || fmt_value(v),
            "a finite number > 0",
        );
    }

    /// Requires a finite value at or above zero.
    pub(super) fn non_negative(&mut self, key: &str, v: f64) {
        self.require(
            v.is_finite() && v >= 0.0,
            key,
            || fmt_value(v),
            "a finite number ≥ 0",
        );
    }

    /// Requires a finite value in the open interval (lo, hi).
    pub(super) fn between(&mut self, key: &str, v: f64, lo: f64, hi: f64) {
        self.require(
            v.is_finite() && v > lo && v < hi,
            key,
            || fmt_value(v),
            &format!(
                "a number strictly between {} and {}",
                fmt_value(lo),
                fmt_value(hi)
            ),
        );
    }

    /// Requires a value at most `hi` (NaN is caught by the other rules).
    pub(super) fn at_most(&mut self, key: &str, v: f64, hi: f64, unit: &str) {
        self.require(
            not_above(v, hi),
            key,
            || fmt_value(v),
            &format!("at most {}{unit}", fmt_value(hi)),
        );
    }

    /// Requires an integer at or above `lo`.
    pub(super) fn at_least(&mut self, key: &str, v: u32, lo: u32) {
        self.require(
            v >= lo,
            key,
            || v.to_string(),
            &format!("an integer ≥ {lo}"),
        );
    }

    /// Requires an integer at most `hi`.
    pub(super) fn at_most_count(&mut self, key: &str, v: u32, hi: u32) {
        self.require(
            v <= hi,
            key,
            || v.to_string(),
            &format!("an integer ≤ {hi}"),
        );
    }

    /// Requires `v > below` (a part that must be larger than another), `what` saying so and
    /// naming the other value, so the message names both keys whichever one the user changed.
    pub(super) fn above(&mut self, key: &str, v: f64, below: f64, what: &str) {
        self.require(
            !(v.is_finite() && below.is_finite() && v <= below),
            key,
            || fmt_value(v),
            &format!("{what}, here {}", fmt_value(below)),
        );
    }
}
