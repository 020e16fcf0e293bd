//! `eqln._eqln`: the native half of the Python package `eqln`. It converts Python values to
//! the workspace crates' types and back, and runs long jobs off the Python thread; every rule
//! (what a valid demonstration is, how boxes default, the search, the printers, the code
//! generator) is the crates' own, so that Python and the CLI give the same results.

#![forbid(unsafe_code)]

mod errors;
mod fit;
mod model;
mod running;

use pyo3::prelude::*;

/// The native module; `eqln/__init__.py` wraps it in the public API.
#[pymodule]
fn _eqln(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<model::NativeModel>()?;
    m.add_function(wrap_pyfunction!(fit::fit_table, m)?)?;
    m.add_function(wrap_pyfunction!(fit::builtin_task, m)?)?;
    m.add_function(wrap_pyfunction!(model::load, m)?)?;
    m.add_function(wrap_pyfunction!(model::from_json, m)?)?;
    Ok(())
}
