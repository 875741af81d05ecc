"""Per-episode metrics used by the benchmark and the dataset generator."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .episode import Episode
from .rules import R_COL_M, R_MIN_M, RULES

__all__ = ["episode_metrics", "validation_row", "inside_rcol_rate", "bottleneck", "score_losses", "RULES", "R_COL_M",
           "ROUTE_RETURN_S"]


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


#: Two rule scores this close count as a tie in :func:`bottleneck`.
_TIE = 1e-12



def bottleneck(report: Mapping[str, Any] | None, r_col_m: float = R_COL_M) -> dict[str, Any]:
    """What set an episode's overall COLREGs score (the minimum of every pair's applicable rule
    scores, 0 on hull contact; reference §7).

    Returns ``{"bottleneck": label, "kind": ..., "pair": index or None, "r_maneuver_m": ..., "r_cpa_m": ...,
    "conflict": bool}``: ``kind`` is ``"stand-on"`` or ``"give-way"`` (that pair's role), ``"contact"``
    (hull contact or a pass inside R_col) or the label itself (``"none"``, ``""``); the two ranges
    of that pair (NaN where there is none), and ``conflict``:
    that pair is a stand-on pair whose first manoeuvre after its ``t_detect`` came while the own
    ship was giving way to another target (inside a give-way pair's ``[t_detect, t_cpa]``), and it
    did not pass inside R_col (a pass inside R_col loses its points to the pass). The reference
    counts that manoeuvre against the stand-on pair whatever target it was for.
    ``label`` is

    * ``"contact"`` for hull contact (the report zeroes every score);
    * ``"inside R_col"`` when a lowest pair passed inside ``r_col_m`` (the report zeroes its scores,
      reference §2; give the scoring config's R_col if it is not the reference's 30 m);
    * ``"<situation> <rules>"``: the lowest pair's situation and every one of its rules at the
      minimum, joined by ``/`` (``"CR-SO S15/S17"``: a stand-on crossing's S15 is its S17);
    * ``"none"`` when nothing is lost (no rule applies, or every one scores 1);
    * ``""`` without a report.

    Of pairs that tie at the minimum, one inside R_col is named first, then the first in target order.
    """
    out: dict[str, Any] = {"bottleneck": "", "kind": "", "pair": None, "r_maneuver_m": math.nan, "r_cpa_m": math.nan,
                           "conflict": False}
    if report is None:
        return out
    pairs = report.get("pairs", [])
    if report.get("collision"):
        out.update(bottleneck="contact", kind="contact")
        return out

    def lowest(p: Mapping[str, Any]) -> float:
        return min((float(v) for r in RULES if (v := p.get("scores", {}).get(r)) is not None), default=math.inf)

    def inside(p: Mapping[str, Any]) -> bool:
        return float(p["r_cpa_m"]) < r_col_m and all(p["scores"].get(r) in (None, 0.0) for r in RULES)

    low = min((lowest(p) for p in pairs), default=math.inf)
    if low >= 1.0:
        out.update(bottleneck="none", kind="none")
        return out
    at_min = [i for i, p in enumerate(pairs) if lowest(p) <= low + _TIE]
    at = next((i for i in at_min if low == 0.0 and inside(pairs[i])), at_min[0])
    p = pairs[at]
    r_man = p.get("r_maneuver_m")
    out.update(pair=at, r_maneuver_m=math.nan if r_man is None else float(r_man), r_cpa_m=float(p["r_cpa_m"]))
    t_man = p.get("t_maneuver_s")
    # A pair that passed inside R_col lost its points to the pass (the report zeroes its scores,
    # reference §2), not to the timing of a manoeuvre: never a role conflict.
    out["conflict"] = not (low == 0.0 and inside(p)) and p.get("role") == "stand-on" and t_man is not None and any(
        q.get("role") == "give-way" and q.get("t_detect_s") is not None and q["t_detect_s"] <= t_man <= q["t_cpa_s"]
        for q in pairs
    )
    if low == 0.0 and inside(p):
        out.update(bottleneck="inside R_col", kind="contact")
    else:
        tied = [r for r in RULES if p["scores"].get(r) is not None and p["scores"][r] <= low + _TIE]
        out.update(bottleneck=f"{p['situation']} {'/'.join(tied)}", kind=p["role"])
    return out


def score_losses(rows: list[dict[str, Any]], keys: Sequence[str] = ("suite", "method")) -> list[dict[str, Any]]:
    """Where the COLREGs points of a set of episodes go: for each group of ``rows``
    (:func:`episode_metrics` each, grouped by ``keys``) and each :func:`bottleneck` label, the
    episodes it set the score of, their share, the points lost to it per episode of the group
    (``Σ (1 − overall) / n``: over the labels these add up to 1 − the group's mean overall score),
    the part of those points lost in a role ``conflict`` (a stand-on pair charged for a manoeuvre
    made while giving way to another target), and the bottleneck pair's median manoeuvre range and
    closest range. Episodes without a score
    (NaN overall) are left out. Groups in the order they first appear, in each the labels by points
    lost."""
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for r in rows:
        if not math.isnan(r["overall"]):
            groups.setdefault(tuple(r[k] for k in keys), []).append(r)
    out = []
    for g, rs in groups.items():
        n = len(rs)
        labels: dict[str, list[dict[str, Any]]] = {}
        for r in rs:
            labels.setdefault(r["bottleneck"], []).append(r)
        part = []
        for label, ls in labels.items():
            man = [x["bottleneck_r_maneuver_m"] for x in ls if not math.isnan(x["bottleneck_r_maneuver_m"])]
            cpa = [x["bottleneck_r_cpa_m"] for x in ls if not math.isnan(x["bottleneck_r_cpa_m"])]
            part.append({
                **dict(zip(keys, g, strict=True)),
                "bottleneck": label,
                "kind": ls[0]["bottleneck_kind"],
                "episodes": len(ls),
                "share": len(ls) / n,
                "points_lost": float(sum(1.0 - x["overall"] for x in ls) / n),
                "points_lost_in_conflict": float(sum(1.0 - x["overall"] for x in ls if x["conflict"]) / n),
                "r_maneuver_median_m": float(np.median(man)) if man else math.nan,
                "r_cpa_median_m": float(np.median(cpa)) if cpa else math.nan,
            })
        out += sorted(part, key=lambda x: (-x["points_lost"], x["bottleneck"]))
    return out


def rule18_give_way(report: Mapping[str, Any] | None) -> tuple[int, int]:
    """``(required, kept_clear)``: the pairs of a COLREGs report where Rule 18 made the own ship give
    way (``responsibility`` ``R18(a)`` or ``R18(d)``), and those of them where it manoeuvred
    (a ``t_maneuver_s``) and passed at ``R_min`` or more (the pair's ``R_min``: the default scaled by
    its ``range_scale``)."""
    if report is None:
        return (0, 0)
    required = kept = 0
    for p in report.get("pairs", []):
        if p.get("role") != "give-way" or p.get("responsibility") not in ("R18(a)", "R18(d)"):
            continue
        required += 1
        r_min = R_MIN_M * float(p.get("range_scale", 1.0))
        if p.get("t_maneuver_s") is not None and float(p["r_cpa_m"]) >= r_min:
            kept += 1
    return (required, kept)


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
    * ``rule18_required``, ``rule18_kept_clear``: :func:`rule18_give_way` of the report.
    * ``bottleneck``, ``bottleneck_kind``, ``conflict``, ``bottleneck_r_maneuver_m``,
      ``bottleneck_r_cpa_m``: what set ``overall`` (:func:`bottleneck`).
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
    m["rule18_required"], m["rule18_kept_clear"] = rule18_give_way(rep)
    b = bottleneck(rep)
    m["bottleneck"] = b["bottleneck"]
    m["bottleneck_kind"] = b["kind"]
    m["conflict"] = b["conflict"]
    m["bottleneck_r_maneuver_m"] = b["r_maneuver_m"]
    m["bottleneck_r_cpa_m"] = b["r_cpa_m"]
    return m


def inside_rcol_rate(ms: list[dict[str, Any]], r_col_m: float = R_COL_M) -> float:
    """The share of episodes (:func:`episode_metrics` each) with a pass inside R_col or contact."""
    return float(np.mean([bool(m["collision"]) or float(m["min_range_m"]) < r_col_m for m in ms]))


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
