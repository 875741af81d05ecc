"""Reproduction of the thesis's Chapter 6 (VO and SBG collision avoidance), claim by claim.

``python -m colregs_gym.experiments.thesis --out DIR`` runs the five thesis situations
(:func:`colregs_gym.scenarios.thesis`) with ``los``, ``vo:thesis``, ``sbg:thesis``, ``vo:improved`` and
``sbg:improved``, the 22 Imazu cases with the same methods, and two ablations (which part of each
``improved`` preset does what), and writes to ``DIR``:

* ``results.json`` and ``results.md``: the per-scenario table, the Imazu table, the ablations and the
  evidence for each claim of the thesis's Chapters 6-8 (:data:`DEFINITIONS` says how every column is
  measured);
* the figures matching the thesis's Figures 6.1-6.13 (:data:`FIGURES` lists them), plus the same
  plots for the improved presets and the crossing from the left, an overview grid, the combined
  time series on one page, and the Imazu overlapping-radii cases.

Everything here is measured from the recorded arrays of :class:`colregs_gym.Episode` (and the pilots'
debug traces for drawing the VO cones and SBG circles); nothing is simulated in Python. Frame: NED,
``x`` north, ``y`` east, headings clockwise from north; plots put east on the horizontal axis.
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
import sys
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Optional, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402  (a matplotlib dependency)

from .. import _core, scenarios  # noqa: E402
from ..episode import Episode  # noqa: E402
from ..plots import METHOD_COLOURS, TARGET_COLOURS  # noqa: E402
from ..scenarios import Scenario  # noqa: E402
from ..sim import Policy, simulate_many  # noqa: E402

__all__ = [
    "SITUATIONS",
    "CHAPTER6",
    "METHODS",
    "SBG_ABLATION",
    "VO_ABLATION",
    "DEFINITIONS",
    "FIGURES",
    "Run",
    "run_traced",
    "reference_run",
    "closest_approach",
    "relative_bearing_deg",
    "passing_side",
    "crossing_order",
    "reversals",
    "first_manoeuvre",
    "tau_stats",
    "scenario_row",
    "imazu_rows",
    "run_experiment",
    "render_markdown",
    "main",
]

#: The five thesis situations, in the order of the thesis's figures (crossing from the left last:
#: the thesis discusses it in Chapter 7 but shows no figure of it).
SITUATIONS = ("head_on", "overtaking", "crossing_right", "crossing_left", "combined")
#: The situations of the thesis's Chapter 6 figures.
CHAPTER6 = ("head_on", "overtaking", "crossing_right", "combined")
#: Pure path following, the thesis's two methods, and their Chapter 9 ("improved") presets.
METHODS = ("los", "vo:thesis", "sbg:thesis", "vo:improved", "sbg:improved")

#: SBG ablation: label -> (policy, parameter overrides). ``radii`` is the improved preset's re-tuned
#: outer/net radii (100 m / 80 m); ``merge`` and ``net`` are its two Chapter 9 features.
SBG_ABLATION: dict[str, tuple[str, dict[str, Any]]] = {
    "sbg:thesis": ("sbg:thesis", {}),
    "sbg:thesis+merge": ("sbg:thesis", {"merge_obstacles": True}),
    "sbg:thesis+net": ("sbg:thesis", {"stand_on_net": True}),
    "sbg:thesis+radii": ("sbg:thesis", {"outer_radius_m": 100.0, "net_radius_m": 80.0}),
    "sbg:thesis+radii+merge": ("sbg:thesis", {"outer_radius_m": 100.0, "net_radius_m": 80.0, "merge_obstacles": True}),
    "sbg:thesis+radii+net": ("sbg:thesis", {"outer_radius_m": 100.0, "net_radius_m": 80.0, "stand_on_net": True}),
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

# Measurement constants (see DEFINITIONS).
DEAD_AHEAD_DEG = 1.0  # passing side "ahead" within this relative bearing [deg]
REVERSAL_DEG = 2.0  # hysteresis of a heading reversal [deg]
SPEED_REVERSAL_MPS = 0.05  # hysteresis of a speed reversal [m/s]
MANOEUVRE_DEG = 3.0  # first manoeuvre: heading change [deg] (scoring reference, t_maneuver)
MANOEUVRE_MPS = 1.0  # ... or speed change [m/s]
TURN_RATE_DEG_S = 1.0  # a turn: |r| at least this [deg/s] ...
TURN_GAP_S = 1.0  # ... merging gaps shorter than this [s] ...
TURN_MIN_DEG = 2.0  # ... and changing the heading by at least this [deg]
STRAIGHT_RATE_DEG_S = 0.5  # straight running: |r| below this [deg/s]
PEAK_LEVEL = 0.5  # a tau peak: |F_y| at least this fraction of its limit
SATURATED = 0.99  # saturated: |F_y| at least this fraction of its limit
FX_ON = 0.95  # surge force below this fraction of its forward limit: the speed controller eases off
SLOW_MPS = 0.2  # slowed down: speed over ground this far below the initial speed [m/s]
ON_PATH_M = 2.0  # back on the path: |cross-track error| at most this [m] from then on
ON_HEADING_DEG = 2.0  # heading settled: |psi - path bearing| at most this [deg] from then on
SBG_INNER_M = 20.0  # SBG's inner safety radius in the thesis (§4) [m]
SBG_OUTER_M = 70.0  # SBG's outer safety radius in the thesis (§4) [m]

#: How each column of the tables is measured (also written into results.json).
DEFINITIONS = {
    "d_min_m": "minimum centre-to-centre distance to each target over the run [m]",
    "t_cpa_s": "time of that minimum [s]",
    "side": "side of the own ship the target is on at that minimum: relative bearing "
    "beta = bearing(own->target) - psi_own, wrapped to (-180, 180]; port if beta < -1 deg, starboard if beta > 1 deg, else ahead (P/S/A in the table)",
    "crossing": "crossings (the scoring report classifies the pair CR-GW or CR-SO): where the own ship first "
    "crosses the target's straight track, 'ahead' if it is then in front of the target along the "
    "target's course, 'astern' if behind; '-' if it never crosses",
    "t_goal_s": "time the own ship reaches its last waypoint (the run stops there) [s]; '-' if it does not",
    "delay_s": "t_goal minus the same for pure path following with the targets removed [s]",
    "reversals": f"heading reversals: turning points of the unwrapped heading confirmed by a {REVERSAL_DEG} deg "
    "hysteresis (the scoring reference's detector, every swing counted)",
    "wiggles": "the COLREGs report's Rule 8(b) wiggle count: reversals of the course over ground with a swing "
    "in (2, 30) deg",
    "turns": f"heading steps: maximal runs of |r| >= {TURN_RATE_DEG_S} deg/s (gaps < {TURN_GAP_S} s merged) that "
    f"change the heading by >= {TURN_MIN_DEG} deg",
    "straight": f"fraction of the run with |r| < {STRAIGHT_RATE_DEG_S} deg/s",
    "t_manoeuvre_s": f"first own-ship manoeuvre from t = 0: first sample with |psi - psi(0)| >= {MANOEUVRE_DEG} deg "
    f"or |U - U(0)| >= {MANOEUVRE_MPS} m/s (U speed over ground), the scoring reference's t_maneuver",
    "r_manoeuvre_m": "distance to the nearest target at t_manoeuvre [m]",
    "int_fx": "integral of |F_x| / F_x,lim dt over the run [s], F_x,lim = 13100 N forward, 6550 N astern "
    "(the limit on the force's side)",
    "int_fy": "integral of |F_y| / 645 N dt over the run [s] (the yaw moment is l_r F_y, so its integral "
    "normalised by l_r * 645 N is the same number)",
    "fy_peaks": f"number of maximal runs with |F_y| >= {PEAK_LEVEL} * 645 N",
    "fy_sat_s": f"time with |F_y| >= {SATURATED} * 645 N (the yaw actuator saturated) [s]",
    "fx_off_s": f"time with F_x < {FX_ON} * 13100 N [s] (the 10 m/s set-point is above the 9.67 m/s top speed, so "
    "F_x sits at its limit whenever the pilot asks for the cruise speed)",
    "dpsi_deg": "the COLREGs report's largest course change relative to the course at detection, up to the "
    "closest approach [deg] (dpsi_port_deg, dpsi_starboard_deg: the largest to each side)",
    "r_max_deg_s": "largest |yaw rate| [deg/s]",
    "psi_d_jump_deg": "largest change of the heading set-point from one sample to the next [deg]",
    "t_slow_s": f"time with the speed over ground more than {SLOW_MPS} m/s below the initial speed [s]",
    "max_xte_m": "largest |cross-track error| to the nominal path [m]",
    "t_on_path_s": f"time from which |cross-track error| stays <= {ON_PATH_M} m to the end of the run [s]",
    "t_on_heading_s": f"time from which |psi - path bearing| stays <= {ON_HEADING_DEG} deg [s]",
    "speed_reversals": f"reversals of the speed over ground with a {SPEED_REVERSAL_MPS} m/s hysteresis",
    "u_min_mps": "lowest speed over ground [m/s]",
    "overall": "the COLREGs report's overall score (min over the applicable rule scores of all pairs, 0 on "
    "collision)",
}

#: Output figures: file name -> what it shows (the thesis figure it corresponds to).
FIGURES = {
    "fig6_01_head_on_vo.png": "Fig. 6.1: head-on with VO (vo:thesis)",
    "fig6_02_overtaking_vo.png": "Fig. 6.2: overtaking with VO",
    "fig6_03_crossing_right_vo.png": "Fig. 6.3: crossing (from the right) with VO",
    "fig6_04_head_on_sbg.png": "Fig. 6.4: head-on with SBG (sbg:thesis)",
    "fig6_05_overtaking_sbg.png": "Fig. 6.5: overtaking with SBG",
    "fig6_06_crossing_right_sbg.png": "Fig. 6.6: crossing (from the right) with SBG",
    "fig6_07_combined_sbg.png": "Fig. 6.7: combined situation with SBG",
    "fig6_08_combined_vo.png": "Fig. 6.8: combined situation with VO",
    "fig6_09_combined_positions.png": "Fig. 6.9: own-ship positions in the combined situation",
    "fig6_10_combined_position_difference.png": "Fig. 6.10: ||p_method(t) - p_ref(t)||, p_ref = path following "
    "without targets",
    "fig6_11_combined_speed.png": "Fig. 6.11: speed in the combined situation",
    "fig6_12_combined_heading.png": "Fig. 6.12: heading in the combined situation",
    "fig6_13_combined_tau.png": "Fig. 6.13: control forces tau in the combined situation",
    "overview.png": "every situation with the four avoiding presets (tracks and snapshots)",
    "combined_timeseries.png": "Figs. 6.10-6.13 on one page, all presets",
    "imazu_overlap.png": "Imazu multi-target cases where sbg:thesis is hit, with the outer circles at contact",
    "imazu_min_distance.png": "minimum distance per Imazu case and method",
    "traj_<situation>_<method>.png": "the same trajectory figure for every situation and avoiding method",
}

_THESIS_FIG = {
    ("head_on", "vo:thesis"): "fig6_01_head_on_vo.png",
    ("overtaking", "vo:thesis"): "fig6_02_overtaking_vo.png",
    ("crossing_right", "vo:thesis"): "fig6_03_crossing_right_vo.png",
    ("head_on", "sbg:thesis"): "fig6_04_head_on_sbg.png",
    ("overtaking", "sbg:thesis"): "fig6_05_overtaking_sbg.png",
    ("crossing_right", "sbg:thesis"): "fig6_06_crossing_right_sbg.png",
    ("combined", "sbg:thesis"): "fig6_07_combined_sbg.png",
    ("combined", "vo:thesis"): "fig6_08_combined_vo.png",
}


# --------------------------------------------------------------------------------------------------
# Runs


@dataclass
class Run:
    """One traced run: the episode and the pilot's debug state every ``trace_every`` samples."""

    situation: str
    label: str
    episode: Episode
    trace: list[tuple[float, dict]] = field(default_factory=list)


