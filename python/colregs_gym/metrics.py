"""Per-episode metrics used by the benchmark and the dataset generator."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .episode import Episode

__all__ = ["episode_metrics", "RULES"]

#: The COLREGs scores reported per rule, in table order.
RULES = ("S8", "S13", "S14", "S15", "S16", "S17")


def episode_metrics(ep: Episode) -> dict[str, Any]:
    """Outcome and quality figures of one episode.

    * ``collision``: hull contact; ``goal``: reached the last waypoint.
    * ``min_range_m``: smallest centre distance to any target (inf without targets).
    * ``max_cross_track_m`` / ``mean_abs_cross_track_m``: deviation from the nominal path.
    * ``time_to_goal_s``: time of the last sample if the goal was reached, else NaN.
    * ``effort``: ∫ (|Fx|/Fx_max + |Fy|/Fy_max) dt [s], control effort normalised by the force limits
      (``Episode.effort_s``, from the core).
    * ``wiggles``: heading reversals (from the COLREGs report when present).
    * ``overall`` and ``S8`` ... ``S17``: the episode's COLREGs scores (min over pairs), when reported.
    """
    # The core integrates the effort over every simulation step (NaN for an episode file without it).
    effort = float(ep.effort_s) if ep.effort_s is not None else math.nan
    mr = ep.min_range
    m: dict[str, Any] = {
        "scenario": ep.scenario.name,
        "policy": ep.policy,
        "collision": bool(ep.collision),
        "goal": ep.outcome == "goal",
        "outcome": ep.outcome,
        "min_range_m": float(mr.min()) if mr.size else math.inf,
        "max_cross_track_m": float(np.max(np.abs(ep.cross_track))),
        "mean_abs_cross_track_m": float(np.mean(np.abs(ep.cross_track))),
        "time_to_goal_s": float(ep.t[-1]) if ep.outcome == "goal" else math.nan,
        "duration_s": float(ep.t[-1]),
        "effort": effort,
    }
    rep = ep.colregs
    if rep is not None:
        m["overall"] = float(rep["overall"])
        m["wiggles"] = int(rep.get("wiggles", 0))
        for r in RULES:
            stats = rep.get("rules", {}).get(r)
            m[r] = float(stats["min"]) if stats is not None else math.nan
    else:
        m["overall"] = math.nan
        m["wiggles"] = -1
        for r in RULES:
            m[r] = math.nan
    return m
