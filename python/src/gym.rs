//! The Gymnasium core: one env (`GymCore`), the batch (`BatchCore`) and scripted pilots (`PilotCore`).
//! The Python classes `colregs_gym.ColregsEnv` and `colregs_gym.ColregsVectorEnv` wrap these.

use std::sync::Arc;

use colregs_env::gym::{Autoreset, BatchEnv, EnvConfig, GymEnv, SharedFactory, Status};
use colregs_env::render::{render_to_vec, Circle, RenderConfig, Scene};
use colregs_env::reward::{N_TERMS, TERM_NAMES};
use colregs_env::scoring::score_episode;
use colregs_env::sim::Episode;
use colregs_env::{EnvError, Pilot, Vec2, VesselState};
use numpy::{PyArray1, PyArray3, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::batch::core_class;
use crate::buffers::{self, bound, BoundArrays};
use crate::convert::{self, from_py_or_default};
use crate::errors::{to_py, IntoPy};
use crate::sim::{episode_dict, make_pilot, scoring_config};

pub(crate) fn shared_factory() -> SharedFactory {
    Arc::new(colregs_baselines::BaselineFactory)
}

/// Dict of an env's episode record: the episode's arrays (as `simulate` gives them) and the actions.
fn record_dict<'py>(
    py: Python<'py>,
    ep: &Episode,
    actions: &[[f64; 2]],
) -> PyResult<Bound<'py, PyDict>> {
    let d = episode_dict(py, ep, None)?;
    let acts: Vec<f64> = actions.iter().flatten().copied().collect();
    d.set_item(
        "actions",
        PyArray1::from_vec(py, acts).reshape([actions.len(), 2])?,
    )?;
    Ok(d)
}

/// Converts and validates an env config dict (None: the defaults).
fn env_config(obj: Option<&Bound<'_, PyAny>>) -> PyResult<EnvConfig> {
    let c: EnvConfig = from_py_or_default("env config", obj)?;
    c.validate().py()?;
    Ok(c)
}

/// Renders the env's current frame: the world, the nominal path, and the tracks so far.
fn render_env<'py>(
    py: Python<'py>,
    env: &GymEnv,
    cfg: &RenderConfig,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let w = env.world();
    let h = env.history();
    let targets: Vec<VesselState> = w.targets.iter().map(|t| t.ship.state).collect();
    let own_track: Vec<Vec2> = h.own.iter().map(|s| Vec2::new(s[0], s[1])).collect();
    let target_tracks: Vec<Vec<Vec2>> = h
        .targets
        .iter()
        .map(|tr| tr.iter().map(|s| Vec2::new(s[0], s[1])).collect())
        .collect();
    let labels: Vec<String> = env
        .assessments()
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let sit = a.role.unwrap_or(a.situation);
            if sit == colregs_env::Situation::None {
                format!("T{}", i + 1)
            } else {
                format!("T{} {}", i + 1, sit.label())
            }
        })
        .collect();
    let circles: Vec<Circle> = Vec::new();
    let scene = Scene {
        t: w.t,
        own: w.own.state,
        targets: &targets,
        length: w.config.vessel.length,
        beam: w.config.vessel.beam,
        own_path: w.own_guide.path.waypoints(),
        own_track: &own_track,
        target_tracks: &target_tracks,
        circles: &circles,
        labels: &labels,
        land: &w.land,
        ..Scene::default()
    };
    let rgb = py.detach(|| render_to_vec(&scene, cfg)).py()?;
    let (hh, ww) = (cfg.height as usize, cfg.width as usize);
    PyArray1::from_vec(py, rgb).reshape([hh, ww, 3])
}

/// Converts and validates a render config dict (None: the defaults).
pub(crate) fn render_config(obj: Option<&Bound<'_, PyAny>>) -> PyResult<RenderConfig> {
    let c: RenderConfig = from_py_or_default("render config", obj)?;
    c.validate().py()?;
    Ok(c)
}

