//! Scenarios, presets and `simulate`.

use colregs_env::presets::{self, RandomConfig};
use colregs_env::scoring::{score_episode, ColregsReport, ScoringConfig};
use colregs_env::sim::{simulate as run, Episode, Outcome};
use colregs_env::world::Contact;
use colregs_env::{EnvError, Pilot, PilotFactory, Scenario, Situation};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{self, from_py, from_py_or_default};
use crate::errors::IntoPy;

/// The factory that knows every policy name (path following and the baselines).
pub fn factory() -> &'static dyn PilotFactory {
    &colregs_baselines::BaselineFactory
}

/// Builds a pilot from a name and a dict of parameter overrides (None: the defaults).
pub fn make_pilot(name: &str, params: Option<&Bound<'_, PyAny>>) -> PyResult<Box<dyn Pilot>> {
    let params: serde_json::Value = from_py_or_default("policy params", params)?;
    factory().make(name, &params).py()
}

/// Converts and validates a scenario dict.
pub fn scenario(obj: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    let s: Scenario = from_py("scenario", obj)?;
    s.validate().py()?;
    Ok(s)
}

/// Validates a scenario dict; returns it with every default filled in.
#[pyfunction]
pub fn validate_scenario<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    convert::to_py(py, &self::scenario(scenario)?)
}

/// The thesis preset `name` as a scenario dict.
#[pyfunction]
pub fn thesis_scenario<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    convert::to_py(py, &presets::thesis(name).py()?)
}

/// The names of the thesis presets.
#[pyfunction]
pub fn thesis_names() -> Vec<&'static str> {
    presets::THESIS_NAMES.to_vec()
}

/// The coastal preset `name` (`colregs_env::coastal`) as a scenario dict.
#[pyfunction]
pub fn coastal_scenario<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    convert::to_py(py, &colregs_env::coastal::coastal(name).py()?)
}

/// The names of the coastal presets.
#[pyfunction]
pub fn coastal_names() -> Vec<&'static str> {
    colregs_env::coastal::COASTAL_NAMES.to_vec()
}

/// Imazu case `case` rescaled to `own_speed` `[m/s]` and `meeting_time` `[s]`, as a scenario dict.
#[pyfunction]
#[pyo3(signature = (case, own_speed = presets::IMAZU_OWN_SPEED_MPS, meeting_time = presets::IMAZU_MEETING_TIME_S))]
pub fn imazu_scenario(
    py: Python<'_>,
    case: i64,
    own_speed: f64,
    meeting_time: f64,
) -> PyResult<Bound<'_, PyAny>> {
    if !(1..=presets::IMAZU_CASES as i64).contains(&case) {
        return Err(crate::errors::to_py(EnvError::invalid(
            "case", case, "1..=22",
        )));
    }
    convert::to_py(
        py,
        &presets::imazu(case as usize, own_speed, meeting_time).py()?,
    )
}

/// A random encounter for `seed`; `config` holds `RandomConfig` fields (unknown keys refused).
#[pyfunction]
#[pyo3(signature = (seed, config = None))]
pub fn random_scenario<'py>(
    py: Python<'py>,
    seed: u64,
    config: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let cfg: RandomConfig = from_py_or_default("random scenario config", config)?;
    convert::to_py(py, &presets::random(seed, &cfg).py()?)
}

/// The default `RandomConfig` as a dict.
#[pyfunction]
pub fn random_config_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    convert::to_py(py, &RandomConfig::default())
}

/// The random generator's ranges per situation label: `{label: {"course_deg": [lo, hi],
/// "speed_ratio": [lo, hi]}}` (the target's course relative to the own heading, its speed as a share
/// of the own speed).
#[pyfunction]
pub fn situation_ranges(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let table: std::collections::BTreeMap<&str, serde_json::Value> = Situation::ALL
        .into_iter()
        .map(|s| {
            let (course, speed) = presets::situation_ranges(s);
            (
                s.label(),
                serde_json::json!({"course_deg": course, "speed_ratio": speed}),
            )
        })
        .collect();
    convert::to_py(py, &table)
}

/// An episode and its COLREGs report.
pub type Scored = (Episode, ColregsReport);

/// Runs one episode and scores it (no GIL needed).
fn run_scored(
    scenario: &Scenario,
    pilot: &mut dyn Pilot,
    scoring: &ScoringConfig,
) -> colregs_env::Result<Scored> {
    let ep = run(scenario, pilot, factory())?;
    let report = score_episode(&ep, scoring)?;
    Ok((ep, report))
}

