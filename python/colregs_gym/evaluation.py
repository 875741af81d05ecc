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

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from . import _core
from .env import ColregsEnv
from .episode import Episode
from .policies import Actor, Resolved, resolve_policy
from .scenarios import Scenario, ScenarioLike, resolve
from .sim import simulate, simulate_many

__all__ = ["evaluate", "evaluate_many", "run_episode", "model_runner"]

#: The engines of :func:`evaluate`.
ENGINES = ("auto", "native", "env")


def _env_episode(scenario: Scenario, act: Actor, env_config: Mapping[str, Any],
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


def _run(sc: Scenario, r: Resolved, seed: int, engine: str, scoring: Mapping[str, Any] | None) -> Episode:
    if r.scripted is not None and engine != "env":
        return simulate(sc, r.scripted, scoring=scoring)
    if r.scripted is None and engine == "native":
        raise _core.invalid_value(
            "engine",
            f"'native' for {type(r.policy).__name__}",
            "'native' only for baselines; a model or callable acts through the env",
        )
    episode = _env_episode(sc, r.start_episode(), r.env_config, r.name, seed, scoring)
    r.end_episode()
    return episode


def evaluate(
    scenario: ScenarioLike,
    policy: Any,
    seed: int = 0,
    *,
    engine: str = "auto",
    env_config: Mapping[str, Any] | None = None,
    scoring: Mapping[str, Any] | None = None,
    deterministic: bool = True,
    trusted: bool = False,
) -> Episode:
    """Runs ``policy`` on ``scenario`` and returns its :class:`~colregs_gym.episode.Episode` with the
    COLREGs report.

    Args:
        scenario: anything :func:`colregs_gym.simulate` takes (a Scenario, dict, JSON, path, preset spec).
        policy: anything :func:`colregs_gym.policies.resolve_policy` takes: a baseline name
            (``"vo:improved"``), :class:`~colregs_gym.sim.Policy` or object
            (``colregs_gym.baselines.VelocityObstacle(preset="improved")``); a saved SB3 model (a path
            to its ``.zip``, ``"model:PATH"``, an ensemble ``.json``, a
            :class:`~colregs_gym.agents.models.ModelPolicy`, or a loaded model with ``predict``); a
            shielded model; or any callable ``obs -> action`` in the env's action space.
        seed: the env's reset seed on the env path (a stochastic model's draws), the seed of a bare
            ``random`` spec. Baselines and the simulation are deterministic.
        engine: ``"auto"`` (baselines natively, models and callables through the env), ``"native"``
            (baselines only), or ``"env"`` (everything through the Gymnasium env).
        env_config: the env config for a callable or a loaded model object (a model saved by
            ``training/train.py`` brings its own); the source is always the given scenario, and the
            record is always kept at every simulation step.
        scoring: overrides of the COLREGs scoring constants.
        deterministic: a model's deterministic action (``model.predict(..., deterministic=...)``).
        trusted: a saved model given by path may be an SB3 zip with pickled statistics, which run
            any code in them when loaded; without it only the safe format loads (docs/security.md).
    """
    if engine not in ENGINES:
        raise _core.invalid_value("engine", repr(engine), ", ".join(ENGINES))
    sc = resolve(scenario, seed)
    return _run(sc, resolve_policy(policy, env_config, deterministic, trusted), seed, engine, scoring)


def evaluate_many(
    scenarios: Sequence[ScenarioLike],
    policy: Any,
    threads: int = 0,
    *,
    env_config: Mapping[str, Any] | None = None,
    scoring: Mapping[str, Any] | None = None,
    trusted: bool = False,
) -> list[Episode]:
    """:func:`evaluate` over many scenarios, in input order. Baselines run natively in parallel over
    ``threads`` cores (0: every core; results do not depend on it); models and callables run one
    after the other through the env; ``trusted`` as for :func:`evaluate`."""
    r = resolve_policy(policy, env_config, trusted=trusted)
    if r.scripted is not None:
        return simulate_many(list(scenarios), r.scripted, threads=threads, scoring=scoring)
    return [_run(resolve(s), r, 0, "auto", scoring) for s in scenarios]


def run_episode(act: Actor, scenario: Scenario,
                env_config: Mapping[str, Any] | None = None, policy_name: str = "model") -> Episode:
    """Runs ``act(obs, env) -> action`` on ``scenario`` through a ColregsEnv (:func:`evaluate`'s env
    path, for code that needs the env inside the policy)."""
    return _env_episode(resolve(scenario), act, dict(env_config or {}), policy_name, 0, None)


def model_runner(path: str, deterministic: bool = True, shield: Mapping[str, Any] | None = None,
                 trusted: bool = False) -> Callable[[Scenario], Episode]:
    """A callable ``Scenario -> Episode`` that evaluates a saved model (see :func:`evaluate`);
    ``shield``: the keyword arguments of :class:`colregs_gym.agents.shield.Shielded` (``fallback``,
    ``dcpa_m``, ``tcpa_s``) to evaluate it behind a shield; ``trusted``: as for :func:`evaluate`."""
    from .agents.models import ModelPolicy

    policy: Any = ModelPolicy.load(path, deterministic, trusted)
    if shield is not None:
        from .agents.shield import Shielded

        policy = Shielded(policy, **shield)
    r = resolve_policy(policy)

    def run(scenario: Scenario) -> Episode:
        return _run(resolve(scenario), r, 0, "auto", None)

    run.policy = policy  # type: ignore[attr-defined]  # the shielded policy's per-episode shares
    return run


#: Names that moved to :mod:`colregs_gym.agents.models`; ``colregs_gym.evaluation.ModelPolicy`` still
#: works for one release, with a DeprecationWarning.
_MOVED_TO_MODELS = ("ModelPolicy", "EnsemblePolicy", "write_ensemble", "is_model_path", "load_model")


def __getattr__(name: str) -> Any:
    if name in _MOVED_TO_MODELS:
        import warnings

        from .agents import models

        warnings.warn(f"colregs_gym.evaluation.{name} moved to colregs_gym.agents.models.{name}; the old path goes "
                      "in the next release", DeprecationWarning, stacklevel=2)
        return getattr(models, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
