"""Per-episode metrics used by the benchmark and the dataset generator."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .episode import Episode

__all__ = ["episode_metrics", "validation_row", "RULES", "ROUTE_RETURN_S"]

#: The COLREGs scores reported per rule, in table order.
RULES = ("S8", "S13", "S14", "S15", "S16", "S17")

#: How long after the last target is past and clear the route-keeping figure
#: ``cross_track_after_clear_m`` is read [s].
ROUTE_RETURN_S = 60.0


def _cross_track_after_clear(ep: Episode) -> float:
    """|cross-track| :data:`ROUTE_RETURN_S` after the last engaged target was past and clear (the
    encounter tracker's ``t_clear_s`` in the report). NaN when no target was engaged, when one never
    came past and clear, or when the record ended before that time without reaching the goal (an
    episode that arrived earlier is read at its last sample)."""
    rep = ep.colregs
    if rep is None or not len(ep):
        return math.nan
    engaged = [p for p in rep.get("pairs", []) if p.get("t_detect_s") is not None]
    if not engaged or any(p.get("t_clear_s") is None for p in engaged):
        return math.nan
    t = max(float(p["t_clear_s"]) for p in engaged) + ROUTE_RETURN_S
    if t > ep.t[-1]:
        if ep.outcome != "goal":
            return math.nan
        t = float(ep.t[-1])
    k = min(int(np.searchsorted(ep.t, t - 1e-9)), len(ep) - 1)
    return float(abs(ep.cross_track[k]))


def episode_metrics(ep: Episode) -> dict[str, Any]:
    """Outcome and quality figures of one episode.

    * ``collision``: hull contact; ``grounding``: hull contact with land; ``goal``: reached the last waypoint (LOS finished: inside the
      acceptance radius or past the last waypoint's normal); ``arrived``: reached it inside the
      acceptance radius (:attr:`Episode.arrived`).
    * ``min_range_m``: smallest centre distance to any target (inf without targets).
    * ``max_cross_track_m`` / ``mean_abs_cross_track_m``: deviation from the nominal path;
      ``cross_track_after_clear_m``: |cross-track| 60 s after the last engaged target is past and
      clear (NaN when that does not happen in the episode).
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
        "grounding": bool(ep.grounding),
        "goal": ep.outcome == "goal",
        "arrived": ep.arrived,
        "outcome": ep.outcome,
        "min_range_m": float(mr.min()) if mr.size else math.inf,
        "max_cross_track_m": float(np.max(np.abs(ep.cross_track))),
        "mean_abs_cross_track_m": float(np.mean(np.abs(ep.cross_track))),
        "cross_track_after_clear_m": _cross_track_after_clear(ep),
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


def validation_row(ms: list[dict[str, Any]]) -> dict[str, float]:
    """The figures of a set of episodes (:func:`episode_metrics` each) that ``training/train.py``
    writes to its ``eval.csv`` and selects a checkpoint by: the collision, goal and arrival rates,
    the mean COLREGs overall score, the median closest range and largest |cross-track|, and the
    mean control effort."""
    return {
        "collision_rate": float(np.mean([m["collision"] for m in ms])),
        "goal_rate": float(np.mean([m["goal"] for m in ms])),
        "arrival_rate": float(np.mean([m["arrived"] for m in ms])),
        "colregs_overall": float(np.mean([m["overall"] for m in ms])),
        "min_range_median_m": float(np.median([m["min_range_m"] for m in ms])),
        "max_cross_track_median_m": float(np.median([m["max_cross_track_m"] for m in ms])),
        "effort_mean_s": float(np.mean([m["effort"] for m in ms])),
    }