def _policy(label: str) -> tuple[str, dict[str, Any]]:
    """``(policy name, parameter overrides)`` of a method label (a policy name or an ablation label)."""
    if label in SBG_ABLATION:
        return SBG_ABLATION[label]
    if label in VO_ABLATION:
        return VO_ABLATION[label]
    return label, {}


def run_traced(scenario: Scenario, label: str, trace_every: int = 10, situation: str = "") -> Run:
    """Runs ``scenario`` with the method ``label`` (a policy name, or a key of :data:`SBG_ABLATION` /
    :data:`VO_ABLATION`), recording the pilot's debug state every ``trace_every`` samples."""
    name, params = _policy(label)
    params_json = json.dumps(params) if params else None
    d, raw = _core.simulate_traced(scenario.to_json(), name, params_json, trace_every)
    ep = Episode._from_core(scenario, d)
    return Run(situation or scenario.name, label, ep, [(t, json.loads(s)) for t, s in raw])


def reference_run(scenario: Scenario, duration_s: Optional[float] = None) -> Episode:
    """Pure path following of ``scenario`` with its targets removed, not stopped at the goal (LOS keeps
    the last leg's course beyond the last waypoint), for ``duration_s`` (default the scenario's).

    With the targets present ``los`` is the same run until its first contact (the targets do not act
    on the own ship), so this is the thesis's "pure path following, with no regards to any obstacles"
    extended past the collision."""
    d = scenario.data
    d["targets"] = []
    d["stop_at_goal"] = False
    if duration_s is not None:
        d["duration_s"] = float(duration_s)
    return simulate_many([Scenario(d)], "los", threads=1)[0]


# --------------------------------------------------------------------------------------------------
# Measurements (every one from the recorded arrays)


def _wrap_deg(a: Any) -> Any:
    """Angles wrapped to (-180, 180] [deg]."""
    w = np.mod(np.asarray(a, dtype=float) + 180.0, 360.0) - 180.0
    w = np.where(w == -180.0, 180.0, w)
    return float(w) if np.ndim(w) == 0 else w


def _speed(ep: Episode) -> np.ndarray:
    return np.hypot(ep.own[:, 3], ep.own[:, 4])


def ranges(ep: Episode) -> np.ndarray:
    """``(k, n)`` centre-to-centre distance to each target [m]."""
    if ep.targets.shape[0] == 0:
        return np.zeros((0, len(ep)))
    return np.linalg.norm(ep.targets[:, :, :2] - ep.own[None, :, :2], axis=2)


def closest_approach(ep: Episode, k: int) -> tuple[float, int]:
    """``(minimum distance [m], sample index)`` to target ``k``."""
    r = ranges(ep)[k]
    i = int(np.argmin(r))
    return float(r[i]), i


def relative_bearing_deg(ep: Episode, k: int, i: int) -> float:
    """Bearing of target ``k`` from the own ship relative to its heading at sample ``i``, in
    (-180, 180] [deg]: negative to port."""
    d = ep.targets[k, i, :2] - ep.own[i, :2]
    return _wrap_deg(math.degrees(math.atan2(d[1], d[0])) - math.degrees(ep.own[i, 2]))


def passing_side(ep: Episode, k: int) -> str:
    """The side of the own ship target ``k`` is on at closest approach: ``"port"``, ``"starboard"``, or
    ``"ahead"`` when its relative bearing is within 1 deg of dead ahead (a head-on collision)."""
    _, i = closest_approach(ep, k)
    beta = relative_bearing_deg(ep, k, i)
    if abs(beta) < DEAD_AHEAD_DEG:
        return "ahead"
    return "port" if beta < 0.0 else "starboard"


def crossing_order(ep: Episode, k: int) -> Optional[str]:
    """Where the own ship first crosses target ``k``'s track (the straight line through the target's
    first position along its initial course): ``"ahead"`` of the target or ``"astern"`` of it along
    the target's course, or None if it never crosses it."""
    psi_t = ep.targets[k, 0, 2]
    e = np.array([math.cos(psi_t), math.sin(psi_t)])
    rel0 = ep.own[:, :2] - ep.targets[k, 0, :2]
    side = np.sign(e[0] * rel0[:, 1] - e[1] * rel0[:, 0])
    changed = np.nonzero(side != side[0])[0]
    if side[0] == 0 or changed.size == 0:
        return None
    i = int(changed[0])
    along = float(np.dot(ep.own[i, :2] - ep.targets[k, i, :2], e))
    return "ahead" if along > 0.0 else "astern"


def reversals(signal: Sequence[float], h: float) -> list[tuple[int, float]]:
    """Turning points of ``signal`` confirmed by the hysteresis ``h``, as ``(index, swing)``: a
    direction is established once the signal has moved ``h`` from the last turning point; the running
    extreme becomes a turning point once the signal has come back ``h`` from it; the swing is the
    distance from the previous turning point (the scoring reference's wiggle detector, every swing
    kept)."""
    x = np.asarray(signal, dtype=float)
    if x.size == 0:
        return []
    pivot = extreme = float(x[0])
    i_ext, direction = 0, 0
    out: list[tuple[int, float]] = []
    for i in range(1, x.size):
        v = float(x[i])
        if direction == 0:
            if abs(v - pivot) >= h:
                direction, extreme, i_ext = (1 if v > pivot else -1), v, i
        elif direction * (v - extreme) > 0.0:
            extreme, i_ext = v, i
        elif direction * (extreme - v) >= h:
            out.append((i_ext, abs(extreme - pivot)))
            pivot, extreme, i_ext, direction = extreme, v, i, -direction
    return out


def _runs(mask: np.ndarray, gap: int = 0) -> list[tuple[int, int]]:
    """Maximal ``[start, end)`` runs of True in ``mask``, merging gaps of at most ``gap`` samples."""
    idx = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(np.int8), [0]))))
    runs = [(int(a), int(b)) for a, b in zip(idx[::2], idx[1::2])]
    merged: list[tuple[int, int]] = []
    for a, b in runs:
        if merged and a - merged[-1][1] <= gap:
            merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    return merged


def first_manoeuvre(ep: Episode) -> tuple[Optional[float], Optional[float]]:
    """``(t, range to the nearest target)`` of the first sample whose heading differs from the initial
    one by at least 3 deg or whose speed over ground differs by at least 1 m/s; ``(None, None)`` if none."""
    dpsi = np.abs(_wrap_deg(np.degrees(ep.own[:, 2] - ep.own[0, 2])))
    u = _speed(ep)
    hit = np.flatnonzero((dpsi >= MANOEUVRE_DEG) | (np.abs(u - u[0]) >= MANOEUVRE_MPS))
    if hit.size == 0:
        return None, None
    i = int(hit[0])
    r = ranges(ep)
    return float(ep.t[i]), (float(r[:, i].min()) if r.shape[0] else None)


def _limits(ep: Episode) -> dict[str, float]:
    a = ep.scenario.data["vessel"]["actuator"]
    return {"fx_max": a["fx_max"], "fx_min": a["fx_min"], "fy_max": max(abs(a["fy_min"]), abs(a["fy_max"]))}


def tau_stats(ep: Episode) -> dict[str, Any]:
    """Normalised control-force integrals and peak counts (see :data:`DEFINITIONS`). ``tau[i]`` is
    held from sample ``i`` to ``i + 1``, so the last sample is not integrated."""
    lim = _limits(ep)
    fx, fy = ep.tau[:-1, 0], ep.tau[:-1, 1]
    fx_n = np.where(fx >= 0.0, fx / lim["fx_max"], -fx / abs(lim["fx_min"]))
    fy_n = np.abs(fy) / lim["fy_max"]
    return {
        "int_fx": float(fx_n.sum() * ep.dt),
        "int_fy": float(fy_n.sum() * ep.dt),
        "fy_peaks": len(_runs(fy_n >= PEAK_LEVEL)),
        "fy_sat_s": float(np.count_nonzero(fy_n >= SATURATED) * ep.dt),
        "fx_off_s": float(np.count_nonzero(fx < FX_ON * lim["fx_max"]) * ep.dt),
    }


