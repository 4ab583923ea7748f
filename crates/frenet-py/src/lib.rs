//! Python bindings of frenet: `import frenet` (the Python layer is python/frenet/__init__.py;
//! this is its compiled core `frenet._frenet`). NumPy arrays in and out; every entry point
//! validates its input (shapes, finite numbers) and runs inside [`guard`], so no Rust panic
//! crosses into Python.
//!
//! PyO3's macros (`#[pyclass]`, `#[pymethods]`, `#[pymodule]`) expand to `unsafe` FFI code; this
//! is the one crate besides frenet-alloc-count allowed it (ARCHITECTURE.md). The code written
//! here has no `unsafe` block of its own.
#![allow(unsafe_code)]

mod arrays;
mod controller;
mod guard;
mod law;
mod model;
mod path;
mod scenario;

use pyo3::prelude::*;

#[pymodule]
fn _frenet(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::Model>()?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<path::Path>()?;
    m.add_class::<law::Tick>()?;
    m.add_class::<controller::Controller>()?;
    m.add_function(wrap_pyfunction!(scenario::run_raw, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::read_parquet_raw, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
