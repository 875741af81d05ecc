//! Scenarios, presets and `simulate`.

use colregs_env::presets::{self, RandomConfig};
use colregs_env::scoring::{score_episode, ScoringConfig};
use colregs_env::sim::{simulate as run, Episode, Outcome};
use colregs_env::world::Contact;
use colregs_env::{EnvError, Pilot, PilotFactory, Scenario};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPy;

/// The factory that knows every policy name (path following and the baselines).
pub fn factory() -> &'static dyn PilotFactory {
    &colregs_baselines::BaselineFactory
}

/// Builds a pilot from a name and a JSON object of parameter overrides.
pub fn make_pilot(name: &str, params_json: Option<&str>) -> PyResult<Box<dyn Pilot>> {
    let params = parse_json("policy params", params_json.unwrap_or("null"))?;
    factory().make(name, &params).py()
}

pub fn parse_json(what: &str, text: &str) -> PyResult<serde_json::Value> {
    serde_json::from_str(text)
        .map_err(|e| EnvError::Parse {
            what: what.into(),
            message: e.to_string(),
        })
        .py()
}

/// Parses and validates a scenario; returns its normalised JSON (every default filled in).
#[pyfunction]
pub fn validate_scenario(json: &str) -> PyResult<String> {
    Ok(Scenario::from_json(json).py()?.to_json())
}

/// The thesis preset `name` as scenario JSON.
#[pyfunction]
pub fn thesis_scenario(name: &str) -> PyResult<String> {
    Ok(presets::thesis(name).py()?.to_json())
}

/// The names of the thesis presets.
#[pyfunction]
pub fn thesis_names() -> Vec<&'static str> {
    presets::THESIS_NAMES.to_vec()
}

/// Imazu case `case` rescaled to `own_speed` `[m/s]` and `meeting_time` `[s]`, as scenario JSON.
#[pyfunction]
#[pyo3(signature = (case, own_speed = presets::IMAZU_OWN_SPEED_MPS, meeting_time = presets::IMAZU_MEETING_TIME_S))]
pub fn imazu_scenario(case: i64, own_speed: f64, meeting_time: f64) -> PyResult<String> {
    if !(1..=presets::IMAZU_CASES as i64).contains(&case) {
        return Err(crate::errors::to_py(EnvError::invalid(
            "case", case, "1..=22",
        )));
    }
    Ok(presets::imazu(case as usize, own_speed, meeting_time)
        .py()?
        .to_json())
}

/// A random encounter for `seed`; `config_json` holds `RandomConfig` fields (unknown keys refused).
#[pyfunction]
#[pyo3(signature = (seed, config_json = None))]
pub fn random_scenario(seed: u64, config_json: Option<&str>) -> PyResult<String> {
    let cfg: RandomConfig = match config_json {
        None => RandomConfig::default(),
        Some(text) => colregs_env::error::parse_json("random scenario config", text).py()?,
    };
    Ok(presets::random(seed, &cfg).py()?.to_json())
}

/// The default `RandomConfig` as JSON.
#[pyfunction]
pub fn random_config_defaults() -> String {
    serde_json::to_string(&RandomConfig::default()).expect("serialisable")
}

/// An episode and its COLREGs report (JSON).
pub type Scored = (Episode, String);

/// Runs one episode and scores it (no GIL needed).
fn run_scored(
    scenario: &Scenario,
    pilot: &mut dyn Pilot,
    scoring: &ScoringConfig,
) -> colregs_env::Result<Scored> {
    let ep = run(scenario, pilot, factory())?;
    let report = score_episode(&ep, scoring)?;
    Ok((ep, report.to_json()))
}

