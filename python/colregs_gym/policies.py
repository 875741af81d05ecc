"""What a policy is, decided once: :func:`resolve_policy` turns whatever a user passes as a policy into
what runs, the env config it runs with, and the name its episodes carry. Every caller (evaluation,
the benchmark, datasets, Minari export, video, the CLI) goes through it; nothing else classifies a
policy.

What it takes, and what comes out (:class:`Resolved`):

====================================  =======================================================
passed                                runs as
====================================  =======================================================
``"vo:improved"``, :class:`Policy`    a scripted baseline: natively (``simulate``), or through
a :class:`~colregs_gym.baselines.     the env with the ``setpoint`` action kind and one decision
Baseline` object                      per simulation step (its set-point passed as it is); with
                                      ``actions="env"``, in the env config's own action space at
                                      its decision rate, as a learned policy acts
``"NAME.json"``, ``"model:PATH"``,    a saved model with its observation statistics and its own
a path object, a :class:`~colregs_    env config (:class:`~colregs_gym.agents.models.ModelPolicy`):
gym.agents.models.ModelPolicy`        the safe format; an SB3 ``"PATH.zip"`` with trusted=True only
``"ENSEMBLE.json"``                   an ensemble of saved models (``EnsemblePolicy``)
a loaded SB3 model (``predict``)      a model without statistics, with the given env config
an episode policy: ``start_episode``,  itself, with its ``env_config`` and ``name`` (a
``end_episode``, ``env_config``,      :class:`~colregs_gym.agents.shield.Shielded` model is one)
``name``, called ``policy(obs, env)``
a callable ``obs -> action``          the callable, with the given env config
a :class:`Resolved`                   itself
====================================  =======================================================
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core
from .agents.models import ModelPolicy, is_model_path
from .baselines import Baseline, baseline
from .sim import Policy

__all__ = ["Resolved", "resolve_policy", "check_policy_name", "scripted_env_config", "Actor", "SCRIPTED_ACTIONS"]

#: How a scripted baseline acts through the env: ``setpoint`` (its course and speed set-point at
#: every simulation step: the episode it gives natively) or ``env`` (in the env config's own action
#: space at its decision rate, by default ``Box(-1, 1, (2,))`` every 0.5 s: what a learned policy
#: acts in, so what is learned from its episodes runs on the env's ids).
SCRIPTED_ACTIONS = ("setpoint", "env")

#: ``act(obs, env) -> action`` for one episode.
Actor = Callable[[np.ndarray, Any], Any]


def scripted_env_config(env_config: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The env config a scripted baseline acts through: ``env_config`` with the ``setpoint`` action
    kind (the pilot's course and speed set-point passed as it is) and one decision per simulation
    step, so that it gives the episode it gives natively."""
    cfg = dict(env_config or {})
    cfg["action"] = dict(cfg.get("action") or {}, kind="setpoint")
    cfg["decision_steps"] = 1
    return cfg


@dataclass(frozen=True)
class Resolved:
    """A policy ready to run (see the module doc).

    Attributes:
        kind: ``"scripted"`` (a baseline), ``"model"`` (a saved model or ensemble), ``"episode"`` (an
            episode policy such as a shield) or ``"callable"``.
        name: the label its episodes and tables carry (``vo:improved``, ``model:best_model``, ...).
        env_config: the env config it acts through the env with.
        scripted: the baseline's name and parameters when it is a scripted baseline (it can then
            also run natively, in parallel, without the env); None otherwise.
        policy: what was resolved: the Policy or Baseline, the ModelPolicy, the episode policy or the
            callable.
    """

    kind: str
    name: str
    env_config: dict[str, Any]
    scripted: Policy | None
    policy: Any
    _start: Callable[[], Actor] = field(repr=False)
    _finish: Callable[[], None] | None = field(default=None, repr=False)

    def start_episode(self) -> Actor:
        """A fresh ``act(obs, env) -> action`` for one episode (a baseline's or a shield's state
        does not carry over from the last one)."""
        return self._start()

    def end_episode(self) -> None:
        """Called once an episode ends (a shield records the share of decisions it took)."""
        if self._finish is not None:
            self._finish()