/// Converts and validates scoring overrides (a dict of `ScoringConfig` fields), or the defaults.
pub fn scoring_config(obj: Option<&Bound<'_, PyAny>>) -> PyResult<ScoringConfig> {
    let c: ScoringConfig = from_py_or_default("scoring config", obj)?;
    c.validate().py()?;
    Ok(c)
}

fn rows<const W: usize>(py: Python<'_>, rows: &[[f64; W]]) -> PyResult<Py<PyAny>> {
    let flat: Vec<f64> = rows.iter().flat_map(|r| r.iter().copied()).collect();
    let arr = PyArray1::from_vec(py, flat).reshape([rows.len(), W])?;
    Ok(arr.into_any().unbind())
}

/// `{"step", "t", "target"}` of a hull contact, or None.
pub fn contact_dict(py: Python<'_>, c: Option<Contact>) -> PyResult<Py<PyAny>> {
    Ok(match c {
        Some(c) => {
            let cd = PyDict::new(py);
            cd.set_item("step", c.step)?;
            cd.set_item("t", c.t)?;
            cd.set_item("target", c.target)?;
            cd.into_any().unbind()
        }
        None => py.None(),
    })
}

/// Converts an episode into a dict of numpy arrays and plain values; `colregs` is the report as a
/// dict (None when not scored).
pub fn episode_dict<'py>(
    py: Python<'py>,
    ep: &Episode,
    report: Option<&ColregsReport>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match report {
        Some(r) => d.set_item("colregs", convert::to_py(py, r)?)?,
        None => d.set_item("colregs", py.None())?,
    }
    d.set_item("scenario", &ep.scenario)?;
    d.set_item("policy", &ep.policy)?;
    d.set_item("dt", ep.dt)?;
    d.set_item("t", PyArray1::from_slice(py, &ep.t))?;
    d.set_item("own", rows(py, &ep.own)?)?;
    let n = ep.len();
    let k = ep.targets.len();
    let flat: Vec<f64> = ep
        .targets
        .iter()
        .flat_map(|tr| tr.iter().flat_map(|r| r.iter().copied()))
        .collect();
    d.set_item("targets", PyArray1::from_vec(py, flat).reshape([k, n, 6])?)?;
    d.set_item("tau", rows(py, &ep.tau)?)?;
    d.set_item("setpoint", rows(py, &ep.setpoint)?)?;
    d.set_item("cross_track", PyArray1::from_slice(py, &ep.cross_track))?;
    d.set_item("progress", PyArray1::from_slice(py, &ep.progress))?;
    d.set_item("effort_s", ep.effort_s)?;
    d.set_item("goal_distance_m", ep.goal_distance_m)?;
    d.set_item("collision", ep.collision.is_some())?;
    d.set_item("contact", contact_dict(py, ep.collision)?)?;
    d.set_item("grounding", ep.grounding.is_some())?;
    let grounding = match ep.grounding {
        Some(g) => {
            let gd = PyDict::new(py);
            gd.set_item("step", g.step)?;
            gd.set_item("t", g.t)?;
            gd.set_item("obstacle", g.obstacle)?;
            Some(gd)
        }
        None => None,
    };
    d.set_item("grounding_contact", grounding)?;
    let outcome = match ep.outcome {
        Outcome::Collision => "collision",
        Outcome::Goal => "goal",
        Outcome::TimeLimit => "time_limit",
        Outcome::Grounding => "grounding",
    };
    d.set_item("outcome", outcome)?;
    if ep.target_estimates.is_empty() {
        d.set_item("target_estimates", py.None())?;
        d.set_item("target_covariances", py.None())?;
    } else {
        let est: Vec<f64> = ep
            .target_estimates
            .iter()
            .flatten()
            .flatten()
            .copied()
            .collect();
        let cov: Vec<f64> = ep
            .target_covariances
            .iter()
            .flatten()
            .flatten()
            .flatten()
            .copied()
            .collect();
        let m = ep.target_estimates.len();
        d.set_item(
            "target_estimates",
            PyArray1::from_vec(py, est).reshape([m, k, 4])?,
        )?;
        let cov = PyArray1::from_vec(py, cov).reshape([m, k, 4, 4])?;
        d.set_item("target_covariances", cov)?;
    }
    Ok(d)
}

/// Runs `scenario` (a dict) with the policy `policy` (name, optional `:preset`), its parameter
/// overrides `params` and scoring overrides `scoring` (dicts).
#[pyfunction]
#[pyo3(signature = (scenario, policy = "los", params = None, scoring = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    policy: &str,
    params: Option<&Bound<'py, PyAny>>,
    scoring: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = self::scenario(scenario)?;
    let mut pilot = make_pilot(policy, params)?;
    let scoring = scoring_config(scoring)?;
    let scored = py
        .detach(|| run_scored(&scenario, pilot.as_mut(), &scoring))
        .py()?;
    episode_dict(py, &scored.0, Some(&scored.1))
}

