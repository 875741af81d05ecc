"""Running scenarios with a policy on the own ship."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from . import _core
from .episode import Episode
from .scenarios import ScenarioLike, resolve

__all__ = ["simulate", "simulate_many", "Policy", "policy_names"]


class Policy:
    """A scripted policy by name with parameter overrides, e.g. ``Policy("vo:improved", t_max_s=60)``.

    Names: ``los`` (pure path following), ``vo``, ``sbg``, each optionally with ``:thesis`` or
    ``:improved`` (see :func:`policy_names`).
    """

    def __init__(self, name: str, **params: Any):
        if not isinstance(name, str) or not name:
            raise _core.invalid_value("policy", repr(name), "a policy name")
        self.name = name
        self.params = dict(params)

    def __repr__(self) -> str:
        args = "".join(f", {k}={v!r}" for k, v in self.params.items())
        return f"Policy({self.name!r}{args})"


def policy_names() -> list[str]:
    """The policy names :func:`simulate` accepts."""
    return list(_core.policy_names())


def _as_policy(policy: str | Policy | Any) -> Policy:
    if isinstance(policy, str):
        return Policy(policy)
    if isinstance(policy, Policy):
        return policy
    name = getattr(policy, "policy_name", None)
    params = getattr(policy, "params", None)
    if isinstance(name, str) and isinstance(params, Mapping):
        return Policy(name, **params)
    raise _core.invalid_value("policy", repr(policy), "a name such as 'los', 'vo:thesis', or a Policy")


def simulate(
    scenario: ScenarioLike,
    policy: str | Policy | Any = "los",
    seed: int = 0,
    scoring: Mapping[str, Any] | None = None,
) -> Episode:
    """Runs ``scenario`` with ``policy`` on the own ship until collision, goal or its duration.

    Args:
        scenario: a :class:`~colregs_gym.scenarios.Scenario`, a dict, JSON text, a path to a JSON file,
            or a preset spec (``thesis:head_on``, ``imazu:5``, ``random:42``, ``random``).
        policy: a policy name (``los``, ``vo``, ``vo:improved``, ``sbg``, ...) or a :class:`Policy`.
        seed: the seed for a bare ``random`` spec. The simulation itself is deterministic.
        scoring: overrides of the COLREGs scoring constants (``the scoring reference``), e.g.
            ``{"ranges": {"r_pref_m": 250}}``.

    Returns:
        An :class:`~colregs_gym.episode.Episode` with numpy arrays and its COLREGs report in
        ``episode.colregs``.
    """
    sc = resolve(scenario, seed)
    pol = _as_policy(policy)
    d = _core.simulate(sc._data, pol.name, pol.params or None, scoring or None)
    return Episode._from_core(sc, d)


def simulate_many(
    scenarios: Sequence[ScenarioLike],
    policy: str | Policy | Any = "los",
    threads: int = 0,
    scoring: Mapping[str, Any] | None = None,
) -> list[Episode]:
    """Runs every scenario with ``policy`` in parallel across cores (the GIL is released) and returns
    the episodes in input order. ``threads=0`` uses every core; the results do not depend on it and are
    bit-identical to calling :func:`simulate` one by one."""
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
        raise _core.invalid_value("threads", repr(threads), "an integer >= 0")
    scs = [resolve(s) for s in scenarios]
    pol = _as_policy(policy)
    dicts = _core.simulate_many([s._data for s in scs], pol.name, pol.params or None, threads, scoring or None)
    return [Episode._from_core(s, d) for s, d in zip(scs, dicts, strict=True)]