def _baseline_env_config(env_config: Mapping[str, Any] | None, actions: str) -> dict[str, Any]:
    """The env config a scripted baseline acts through, by ``actions`` (:data:`SCRIPTED_ACTIONS`)."""
    if actions not in SCRIPTED_ACTIONS:
        raise _core.invalid_value("actions", repr(actions), ", ".join(SCRIPTED_ACTIONS))
    return scripted_env_config(env_config) if actions == "setpoint" else dict(env_config or {})


def _scripted(p: Policy, env_config: Mapping[str, Any] | None, actions: str, made: Baseline | None = None) -> Resolved:
    """A scripted baseline: ``p`` natively; through the env, the Baseline ``made`` (built from ``p`` on
    the first episode when not given), reset at the start of every episode, acting by ``actions``."""
    held: list[Baseline] = [made] if made is not None else []

    def start() -> Actor:
        if not held:
            held.append(baseline(p.name, **p.params))
        bl = held[0]
        bl.reset()
        return lambda obs, env: bl(env)

    return Resolved("scripted", p.name, _baseline_env_config(env_config, actions), p, made if made is not None else p, start)


def check_policy_name(policy: Any) -> None:
    """Refuses, before anything runs, a policy given by name (the CLI's ``--policy``, a dataset run's
    ``policy``) that is neither a baseline the core knows nor a saved model file that exists."""
    if isinstance(policy, str) and is_model_path(policy):
        path = policy.removeprefix("model:")
        if not os.path.isfile(path):
            raise _core.io_error(path, "no such model file")
        return
    known = _core.policy_names()
    if policy not in known:
        raise _core.unknown_name("policy", str(policy), ", ".join(known) + ", or a saved model MODEL.zip or ensemble ENSEMBLE.json")


def _is_episode_policy(policy: Any) -> bool:
    """An object that runs whole episodes itself: ``start_episode()``, ``end_episode()``, an
    ``env_config`` and a ``name``, called as ``policy(obs, env)`` (a shield is one)."""
    return (callable(getattr(policy, "start_episode", None)) and callable(getattr(policy, "end_episode", None))
            and isinstance(getattr(policy, "env_config", None), Mapping) and isinstance(getattr(policy, "name", None), str))


def resolve_policy(policy: Any, env_config: Mapping[str, Any] | None = None, deterministic: bool = True,
                   trusted: bool = False, *, actions: str = "setpoint") -> Resolved:
    """The :class:`Resolved` form of ``policy`` (module doc). ``env_config`` replaces the env config a
    saved model brings; ``deterministic``: a loaded model's deterministic action; ``trusted``: a
    saved model given by path may be an SB3 zip with pickled statistics, which run code when loaded
    (otherwise only the safe format loads, docs/security.md); ``actions``: how a scripted baseline
    acts through the env (:data:`SCRIPTED_ACTIONS`; other policies act in their own env config's
    space)."""
    if isinstance(policy, Resolved):
        return policy
    if isinstance(policy, str) and not is_model_path(policy):
        policy = Policy(policy)
    if isinstance(policy, Policy):
        return _scripted(policy, env_config, actions)
    if isinstance(policy, Baseline):
        return _scripted(Policy(policy.policy_name, **policy.params), env_config, actions, policy)
    if _is_episode_policy(policy):
        sh = policy

        def start_sh() -> Actor:
            sh.start_episode()
            return sh

        cfg = dict(sh.env_config if env_config is None else env_config)
        return Resolved("episode", sh.name, cfg, None, sh, start_sh, sh.end_episode)
    if is_model_path(policy):
        policy = ModelPolicy.load(os.fspath(policy).removeprefix("model:"), deterministic, trusted)
    elif not isinstance(policy, ModelPolicy) and hasattr(policy, "predict") and not callable(policy):
        policy = ModelPolicy(policy, None, env_config, "model", deterministic)
    if isinstance(policy, ModelPolicy):
        mp = policy
        cfg = dict(mp.env_config if env_config is None else env_config)
        return Resolved("model", mp.name, cfg, None, mp, lambda: (lambda obs, env: mp(obs)))
    if callable(policy):
        fn = policy
        name = f"callable:{getattr(fn, '__name__', 'callable')}"
        return Resolved("callable", name, dict(env_config or {}), None, fn, lambda: (lambda obs, env: fn(obs)))
    raise _core.invalid_value(
        "policy", repr(policy), "a baseline name or object, a saved SB3 model, or a callable obs -> action"
    )