/// Runs many scenarios with the same policy in parallel (rayon, GIL released) and returns the
/// episodes in input order. `threads` = 0 uses every core. Results do not depend on `threads`.
#[pyfunction]
#[pyo3(signature = (scenarios, policy = "los", params = None, threads = 0, scoring = None))]
pub fn simulate_many<'py>(
    py: Python<'py>,
    scenarios: Vec<Bound<'py, PyAny>>,
    policy: &str,
    params: Option<&Bound<'py, PyAny>>,
    threads: usize,
    scoring: Option<&Bound<'py, PyAny>>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let scoring = scoring_config(scoring)?;
    let scenarios = scenarios
        .iter()
        .enumerate()
        .map(|(i, obj)| {
            let s: Scenario = from_py("scenario", obj)?;
            s.validate()
                .map_err(|e| e.within(&format!("scenarios[{i}]")))
                .py()?;
            Ok(s)
        })
        .collect::<PyResult<Vec<_>>>()?;
    let prototype = make_pilot(policy, params)?;
    let pilots: Vec<Box<dyn Pilot>> = scenarios.iter().map(|_| prototype.clone_box()).collect();
    let episodes = py
        .detach(move || {
            let run_all = move || {
                use rayon::prelude::*;
                scenarios
                    .par_iter()
                    .zip(pilots.into_par_iter())
                    .map(|(s, mut pilot)| run_scored(s, pilot.as_mut(), &scoring))
                    .collect::<Vec<_>>()
            };
            if threads == 0 {
                Ok(run_all())
            } else {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map(|pool| pool.install(run_all))
                    .map_err(|e| {
                        EnvError::invalid(
                            "threads",
                            threads,
                            format!("a thread count the OS allows ({e})"),
                        )
                    })
            }
        })
        .py()?;
    episodes
        .into_iter()
        .map(|scored| {
            let (ep, rep) = scored.py()?;
            episode_dict(py, &ep, Some(&rep))
        })
        .collect()
}

/// An episode dict and the pilot's debug trace `[(t, debug_state), ...]`.
type Traced<'py> = (Bound<'py, PyDict>, Vec<(f64, Bound<'py, PyAny>)>);

/// Like `simulate`, plus the pilot's debug state (a dict) every `trace_every` samples:
/// returns `(episode, [(t, debug_state), ...])`.
#[pyfunction]
#[pyo3(signature = (scenario, policy = "los", params = None, trace_every = 10))]
pub fn simulate_traced<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    policy: &str,
    params: Option<&Bound<'py, PyAny>>,
    trace_every: usize,
) -> PyResult<Traced<'py>> {
    if trace_every == 0 {
        return Err(crate::errors::to_py(EnvError::invalid(
            "trace_every",
            0,
            "an integer >= 1",
        )));
    }
    let scenario = self::scenario(scenario)?;
    let mut pilot = make_pilot(policy, params)?;
    let scoring = ScoringConfig::default();
    let (scored, trace) = py
        .detach(|| {
            let mut trace = Vec::new();
            let mut i = 0usize;
            let ep = colregs_env::sim::simulate_observed(
                &scenario,
                pilot.as_mut(),
                factory(),
                &mut |w, p| {
                    if i.is_multiple_of(trace_every) {
                        trace.push((w.t, p.debug_state()));
                    }
                    i += 1;
                },
            )?;
            let report = score_episode(&ep, &scoring)?;
            Ok::<_, EnvError>(((ep, report), trace))
        })
        .py()?;
    let trace = trace
        .iter()
        .map(|(t, state)| Ok((*t, convert::to_py(py, state)?)))
        .collect::<PyResult<Vec<_>>>()?;
    Ok((episode_dict(py, &scored.0, Some(&scored.1))?, trace))
}

/// Policy names the factory knows.
#[pyfunction]
pub fn policy_names() -> Vec<String> {
    factory().known()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(validate_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(thesis_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(thesis_names, m)?)?;
    m.add_function(wrap_pyfunction!(imazu_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(coastal_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(coastal_names, m)?)?;
    m.add_function(wrap_pyfunction!(random_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(random_config_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(situation_ranges, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_traced, m)?)?;
    m.add_function(wrap_pyfunction!(policy_names, m)?)?;
    Ok(())
}