def _path_bearing_deg(ep: Episode) -> float:
    w = np.asarray(ep.scenario.data["own_ship"]["waypoints_m"], dtype=float)
    d = w[-1] - w[-2]
    return math.degrees(math.atan2(d[1], d[0]))


def _settle_time(t: np.ndarray, err: np.ndarray, tol: float) -> Optional[float]:
    """The first time from which ``|err| <= tol`` to the end, None if not even at the end."""
    out = np.flatnonzero(np.abs(err) > tol)
    if out.size == 0:
        return float(t[0])
    if out[-1] == len(t) - 1:
        return None
    return float(t[out[-1] + 1])


def _turns(ep: Episode) -> int:
    r = np.degrees(ep.own[:, 5])
    psi = np.degrees(np.unwrap(ep.own[:, 2]))
    gap = int(round(TURN_GAP_S / ep.dt))
    return sum(1 for a, b in _runs(np.abs(r) >= TURN_RATE_DEG_S, gap) if abs(psi[b - 1] - psi[a]) >= TURN_MIN_DEG)


def _pair_situations(ep: Episode) -> list[Optional[str]]:
    sit: list[Optional[str]] = [None] * ep.targets.shape[0]
    for p in (ep.colregs or {}).get("pairs", []):
        sit[p["target"]] = p["situation"]
    return sit


def scenario_row(run: Run, reference: Optional[Episode] = None) -> dict[str, Any]:
    """The table row of one run (every column of :data:`DEFINITIONS`). ``reference`` is
    :func:`reference_run` of the same scenario, for the delay and the position difference."""
    ep = run.episode
    t = ep.t
    sits = _pair_situations(ep)
    targets = []
    pairs = {p["target"]: p for p in (ep.colregs or {}).get("pairs", [])}
    for k in range(ep.targets.shape[0]):
        d, i = closest_approach(ep, k)
        sit = sits[k]
        pair = pairs.get(k, {})
        targets.append(
            {
                "target": k,
                "label": ep.scenario.data["targets"][k].get("label"),
                "situation": sit,
                "d_min_m": d,
                "t_cpa_s": float(t[i]),
                "beta_cpa_deg": relative_bearing_deg(ep, k, i),
                "side": passing_side(ep, k),
                "crossing": crossing_order(ep, k) if sit in ("CR-GW", "CR-SO") else None,
                "dpsi_deg": pair.get("dpsi_deg"),
                "dpsi_port_deg": pair.get("dpsi_port_deg"),
                "dpsi_starboard_deg": pair.get("dpsi_starboard_deg"),
                "t_maneuver_report_s": pair.get("t_maneuver_s"),
            }
        )
    psi = np.degrees(np.unwrap(ep.own[:, 2]))
    u = _speed(ep)
    t_m, r_m = first_manoeuvre(ep)
    rep = ep.colregs or {}
    rules = {k: v["min"] for k, v in rep.get("rules", {}).items()}
    safety = [p["scores"]["safety"] for p in rep.get("pairs", []) if "safety" in p.get("scores", {})]
    if safety:
        rules["safety"] = float(min(safety))
    goal = ep.outcome == "goal"
    row: dict[str, Any] = {
        "situation": run.situation,
        "method": run.label,
        "policy": ep.policy,
        "outcome": ep.outcome,
        "collision": bool(ep.collision),
        "targets": targets,
        "d_min_m": min((x["d_min_m"] for x in targets), default=math.inf),
        "t_goal_s": float(t[-1]) if goal else None,
        "t_end_s": float(t[-1]),
        "reversals": len(reversals(psi, REVERSAL_DEG)),
        "reversals_first_30s": len(reversals(psi[t <= 30.0], REVERSAL_DEG)),
        "wiggles": int(rep.get("wiggles", 0)),
        "turns": _turns(ep),
        "straight": float(np.mean(np.abs(np.degrees(ep.own[:, 5])) < STRAIGHT_RATE_DEG_S)),
        "t_manoeuvre_s": t_m,
        "r_manoeuvre_m": r_m,
        **tau_stats(ep),
        "max_xte_m": float(np.max(np.abs(ep.cross_track))),
        "t_on_path_s": _settle_time(t, ep.cross_track, ON_PATH_M),
        "t_on_heading_s": _settle_time(t, _wrap_deg(psi - _path_bearing_deg(ep)), ON_HEADING_DEG),
        "speed_reversals": len(reversals(u, SPEED_REVERSAL_MPS)),
        "u_min_mps": float(u.min()),
        "r_max_deg_s": float(np.max(np.abs(np.degrees(ep.own[:, 5])))),
        "psi_d_jump_deg": float(np.max(np.abs(_wrap_deg(np.degrees(np.diff(ep.setpoint[:, 1])))), initial=0.0)),
        "t_slow_s": float(np.count_nonzero(u < u[0] - SLOW_MPS) * ep.dt),
        "heading_range_deg": [float(psi.min()), float(psi.max())],
        "overall": float(rep.get("overall", math.nan)),
        "rules": rules,
    }
    if reference is not None:
        n = min(len(reference), len(ep))
        diff = np.linalg.norm(ep.own[:n, :2] - reference.own[:n, :2], axis=1)
        ref_goal = _goal_time(ep.scenario)
        row["delay_s"] = (row["t_goal_s"] - ref_goal) if (goal and ref_goal is not None) else None
        row["dp_end_m"] = float(diff[-1])
        row["dp_max_m"] = float(diff.max())
    return row


def _goal_time(scenario: Scenario) -> Optional[float]:
    """When pure path following without targets reaches the last waypoint [s] (None if it does not)."""
    d = scenario.data
    d["targets"] = []
    d["stop_at_goal"] = True
    ep = simulate_many([Scenario(d)], "los", threads=1)[0]
    return float(ep.t[-1]) if ep.outcome == "goal" else None


# --------------------------------------------------------------------------------------------------
# Imazu


def _overlap_time(ep: Episode, r_outer: float) -> float:
    """Time the own ship spends inside the outer circles (radius ``r_outer``) of two or more targets at
    once [s]: the situation SBG without merging cannot resolve."""
    r = ranges(ep)
    if r.shape[0] < 2:
        return 0.0
    return float(np.count_nonzero((r <= r_outer).sum(axis=0) >= 2) * ep.dt)


def sbg_at_contact(run: Run) -> Optional[dict[str, Any]]:
    """What an SBG pilot was doing at the last trace entry before the contact (None without a
    contact): its mode, the target it was avoiding (the plan's anchor, as a target index), the
    situation and side it had chosen for it, and a diagnosis:

    * ``stood on``: avoiding the target that hit it (or its merged cluster), by keeping course (crossing
      from the left);
    * ``avoiding another target``: hit by a target while its plan was for a different one, not merged
      with it (SBG handles one obstacle at a time);
    * ``avoiding it``: hit by the target (or a member of the merged cluster) it was avoiding: the
      manoeuvre came too late or was too small;
    * ``path following``: not in obstacle avoidance (the mode switch released or never triggered)."""
    ep = run.episode
    if not ep.contact or not run.trace:
        return None
    hit = int(ep.contact["target"])
    before = [d for t, d in run.trace if t <= ep.contact["t"]]
    d = before[-1] if before else run.trace[0][1]
    act = d.get("active") if d.get("mode") == "obstacle_avoidance" else None
    anchor = int(act["anchor_id"]) - 1 if act and act.get("anchor_id") is not None else None
    members = {int(i) - 1 for c in d.get("circles", []) if c.get("active") for i in c["ids"]}
    if act is None:
        why = "path following"
    elif hit not in members | {anchor}:
        why = "avoiding another target"
    elif act.get("side") is None:
        why = "stood on"
    else:
        why = "avoiding it"
    return {
        "hit_target": hit,
        "mode": d.get("mode"),
        "avoiding_target": anchor,
        "situation": act.get("situation") if act else None,
        "side": act.get("side") if act else None,
        "merged": any(c.get("merged") for c in d.get("circles", [])),
        "diagnosis": why,
    }


def imazu_rows(labels: Sequence[str], cases: Iterable[int] = range(1, scenarios.IMAZU_CASES + 1),
               trace_every: int = 5) -> list[dict[str, Any]]:
    """Per Imazu case: the number of targets, and per method the outcome, the minimum distance to any
    target, the target hit (if any) with the scoring report's situation for it, the time the own ship
    spent inside two or more of SBG's 70 m outer circles at once, and for SBG :func:`sbg_at_contact`."""
    cases = list(cases)
    scs = [scenarios.imazu(c) for c in cases]
    per_method: dict[str, list[Run]] = {}
    for label in labels:
        name, params = _policy(label)
        if name.startswith("sbg"):
            per_method[label] = [run_traced(sc, label, trace_every, f"imazu:{c}") for sc, c in zip(scs, cases)]
        else:
            eps = simulate_many(scs, Policy(name, **params), threads=1)
            per_method[label] = [Run(f"imazu:{c}", label, ep) for ep, c in zip(eps, cases)]
    rows = []
    for j, c in enumerate(cases):
        row: dict[str, Any] = {"case": c, "n_targets": scs[j].n_targets, "methods": {}}
        for label in labels:
            run = per_method[label][j]
            ep = run.episode
            sits = _pair_situations(ep)
            hit = ep.contact["target"] if ep.contact else None
            row["methods"][label] = {
                "outcome": ep.outcome,
                "collision": bool(ep.collision),
                "d_min_m": float(ep.min_range.min()),
                "d_min_per_target_m": [float(x) for x in ep.min_range],
                "t_goal_s": float(ep.t[-1]) if ep.outcome == "goal" else None,
                "hit_target": hit,
                "hit_situation": sits[hit] if hit is not None else None,
                "situations": sits,
                "overlap_s": _overlap_time(ep, SBG_OUTER_M),
                "overall": float((ep.colregs or {}).get("overall", math.nan)),
                "sbg_at_contact": sbg_at_contact(run) if run.trace else None,
            }
        rows.append(row)
    return rows


