//! The vessel models, navigational statuses and the AIS mapping (`colregs_env::models`,
//! `colregs_env::status`, `colregs_env::ais_types`), as Python values.

use colregs_env::ais_types;
use colregs_env::models::{self, MODEL_NAMES};
use colregs_env::status::NavStatus;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::IntoPy as _;

/// The names of the built-in vessel models, the default first.
#[pyfunction]
fn vessel_names() -> Vec<&'static str> {
    MODEL_NAMES.to_vec()
}

/// The navigational statuses a target may have, the default first.
#[pyfunction]
fn nav_statuses() -> Vec<&'static str> {
    NavStatus::ALL.iter().map(|s| s.label()).collect()
}

/// `{"params", "controller"}` of the built-in model `name`.
#[pyfunction]
fn vessel_model<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let m = models::model_or_error("name", name).py()?;
    convert::to_py(py, &m)
}

/// `{"vessel", "status"}`, the scenario fields of an AIS target of message 5 ship type
/// `ship_type` (0-99) and messages 1-3 navigational status `nav_status` (0-15), with its reported
/// length and beam `[m]` (None or 0: not available).
#[pyfunction]
#[pyo3(signature = (ship_type, nav_status, length_m = None, beam_m = None))]
fn vessel_from_ais<'py>(
    py: Python<'py>,
    ship_type: i64,
    nav_status: i64,
    length_m: Option<f64>,
    beam_m: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let code = |field: &str, v: i64, hi: i64| -> PyResult<u8> {
        if (0..=hi).contains(&v) {
            Ok(v as u8)
        } else {
            Err(colregs_env::EnvError::invalid(
                field,
                v,
                format!("an integer 0-{hi} (ITU-R M.1371)"),
            ))
            .py()
        }
    };
    let (t, s) = (
        code("ship_type", ship_type, 99)?,
        code("nav_status", nav_status, 15)?,
    );
    let v = ais_types::vessel_from_ais(t, s, length_m, beam_m).py()?;
    convert::to_py(py, &v)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(vessel_names, m)?)?;
    m.add_function(wrap_pyfunction!(nav_statuses, m)?)?;
    m.add_function(wrap_pyfunction!(vessel_model, m)?)?;
    m.add_function(wrap_pyfunction!(vessel_from_ais, m)?)
}
