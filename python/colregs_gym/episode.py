"""The recorded result of :func:`colregs_gym.simulate`."""

from __future__ import annotations

import json
import os
from dataclasses import MISSING, dataclass, field, fields
from typing import Any

import numpy as np

from .scenarios import Scenario

__all__ = ["Episode", "ARRAYS"]


#: The per-sample arrays of the record (the :class:`Episode` fields with one row per simulation step).
ARRAYS = ("t", "own", "targets", "tau", "setpoint", "cross_track", "progress")


@dataclass(frozen=True, eq=False)
class Episode:
    """One episode, sampled every ``dt`` seconds (``n`` samples, ``k`` targets).

    Attributes:
        t: ``(n,)`` time [s].
        own: ``(n, 6)`` own-ship state ``[x, y, psi, u, v, r]`` (NED [m], heading [rad], body
            velocities [m/s, m/s, rad/s]).
        targets: ``(k, n, 6)`` target states.
        tau: ``(n, 3)`` own-ship force vector ``[Fx, Fy, l_r Fy]`` applied from each sample to the next.
        setpoint: ``(n, 2)`` own-ship set-points ``[u_d, psi_d]``.
        cross_track: ``(n,)`` cross-track error to the nominal path [m].
        progress: ``(n,)`` distance travelled along the nominal path [m].
        collision: whether the own ship touched a target (hull contact).
        contact: ``{"step", "t", "target"}`` of the first contact, or None.
        outcome: ``"collision"``, ``"grounding"``, ``"goal"`` or ``"time_limit"``.
        grounding: whether the own ship's hull touched land (a scenario obstacle); it ends the
            episode (``outcome == "grounding"``, unless a collision came on the same step).
        grounding_contact: ``{"step", "t", "obstacle"}`` of the first contact with land, or None.
        colregs: the COLREGs compliance report, or None when it was not computed.
        effort_s: the control effort ``∫ (|Fx|/Fx_max + |Fy|/Fy_max) dt`` [s] integrated over every
            simulation step by the core (None only for an episode loaded from an older file).
        goal_distance_m: the own ship's distance to its last waypoint when it first reached the goal
            (LOS finished: inside the acceptance radius, or past the last waypoint's normal) [m];
            None when the goal was not reached. :attr:`arrived` compares it with the radius.
        target_estimates: ``(n, k, 4)`` the own ship's estimate of each target ``[north, east,
            v_north, v_east]`` ([m], [m/s]) from its sensors: the confirmed track that AIS names as
            the target, NaN where it has none; None under perfect sensing (the scenario's
            ``sensors``).
        target_covariances: ``(n, k, 4, 4)`` their covariances, NaN where a target has no track;
            None under perfect sensing.
    """

    scenario: Scenario
    policy: str
    dt: float
    t: np.ndarray
    own: np.ndarray
    targets: np.ndarray
    tau: np.ndarray
    setpoint: np.ndarray
    cross_track: np.ndarray
    progress: np.ndarray
    collision: bool
    contact: dict | None
    outcome: str
    colregs: dict | None = field(default=None)
    effort_s: float | None = field(default=None)
    goal_distance_m: float | None = field(default=None)
    grounding: bool = field(default=False)
    grounding_contact: dict | None = field(default=None)
    target_estimates: np.ndarray | None = field(default=None)
    target_covariances: np.ndarray | None = field(default=None)

    @classmethod
    def _from_core(cls, scenario: Scenario, d: dict) -> Episode:
        """The episode of the core's record dict (``simulate``'s, the env's ``history``): every field
        without a default must be in it."""
        kw: dict[str, Any] = {}
        for f in fields(cls):
            if f.name == "scenario":
                continue
            kw[f.name] = d[f.name] if f.default is MISSING else d.get(f.name, f.default)
        kw["collision"] = bool(kw["collision"])
        kw["grounding"] = bool(kw["grounding"])
        return cls(scenario=scenario, **kw)

    @property
    def arrived(self) -> bool:
        """Whether the own ship reached its goal *inside* the LOS acceptance radius (not only past the
        last waypoint's normal, which also ends path following)."""
        if self.goal_distance_m is None:
            return False
        radius = float(self.scenario.data["los"]["acceptance_radius_m"])
        return bool(self.goal_distance_m <= radius + 1e-9)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def min_range(self) -> np.ndarray:
        """``(k,)`` minimum centre-to-centre distance to each target over the episode [m]."""
        if self.targets.shape[0] == 0:
            return np.zeros(0)
        d = np.linalg.norm(self.targets[:, :, :2] - self.own[None, :, :2], axis=2)
        return d.min(axis=1)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (arrays as nested lists), its keys the fields in order."""
        out: dict[str, Any] = {}
        for f in fields(self):
            v = getattr(self, f.name)
            out[f.name] = self.scenario.data if f.name == "scenario" else v.tolist() if isinstance(v, np.ndarray) else v
        return out

    def to_json(self) -> str:
        return json.dumps(self.to_dict())

    def save(self, path: str | os.PathLike) -> None:
        """Writes :meth:`to_json` to ``path``."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.to_json())

    def summary(self) -> str:
        mr = ", ".join(f"{x:.1f}" for x in self.min_range)
        return (
            f"{self.scenario.name} [{self.policy}]: {self.outcome} after {self.t[-1]:.1f} s, "
            f"collision={self.collision}, min range to targets [m]: [{mr}]"
        )

    def __repr__(self) -> str:
        return f"Episode({self.summary()})"