def _imazu_summary(rows: list[dict[str, Any]], labels: Sequence[str]) -> dict[str, Any]:
    out = {}
    for m in labels:
        ms = [r["methods"][m] for r in rows]
        multi = [r["methods"][m] for r in rows if r["n_targets"] > 1]
        out[m] = {
            "collisions": sum(x["collision"] for x in ms),
            "collision_cases": [r["case"] for r in rows if r["methods"][m]["collision"]],
            "time_limits": sum(x["outcome"] == "time_limit" for x in ms),
            "worst_d_min_m": min(x["d_min_m"] for x in ms),
            "median_d_min_m": float(np.median([x["d_min_m"] for x in ms])),
            "collisions_single": sum(r["methods"][m]["collision"] for r in rows if r["n_targets"] == 1),
            "collisions_multi": sum(x["collision"] for x in multi),
            "n_single": sum(1 for r in rows if r["n_targets"] == 1),
            "n_multi": len(multi),
            "hits_on_stand_on": sum(1 for x in ms if x["hit_situation"] == "CR-SO"),
            "hits_on_give_way": sum(1 for x in ms if x["hit_situation"] in ("HO", "CR-GW", "OT-GW")),
            "mean_overall": float(np.nanmean([x["overall"] for x in ms])),
            "median_t_goal_s": float(np.median([x["t_goal_s"] for x in ms if x["t_goal_s"] is not None]))
            if any(x["t_goal_s"] is not None for x in ms) else None,
            "diagnoses": {k: sum(1 for x in ms if (x["sbg_at_contact"] or {}).get("diagnosis") == k)
                          for k in ("stood on", "avoiding another target", "avoiding it", "path following")}
            if any(x["sbg_at_contact"] for x in ms) else None,
        }
    return out


# --------------------------------------------------------------------------------------------------
# Figures

_GLYPH_SCALE = 2.0  # ship glyphs are drawn this many times the hull size
_ZOOM_HALF_M = 150.0  # half-width of the encounter close-ups [m]


def _ship(ax: Any, n: float, e: float, psi: float, length: float, beam: float, colour: str) -> None:
    """A ship glyph at (north n, east e) with heading psi, on east-horizontal axes."""
    L, B = length * _GLYPH_SCALE, beam * _GLYPH_SCALE
    body = np.array([[L / 2, 0], [L / 6, B / 2], [-L / 2, B / 2], [-L / 2, -B / 2], [L / 6, -B / 2]])
    c, s = math.cos(psi), math.sin(psi)
    x = n + c * body[:, 0] - s * body[:, 1]
    y = e + s * body[:, 0] + c * body[:, 1]
    ax.fill(y, x, color=colour, lw=0, zorder=5)


def _attends(d: dict, k: int) -> bool:
    """Whether the pilot state ``d`` acts on target ``k`` (VO: a threat; SBG: the obstacle it avoids)."""
    wid = k + 1  # world ids: 0 is the own ship
    if d.get("method") == "vo":
        return any(int(th["id"]) == wid for th in d.get("threats", []))
    if d.get("method") == "sbg" and d.get("mode") == "obstacle_avoidance":
        return any(c.get("active") and wid in c["ids"] for c in d.get("circles", []))
    return False


def _snapshot_times(run: Run, k: int) -> list[float]:
    """Instants to draw the pilot's state for the encounter with target ``k``: when the pilot first and
    last acts on it inside the close-up window, and the closest approach (8 s before it as well if the
    pilot never acts)."""
    ep = run.episode
    _, i_cpa = closest_approach(ep, k)
    t_cpa = float(ep.t[i_cpa])
    centre = ep.own[i_cpa, :2]

    def in_window(t: float) -> bool:
        i = int(np.argmin(np.abs(ep.t - t)))
        return bool(np.all(np.abs(ep.own[i, :2] - centre) <= 0.9 * _ZOOM_HALF_M))

    act = [t for t, d in run.trace if _attends(d, k) and in_window(t)]
    cands = [act[0], t_cpa, act[-1]] if act else [max(0.0, t_cpa - 8.0), t_cpa]
    picked: list[float] = []
    for c in sorted(cands):
        if all(abs(c - p) >= 3.0 for p in picked):
            picked.append(c)
    return picked


def _trace_at(run: Run, t: float) -> dict:
    return min(run.trace, key=lambda x: abs(x[0] - t))[1] if run.trace else {}


def _draw_tracks(ax: Any, run: Run) -> None:
    ep = run.episode
    sc = ep.scenario.data
    wps = np.asarray(sc["own_ship"]["waypoints_m"], dtype=float)
    ax.plot(wps[:, 1], wps[:, 0], ":", color="0.55", lw=0.8)
    for w in wps:
        ax.add_patch(plt.Circle((w[1], w[0]), sc["los"]["acceptance_radius_m"], fill=False, ls=":", color="0.4", lw=0.8))
    for k in range(ep.targets.shape[0]):
        tc = TARGET_COLOURS[k % len(TARGET_COLOURS)]
        ax.plot(ep.targets[k, :, 1], ep.targets[k, :, 0], "-", color=tc, lw=0.9, label=f"target {k}")
    own_c = METHOD_COLOURS.get(run.label, "tab:blue")
    ax.plot(ep.own[:, 1], ep.own[:, 0], "-", color=own_c, lw=1.4, label=f"own ({run.label})")
    if ep.collision:
        ax.plot(ep.own[-1, 1], ep.own[-1, 0], "kx", ms=8, mew=2, zorder=6)


def _draw_snapshot(ax: Any, run: Run, t: float) -> None:
    """Ship glyphs at time ``t`` and the pilot state recorded nearest to it."""
    ep = run.episode
    sc = ep.scenario.data
    L, B = sc["vessel"]["length"], sc["vessel"]["beam"]
    i = int(np.argmin(np.abs(ep.t - t)))
    o = ep.own[i]
    own_c = METHOD_COLOURS.get(run.label, "tab:blue")
    _draw_state(ax, _trace_at(run, t), o)
    _ship(ax, o[0], o[1], o[2], L, B, own_c)
    ax.annotate(f"{ep.t[i]:.0f} s", (o[1], o[0]), xytext=(5, -3), textcoords="offset points", fontsize=6, color=own_c)
    for k in range(ep.targets.shape[0]):
        tg = ep.targets[k, i]
        _ship(ax, tg[0], tg[1], tg[2], L, B, TARGET_COLOURS[k % len(TARGET_COLOURS)])


def _draw_state(ax: Any, d: dict, own: np.ndarray) -> None:
    """VO: the collision cone of each threat (boundary rays from the own ship: the cone of relative
    velocities, i.e. the VO translated by -v_B) and the chosen velocity (arrow, 8 s long); SBG: the
    inner (dashed) and outer (dotted) circles of nearby obstacles (black when merged), the planning
    circle(s) at the obstacle's CPA position (thin grey) and the obstacle-avoidance waypoints (stars)."""
    if d.get("method") == "vo":
        for th in d.get("threats", []):
            k = int(th["id"]) - 1
            tc = TARGET_COLOURS[k % len(TARGET_COLOURS)]
            length = th["range_m"] * 1.15
            ls = ":" if th.get("standing_on") else "-"
            for key in ("left", "right"):
                v = th[key]
                ax.plot([own[1], own[1] + v[1] * length], [own[0], own[0] + v[0] * length], ls, color=tc, lw=0.8)
        ch = d.get("chosen")
        if ch and d.get("threats"):
            a = math.radians(ch["psi_deg"])
            ln = 8.0 * ch["u_mps"]
            ax.annotate("", (own[1] + ln * math.sin(a), own[0] + ln * math.cos(a)), (own[1], own[0]),
                        arrowprops={"arrowstyle": "->", "color": "k", "lw": 0.8})
    elif d.get("method") == "sbg":
        for c in d.get("circles", []):
            if not (c.get("active") or c["sigma_m"] <= 1.5 * c["outer_m"]):
                continue
            k = int(c["ids"][0]) - 1
            col = "k" if c.get("merged") else TARGET_COLOURS[k % len(TARGET_COLOURS)]
            cy, cx = c["centre"][1], c["centre"][0]
            ax.add_patch(plt.Circle((cy, cx), c["outer_m"], fill=False, ls=":", color=col, lw=0.9))
            ax.add_patch(plt.Circle((cy, cx), c["inner_m"], fill=False, ls="--", color=col, lw=0.9))
        act = d.get("active")
        if act and d.get("mode") == "obstacle_avoidance":
            for pc in act.get("plan_circles", []):
                ax.add_patch(plt.Circle((pc[1], pc[0]), act["plan_radius_m"], fill=False, ls="-", color="0.6", lw=0.5))
        wps = d.get("oa_waypoints") or []
        if wps:
            w = np.asarray(wps)
            ax.plot(np.r_[own[1], w[:, 1]], np.r_[own[0], w[:, 0]], "-", color="k", lw=0.6)
            ax.plot(w[:, 1], w[:, 0], "k*", ms=6, zorder=6)