/// The COLREGs report of `env` as a dict: the env's own (online tracker), or the record (`last`:
/// the previous episode's) scored under `scoring` overrides.
fn report<'py>(
    py: Python<'py>,
    env: &GymEnv,
    last: bool,
    scoring: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let report = match scoring {
        None => env.colregs_report(last).py()?,
        Some(_) => {
            let cfg = scoring_config(scoring)?;
            let rec = if last {
                env.last_episode()
            } else {
                env.history()
            };
            py.detach(|| score_episode(rec, &cfg)).py()?
        }
    };
    convert::to_py(py, &report)
}

/// Copies an action (a contiguous array of at most 2 values) into `buf` as f64; its length.
fn widen_into<T: Copy + Into<f64>, E>(a: Result<&[T], E>, buf: &mut [f64; 2]) -> PyResult<usize> {
    let v = a.map_err(|_| {
        to_py(EnvError::invalid(
            "action",
            "a non-contiguous array",
            "a contiguous float32 or float64 array",
        ))
    })?;
    if v.len() > buf.len() {
        return Err(to_py(EnvError::invalid(
            "action",
            format!("{} value(s)", v.len()),
            "at most 2 values",
        )));
    }
    for (b, &x) in buf.iter_mut().zip(v) {
        *b = x.into();
    }
    Ok(v.len())
}

/// A scripted pilot (path following, VO, SBG) with its own state across steps.
#[pyclass(module = "colregs_gym._core", name = "PilotCore")]
pub struct PyPilot {
    inner: Box<dyn Pilot>,
}

#[pymethods]
impl PyPilot {
    #[new]
    #[pyo3(signature = (name, params = None))]
    fn new(name: &str, params: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        Ok(PyPilot {
            inner: make_pilot(name, params)?,
        })
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name()
    }

    fn reset(&mut self) {
        self.inner.reset();
    }

    /// The pilot's internal state (VO cones, SBG mode and waypoints...) as a dict.
    fn debug_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_py(py, &self.inner.debug_state())
    }

    /// The parameters in force (the preset with its overrides) as a dict.
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_py(py, &self.inner.params())
    }
}

/// One environment.
#[pyclass(module = "colregs_gym._core", name = "GymCore")]
pub struct PyGymEnv {
    inner: GymEnv,
}

