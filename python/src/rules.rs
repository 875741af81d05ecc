//! The rule values the Python package reads instead of copying them: the rule score names, the
//! collision range R_col, the number of Imazu cases and each situation's role for the own ship.

use colregs_env::encounter::Situation;
use colregs_env::presets::IMAZU_CASES;
use colregs_env::scoring::{ScoringConfig, RULE_NAMES};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `{"rules", "r_col_m", "r_min_m", "imazu_cases", "situations"}`: the rule score names in report
/// order, the default R_col and R_min [m], the number of Imazu cases, and for every situation label whether the own
/// ship gives way and whether it stands on.
#[pyfunction]
fn rule_values(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("rules", RULE_NAMES.to_vec())?;
    d.set_item("r_col_m", ScoringConfig::default().ranges.r_col_m)?;
    d.set_item("r_min_m", ScoringConfig::default().ranges.r_min_m)?;
    d.set_item("imazu_cases", IMAZU_CASES)?;
    let situations = PyDict::new(py);
    for s in Situation::ALL {
        situations.set_item(s.label(), (s.own_gives_way(), s.own_stands_on()))?;
    }
    d.set_item("situations", situations)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rule_values, m)?)
}
