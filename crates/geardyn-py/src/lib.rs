//! `geardyn._native`: the Python extension module of geardyn, a thin front
//! end over the library and its scenario crate (`geardyn-scenario`).
//!
//! Every function takes the scenario and the faults in the same forms as the
//! CLI (a TOML scenario; fault tables with the `[[fault]]` keys) and calls the
//! same functions of `geardyn_scenario::run`, so its numbers are the CLI's to
//! the bit. The pure-Python package `geardyn` (in `python/geardyn`) wraps these
//! functions into result classes with docstrings; users import that, not this.
//!
//! Conventions at this boundary:
//! - errors: an input error (`geardyn_scenario::is_input_error`) raises
//!   `geardyn.errors.InputError` (a `ValueError`), any other failure
//!   `geardyn.errors.ComputationError` (a `RuntimeError`), and a Rust panic is
//!   caught before it reaches Python and raises `geardyn.errors.InternalError`
//!   (a `RuntimeError`);
//! - long work runs with the GIL released ([`study::run_detached`]);
//! - arrays cross as whole numpy arrays, never a Python object per element;
//! - summaries cross as JSON text, parsed by the Python side (`serde_json`
//!   writes the shortest text that reads back to the same `f64`).

use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::prelude::*;

mod arrays;
mod diagnose;
mod orbits;
mod scenario;
mod signal;
mod study;
mod sweep;

/// The kind of a Python exception raised by this module.
#[derive(Debug, Clone, Copy)]
pub(crate) enum ErrorKind {
    Input,
    Computation,
    Internal,
}

/// Builds the `geardyn.errors` exception of `kind` with `message`.
pub(crate) fn py_error(py: Python<'_>, kind: ErrorKind, message: String) -> PyErr {
    let name = match kind {
        ErrorKind::Input => "InputError",
        ErrorKind::Computation => "ComputationError",
        ErrorKind::Internal => "InternalError",
    };
    let made = py
        .import("geardyn.errors")
        .and_then(|m| m.getattr(name))
        .and_then(|cls| cls.call1((message.clone(),)));
    match made {
        Ok(e) => PyErr::from_value(e),
        // The package is not importable (the module loaded on its own): fall
        // back to the built-in classes the package's ones derive from.
        Err(_) => match kind {
            ErrorKind::Input => pyo3::exceptions::PyValueError::new_err(message),
            _ => pyo3::exceptions::PyRuntimeError::new_err(message),
        },
    }
}

/// The Python exception of a library or scenario error.
pub(crate) fn to_py_err(py: Python<'_>, e: anyhow::Error) -> PyErr {
    let kind = if geardyn_scenario::is_input_error(&e) {
        ErrorKind::Input
    } else {
        ErrorKind::Computation
    };
    py_error(py, kind, format!("{e:#}"))
}

/// Issues each of `messages` as a `geardyn.errors.GeardynWarning`.
pub(crate) fn warn_all(py: Python<'_>, messages: &[String]) -> PyResult<()> {
    if messages.is_empty() {
        return Ok(());
    }
    let category = py.import("geardyn.errors")?.getattr("GeardynWarning")?;
    let warnings = py.import("warnings")?;
    for m in messages {
        warnings.call_method1("warn", (m.as_str(), &category, 2))?;
    }
    Ok(())
}

/// The message of a caught panic.
pub(crate) fn panic_message(payload: Box<dyn std::any::Any + Send>) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".to_string());
    format!("internal error in geardyn (a bug; please report it with the inputs): {what}")
}

/// Runs `f` (holding the GIL) and converts its error or panic to a Python
/// exception.
pub(crate) fn guarded<T>(py: Python<'_>, f: impl FnOnce() -> anyhow::Result<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(to_py_err(py, e)),
        Err(p) => Err(py_error(py, ErrorKind::Internal, panic_message(p))),
    }
}

/// Runs `f` with the GIL released and converts its error or panic to a
/// Python exception.
pub(crate) fn detached<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> anyhow::Result<T> + Send,
) -> PyResult<T> {
    let r = py.detach(|| catch_unwind(AssertUnwindSafe(f)));
    match r {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(to_py_err(py, e)),
        Err(p) => Err(py_error(py, ErrorKind::Internal, panic_message(p))),
    }
}

/// Panics inside the boundary guard, for the test that no panic crosses
/// into Python (it must arrive as `geardyn.errors.InternalError`).
#[pyfunction]
fn _panic_inside_guard(py: Python<'_>, detach: bool) -> PyResult<()> {
    if detach {
        detached(py, || -> anyhow::Result<()> {
            panic!("test panic (released GIL)")
        })
    } else {
        guarded(py, || -> anyhow::Result<()> {
            panic!("test panic (GIL held)")
        })
    }
}

/// The version of the Rust crates this module was built from.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_inside_guard, m)?)?;
    scenario::register(m)?;
    study::register(m)?;
    signal::register(m)?;
    signal::register_studies(m)?;
    sweep::register(m)?;
    diagnose::register(m)?;
    orbits::register(m)?;
    Ok(())
}