core_class!(PyGymEnv: dims spaces;
    #[new]
    fn new(config: &Bound<'_, PyAny>) -> PyResult<Self> {
        let cfg = env_config(Some(config))?;
        Ok(PyGymEnv {
            inner: GymEnv::with_factory(cfg, shared_factory()).py()?,
        })
    }

    /// The action box `(low, high)` of the present episode (continuous and set-point kinds).
    fn action_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.inner.action_map().bounds()
    }

    fn obs_names(&self) -> Vec<String> {
        self.inner.obs_names()
    }

    /// Whether an episode is under way (reset, and not ended: by its end or by a step that
    /// failed because a state stopped being finite).
    #[getter]
    fn running(&self) -> bool {
        self.inner.status() == Status::Running
    }

    /// Starts an episode and returns the first observation.
    #[pyo3(signature = (seed = None, case = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
        case: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let mut obs = vec![0f32; self.inner.obs_dim()];
        self.inner.reset(seed, case, &mut obs).py()?;
        Ok(PyArray1::from_vec(py, obs))
    }

    /// One decision step: `(obs, reward, terminated, truncated, terms, collision, goal, grounding)`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f32>>,
        f64,
        bool,
        bool,
        Bound<'py, PyDict>,
        bool,
        bool,
        bool,
    )> {
        // float32 (the learning action spaces) or float64 (the set-point kind); float32 converts
        // exactly. At most 2 values; the core checks the length against the action space.
        let mut buf = [0f64; 2];
        let n = if let Ok(a) = action.extract::<PyReadonlyArray1<'py, f32>>() {
            widen_into(a.as_slice(), &mut buf)?
        } else {
            let a: PyReadonlyArray1<'py, f64> = action.extract()?;
            widen_into(a.as_slice(), &mut buf)?
        };
        let a = &buf[..n];
        let mut obs = vec![0f32; self.inner.obs_dim()];
        let out = self.inner.step(a, &mut obs).py()?;
        let terms = PyDict::new(py);
        for (name, v) in TERM_NAMES.iter().zip(out.terms.to_array()) {
            terms.set_item(*name, v)?;
        }
        Ok((
            PyArray1::from_vec(py, obs),
            out.reward,
            out.terminated,
            out.truncated,
            terms,
            out.collision,
            out.goal,
            out.grounding,
        ))
    }

    /// The current observation (without stepping).
    fn observe<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let mut obs = vec![0f32; self.inner.obs_dim()];
        self.inner.observe(&mut obs).py()?;
        Ok(PyArray1::from_vec(py, obs))
    }

    /// The action a scripted pilot takes now, in this env's action space.
    fn pilot_action<'py>(
        &mut self,
        py: Python<'py>,
        pilot: &mut PyPilot,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut a = vec![0f64; self.inner.action_dim()];
        self.inner.pilot_action(pilot.inner.as_mut(), &mut a).py()?;
        Ok(PyArray1::from_vec(py, a))
    }

    /// The current episode's record (`config.record_every` simulation steps between samples) and
    /// its actions.
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        record_dict(py, self.inner.history(), self.inner.history_actions())
    }

    /// The COLREGs report of the current episode so far, as a dict: the env's own (its `scoring`
    /// config, from the online encounter tracker), or the record scored under `scoring` overrides.
    #[pyo3(signature = (scoring = None))]
    fn score<'py>(
        &self,
        py: Python<'py>,
        scoring: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        report(py, &self.inner, false, scoring)
    }

    /// The scenario of the current episode, as a dict.
    fn scenario<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_py(py, self.inner.scenario())
    }

    /// The own ship's and the targets' states `[x, y, psi, u, v, r]` and the time.
    fn world_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let w = self.inner.world();
        let d = PyDict::new(py);
        d.set_item("t", w.t)?;
        d.set_item("own", PyArray1::from_slice(py, &w.own.state.as_array()))?;
        let tg: Vec<f64> = w
            .targets
            .iter()
            .flat_map(|t| t.ship.state.as_array())
            .collect();
        d.set_item(
            "targets",
            PyArray1::from_vec(py, tg).reshape([w.targets.len(), 6])?,
        )?;
        d.set_item("setpoint", (w.own.setpoint.u_d, w.own.setpoint.psi_d))?;
        Ok(d)
    }

    /// An `(H, W, 3)` uint8 frame drawn with the render config `config` (a dict).
    #[pyo3(signature = (config = None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        config: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let cfg = render_config(config)?;
        render_env(py, &self.inner, &cfg)
    }

    /// The full state as JSON text (for pickling: an opaque blob, not a document to edit);
    /// `GymCore.restore(text)` rebuilds it bit-identically.
    fn snapshot_json(&self) -> String {
        self.inner.snapshot_json()
    }

    #[staticmethod]
    fn restore(json: &str) -> PyResult<Self> {
        Ok(PyGymEnv {
            inner: GymEnv::restore_json(json, shared_factory()).py()?,
        })
    }
);

/// N environments stepped in parallel in Rust, writing into numpy buffers bound once.
#[pyclass(module = "colregs_gym._core", name = "BatchCore")]
pub struct PyBatchEnv {
    inner: BatchEnv,
    buffers: Option<BoundArrays>,
}

