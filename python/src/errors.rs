//! The crate's errors as Python exceptions, by the same classes the
//! command line's exit codes sort them into (`gallop::cli::exit_code`).

use gallop::error::CaseError as RustCaseError;
use gallop::Error;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    _gallop,
    CaseError,
    PyValueError,
    "A case the model refuses: `key` is the key path (`conductor.ea`, `support[2].x`; None when \
     the file cannot be read), `path` the file (with :line:column for a parse error), `message` \
     what the command line prints after `gallop: error:`."
);
pyo3::create_exception!(
    _gallop,
    SolveError,
    PyRuntimeError,
    "Work that started and failed: no convergence, a divergence, a run stopped early (the \
     command line's exit status 1)."
);

/// A `CaseError` with its attributes set.
pub fn case_error(path: &str, key: Option<&str>, message: &str) -> PyErr {
    Python::attach(|py| {
        let err = CaseError::new_err(message.to_string());
        let value = err.value(py);
        // Setting attributes on a fresh exception instance cannot fail.
        let _ = value.setattr("key", key);
        let _ = value.setattr("path", path);
        let _ = value.setattr("message", message);
        err
    })
}

fn case_path(e: &RustCaseError) -> &str {
    match e {
        RustCaseError::Read { path, .. }
        | RustCaseError::Parse { path, .. }
        | RustCaseError::Invalid { path, .. } => path,
    }
}

/// The Python exception of `e`, its message the one the CLI prints.
pub fn to_py(e: Error) -> PyErr {
    let message = e.to_string();
    match &e {
        Error::Case(c) => case_error(case_path(c), c.key(), &message),
        Error::Hinted { error, .. } => match error.as_ref() {
            Error::Case(c) => case_error(case_path(c), c.key(), &message),
            _ if gallop::cli::exit_code(&e) == gallop::cli::EXIT_BAD_INPUT => {
                PyValueError::new_err(message)
            }
            _ => SolveError::new_err(message),
        },
        Error::Interrupted(_) => PyKeyboardInterrupt::new_err(message),
        Error::Output(_) | Error::OutputPath(_) => PyOSError::new_err(message),
        _ if gallop::cli::exit_code(&e) == gallop::cli::EXIT_BAD_INPUT => {
            PyValueError::new_err(message)
        }
        _ => SolveError::new_err(message),
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CaseError", m.py().get_type::<CaseError>())?;
    m.add("SolveError", m.py().get_type::<SolveError>())?;
    Ok(())
}