/// Parses scoring overrides (a JSON object of `ScoringConfig` fields) or the defaults.
pub fn scoring_config(json: Option<&str>) -> PyResult<ScoringConfig> {
    match json {
        None => Ok(ScoringConfig::default()),
        Some(text) => ScoringConfig::from_json(text).py(),
    }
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

/// Converts an episode into a dict of numpy arrays and plain values; `colregs` is the report's JSON
/// (None when not scored).
pub fn episode_dict<'py>(
    py: Python<'py>,
    ep: &Episode,
    report: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("colregs", report)?;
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
    d.set_item("collision", ep.collision.is_some())?;
    d.set_item("contact", contact_dict(py, ep.collision)?)?;
    let outcome = match ep.outcome {
        Outcome::Collision => "collision",
        Outcome::Goal => "goal",
        Outcome::TimeLimit => "time_limit",
    };
    d.set_item("outcome", outcome)?;
    Ok(d)
}

/// Runs `scenario_json` with the policy `policy` (name, optional `:preset`) and parameter overrides.
#[pyfunction]
#[pyo3(signature = (scenario_json, policy = "los", params_json = None, scoring_json = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario_json: &str,
    policy: &str,
    params_json: Option<&str>,
    scoring_json: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = Scenario::from_json(scenario_json).py()?;
    let mut pilot = make_pilot(policy, params_json)?;
    let scoring = scoring_config(scoring_json)?;
    let scored = py
        .detach(|| run_scored(&scenario, pilot.as_mut(), &scoring))
        .py()?;
    episode_dict(py, &scored.0, Some(&scored.1))
}

/// Runs many scenarios with the same policy in parallel (rayon, GIL released) and returns the
/// episodes in input order. `threads` = 0 uses every core. Results do not depend on `threads`.
#[pyfunction]
#[pyo3(signature = (scenarios_json, policy = "los", params_json = None, threads = 0, scoring_json = None))]
pub fn simulate_many<'py>(
    py: Python<'py>,
    scenarios_json: Vec<String>,
    policy: &str,
    params_json: Option<&str>,
    threads: usize,
    scoring_json: Option<&str>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let scoring = scoring_config(scoring_json)?;
    let scenarios = scenarios_json
        .iter()
        .enumerate()
        .map(|(i, text)| {
            Scenario::from_json(text).map_err(|e| match e {
                EnvError::InvalidValue {
                    field,
                    value,
                    allowed,
                } => EnvError::InvalidValue {
                    field: format!("scenarios[{i}].{field}"),
                    value,
                    allowed,
                },
                other => other,
            })
        })
        .collect::<colregs_env::Result<Vec<_>>>()
        .py()?;
    let prototype = make_pilot(policy, params_json)?;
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

/// An episode dict and the pilot's debug trace `[(t, debug_json), ...]`.
type Traced<'py> = (Bound<'py, PyDict>, Vec<(f64, String)>);

/// Like `simulate`, plus the pilot's debug state (JSON text) every `trace_every` samples:
/// returns `(episode, [(t, debug_json), ...])`.
#[pyfunction]
#[pyo3(signature = (scenario_json, policy = "los", params_json = None, trace_every = 10))]
pub fn simulate_traced<'py>(
    py: Python<'py>,
    scenario_json: &str,
    policy: &str,
    params_json: Option<&str>,
    trace_every: usize,
) -> PyResult<Traced<'py>> {
    if trace_every == 0 {
        return Err(crate::errors::to_py(EnvError::invalid(
            "trace_every",
            0,
            "an integer >= 1",
        )));
    }
    let scenario = Scenario::from_json(scenario_json).py()?;
    let mut pilot = make_pilot(policy, params_json)?;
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
                        trace.push((w.t, p.debug_state().to_string()));
                    }
                    i += 1;
                },
            )?;
            let report = score_episode(&ep, &scoring)?;
            Ok::<_, EnvError>(((ep, report.to_json()), trace))
        })
        .py()?;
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
    m.add_function(wrap_pyfunction!(random_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(random_config_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_traced, m)?)?;
    m.add_function(wrap_pyfunction!(policy_names, m)?)?;
    Ok(())
}
