//! Library errors → Python exceptions, each classified once, as the command line's exit codes
//! are: bad input → `ValueError`, a model that diverges or no graphics adapter → `RuntimeError`,
//! a file that cannot be written → `OSError`, anything else → `RuntimeError`.

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;
use spinwing::InputError;

/// The error and its causes joined by ": ", each cause left out where the text before it already
/// says it: the text `spinwing` prints after `error: `.
pub fn error_text(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = String::new();
    let mut cause: Option<&(dyn std::error::Error + 'static)> = Some(e);
    while let Some(c) = cause {
        let part = c.to_string();
        if !text.contains(&part) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&part);
        }
        cause = c.source();
    }
    text
}

/// Whether an error is a model's state or metric becoming NaN/infinite: the CLI counts it as bad
/// input (the parameters are far out), Python as a `RuntimeError` (the run diverged).
fn diverged(e: &spinwing::robot::SimError) -> bool {
    use spinwing::reduced::ReducedError;
    use spinwing::rigid::RigidError;
    use spinwing::robot::SimError;
    matches!(
        e,
        SimError::NonFinite { .. }
            | SimError::Reduced(ReducedError::NonFinite { .. })
            | SimError::Rigid(RigidError::NonFinite { .. })
    )
}

/// A simulation error, with `context` (e.g. "simulating") before it.
pub fn sim(e: &spinwing::robot::SimError) -> PyErr {
    let text = error_text(e);
    if diverged(e) {
        PyRuntimeError::new_err(text)
    } else if e.is_input_error() {
        PyValueError::new_err(text)
    } else {
        PyRuntimeError::new_err(text)
    }
}

/// A robot that could not be built.
pub fn robot(context: &str, e: &spinwing::robot::RobotError) -> PyErr {
    let text = if e.names_its_source() {
        error_text(e)
    } else {
        format!("{context}: {}", error_text(e))
    };
    if e.is_input_error() {
        PyValueError::new_err(text)
    } else {
        PyRuntimeError::new_err(text)
    }
}

/// A render error: no adapter is a `RuntimeError` (the machine lacks something), an unknown
/// backend or a bad size a `ValueError`.
pub fn render(e: &spinwing::render::RenderError) -> PyErr {
    use spinwing::render::RenderError;
    let text = format!("rendering: {}", error_text(e));
    match e {
        RenderError::NoAdapter { .. } => PyRuntimeError::new_err(text),
        _ if e.is_input_error() => PyValueError::new_err(text),
        _ => PyRuntimeError::new_err(text),
    }
}

/// A file or folder that could not be written or encoded.
pub fn output(e: &spinwing::output::OutputError) -> PyErr {
    let text = error_text(e);
    if e.is_input_error() {
        PyOSError::new_err(text)
    } else {
        PyRuntimeError::new_err(text)
    }
}

/// A sweep that cannot run.
pub fn sweep(e: &spinwing::study::sweep::SweepError) -> PyErr {
    PyValueError::new_err(error_text(e))
}

/// Bad input found by the binding itself (a type, a name), worded like the CLI's.
pub fn bad(text: impl Into<String>) -> PyErr {
    PyValueError::new_err(text.into())
}

/// A Python `int` of any size, so that a negative or enormous size or count is refused in the
/// CLI's words, naming its argument, rather than by PyO3's "out of range integral type
/// conversion". Anything else (a float, a string) is a `TypeError`, as for any Python function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Int(pub Option<i64>);

impl<'py> pyo3::FromPyObject<'py> for Int {
    fn extract_bound(ob: &pyo3::Bound<'py, pyo3::PyAny>) -> pyo3::PyResult<Self> {
        use pyo3::types::{PyAnyMethods, PyInt, PyTypeMethods};
        if let Ok(n) = ob.extract::<i64>() {
            Ok(Self(Some(n)))
        } else if ob.is_instance_of::<PyInt>() {
            Ok(Self(None))
        } else {
            Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "expected an int, got {}",
                ob.get_type().name()?
            )))
        }
    }
}

impl Int {
    /// The value if it lies in `range`.
    pub fn within(self, range: std::ops::RangeInclusive<i64>) -> Option<i64> {
        self.0.filter(|n| range.contains(n))
    }
}

impl std::fmt::Display for Int {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(n) => write!(f, "{n}"),
            None => f.write_str("(an int beyond 64 bits)"),
        }
    }
}

pyo3::create_exception!(
    spinwing,
    SpinwingWarning,
    pyo3::exceptions::PyUserWarning,
    "A warning about a spinwing run: the same text the command line prints as `WARNING: …` \
     (a coil past its stop, a ratchet that slips, wings turning backwards, …)."
);

/// Says each of a run's warnings (what the CLI prints as `WARNING: …`) as a Python
/// `spinwing.SpinwingWarning`, in order, attributed to the caller of the extension function.
pub fn warn_all(py: pyo3::Python<'_>, warnings: &[String]) -> pyo3::PyResult<()> {
    warn_all_at(py, warnings, 1)
}

/// [`warn_all`] attributed `stacklevel` frames up (2: the caller of a `spinwing/__init__.py`
/// wrapper).
pub fn warn_all_at(
    py: pyo3::Python<'_>,
    warnings: &[String],
    stacklevel: i32,
) -> pyo3::PyResult<()> {
    for w in warnings {
        let text = std::ffi::CString::new(w.as_str()).unwrap_or_default();
        PyErr::warn(py, &py.get_type::<SpinwingWarning>(), &text, stacklevel)?;
    }
    Ok(())
}

/// Says a note the CLI prints on stderr (the contact window's, say) as a Python `UserWarning`.
pub fn warn_note(py: pyo3::Python<'_>, note: String) -> pyo3::PyResult<()> {
    let text = std::ffi::CString::new(note).unwrap_or_default();
    PyErr::warn(
        py,
        &py.get_type::<pyo3::exceptions::PyUserWarning>(),
        &text,
        1,
    )
}
