//! The single error-mapping point of the binding: the Python exception tree and the one conversion
//! from the core's `EnvError`.
//!
//! ```text
//! ValueError
//! └── colregs_gym.ColregsError            every refusal of bad input
//!     ├── colregs_gym.InvalidValueError   a field out of its allowed range
//!     ├── colregs_gym.ParseError          a malformed scenario or config document
//!     └── colregs_gym.UnknownNameError    an unknown policy, preset, suite or case
//! OSError
//! └── colregs_gym.ColregsIOError          a file that cannot be read or written
//! ```

use colregs_env::EnvError;
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    colregs_gym,
    ColregsError,
    PyValueError,
    "Bad input to colregs-gym."
);
create_exception!(
    colregs_gym,
    InvalidValueError,
    ColregsError,
    "A field holds a value outside its allowed range."
);
create_exception!(
    colregs_gym,
    ParseError,
    ColregsError,
    "A scenario or config document could not be parsed."
);
create_exception!(
    colregs_gym,
    UnknownNameError,
    ColregsError,
    "An unknown policy, preset, suite or case name."
);
create_exception!(
    colregs_gym,
    ColregsIOError,
    PyOSError,
    "A file could not be read or written."
);

/// Converts a core error into the matching Python exception.
pub fn to_py(e: EnvError) -> PyErr {
    let msg = e.to_string();
    match e {
        EnvError::InvalidValue { .. } => InvalidValueError::new_err(msg),
        EnvError::Parse { .. } => ParseError::new_err(msg),
        EnvError::Unknown { .. } => UnknownNameError::new_err(msg),
        EnvError::Io { .. } => ColregsIOError::new_err(msg),
    }
}

/// `Result` extension: `.py()?` maps the error.
pub trait IntoPy<T> {
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for colregs_env::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}

/// The `InvalidValueError` for a bad argument checked on the Python side, worded by the core
/// (``invalid value for `field`: value (allowed: ...)``): `raise _core.invalid_value(...)`. `value` is
/// shown as given (pass `repr(x)` for a Python value).
#[pyfunction]
fn invalid_value(py: Python<'_>, field: &str, value: &str, allowed: &str) -> Py<PyAny> {
    to_py(EnvError::invalid(field, value, allowed))
        .into_value(py)
        .into_any()
}

/// The `UnknownNameError` for an unknown name checked on the Python side, worded by the core
/// (``unknown kind `name` (known: ...)``): `raise _core.unknown_name(...)`.
#[pyfunction]
fn unknown_name(py: Python<'_>, kind: &str, name: &str, known: &str) -> Py<PyAny> {
    to_py(EnvError::Unknown {
        kind: kind.into(),
        name: name.into(),
        known: known.into(),
    })
    .into_value(py)
    .into_any()
}

/// The `ColregsIOError` for a file the Python side cannot read or write, worded by the core.
#[pyfunction]
fn io_error(py: Python<'_>, path: &str, message: &str) -> Py<PyAny> {
    to_py(EnvError::Io {
        path: path.into(),
        message: message.into(),
    })
    .into_value(py)
    .into_any()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(invalid_value, m)?)?;
    m.add_function(wrap_pyfunction!(unknown_name, m)?)?;
    m.add_function(wrap_pyfunction!(io_error, m)?)?;
    let py = m.py();
    m.add("ColregsError", py.get_type::<ColregsError>())?;
    m.add("InvalidValueError", py.get_type::<InvalidValueError>())?;
    m.add("ParseError", py.get_type::<ParseError>())?;
    m.add("UnknownNameError", py.get_type::<UnknownNameError>())?;
    m.add("ColregsIOError", py.get_type::<ColregsIOError>())?;
    Ok(())
}