core_class!(PyBatchEnv: dims buffers masks;
    #[new]
    #[pyo3(signature = (config, num_envs, autoreset = "next_step"))]
    fn new(config: &Bound<'_, PyAny>, num_envs: usize, autoreset: &str) -> PyResult<Self> {
        let cfg = env_config(Some(config))?;
        let mode = match autoreset {
            "next_step" => Autoreset::NextStep,
            "same_step" => Autoreset::SameStep,
            other => {
                return Err(to_py(EnvError::invalid(
                    "autoreset_mode",
                    other,
                    "next_step or same_step",
                )))
            }
        };
        Ok(PyBatchEnv {
            inner: BatchEnv::new(cfg, num_envs, shared_factory(), mode).py()?,
            buffers: None,
        })
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.inner.num_envs()
    }

    /// Resets every env (env i with `seed + i`) into the bound observations.
    #[pyo3(signature = (seed = None))]
    fn reset(&mut self, py: Python<'_>, seed: Option<u64>) -> PyResult<()> {
        bound(&self.buffers)?.reset(py, &mut self.inner, |inner, buf| inner.reset(seed, buf.obs))
    }

    /// Resets env `i` alone into its row of the bound observations.
    #[pyo3(signature = (i, seed = None, case = None))]
    fn reset_env(
        &mut self,
        py: Python<'_>,
        i: usize,
        seed: Option<u64>,
        case: Option<usize>,
    ) -> PyResult<()> {
        self.env(i)?; // the index, checked before the buffer slice below
        let d = self.inner.obs_dim();
        bound(&self.buffers)?.reset(py, &mut self.inner, |inner, buf| {
            inner.reset_env(i, seed, case, &mut buf.obs[i * d..(i + 1) * d])
        })
    }

    /// Steps every env in parallel with the GIL released, writing into the bound arrays (the info
    /// arrays too, when bound); `actions` `(N, action_dim)` float32. Returns the number of envs
    /// whose episode ended in this step.
    fn step(&mut self, py: Python<'_>, actions: PyReadonlyArray2<'_, f32>) -> PyResult<usize> {
        let a = buffers::actions(&actions)?;
        bound(&self.buffers)?.step(py, &mut self.inner, |inner, buf| inner.step(a, buf))
    }

    /// Env i's current (or, just after an autoreset, previous) episode record.
    #[pyo3(signature = (i, last = false))]
    fn history<'py>(&self, py: Python<'py>, i: usize, last: bool) -> PyResult<Bound<'py, PyDict>> {
        let env = self.env(i)?;
        if last {
            record_dict(py, env.last_episode(), env.last_actions())
        } else {
            record_dict(py, env.history(), env.history_actions())
        }
    }

    /// The COLREGs report (a dict) of env i's current episode, or of its previous one (`last`).
    #[pyo3(signature = (i, last = false, scoring = None))]
    fn score<'py>(
        &self,
        py: Python<'py>,
        i: usize,
        last: bool,
        scoring: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        report(py, self.env(i)?, last, scoring)
    }

    /// The scenario (a dict) of env i's current episode.
    fn scenario<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyAny>> {
        convert::to_py(py, self.env(i)?.scenario())
    }

    #[pyo3(signature = (i, config = None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        i: usize,
        config: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let cfg = render_config(config)?;
        render_env(py, self.env(i)?, &cfg)
    }

    /// Env i as a standalone `GymCore` (a copy).
    fn env_copy(&self, i: usize) -> PyResult<PyGymEnv> {
        Ok(PyGymEnv {
            inner: self.env(i)?.clone(),
        })
    }
);

impl PyBatchEnv {
    fn env(&self, i: usize) -> PyResult<&GymEnv> {
        let n = self.inner.num_envs();
        self.inner
            .env(i)
            .ok_or_else(|| to_py(EnvError::invalid("env index", i, format!("0..{n}"))))
    }
}

#[pyfunction]
fn reward_term_names() -> Vec<&'static str> {
    TERM_NAMES.to_vec()
}

/// `(name, description, low, high)` of every observation index for a config.
#[pyfunction]
#[pyo3(signature = (config = None))]
fn obs_features(config: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(String, String, f32, f32)>> {
    let cfg = env_config(config)?;
    Ok(colregs_env::gym::obs::features(&cfg.observation)
        .into_iter()
        .map(|(name, f)| (name, f.description.to_string(), f.low, f.high))
        .collect())
}

/// Checks a render config (a dict); returns it with every default filled in.
#[pyfunction]
fn validate_render_config<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    convert::to_py(py, &render_config(Some(config))?)
}

/// Checks scoring overrides (a dict); returns the complete scoring config.
#[pyfunction]
fn validate_scoring<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    convert::to_py(py, &scoring_config(Some(config))?)
}

/// The default env config as a dict.
#[pyfunction]
fn env_config_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    convert::to_py(py, &EnvConfig::default())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPilot>()?;
    m.add_class::<PyGymEnv>()?;
    m.add_class::<PyBatchEnv>()?;
    m.add_function(wrap_pyfunction!(reward_term_names, m)?)?;
    m.add_function(wrap_pyfunction!(env_config_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(obs_features, m)?)?;
    m.add_function(wrap_pyfunction!(validate_render_config, m)?)?;
    m.add_function(wrap_pyfunction!(validate_scoring, m)?)?;
    m.add("N_REWARD_TERMS", N_TERMS)?;
    Ok(())
}
