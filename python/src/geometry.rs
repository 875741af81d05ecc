//! Small geometry helpers exposed for users and tests: CPA, encounter classification, and the
//! reversal detector of the Rule 8(b) wiggle count.

use colregs_env::cpa::cpa as core_cpa;
use colregs_env::encounter::{classify, Classifier, PairGeometry};
use colregs_env::{EnvError, Vec2};
use pyo3::prelude::*;

use crate::errors::to_py;

/// `(t_cpa [s], d_cpa [m])` of two constant-velocity points (thesis eqs. 3.27-3.28).
#[pyfunction]
pub fn cpa(pa: [f64; 2], va: [f64; 2], pb: [f64; 2], vb: [f64; 2]) -> (f64, f64) {
    let c = core_cpa(
        Vec2::new(pa[0], pa[1]),
        Vec2::new(va[0], va[1]),
        Vec2::new(pb[0], pb[1]),
        Vec2::new(vb[0], vb[1]),
    );
    (c.t_cpa, c.d_cpa)
}

/// The own ship's situation label (`HO`, `OT-GW`, `OT-SO`, `CR-GW`, `CR-SO`, `none`) for a target.
/// Positions `[m]`, headings `[deg]`, speeds `[m/s]`; `classifier` is `two_angle` or `thesis`.
#[pyfunction]
#[pyo3(signature = (own_pos, own_heading_deg, own_speed, target_pos, target_heading_deg, target_speed, classifier = "two_angle"))]
pub fn classify_encounter(
    own_pos: [f64; 2],
    own_heading_deg: f64,
    own_speed: f64,
    target_pos: [f64; 2],
    target_heading_deg: f64,
    target_speed: f64,
    classifier: &str,
) -> PyResult<&'static str> {
    let c = match classifier {
        "two_angle" => Classifier::TwoAngle,
        "thesis" => Classifier::Thesis,
        other => {
            return Err(to_py(EnvError::Unknown {
                kind: "classifier".into(),
                name: other.into(),
                known: "two_angle, thesis".into(),
            }))
        }
    };
    let g = PairGeometry::new(
        Vec2::new(own_pos[0], own_pos[1]),
        own_heading_deg.to_radians(),
        own_speed,
        Vec2::new(target_pos[0], target_pos[1]),
        target_heading_deg.to_radians(),
        target_speed,
    );
    Ok(classify(c, &g).label())
}

/// Every reversal of a continuous signal confirmed with hysteresis `h`, as `(index of the turning
/// point, swing)`: the detector of the COLREGs report's Rule 8(b) wiggle count
/// (`colregs_env::scoring::reversals`), with no upper bound on the swing.
#[pyfunction]
pub fn reversals(signal: numpy::PyReadonlyArray1<'_, f64>, h: f64) -> PyResult<Vec<(usize, f64)>> {
    if !(h.is_finite() && h > 0.0) {
        return Err(to_py(EnvError::invalid("h", h, "a finite number > 0")));
    }
    let v = signal.as_array();
    Ok(colregs_env::scoring::reversals(v.iter().copied(), h)
        .into_iter()
        .map(|r| (r.k, r.swing))
        .collect())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(cpa, m)?)?;
    m.add_function(wrap_pyfunction!(reversals, m)?)?;
    m.add_function(wrap_pyfunction!(classify_encounter, m)?)?;
    Ok(())
}
