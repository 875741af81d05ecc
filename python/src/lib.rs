//! `colregs_gym._core`: the thin PyO3 binding over the pure-Rust core. Python-facing conveniences
//! live in the `colregs_gym` package; everything here converts types and maps errors.

use pyo3::prelude::*;

mod batch;
mod buffers;
mod convert;
mod errors;
mod geometry;
mod gym;
mod multi;
mod rules;
mod sim;
mod vessels;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    sim::register(m)?;
    geometry::register(m)?;
    gym::register(m)?;
    multi::register(m)?;
    rules::register(m)?;
    vessels::register(m)?;
    Ok(())
}
