"""One evaluation path for every kind of policy: :func:`evaluate`.

Every episode, whatever steers the own ship, is run by the core's one runner and recorded at the
simulation step (the record :func:`colregs_gym.simulate` gives), and scored by the one COLREGs
scorer. A scripted baseline given by name or object runs natively in Rust (as ``simulate``); with
``engine="env"`` it acts through the Gymnasium env instead, with the ``setpoint`` action kind (its
course and speed set-point passed as they are) and one decision per simulation step, and gives the
same episode. A saved SB3 model or any callable ``obs -> action`` acts through the env with the
model's own env config (its decision period, action and observation settings).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from . import _core
from .baselines import Baseline, baseline
from .env import ColregsEnv
from .episode import Episode
from .scenarios import Scenario, ScenarioLike, resolve
from .sim import Policy, simulate, simulate_many

__all__ = ["evaluate", "evaluate_many", "load_model", "ModelPolicy", "EnsemblePolicy", "is_model_path", "run_episode",
           "model_runner", "write_ensemble"]

#: The engines of :func:`evaluate`.
ENGINES = ("auto", "native", "env")


class ModelPolicy:
    """A saved SB3 model as a policy ``obs -> action``, with the VecNormalize observation statistics
    and the env config it was trained with (see :func:`load_model`)."""

    def __init__(self, model: Any, obs_rms: Any = None, env_config: Mapping[str, Any] | None = None,
                 name: str = "model", deterministic: bool = True):
        self.model = model
        self.obs_rms = obs_rms
        self.env_config = dict(env_config or {})
        self.name = name
        self.deterministic = deterministic

    @classmethod
    def load(cls, path: str | os.PathLike, deterministic: bool = True) -> ModelPolicy:
        """A saved SB3 model (``.zip``), or an ensemble manifest (``.json``, see
        :class:`EnsemblePolicy`)."""
        if os.fspath(path).endswith(".json"):
            return EnsemblePolicy.load(path, deterministic)
        model, obs_rms, env_config = load_model(os.fspath(path))
        name = f"model:{os.path.splitext(os.path.basename(os.fspath(path)))[0]}"
        return cls(model, obs_rms, env_config, name, deterministic)

    def __call__(self, obs: np.ndarray) -> Any:
        if self.obs_rms is not None:
            rms, clip, eps = self.obs_rms
            obs = np.clip((obs - rms.mean) / np.sqrt(rms.var + eps), -clip, clip).astype(np.float32)
        a, _ = self.model.predict(obs, deterministic=self.deterministic)
        return a


class EnsemblePolicy(ModelPolicy):
    """Several saved models acting as one: the mean of their actions, each model with its own
    observation statistics. Behaviour-cloned policies trained from different seeds err in different
    states, and their mean errs less (docs/results.md, "An ensemble of clones").

    Saved as a manifest ``ENSEMBLE.json``: ``{"members": ["PATH.zip", ...]}``, each path relative to
    the manifest's folder (:func:`write_ensemble`). Every member must have been trained with the
    same env config; the ensemble acts with it."""

    def __init__(self, members: Sequence[ModelPolicy], name: str = "ensemble", deterministic: bool = True):
        if not members:
            raise _core.invalid_value("members", "[]", "one saved model or more")
        for i, m in enumerate(members[1:], start=1):
            if m.env_config != members[0].env_config:
                raise _core.invalid_value(
                    f"members[{i}]", f"{m.name} (env config {json.dumps(m.env_config, sort_keys=True)})",
                    f"the env config of members[0], {members[0].name}: {json.dumps(members[0].env_config, sort_keys=True)}")
        super().__init__(None, None, members[0].env_config, name, deterministic)
        self.members = list(members)

    @classmethod
    def load(cls, path: str | os.PathLike, deterministic: bool = True) -> EnsemblePolicy:
        path = os.fspath(path)
        if not os.path.exists(path):
            raise _core.io_error(path, "no such ensemble manifest")
        with open(path, encoding="utf-8") as f:
            try:
                manifest = json.load(f)
            except json.JSONDecodeError as e:
                raise _core.ParseError(f"could not parse {path}: {e}") from None
        members = manifest.get("members") if isinstance(manifest, dict) else None
        if not isinstance(members, list) or not members or not all(isinstance(m, str) for m in members):
            raise _core.invalid_value("members", f"{members!r} in {path}", "a non-empty list of model paths (.zip)")
        folder = os.path.dirname(os.path.abspath(path))
        loaded = [ModelPolicy.load(os.path.join(folder, m), deterministic) for m in members]
        name = f"model:{os.path.splitext(os.path.basename(path))[0]}"
        return cls(loaded, name, deterministic)

    def __call__(self, obs: np.ndarray) -> Any:
        return np.mean([m(obs) for m in self.members], axis=0)


def write_ensemble(path: str | os.PathLike, members: Sequence[str | os.PathLike]) -> str:
    """Writes the manifest of an :class:`EnsemblePolicy` at ``path`` (``.json``), the member paths
    stored relative to its folder, after loading them (a bad member is refused and nothing is
    written). Returns the path."""
    path = os.fspath(path)
    if not path.endswith(".json"):
        raise _core.invalid_value("path", path, "a manifest file name ending in .json")
    EnsemblePolicy([ModelPolicy.load(os.fspath(m)) for m in members])  # refuses bad members before writing
    folder = os.path.dirname(os.path.abspath(path))
    rel = [os.path.relpath(os.path.abspath(os.fspath(m)), folder) for m in members]
    os.makedirs(folder, exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        json.dump({"members": rel}, f, indent=1)
        f.write("\n")
    return path


def is_model_path(policy: Any) -> bool:
    """Whether ``policy`` names a saved model: a path object, ``MODEL.zip``, an ensemble manifest
    ``ENSEMBLE.json``, or ``model:PATH``."""
    if isinstance(policy, os.PathLike):
        return True
    return isinstance(policy, str) and (policy.endswith((".zip", ".json")) or policy.startswith("model:"))


def _env_episode(scenario: Scenario, act: Callable[[np.ndarray, ColregsEnv], Any], env_config: Mapping[str, Any],
                 name: str, seed: int, scoring: Mapping[str, Any] | None) -> Episode:
    cfg = dict(env_config)
    cfg["source"] = {"type": "fixed", "scenario": scenario.data}
    cfg.pop("record_tracks", None)
    cfg.pop("record_every", None)
    # A complete saved config (train.py's) carries its own scoring; an explicit one replaces it.
    saved_scoring = cfg.pop("scoring", None)
    env = ColregsEnv(scoring=dict(scoring) if scoring else saved_scoring, **cfg)
    obs, _ = env.reset(seed=seed)
    while True:
        obs, _, terminated, truncated, info = env.step(act(obs, env))
        if terminated or truncated:
            break
    d = env.history()
    d["scenario"], d["policy"], d["colregs"] = scenario.name, name, info["colregs"]
    return Episode._from_core(scenario, d)


def evaluate(
    scenario: ScenarioLike,
    policy: Any,
    seed: int = 0,
    *,
    engine: str = "auto",
    env_config: Mapping[str, Any] | None = None,
    scoring: Mapping[str, Any] | None = None,
    deterministic: bool = True,
) -> Episode:
    """Runs ``policy`` on ``scenario`` and returns its :class:`~colregs_gym.episode.Episode` with the
    COLREGs report.

    Args:
        scenario: anything :func:`colregs_gym.simulate` takes (a Scenario, dict, JSON, path, preset spec).
        policy: a baseline name (``"vo:improved"``) or :class:`~colregs_gym.sim.Policy`; a baseline object
            (``colregs_gym.baselines.VelocityObstacle(preset="improved")``); a saved SB3 model (a path
            to its ``.zip``, ``"model:PATH"``, a :class:`ModelPolicy`, or a loaded model with
            ``predict``); or any callable ``obs -> action`` in the env's action space.
        seed: the env's reset seed on the env path (a stochastic model's draws), the seed of a bare
            ``random`` spec. Baselines and the simulation are deterministic.
        engine: ``"auto"`` (baselines natively, models and callables through the env), ``"native"``
            (baselines only), or ``"env"`` (everything through the Gymnasium env).
        env_config: the env config for a callable or a loaded model object (a model saved by
            ``training/train.py`` brings its own); the source is always the given scenario, and the
            record is always kept at every simulation step.
        scoring: overrides of the COLREGs scoring constants.
        deterministic: a model's deterministic action (``model.predict(..., deterministic=...)``).
    """
    if engine not in ENGINES:
        raise _core.invalid_value("engine", repr(engine), ", ".join(ENGINES))
    sc = resolve(scenario, seed)
    if isinstance(policy, str) and not is_model_path(policy):
        policy = Policy(policy)
    if isinstance(policy, Policy):
        if engine == "env":
            policy = baseline(policy.name, **policy.params)
        else:
            return simulate(sc, policy, scoring=scoring)
    if isinstance(policy, Baseline):
        if engine != "env":
            return simulate(sc, Policy(policy.policy_name, **policy.params), scoring=scoring)
        # The baseline's own set-point, each simulation step: nothing of it is lost to the action space.
        bl = policy
        bl.reset()
        cfg = dict(env_config or {})
        cfg["action"] = dict(cfg.get("action") or {}, kind="setpoint")
        cfg["decision_steps"] = 1
        return _env_episode(sc, lambda obs, env: bl(env), cfg, bl.policy_name, seed, scoring)
    if engine == "native":
        raise _core.invalid_value(
            "engine",
            f"'native' for {type(policy).__name__}",
            "'native' only for baselines; a model or callable acts through the env",
        )
    from .shield import Shielded

    if isinstance(policy, Shielded):
        sh = policy
        sh.start_episode()
        cfg = dict(sh.env_config if env_config is None else env_config)
        episode = _env_episode(sc, sh, cfg, sh.name, seed, scoring)
        sh.end_episode()
        return episode
    if is_model_path(policy):
        path = os.fspath(policy)
        policy = ModelPolicy.load(path.removeprefix("model:"), deterministic)
    elif not isinstance(policy, ModelPolicy) and hasattr(policy, "predict") and not callable(policy):
        policy = ModelPolicy(policy, None, env_config, "model", deterministic)
    if isinstance(policy, ModelPolicy):
        cfg = dict(policy.env_config if env_config is None else env_config)
        mp = policy
        return _env_episode(sc, lambda obs, env: mp(obs), cfg, mp.name, seed, scoring)
    if callable(policy):
        fn = policy
        name = getattr(fn, "__name__", "callable")
        return _env_episode(sc, lambda obs, env: fn(obs), dict(env_config or {}), f"callable:{name}", seed, scoring)
    raise _core.invalid_value(
        "policy", repr(policy), "a baseline name or object, a saved SB3 model, or a callable obs -> action"
    )


def evaluate_many(
    scenarios: Sequence[ScenarioLike],
    policy: Any,
    threads: int = 0,
    *,
    env_config: Mapping[str, Any] | None = None,
    scoring: Mapping[str, Any] | None = None,
) -> list[Episode]:
    """:func:`evaluate` over many scenarios, in input order. Baselines run natively in parallel over
    ``threads`` cores (0: every core; results do not depend on it); models and callables run one
    after the other through the env."""
    if isinstance(policy, str) and not is_model_path(policy):
        policy = Policy(policy)
    if isinstance(policy, Baseline):
        policy = Policy(policy.policy_name, **policy.params)
    if isinstance(policy, Policy):
        return simulate_many(list(scenarios), policy, threads=threads, scoring=scoring)
    if is_model_path(policy):
        policy = ModelPolicy.load(os.fspath(policy).removeprefix("model:"))
    return [evaluate(s, policy, env_config=env_config, scoring=scoring) for s in scenarios]


def run_episode(act: Callable[[np.ndarray, ColregsEnv], Any], scenario: Scenario,
                env_config: Mapping[str, Any] | None = None, policy_name: str = "model") -> Episode:
    """Runs ``act(obs, env) -> action`` on ``scenario`` through a ColregsEnv (:func:`evaluate`'s env
    path, for code that needs the env inside the policy)."""
    return _env_episode(resolve(scenario), act, dict(env_config or {}), policy_name, 0, None)


def load_model(path: str) -> tuple[Any, Any | None, dict]:
    """Loads an SB3 model saved by ``training/train.py``: ``(model, obs_rms or None, env_config)``.
    The VecNormalize statistics and the env config are read from ``vecnormalize.pkl`` /
    ``<name>_vecnormalize.pkl`` and ``config.json`` beside the model, when present."""
    import pickle

    import torch
    from stable_baselines3 import PPO, SAC

    # One observation at a time through a small MLP gains nothing from torch's thread pool, and on a
    # busy machine (training beside it) the pool made evaluation 70x slower (10 s against 0.14 s for
    # one random encounter). This sets torch's process-wide thread count.
    torch.set_num_threads(1)

    if not os.path.exists(path):
        raise _core.io_error(path, "no such model file")
    model = None
    for algo in (PPO, SAC):
        try:
            model = algo.load(path, device="cpu")
            break
        except Exception:  # wrong algorithm class: try the next one
            continue
    if model is None:
        raise _core.ParseError(f"could not parse {path}: not a PPO or SAC model")
    folder = os.path.dirname(os.path.abspath(path))
    stem = os.path.splitext(os.path.basename(path))[0]
    obs_rms = None
    for cand in (f"{stem}_vecnormalize.pkl", "vecnormalize.pkl"):
        p = os.path.join(folder, cand)
        if os.path.exists(p):
            with open(p, "rb") as f:
                vn = pickle.load(f)
            obs_rms = (vn.obs_rms, vn.clip_obs, vn.epsilon) if getattr(vn, "norm_obs", False) else None
            break
    env_config: dict = {}
    env_id = None
    p = os.path.join(folder, "config.json")
    if os.path.exists(p):
        with open(p, encoding="utf-8") as f:
            saved = json.load(f)
        env_config = saved.get("env_config", {})
        env_id = saved.get("env_id")
    _check_observation(path, model, env_config, env_id)
    return model, obs_rms, env_config


def _check_observation(path: str, model: Any, env_config: dict, env_id: str | None) -> None:
    """Refuses a model whose observation does not match what this version's env gives for its
    config (a model trained on an older env version: its layout differs)."""
    from .env import ColregsEnv

    shape = getattr(model.observation_space, "shape", None)
    try:
        want = ColregsEnv(**env_config).observation_space.shape
    except Exception:  # a config this version refuses: evaluation reports it by name later
        return
    if shape is not None and want is not None and tuple(shape) != tuple(want):
        trained = f" on {env_id}" if env_id else ""
        raise _core.invalid_value(
            "model",
            f"{path} (trained{trained}: observations of {shape[0]} features)",
            f"a model trained on this version's observation ({want[0]} features for its config; "
            "the env ids' version history in colregs_gym.env says what changed): retrain with training/train.py",
        )


def model_runner(path: str, deterministic: bool = True, shield: Mapping[str, Any] | None = None
                 ) -> Callable[[Scenario], Episode]:
    """A callable ``Scenario -> Episode`` that evaluates a saved SB3 model (see :func:`evaluate`);
    ``shield``: the keyword arguments of :class:`colregs_gym.shield.Shielded` (``fallback``,
    ``dcpa_m``, ``tcpa_s``) to evaluate it behind a shield."""
    policy: Any = ModelPolicy.load(path, deterministic)
    if shield is not None:
        from .shield import Shielded

        policy = Shielded(policy, **shield)

    def run(scenario: Scenario) -> Episode:
        return evaluate(scenario, policy)

    run.policy = policy  # type: ignore[attr-defined]  # the shielded policy's per-episode shares
    return run