def _style(ax: Any, title: str, labels: bool = True) -> None:
    ax.set_aspect("equal", adjustable="box")
    if labels:
        ax.set_xlabel("east [m]", fontsize=7)
        ax.set_ylabel("north [m]", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.set_title(title, fontsize=7)


def draw_encounter(ax: Any, run: Run, k: int, title: Optional[str] = None, labels: bool = True) -> None:
    """A close-up of the encounter with target ``k``: the tracks, and snapshots of the ships and the
    pilot state (see :func:`_draw_state`) when the pilot starts and stops acting on the target and at
    the closest approach."""
    ep = run.episode
    _draw_tracks(ax, run)
    for t in _snapshot_times(run, k):
        _draw_snapshot(ax, run, t)
    d, i = closest_approach(ep, k)
    c = ep.own[i, :2]
    ax.set_xlim(c[1] - _ZOOM_HALF_M, c[1] + _ZOOM_HALF_M)
    ax.set_ylim(c[0] - _ZOOM_HALF_M, c[0] + _ZOOM_HALF_M)
    status = "COLLISION" if ep.collision and ep.contact and ep.contact["target"] == k else f"d_min {d:.1f} m"
    _style(ax, title or f"target {k}: {status}", labels)


def trajectory_figure(run: Run, path: str) -> str:
    """The whole run (left) and a close-up of each encounter with its snapshots (right)."""
    ep = run.episode
    k = ep.targets.shape[0]
    w = np.asarray(ep.scenario.data["own_ship"]["waypoints_m"], dtype=float)
    span = float(np.ptp(np.r_[w[:, 0], ep.own[:, 0]]))
    ratio = max(0.4, 2.0 * _ZOOM_HALF_M / max(span, 1.0))
    fig, axes = plt.subplots(1, 1 + k, figsize=(0.6 + 3.0 * (k + ratio), 3.5), squeeze=False,
                             gridspec_kw={"width_ratios": [ratio] + [1.0] * k})
    ax0 = axes[0][0]
    _draw_tracks(ax0, run)
    for j in range(k):
        d, i = closest_approach(ep, j)
        c = ep.own[i, :2]
        ax0.add_patch(plt.Rectangle((c[1] - _ZOOM_HALF_M, c[0] - _ZOOM_HALF_M), 2 * _ZOOM_HALF_M, 2 * _ZOOM_HALF_M,
                                    fill=False, color="0.6", lw=0.6))
    half = max(ratio * span / 2.0, float(np.max(np.abs(ep.own[:, 1]))) + 30.0)
    ax0.set_xlim(-half, half)
    _style(ax0, "track")
    ax0.legend(fontsize=5, loc="lower left")
    for j in range(k):
        draw_encounter(axes[0][1 + j], run, j, labels=(j == 0))
    status = "COLLISION" if ep.collision else f"{ep.outcome} at {ep.t[-1]:.1f} s"
    fig.suptitle(f"{run.situation} - {run.label}: {status} (glyphs {_GLYPH_SCALE:g}x hull size)", fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return _save(fig, path)


def _save(fig: Any, path: str, dpi: int = 100) -> str:
    """Saves ``fig`` as a PNG with a 128-colour palette (a third of the size of a full-colour one)."""
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="png")
    plt.close(fig)
    buf.seek(0)
    with Image.open(buf) as im:
        im.convert("RGB").quantize(colors=128, method=Image.Quantize.MEDIANCUT).save(path, optimize=True)
    return path


def overview_figure(runs: Mapping[tuple[str, str], Run], situations: Sequence[str], labels: Sequence[str], path: str) -> str:
    """Rows: methods; columns: the encounters of every situation (the combined one has two)."""
    cols = [(s, k) for s in situations for k in range(scenarios.thesis(s).n_targets)]
    fig, axes = plt.subplots(len(labels), len(cols), figsize=(1.95 * len(cols), 2.05 * len(labels)), squeeze=False)
    for r, m in enumerate(labels):
        for c, (s, k) in enumerate(cols):
            ax = axes[r][c]
            run = runs.get((s, m))
            if run is None:
                ax.axis("off")
                continue
            ep = run.episode
            hit = ep.collision and ep.contact and ep.contact["target"] == k
            name = s if scenarios.thesis(s).n_targets == 1 else f"{s} T{k}"
            d = closest_approach(ep, k)[0]
            draw_encounter(ax, run, k, title=f"{name} | {m} | {'HIT' if hit else f'{d:.0f} m'}", labels=False)
            ax.title.set_fontsize(6)
            ax.tick_params(labelsize=5)
    fig.suptitle("Close-ups (300 m x 300 m, east right, north up) of each encounter: own track (colour = method), "
                 "targets (green, brown), snapshots of ships (2x hull size) and pilot state; x = collision", fontsize=7)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return _save(fig, path, dpi=72)


def _ls(label: str) -> str:
    """Improved presets dashed, so that a run identical to its thesis preset stays visible."""
    return "--" if label.endswith(":improved") else "-"


def _plot_position_difference(ax: Any, runs: Sequence[Run], ref: Episode) -> None:
    for run in runs:
        ep = run.episode
        n = min(len(ep), len(ref))
        ax.plot(ep.t[:n], np.linalg.norm(ep.own[:n, :2] - ref.own[:n, :2], axis=1), color=METHOD_COLOURS.get(run.label), lw=1,
                ls=_ls(run.label), label=run.label)
    ax.set_ylabel("|p - p_ref| [m]", fontsize=7)


def _plot_speed(ax: Any, runs: Sequence[Run], ref: Episode) -> None:
    t_end = max(r.episode.t[-1] for r in runs)
    m = ref.t <= t_end
    ax.plot(ref.t[m], _speed(ref)[m], color="0.45", lw=1, ls="--", label="path following (no targets)")
    for run in runs:
        ax.plot(run.episode.t, _speed(run.episode), color=METHOD_COLOURS.get(run.label), lw=1, ls=_ls(run.label), label=run.label)
    ax.set_ylabel("U [m/s]", fontsize=7)


def _plot_heading(ax: Any, runs: Sequence[Run], ref: Episode) -> None:
    t_end = max(r.episode.t[-1] for r in runs)
    m = ref.t <= t_end
    ax.plot(ref.t[m], np.degrees(ref.own[m, 2]), color="0.45", lw=1, ls="--", label="path following (no targets)")
    for run in runs:
        ax.plot(run.episode.t, np.degrees(np.unwrap(run.episode.own[:, 2])), color=METHOD_COLOURS.get(run.label), lw=1,
                ls=_ls(run.label), label=run.label)
    ax.set_ylabel("heading psi [deg]", fontsize=7)


def _plot_tau(ax_x: Any, ax_y: Any, runs: Sequence[Run]) -> None:
    for run in runs:
        ep = run.episode
        lim = _limits(ep)
        c = METHOD_COLOURS.get(run.label)
        ax_x.plot(ep.t[:-1], ep.tau[:-1, 0] / lim["fx_max"], color=c, lw=0.9, ls=_ls(run.label), label=run.label)
        ax_y.plot(ep.t[:-1], ep.tau[:-1, 1] / lim["fy_max"], color=c, lw=0.9, ls=_ls(run.label), label=run.label)
    ax_x.set_ylabel("F_x / 13100 N", fontsize=7)
    ax_y.set_ylabel("F_y / 645 N\n(= N / (l_r 645 N))", fontsize=7)


def combined_figures(runs: Sequence[Run], ref: Episode, out: str, prefix_runs: Sequence[Run]) -> list[str]:
    """Figures 6.9-6.13 for ``prefix_runs`` (the thesis presets) and the one-page time series of
    ``runs`` (every avoiding preset)."""
    written = []
    # 6.9: positions of path following and each method.
    fig, axes = plt.subplots(1, len(prefix_runs), figsize=(3.2 * len(prefix_runs), 4.2), squeeze=False)
    t_end = max(r.episode.t[-1] for r in prefix_runs)
    m = ref.t <= t_end
    for ax, run in zip(axes[0], prefix_runs):
        ax.plot(ref.own[m, 1], ref.own[m, 0], "--", color="0.45", lw=1, label="path following")
        ax.plot(run.episode.own[:, 1], run.episode.own[:, 0], color=METHOD_COLOURS.get(run.label), lw=1.3, label=run.label)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"combined: {run.label}", fontsize=8)
        ax.set_xlabel("east [m]", fontsize=7)
        ax.set_ylabel("north [m]", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.legend(fontsize=6)
    fig.tight_layout()
    written.append(_save(fig, os.path.join(out, "fig6_09_combined_positions.png")))
    for name, fn, ylab in (
        ("fig6_10_combined_position_difference.png", _plot_position_difference, None),
        ("fig6_11_combined_speed.png", _plot_speed, None),
        ("fig6_12_combined_heading.png", _plot_heading, None),
    ):
        fig, ax = plt.subplots(figsize=(6, 2.8))
        fn(ax, prefix_runs, ref)
        ax.set_xlabel("t [s]", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.legend(fontsize=6)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        written.append(_save(fig, os.path.join(out, name)))
    fig, (ax_x, ax_y) = plt.subplots(2, 1, figsize=(6, 4), sharex=True)
    _plot_tau(ax_x, ax_y, prefix_runs)
    for ax in (ax_x, ax_y):
        ax.tick_params(labelsize=6)
        ax.grid(alpha=0.3)
    ax_x.legend(fontsize=6)
    ax_y.set_xlabel("t [s]", fontsize=7)
    fig.tight_layout()
    written.append(_save(fig, os.path.join(out, "fig6_13_combined_tau.png")))
    # All presets on one page.
    fig, axes = plt.subplots(5, 1, figsize=(6.4, 8.6), sharex=True)
    _plot_position_difference(axes[0], runs, ref)
    _plot_speed(axes[1], runs, ref)
    _plot_heading(axes[2], runs, ref)
    _plot_tau(axes[3], axes[4], runs)
    for ax, lab in zip(axes, ("Fig. 6.10", "Fig. 6.11", "Fig. 6.12", "Fig. 6.13", "Fig. 6.13")):
        ax.tick_params(labelsize=6)
        ax.grid(alpha=0.3)
        ax.text(0.995, 0.95, lab, transform=ax.transAxes, ha="right", va="top", fontsize=6, color="0.3")
    axes[1].legend(fontsize=6, loc="lower left", ncol=3)
    axes[-1].set_xlabel("t [s]", fontsize=7)
    fig.suptitle("combined situation: reference p_ref = path following with the targets removed", fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    written.append(_save(fig, os.path.join(out, "combined_timeseries.png"), dpi=80))
    return written


def imazu_overlap_figure(rows: list[dict[str, Any]], path: str, max_cases: int = 6) -> Optional[str]:
    """Multi-target Imazu cases where ``sbg:thesis`` is hit by one target while avoiding another (see
    :func:`sbg_at_contact`): its track, ``sbg:improved``'s and ``vo:thesis``'s, with the 70 m outer and
    20 m inner circles of every target at the contact."""
    cases = [r["case"] for r in rows if ((r["methods"].get("sbg:thesis") or {}).get("sbg_at_contact") or {})
             .get("diagnosis") == "avoiding another target"][:max_cases]
    if not cases:
        return None
    cols = 3
    nrows = math.ceil(len(cases) / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(3.1 * cols, 3.2 * nrows), squeeze=False)
    for ax in axes.flat[len(cases):]:
        ax.axis("off")
    for ax, c in zip(axes.flat, cases):
        sc = scenarios.imazu(c)
        runs = [run_traced(sc, m, 10, f"imazu:{c}") for m in ("vo:thesis", "sbg:improved", "sbg:thesis")]
        hit = runs[2].episode
        i = len(hit) - 1
        for k in range(hit.targets.shape[0]):
            tc = TARGET_COLOURS[k % len(TARGET_COLOURS)]
            ax.plot(hit.targets[k, :, 1], hit.targets[k, :, 0], "-", color=tc, lw=0.8)
            tg = hit.targets[k, i]
            ax.add_patch(plt.Circle((tg[1], tg[0]), SBG_OUTER_M, fill=False, ls=":", color=tc, lw=0.8))
            ax.add_patch(plt.Circle((tg[1], tg[0]), SBG_INNER_M, fill=False, ls="--", color=tc, lw=0.8))
        for run in runs:
            ep = run.episode
            ax.plot(ep.own[:, 1], ep.own[:, 0], color=METHOD_COLOURS.get(run.label), lw=1.6 if run.label == "sbg:thesis" else 1.0,
                    label=run.label)
            if ep.collision:
                ax.plot(ep.own[-1, 1], ep.own[-1, 0], "kx", ms=7, mew=2)
        ax.set_xlim(-450, 450)
        ax.set_ylim(-450, 450)
        ax.set_aspect("equal")
        m = next(r for r in rows if r["case"] == c)["methods"]["sbg:thesis"]
        a = m["sbg_at_contact"]
        ax.set_title(f"Imazu {c}: sbg:thesis hit by T{a['hit_target']} at {hit.t[-1]:.0f} s\nwhile avoiding "
                     f"T{a['avoiding_target']} ({a['situation']}); {m['overlap_s']:.0f} s inside 2 outer circles", fontsize=6.5)
        ax.tick_params(labelsize=5)
    axes.flat[0].legend(fontsize=5.5, loc="lower left")
    fig.suptitle("Imazu cases where sbg:thesis, avoiding one target, is hit by another (circles: 70 m / 20 m round "
                 "each target at the contact; 900 m x 900 m round the meeting point)", fontsize=7)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return _save(fig, path, dpi=80)


def imazu_distance_figure(rows: list[dict[str, Any]], labels: Sequence[str], path: str) -> str:
    fig, ax = plt.subplots(figsize=(7.5, 3.0))
    x = np.array([r["case"] for r in rows])
    w = 0.8 / len(labels)
    for j, m in enumerate(labels):
        d = np.array([r["methods"][m]["d_min_m"] for r in rows])
        col = np.array([r["methods"][m]["collision"] for r in rows])
        xs = x - 0.4 + w * (j + 0.5)
        ax.bar(xs, d, width=w, color=METHOD_COLOURS.get(m), label=m)
        ax.plot(xs[col], d[col] + 3, "kx", ms=4)
    ax.axhline(SBG_INNER_M, color="0.5", ls="--", lw=0.7)
    ax.set_xticks(x)
    ax.tick_params(labelsize=6)
    ax.set_xlabel("Imazu case (cases 5-22 have 2-3 targets)", fontsize=7)
    ax.set_ylabel("min distance [m]", fontsize=7)
    ax.legend(fontsize=6, ncol=len(labels))
    ax.set_title("Imazu: minimum centre distance to any target (x = collision; dashed: SBG inner radius 20 m)", fontsize=8)
    fig.tight_layout()
    return _save(fig, path, dpi=80)


# --------------------------------------------------------------------------------------------------
# The experiment


def run_experiment(
    out_dir: str,
    situations: Sequence[str] = SITUATIONS,
    methods: Sequence[str] = METHODS,
    imazu_cases: Optional[Sequence[int]] = tuple(range(1, scenarios.IMAZU_CASES + 1)),
    ablation: bool = True,
    figures: bool = True,
    trace_every: int = 10,
    command: str = "",
) -> dict[str, Any]:
    """Runs everything and writes ``results.json``, ``results.md`` and the figures into ``out_dir``;
    returns the results dict (with the :class:`Run` objects under ``"_runs"``, not written)."""
    os.makedirs(out_dir, exist_ok=True)
    unknown = [s for s in situations if s not in SITUATIONS]
    if unknown:
        raise scenarios.InvalidValueError(f"invalid value for `situations`: {unknown} (allowed: {', '.join(SITUATIONS)})")
    runs: dict[tuple[str, str], Run] = {}
    refs: dict[str, Episode] = {}
    rows: dict[str, dict[str, Any]] = {}
    for s in situations:
        sc = scenarios.thesis(s)
        refs[s] = reference_run(sc)
        rows[s] = {}
        for m in methods:
            run = run_traced(sc, m, trace_every, s)
            runs[(s, m)] = run
            rows[s][m] = scenario_row(run, refs[s])
    ablations: dict[str, Any] = {}
    if ablation:
        for family, table in (("sbg", SBG_ABLATION), ("vo", VO_ABLATION)):
            ab_rows = {}
            for s in situations:
                sc = scenarios.thesis(s)
                ab_rows[s] = {lab: _short(scenario_row(run_traced(sc, lab, trace_every, s), refs[s])) for lab in table}
            ablations[family] = {"variants": {k: {"policy": v[0], "params": v[1]} for k, v in table.items()}, "thesis": ab_rows}
    imazu: dict[str, Any] = {}
    if imazu_cases:
        labels = [m for m in methods]
        im_rows = imazu_rows(labels, imazu_cases)
        imazu = {"rows": im_rows, "summary": _imazu_summary(im_rows, labels)}
        if ablation:
            ab_labels = list(SBG_ABLATION) + list(VO_ABLATION)
            ab = imazu_rows(ab_labels, imazu_cases)
            imazu["ablation_summary"] = _imazu_summary(ab, ab_labels)
    ref_info = {s: {"t_goal_s": _goal_time(scenarios.thesis(s))} for s in situations}
    result: dict[str, Any] = {
        "command": command,
        "version": _core.__version__,
        "definitions": DEFINITIONS,
        "reference": "pure path following (los) of the same scenario with the targets removed, run past the "
        "goal; with the targets present los is identical until its first contact",
        "reference_runs": ref_info,
        "situations": list(situations),
        "methods": list(methods),
        "thesis": rows,
        "ablation": ablations,
        "imazu": imazu,
    }
    if "los" in methods:
        result["reference_check"] = {
            s: _reference_check(runs[(s, "los")].episode, refs[s]) for s in situations if (s, "los") in runs
        }
    result["claims"] = claim_evidence(result)
    written: list[str] = []
    if figures:
        written = _write_figures(out_dir, runs, refs, situations, methods, imazu)
    result["figures"] = [os.path.basename(p) for p in written]
    with open(os.path.join(out_dir, "results.json"), "w", encoding="utf-8") as f:
        json.dump(result, f, indent=1, default=_json_default)
    with open(os.path.join(out_dir, "results.md"), "w", encoding="utf-8") as f:
        f.write(render_markdown(result))
    result["_runs"] = runs
    result["_refs"] = refs
    return result


def _json_default(x: Any) -> Any:
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    raise TypeError(type(x).__name__)


def _reference_check(los: Episode, ref: Episode) -> dict[str, Any]:
    n = len(los)
    return {"los_t_end_s": float(los.t[-1]), "max_position_difference_m": float(np.abs(los.own[:, :2] - ref.own[:n, :2]).max())}


def _short(row: dict[str, Any]) -> dict[str, Any]:
    keys = ("outcome", "collision", "d_min_m", "t_goal_s", "t_manoeuvre_s", "r_manoeuvre_m", "reversals", "wiggles",
            "int_fy", "fy_peaks", "max_xte_m", "overall")
    out = {k: row[k] for k in keys}
    out["d_min_per_target_m"] = [t["d_min_m"] for t in row["targets"]]
    out["sides"] = [t["side"] for t in row["targets"]]
    out["crossing"] = [t["crossing"] for t in row["targets"]]
    return out


def _write_figures(out: str, runs: Mapping[tuple[str, str], Run], refs: Mapping[str, Episode], situations: Sequence[str],
                   methods: Sequence[str], imazu: Mapping[str, Any]) -> list[str]:
    written = []
    avoiders = [m for m in methods if m != "los"]
    for (s, m), run in runs.items():
        if m == "los":
            continue
        name = _THESIS_FIG.get((s, m), f"traj_{s}_{m.replace(':', '_')}.png")
        written.append(trajectory_figure(run, os.path.join(out, name)))
    if avoiders:
        written.append(overview_figure(runs, situations, avoiders, os.path.join(out, "overview.png")))
    if "combined" in situations and avoiders:
        comb = [runs[("combined", m)] for m in avoiders]
        thesis_runs = [runs[("combined", m)] for m in ("sbg:thesis", "vo:thesis") if ("combined", m) in runs] or comb
        written += combined_figures(comb, refs["combined"], out, thesis_runs)
    if imazu:
        rows = imazu["rows"]
        if all(m in rows[0]["methods"] for m in ("vo:thesis", "sbg:thesis", "sbg:improved")):
            p = imazu_overlap_figure(rows, os.path.join(out, "imazu_overlap.png"))
            if p:
                written.append(p)
        written.append(imazu_distance_figure(rows, [m for m in methods if m != "los"], os.path.join(out, "imazu_min_distance.png")))
    return written


# --------------------------------------------------------------------------------------------------
# Claim evidence: the numbers behind each finding of the thesis's Chapters 6-8


def _get(rows: Mapping[str, Mapping[str, Any]], s: str, m: str) -> Optional[Mapping[str, Any]]:
    return rows.get(s, {}).get(m)


def _value(row: Mapping[str, Any], key: str) -> Any:
    """A row's column, or the per-target list of a target column."""
    if key in row:
        return row[key]
    return [t.get(key) for t in row["targets"]]


def claim_evidence(result: Mapping[str, Any]) -> dict[str, Any]:
    """Per claim, the measured numbers (only what the runs that were made can show)."""
    rows = result["thesis"]
    sits = [s for s in result["situations"]]
    ev: dict[str, Any] = {}
    pairs = [("vo:thesis", "sbg:thesis"), ("vo:improved", "sbg:improved")]

    # C1: both methods avoid collision and pass on the COLREGs side in the Chapter 6 situations.
    c1 = {}
    for s in (x for x in CHAPTER6 if x in sits):
        for m in ("vo:thesis", "sbg:thesis", "vo:improved", "sbg:improved"):
            r = _get(rows, s, m)
            if r is None:
                continue
            checks = []
            for t in r["targets"]:
                want_side = "port" if t["situation"] in ("HO", "OT-GW") else None
                ok_side = want_side is None or t["side"] == want_side
                ok_cross = t["situation"] != "CR-GW" or t["crossing"] == "astern"
                checks.append({"target": t["target"], "situation": t["situation"], "d_min_m": t["d_min_m"],
                               "side": t["side"], "crossing": t["crossing"], "colregs_side": ok_side and ok_cross,
                               "outside_inner_20m": t["d_min_m"] >= SBG_INNER_M})
            c1[f"{s}|{m}"] = {"collision": r["collision"], "targets": checks}
    ev["C1_avoid_and_colregs_side"] = c1

    def compare(keys: Sequence[str], situations: Iterable[str] = sits) -> dict[str, Any]:
        out = {}
        for s in situations:
            for vo, sbg in pairs:
                a, b = _get(rows, s, vo), _get(rows, s, sbg)
                if a is None or b is None:
                    continue
                out[f"{s}|{vo.split(':')[1]}"] = {k: {"vo": _value(a, k), "sbg": _value(b, k)} for k in keys}
        return out

    ok = [s for s in sits if s != "crossing_left"]
    ev["C2_rule8b_straighter_fewer_steps"] = compare(("reversals", "wiggles", "turns", "straight", "dpsi_deg", "rules"), ok)
    ev["C3_rule16_vo_acts_earlier"] = compare(("t_manoeuvre_s", "r_manoeuvre_m"))
    ev["C4_tau_peaks"] = compare(("fy_peaks", "fy_sat_s", "int_fy", "int_fx"), ok)
    ev["C5_sbg_deviates_more_returns_later"] = compare(("max_xte_m", "t_on_path_s", "t_goal_s", "delay_s", "dp_end_m", "dp_max_m"), ok)
    ev["C6_speed_and_heading_combined"] = compare(("speed_reversals", "u_min_mps", "reversals_first_30s", "t_on_heading_s"), [s for s in ("combined",) if s in sits])
    cl = {}
    for m in ("vo:thesis", "sbg:thesis", "vo:improved", "sbg:improved"):
        r = _get(rows, "crossing_left", m)
        if r is not None:
            t = r["targets"][0]
            cl[m] = {"collision": r["collision"], "d_min_m": t["d_min_m"], "t_manoeuvre_s": r["t_manoeuvre_s"],
                     "dpsi_port_deg": t["dpsi_port_deg"], "dpsi_starboard_deg": t["dpsi_starboard_deg"],
                     "r_manoeuvre_m": r["r_manoeuvre_m"], "crossing": t["crossing"], "side": t["side"],
                     "heading_range_deg": r["heading_range_deg"], "S17": r["rules"].get("S17"), "overall": r["overall"]}
    ev["C7_crossing_left_stand_on"] = cl
    if result.get("imazu"):
        ev["C8_imazu_overlap"] = result["imazu"]["summary"]
        if "ablation_summary" in result["imazu"]:
            ev["C8_imazu_ablation"] = result["imazu"]["ablation_summary"]
    return ev


# --------------------------------------------------------------------------------------------------
# Markdown


def _f(x: Any, nd: int = 1) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, float):
        if math.isnan(x):
            return "-"
        if math.isinf(x):
            return "inf"
        return f"{x:.{nd}f}"
    return str(x)


def _side_str(t: Mapping[str, Any]) -> str:
    s = t["side"][0].upper()
    if t.get("crossing"):
        s += "/" + t["crossing"]
    return s


def _table(head: Sequence[str], rows: Iterable[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def scenario_table(result: Mapping[str, Any]) -> str:
    """Table 1: outcome, distances, sides, timing and the overall COLREGs score, every method."""
    head = ["situation", "method", "collision", "d_min per target [m]", "side / crossing", "Δψ per target [deg]",
            "t_goal [s]", "delay [s]", "t_manoeuvre [s]", "r_manoeuvre [m]", "overall"]
    rows = []
    for s in result["situations"]:
        for m in result["methods"]:
            r = result["thesis"][s][m]
            rows.append([s, m, _f(r["collision"]), ", ".join(_f(t["d_min_m"]) for t in r["targets"]),
                         ", ".join(_side_str(t) for t in r["targets"]), ", ".join(_f(t["dpsi_deg"]) for t in r["targets"]),
                         _f(r["t_goal_s"]), _f(r.get("delay_s")), _f(r["t_manoeuvre_s"]), _f(r["r_manoeuvre_m"], 0),
                         _f(r["overall"], 2)])
    return _table(head, rows)


def quality_table(result: Mapping[str, Any]) -> str:
    """Table 2: manoeuvre quality of the avoiding methods."""
    head = ["situation", "method", "reversals", "wiggles", "turns", "straight", "∫\\|F_x\\| [s]", "F_x eased [s]",
            "∫\\|F_y\\| [s]", "F_y peaks", "F_y sat. [s]", "max xte [m]", "on path at [s]", "on heading at [s]",
            "speed reversals", "U_min [m/s]", "slowed [s]", "‖p−p_ref‖ at end [m]", "max \\|r\\| [deg/s]", "max ψ_d jump [deg]"]
    rows = []
    for s in result["situations"]:
        for m in (x for x in result["methods"] if x != "los"):
            r = result["thesis"][s][m]
            rows.append([s, m, str(r["reversals"]), str(r["wiggles"]), str(r["turns"]), _f(r["straight"], 2), _f(r["int_fx"]),
                         _f(r["fx_off_s"]), _f(r["int_fy"]), str(r["fy_peaks"]), _f(r["fy_sat_s"]), _f(r["max_xte_m"]),
                         _f(r["t_on_path_s"]), _f(r["t_on_heading_s"]), str(r["speed_reversals"]), _f(r["u_min_mps"], 2),
                         _f(r["t_slow_s"]), _f(r.get("dp_end_m")), _f(r["r_max_deg_s"], 2), _f(r["psi_d_jump_deg"])])
    return _table(head, rows)


def rules_table(result: Mapping[str, Any]) -> str:
    """Table 3: the COLREGs report's rule scores and S_safety (minimum over pairs) of the avoiding methods."""
    names = ("S8", "S13", "S14", "S15", "S16", "S17", "safety")
    rows = []
    for s in result["situations"]:
        for m in (x for x in result["methods"] if x != "los"):
            r = result["thesis"][s][m]
            rows.append([s, m] + [_f(r["rules"].get(n), 2) for n in names] + [_f(r["overall"], 2)])
    return _table(["situation", "method", *names, "overall"], rows)


#: Claim tables: title -> (situations filter, columns).
_CLAIM_TABLES = (
    ("Rule 8(b): heading changes (C2)", "C2_rule8b_straighter_fewer_steps",
     ("reversals", "wiggles", "turns", "straight", "dpsi_deg")),
    ("Rule 16: first manoeuvre (C3)", "C3_rule16_vo_acts_earlier", ("t_manoeuvre_s", "r_manoeuvre_m")),
    ("Control forces (C4)", "C4_tau_peaks", ("fy_peaks", "fy_sat_s", "int_fy")),
    ("Deviation and return (C5)", "C5_sbg_deviates_more_returns_later",
     ("max_xte_m", "t_on_path_s", "delay_s", "dp_end_m")),
    ("Combined situation: speed and heading, Figs. 6.11-6.12 (C6)", "C6_speed_and_heading_combined",
     ("speed_reversals", "u_min_mps", "reversals_first_30s", "t_on_heading_s")),
)


def _cell(v: Any, column: str) -> str:
    if isinstance(v, list):
        return "/".join(_f(x, 0) if isinstance(x, float) else _f(x) for x in v)
    return _f(v, 2 if column in ("straight", "u_min_mps") else 1)


def claim_tables(result: Mapping[str, Any]) -> str:
    """The claim evidence as tables, VO beside SBG (same preset family) per situation."""
    out = []
    for title, key, cols in _CLAIM_TABLES:
        ev = result["claims"].get(key) or {}
        if not ev:
            continue
        head = ["situation", "presets"] + [f"{c} {w}" for c in cols for w in ("VO", "SBG")]
        rows = []
        for k, v in ev.items():
            s, p = k.split("|")
            rows.append([s, p] + [_cell(v[c][w], c) for c in cols for w in ("vo", "sbg")])
        out += [f"### {title}", "", _table(head, rows), ""]
    cl = result["claims"].get("C7_crossing_left_stand_on")
    if cl:
        head = ["method", "collision", "d_min [m]", "t_manoeuvre [s]", "r_manoeuvre [m]", "largest turn to port / "
                "starboard before CPA [deg]", "side / crossing", "S17", "overall"]
        rows = [[m, _f(x["collision"]), _f(x["d_min_m"]), _f(x["t_manoeuvre_s"]), _f(x["r_manoeuvre_m"], 0),
                 f"{_f(x['dpsi_port_deg'])} / {_f(x['dpsi_starboard_deg'])}",
                 _side_str({"side": x["side"], "crossing": x["crossing"]}), _f(x["S17"], 2), _f(x["overall"], 2)]
                for m, x in cl.items()]
        out += ["### Crossing from the left, the target does not give way (C7)", "", _table(head, rows), ""]
    return "\n".join(out)


def imazu_table(result: Mapping[str, Any]) -> str:
    im = result["imazu"]
    labels = list(im["summary"])
    lines = ["| case | targets | " + " | ".join(labels) + " |", "|" + "---|" * (len(labels) + 2)]
    for r in im["rows"]:
        cells = []
        for m in labels:
            x = r["methods"][m]
            tag = " **X**" if x["collision"] else (" T" if x["outcome"] == "time_limit" else "")
            cells.append(f"{x['d_min_m']:.1f}{tag}")
        lines.append(f"| {r['case']} | {r['n_targets']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def imazu_summary_table(summary: Mapping[str, Any]) -> str:
    lines = ["| method | collisions (of 22) | single-target | multi-target | hit by a target the own ship stands on "
             "for (CR-SO) | hit by a target it gives way to | SBG at contact: stood on / avoiding another / avoiding "
             "it / path following | time limits | worst d_min [m] | median d_min [m] | median t_goal [s] | mean overall |",
             "|" + "---|" * 12]
    for m, x in summary.items():
        dg = x.get("diagnoses")
        dgs = " / ".join(str(v) for v in dg.values()) if dg else "-"
        lines.append(f"| {m} | {x['collisions']} ({', '.join(map(str, x['collision_cases'])) or '-'}) | "
                     f"{x['collisions_single']}/{x['n_single']} | {x['collisions_multi']}/{x['n_multi']} | {x['hits_on_stand_on']} "
                     f"| {x['hits_on_give_way']} | {dgs} | {x['time_limits']} | {x['worst_d_min_m']:.1f} | {x['median_d_min_m']:.1f} "
                     f"| {_f(x['median_t_goal_s'])} | {x['mean_overall']:.2f} |")
    return "\n".join(lines)


def overlap_table(result: Mapping[str, Any]) -> str:
    """Multi-target Imazu cases: time inside two outer circles at once, and what SBG was doing when hit."""
    rows = [r for r in result["imazu"]["rows"] if r["n_targets"] > 1]
    labels = [m for m in ("sbg:thesis", "sbg:improved", "vo:thesis") if m in result["imazu"]["summary"]]
    if "sbg:thesis" not in labels:
        return ""
    lines = ["| case | targets | sbg:thesis: time inside ≥2 outer (70 m) circles [s] | sbg:thesis: target hit (scoring "
             "situation) | sbg:thesis at contact: avoiding (its situation, side) | diagnosis | "
             + " | ".join(f"{m} d_min [m]" for m in labels) + " |", "|" + "---|" * (6 + len(labels))]
    for r in rows:
        x = r["methods"]["sbg:thesis"]
        hit = f"{x['hit_target']} ({x['hit_situation']})" if x["collision"] else "-"
        a = x.get("sbg_at_contact") or {}
        doing = (f"{a['avoiding_target']} ({a['situation']}, {a['side'] or 'keep course'})"
                 if a.get("avoiding_target") is not None else (a.get("mode") or "-"))
        lines.append(f"| {r['case']} | {r['n_targets']} | {x['overlap_s']:.1f} | {hit} | {doing if a else '-'} | "
                     f"{a.get('diagnosis', '-')} | "
                     + " | ".join(f"{r['methods'][m]['d_min_m']:.1f}{' X' if r['methods'][m]['collision'] else ''}" for m in labels) + " |")
    return "\n".join(lines)


def ablation_table(result: Mapping[str, Any], family: str) -> str:
    ab = result["ablation"].get(family)
    if not ab:
        return ""
    labels = list(ab["variants"])
    lines = ["| situation | " + " | ".join(labels) + " |", "|" + "---|" * (len(labels) + 1)]
    for s, per in ab["thesis"].items():
        cells = []
        for lab in labels:
            r = per[lab]
            d = "/".join(f"{d:.0f}" for d in r["d_min_per_target_m"])
            cells.append(("HIT " if r["collision"] else "") + f"{d} m, {_f(r['t_manoeuvre_s'])} s")
        lines.append(f"| {s} | " + " | ".join(cells) + " |")
    im = result["imazu"].get("ablation_summary", {})
    if im:
        lines.append("| Imazu collisions | " + " | ".join(
            f"{im[lab]['collisions']} ({', '.join(map(str, im[lab]['collision_cases'])) or '-'})" for lab in labels) + " |")
        lines.append("| Imazu worst d_min [m] | " + " | ".join(f"{im[lab]['worst_d_min_m']:.1f}" for lab in labels) + " |")
        if family == "sbg":
            lines.append("| Imazu, at contact: stood on / avoiding another / avoiding it / path following | " + " | ".join(
                " / ".join(str(v) for v in (im[lab]["diagnoses"] or {}).values()) or "-" for lab in labels) + " |")
    return "\n".join(lines)


def render_markdown(result: Mapping[str, Any]) -> str:
    out = [
        "# Thesis Chapter 6 reproduction: results",
        "",
        f"Generated by `{result['command'] or 'colregs_gym.experiments.thesis'}` (colregs-gym {result['version']}).",
        "",
        "## Definitions",
        "",
    ]
    out += [f"- `{k}`: {v}" for k, v in result["definitions"].items()]
    out += ["", f"Reference run: {result['reference']}."]
    if result.get("reference_check"):
        out += ["", "Check that `los` equals the no-target reference until its contact: " + ", ".join(
            f"{s}: contact at {v['los_t_end_s']:.1f} s, max |Δp| {v['max_position_difference_m']:.3g} m"
            for s, v in result["reference_check"].items())]
    out += ["", "Path following without targets reaches the last waypoint at: " + ", ".join(
        f"{s} {_f(v['t_goal_s'])} s" for s, v in result["reference_runs"].items())]
    out += ["", "## Thesis situations", "", "### Table 1: outcome", "",
            "Side: P/S/A = the target on the own ship's port/starboard side (or dead ahead) at the closest approach; "
            "for crossings, whether the own ship crossed the target's track ahead of or astern of it. Δψ: the "
            "COLREGs report's largest course change before the closest approach.", "", scenario_table(result), "",
            "### Table 2: manoeuvre quality", "", quality_table(result), "", "### Table 3: COLREGs rule scores", "",
            rules_table(result), "", "## Claim evidence", "", claim_tables(result)]
    for fam in ("sbg", "vo"):
        t = ablation_table(result, fam)
        if t:
            ab = result["ablation"][fam]["variants"]
            out += ["", f"## Ablation: {fam.upper()} (d_min per target, first manoeuvre)", "",
                    "Variants: " + "; ".join(f"`{k}` = `{v['policy']}` + {json.dumps(v['params'])}" for k, v in ab.items()), "", t]
    if result.get("imazu"):
        out += ["", "## Imazu cases (minimum distance to any target [m]; **X** collision, T time limit)", "",
                imazu_table(result), "", imazu_summary_table(result["imazu"]["summary"]), ""]
        ot = overlap_table(result)
        if ot:
            out += ["### Multi-target cases: overlapping SBG circles", "", ot, ""]
    out += ["(Every number of the claim tables is also in `results.json` under `claims`.)", ""]
    if result.get("figures"):
        out += ["## Figures", ""] + [f"- `{f}`" for f in result["figures"]]
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------------------------------
# Command line


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m colregs_gym.experiments.thesis",
        description="Reproduce the thesis's Chapter 6 (VO and SBG) and measure each of its claims.",
    )
    ap.add_argument("--out", required=True, help="output directory (results.json, results.md, figures)")
    ap.add_argument("--situations", nargs="+", default=list(SITUATIONS), choices=SITUATIONS, metavar="NAME",
                    help=f"thesis situations (default: all of {', '.join(SITUATIONS)})")
    ap.add_argument("--methods", nargs="+", default=list(METHODS), metavar="NAME",
                    help=f"methods (default: {' '.join(METHODS)})")
    ap.add_argument("--imazu", nargs="*", type=int, default=None, metavar="CASE",
                    help="Imazu cases (default: all 22; give none to skip)")
    ap.add_argument("--no-ablation", action="store_true", help="skip the SBG/VO ablations")
    ap.add_argument("--no-figures", action="store_true", help="write the tables only")
    ap.add_argument("--trace-every", type=int, default=10, help="samples between pilot-state snapshots (default 10)")
    args = ap.parse_args(argv)
    cases = list(range(1, scenarios.IMAZU_CASES + 1)) if args.imazu is None else args.imazu
    cmd = "python -m colregs_gym.experiments.thesis " + " ".join(argv if argv is not None else sys.argv[1:])
    res = run_experiment(args.out, args.situations, args.methods, cases, not args.no_ablation, not args.no_figures,
                         args.trace_every, command=cmd.strip())
    print(render_markdown({k: v for k, v in res.items() if not k.startswith("_")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
