"""The runs of the thesis reproduction: its situations and methods, the ablation variants, and the
traced and reference simulations every measurement starts from (:mod:`.measure`, :mod:`.figures`).

Nothing is simulated in Python: every run is the Rust core's (:func:`colregs_gym._core.simulate_traced`,
:func:`colregs_gym.simulate_many`), scored with the core's default scoring config.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from colregs_gym import _core
from colregs_gym.episode import Episode
from colregs_gym.scenarios import Scenario, ScenarioLike
from colregs_gym.sim import simulate_many

__all__ = [
    "SITUATIONS",
    "CHAPTER6",
    "METHODS",
    "SBG_INNER_M",
    "SBG_OUTER_M",
    "SBG_IMPROVED_OUTER_M",
    "SBG_IMPROVED_NET_M",
    "SBG_ABLATION",
    "VO_ABLATION",
    "Run",
    "policy_for",
    "run_traced",
    "reference_run",
    "goal_time",
]

#: The five thesis situations, in the order of the thesis's figures (crossing from the left last:
#: the thesis discusses it in Chapter 7 but shows no figure of it).
SITUATIONS = ("head_on", "overtaking", "crossing_right", "crossing_left", "combined")
#: The situations of the thesis's Chapter 6 figures.
CHAPTER6 = ("head_on", "overtaking", "crossing_right", "combined")
#: Pure path following, the thesis's two methods, and their Chapter 9 ("improved") presets.
METHODS = ("los", "vo:thesis", "sbg:thesis", "vo:improved", "sbg:improved")

# SBG's safety radii: parameters of the SBG pilot presets (baselines/src/sbg.rs), read from them.
_SBG_THESIS = _core.PilotCore("sbg:thesis").params()
_SBG_IMPROVED = _core.PilotCore("sbg:improved").params()
SBG_INNER_M: float = _SBG_THESIS["inner_radius_m"]  #: SBG's inner safety radius in the thesis (§4) [m]
SBG_OUTER_M: float = _SBG_THESIS["outer_radius_m"]  #: SBG's outer safety radius in the thesis (§4) [m]
SBG_IMPROVED_OUTER_M: float = _SBG_IMPROVED["outer_radius_m"]  #: ``sbg:improved``'s re-tuned outer radius [m]
SBG_IMPROVED_NET_M: float = _SBG_IMPROVED["net_radius_m"]  #: ``sbg:improved``'s stand-on net radius [m]

_RADII = {"outer_radius_m": SBG_IMPROVED_OUTER_M, "net_radius_m": SBG_IMPROVED_NET_M}

#: SBG ablation: label -> (policy, parameter overrides). ``radii`` is the improved preset's re-tuned
#: outer/net radii; ``merge`` and ``net`` are its two Chapter 9 features.
SBG_ABLATION: dict[str, tuple[str, dict[str, Any]]] = {
    "sbg:thesis": ("sbg:thesis", {}),
    "sbg:thesis+merge": ("sbg:thesis", {"merge_obstacles": True}),
    "sbg:thesis+net": ("sbg:thesis", {"stand_on_net": True}),
    "sbg:thesis+radii": ("sbg:thesis", dict(_RADII)),
    "sbg:thesis+radii+merge": ("sbg:thesis", {**_RADII, "merge_obstacles": True}),
    "sbg:thesis+radii+net": ("sbg:thesis", {**_RADII, "stand_on_net": True}),
    "sbg:improved": ("sbg:improved", {}),
}
#: VO ablation: the improved preset is the thesis preset with the two-angle classifier and Rule 17
#: stand-on behaviour.
VO_ABLATION: dict[str, tuple[str, dict[str, Any]]] = {
    "vo:thesis": ("vo:thesis", {}),
    "vo:thesis+two_angle": ("vo:thesis", {"classifier": "two_angle"}),
    "vo:thesis+stand_on": ("vo:thesis", {"stand_on": True}),
    "vo:improved": ("vo:improved", {}),
}


@dataclass
class Run:
    """One traced run: the episode and the pilot's debug state every ``trace_every`` samples."""

    situation: str
    label: str
    episode: Episode
    trace: list[tuple[float, dict]] = field(default_factory=list)


def policy_for(label: str) -> tuple[str, dict[str, Any]]:
    """``(policy name, parameter overrides)`` of a method label (a policy name or an ablation label)."""
    if label in SBG_ABLATION:
        return SBG_ABLATION[label]
    if label in VO_ABLATION:
        return VO_ABLATION[label]
    return label, {}


def run_traced(scenario: Scenario, label: str, trace_every: int = 10, situation: str = "") -> Run:
    """Runs ``scenario`` with the method ``label`` (a policy name, or a key of :data:`SBG_ABLATION` /
    :data:`VO_ABLATION`), recording the pilot's debug state every ``trace_every`` samples."""
    name, params = policy_for(label)
    d, trace = _core.simulate_traced(scenario._data, name, params or None, trace_every)
    ep = Episode._from_core(scenario, d)
    return Run(situation or scenario.name, label, ep, trace)


def _los_without_targets(scenario: Scenario, stop_at_goal: bool, duration_s: float | None = None) -> Episode:
    d = scenario.data
    d["targets"] = []
    d["stop_at_goal"] = stop_at_goal
    if duration_s is not None:
        d["duration_s"] = float(duration_s)
    runs: list[ScenarioLike] = [Scenario(d)]
    return simulate_many(runs, "los", threads=1)[0]


def reference_run(scenario: Scenario, duration_s: float | None = None) -> Episode:
    """Pure path following of ``scenario`` with its targets removed, not stopped at the goal (LOS keeps
    the last leg's course beyond the last waypoint), for ``duration_s`` (default the scenario's).

    With the targets present ``los`` is the same run until its first contact (the targets do not act
    on the own ship), so this is the thesis's "pure path following, with no regards to any obstacles"
    extended past the collision."""
    return _los_without_targets(scenario, stop_at_goal=False, duration_s=duration_s)


def goal_time(scenario: Scenario) -> float | None:
    """When pure path following without targets reaches the last waypoint [s] (None if it does not)."""
    ep = _los_without_targets(scenario, stop_at_goal=True)
    return float(ep.t[-1]) if ep.outcome == "goal" else None
