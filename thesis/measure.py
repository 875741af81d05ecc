"""Measurements of the thesis reproduction, every one from the recorded arrays of
:class:`colregs_gym.Episode` (and, for SBG at a contact, the pilot's debug trace).

The COLREGs thresholds are not restated here: they are read from the Rust core's default scoring
config (:func:`scoring_defaults`, ``env/src/scoring/config.rs``), the config the runs of
:mod:`.runs` are scored with. Where the core's COLREGs report already has a number (the Rule 8(b)
wiggle count, the course changes ``dpsi``, the rule scores), the rows take it from the report. The
other constants below are properties of this experiment's own measures (see :data:`DEFINITIONS`).

Frame: NED, ``x`` north, ``y`` east, headings clockwise from north.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from colregs_gym import _core, scenarios
from colregs_gym.episode import Episode
from colregs_gym.scenarios import ScenarioLike
from colregs_gym.sim import Policy, simulate_many

from .runs import CHAPTER6, SBG_INNER_M, SBG_OUTER_M, SITUATIONS, Run, goal_time, policy_for, run_traced

__all__ = [
    "scoring_defaults",
    "DEFINITIONS",
    "ranges",
    "speed_over_ground",
    "force_limits",
    "closest_approach",
    "relative_bearing_deg",
    "passing_side",
    "crossing_order",
    "reversals",
    "first_manoeuvre",
    "tau_stats",
    "scenario_row",
    "reference_check",
    "DIAGNOSES",
    "sbg_at_contact",
    "imazu_rows",
    "imazu_summary",
    "claim_evidence",
]


def scoring_defaults() -> dict[str, Any]:
    """The Rust core's default scoring config (every section of ``ScoringConfig``), as a dict."""
    return _core.validate_scoring({})


_SCORING = scoring_defaults()

# Thresholds of the COLREGs report, from the core's scoring config.
#: First manoeuvre: a heading change of at least this [deg] (``encounter.maneuver_course_deg``) ...
MANOEUVRE_DEG: float = _SCORING["encounter"]["maneuver_course_deg"]
#: ... or a speed change of at least this [m/s] (``encounter.maneuver_speed_mps``).
MANOEUVRE_MPS: float = _SCORING["encounter"]["maneuver_speed_mps"]
#: Hysteresis of a heading reversal [deg]: the report's wiggle detector's (``rule8.wiggle_min_deg``).
REVERSAL_DEG: float = _SCORING["rule8"]["wiggle_min_deg"]
#: The report counts a reversal as a Rule 8(b) wiggle when its swing is below this [deg]
#: (``rule8.wiggle_max_deg``); above :data:`REVERSAL_DEG`.
WIGGLE_MAX_DEG: float = _SCORING["rule8"]["wiggle_max_deg"]

# The thesis vessel and its set-points (the core's thesis presets, env/src/presets.rs), for the text of
# DEFINITIONS; the measurements read the limits of each run's own scenario.
_THESIS_PRESET = scenarios.thesis(SITUATIONS[0]).data
_ACTUATOR = _THESIS_PRESET["vessel"]["actuator"]
_FX_MAX_N: float = _ACTUATOR["fx_max"]
_FX_ASTERN_N: float = abs(_ACTUATOR["fx_min"])
_FY_MAX_N: float = max(abs(_ACTUATOR["fy_min"]), abs(_ACTUATOR["fy_max"]))
_CRUISE_MPS: float = _THESIS_PRESET["own_ship"]["cruise_speed_mps"]
_TOP_SPEED_MPS: float = _THESIS_PRESET["own_ship"]["speed_mps"]  # the presets start at top speed

# Constants of this experiment's own measures (see DEFINITIONS).
DEAD_AHEAD_DEG = 1.0  # passing side "ahead" within this relative bearing [deg]
SPEED_REVERSAL_MPS = 0.05  # hysteresis of a speed reversal [m/s]
TURN_RATE_DEG_S = 1.0  # a turn: |r| at least this [deg/s] ...
TURN_GAP_S = 1.0  # ... merging gaps shorter than this [s] ...
TURN_MIN_DEG = 2.0  # ... and changing the heading by at least this [deg]
STRAIGHT_RATE_DEG_S = 0.5  # straight running: |r| below this [deg/s]
EARLY_S = 30.0  # the early part of the run, for its heading reversals (claim C6, Fig. 6.12) [s]
PEAK_LEVEL = 0.5  # a tau peak: |F_y| at least this fraction of its limit
SATURATED = 0.99  # saturated: |F_y| at least this fraction of its limit
FX_ON = 0.95  # surge force below this fraction of its forward limit: the speed controller eases off
SLOW_MPS = 0.2  # slowed down: speed over ground this far below the initial speed [m/s]
ON_PATH_M = 2.0  # back on the path: |cross-track error| at most this [m] from then on
ON_HEADING_DEG = 2.0  # heading settled: |psi - path bearing| at most this [deg] from then on

#: How each column of the tables is measured (also written into results.json).
DEFINITIONS = {
    "d_min_m": "minimum centre-to-centre distance to each target over the run [m]",
    "t_cpa_s": "time of that minimum [s]",
    "side": "side of the own ship the target is on at that minimum: relative bearing "
    f"beta = bearing(own->target) - psi_own, wrapped to (-180, 180]; port if beta < -{DEAD_AHEAD_DEG:g} deg, "
    f"starboard if beta > {DEAD_AHEAD_DEG:g} deg, else ahead (P/S/A in the table)",
    "crossing": "crossings (the scoring report classifies the pair CR-GW or CR-SO): where the own ship first "
    "crosses the target's straight track, 'ahead' if it is then in front of the target along the "
    "target's course, 'astern' if behind; '-' if it never crosses",
    "t_goal_s": "time the own ship reaches its last waypoint (the run stops there) [s]; '-' if it does not",
    "delay_s": "t_goal minus the same for pure path following with the targets removed [s]",
    "reversals": f"heading reversals: turning points of the unwrapped heading confirmed by a {REVERSAL_DEG} deg "
    "hysteresis (the COLREGs report's wiggle detector, on the heading, every swing counted)",
    "wiggles": "the COLREGs report's Rule 8(b) wiggle count: reversals of the course over ground with a swing "
    f"in ({REVERSAL_DEG:g}, {WIGGLE_MAX_DEG:g}) deg",
    "turns": f"heading steps: maximal runs of |r| >= {TURN_RATE_DEG_S} deg/s (gaps < {TURN_GAP_S} s merged) that "
    f"change the heading by >= {TURN_MIN_DEG} deg",
    "straight": f"fraction of the run with |r| < {STRAIGHT_RATE_DEG_S} deg/s",
    "t_manoeuvre_s": f"first own-ship manoeuvre from t = 0: first sample with |psi - psi(0)| >= {MANOEUVRE_DEG} deg "
    f"or |U - U(0)| >= {MANOEUVRE_MPS} m/s (U speed over ground), the COLREGs report's t_maneuver thresholds "
    "applied to the whole run",
    "r_manoeuvre_m": "distance to the nearest target at t_manoeuvre [m]",
    "int_fx": f"integral of |F_x| / F_x,lim dt over the run [s], F_x,lim = {_FX_MAX_N:g} N forward, {_FX_ASTERN_N:g} N "
    "astern (the limit on the force's side)",
    "int_fy": f"integral of |F_y| / {_FY_MAX_N:g} N dt over the run [s] (the yaw moment is l_r F_y, so its integral "
    f"normalised by l_r * {_FY_MAX_N:g} N is the same number)",
    "fy_peaks": f"number of maximal runs with |F_y| >= {PEAK_LEVEL} * {_FY_MAX_N:g} N",
    "fy_sat_s": f"time with |F_y| >= {SATURATED} * {_FY_MAX_N:g} N (the yaw actuator saturated) [s]",
    "fx_off_s": f"time with F_x < {FX_ON} * {_FX_MAX_N:g} N [s] (the {_CRUISE_MPS:g} m/s set-point is above the "
    f"{_TOP_SPEED_MPS:.2f} m/s top speed, so F_x sits at its limit whenever the pilot asks for the cruise speed)",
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


# --------------------------------------------------------------------------------------------------
# Episode measurements


def _wrap_deg(a: Any) -> Any:
    """Angles wrapped to (-180, 180] [deg]."""
    w = np.mod(np.asarray(a, dtype=float) + 180.0, 360.0) - 180.0
    w = np.where(w == -180.0, 180.0, w)
    return float(w) if np.ndim(w) == 0 else w


def speed_over_ground(ep: Episode) -> np.ndarray:
    """``(n,)`` own-ship speed over ground [m/s]."""
    return np.hypot(ep.own[:, 3], ep.own[:, 4])


def force_limits(ep: Episode) -> dict[str, float]:
    """The actuator limits of the episode's vessel: ``fx_max``, ``fx_min`` (astern, negative) and
    ``fy_max`` (the larger magnitude of the two sides) [N]."""
    a = ep.scenario.data["vessel"]["actuator"]
    return {"fx_max": a["fx_max"], "fx_min": a["fx_min"], "fy_max": max(abs(a["fy_min"]), abs(a["fy_max"]))}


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
    ``"ahead"`` when its relative bearing is within :data:`DEAD_AHEAD_DEG` of dead ahead (a head-on
    collision)."""
    _, i = closest_approach(ep, k)
    beta = relative_bearing_deg(ep, k, i)
    if abs(beta) < DEAD_AHEAD_DEG:
        return "ahead"
    return "port" if beta < 0.0 else "starboard"


def crossing_order(ep: Episode, k: int) -> str | None:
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


def reversals(signal: npt.ArrayLike, h: float) -> list[tuple[int, float]]:
    """Turning points of ``signal`` confirmed by the hysteresis ``h``, as ``(index, swing)``: the
    core's detector of the COLREGs report's Rule 8(b) wiggle count (``_core.reversals``) with every
    swing kept. The report counts only the swings in ``(h, rule8.wiggle_max_deg)`` on the course over
    ground (``Episode.colregs["wiggles"]``, the rows' ``wiggles`` column); the ``reversals`` columns
    count them all."""
    return list(_core.reversals(np.ascontiguousarray(signal, dtype=np.float64), float(h)))


def _runs(mask: np.ndarray, gap: int = 0) -> list[tuple[int, int]]:
    """Maximal ``[start, end)`` runs of True in ``mask``, merging gaps of at most ``gap`` samples."""
    idx = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(np.int8), [0]))))
    runs = [(int(a), int(b)) for a, b in zip(idx[::2], idx[1::2], strict=True)]
    merged: list[tuple[int, int]] = []
    for a, b in runs:
        if merged and a - merged[-1][1] <= gap:
            merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    return merged


def first_manoeuvre(ep: Episode) -> tuple[float | None, float | None]:
    """``(t, range to the nearest target)`` of the first sample whose heading differs from the initial
    one by at least :data:`MANOEUVRE_DEG` or whose speed over ground differs by at least
    :data:`MANOEUVRE_MPS`; ``(None, None)`` if none.

    The thresholds are the COLREGs report's, but the window is not: the report's per-pair
    ``t_maneuver_s`` (kept in the rows as ``t_maneuver_report_s``) starts at that pair's detection and
    uses the course over ground, this is the first manoeuvre of the run."""
    dpsi = np.abs(_wrap_deg(np.degrees(ep.own[:, 2] - ep.own[0, 2])))
    u = speed_over_ground(ep)
    hit = np.flatnonzero((dpsi >= MANOEUVRE_DEG) | (np.abs(u - u[0]) >= MANOEUVRE_MPS))
    if hit.size == 0:
        return None, None
    i = int(hit[0])
    r = ranges(ep)
    return float(ep.t[i]), (float(r[:, i].min()) if r.shape[0] else None)


def tau_stats(ep: Episode) -> dict[str, Any]:
    """Normalised control-force integrals and peak counts (see :data:`DEFINITIONS`). ``tau[i]`` is
    held from sample ``i`` to ``i + 1``, so the last sample is not integrated."""
    lim = force_limits(ep)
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


def _settle_time(t: np.ndarray, err: np.ndarray, tol: float) -> float | None:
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


def _pair_situations(ep: Episode) -> list[str | None]:
    """The COLREGs report's situation of each target (None for a target it does not list)."""
    sit: list[str | None] = [None] * ep.targets.shape[0]
    for p in (ep.colregs or {}).get("pairs", []):
        sit[p["target"]] = p["situation"]
    return sit


def scenario_row(run: Run, reference: Episode | None = None) -> dict[str, Any]:
    """The table row of one run (every column of :data:`DEFINITIONS`). ``reference`` is
    :func:`.runs.reference_run` of the same scenario, for the delay and the position difference."""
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
    u = speed_over_ground(ep)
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
        "reversals_first_30s": len(reversals(psi[t <= EARLY_S], REVERSAL_DEG)),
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
        ref_goal = goal_time(ep.scenario)
        row["delay_s"] = (row["t_goal_s"] - ref_goal) if (goal and ref_goal is not None) else None
        row["dp_end_m"] = float(diff[-1])
        row["dp_max_m"] = float(diff.max())
    return row


def reference_check(los: Episode, ref: Episode) -> dict[str, Any]:
    """How far ``los`` (with the targets) strays from the no-target reference before its contact."""
    n = len(los)
    return {"los_t_end_s": float(los.t[-1]), "max_position_difference_m": float(np.abs(los.own[:, :2] - ref.own[:n, :2]).max())}


# --------------------------------------------------------------------------------------------------
# Imazu


def _overlap_time(ep: Episode, r_outer: float) -> float:
    """Time the own ship spends inside the outer circles (radius ``r_outer``) of two or more targets at
    once [s]: the situation SBG without merging cannot resolve."""
    r = ranges(ep)
    if r.shape[0] < 2:
        return 0.0
    return float(np.count_nonzero((r <= r_outer).sum(axis=0) >= 2) * ep.dt)


#: The diagnoses of :func:`sbg_at_contact`, in the order the tables list them.
DIAGNOSES = ("stood on", "avoiding another target", "avoiding it", "path following")


def sbg_at_contact(run: Run) -> dict[str, Any] | None:
    """What an SBG pilot was doing at the last trace entry before the contact (None without a
    contact): its mode, the target it was avoiding (the plan's anchor, as a target index), the
    situation and side it had chosen for it, and a diagnosis:

    * ``stood on``: its plan was for the target that hit it (or its merged cluster), keeping course
      (crossing from the left): a plan without waypoints, which is path following in the thesis's
      Algorithm 2 and an obstacle-avoidance mode for the improved preset's stand-on net;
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
    # A stand-on plan (no side, no waypoints) is in force in path following too (Algorithm 2).
    act = d.get("active")
    if act is not None and d.get("mode") != "obstacle_avoidance" and act.get("side") is not None:
        act = None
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
    spent inside two or more of SBG's outer circles (:data:`.runs.SBG_OUTER_M`) at once, and for SBG
    :func:`sbg_at_contact`."""
    cases = list(cases)
    scs = [scenarios.imazu(c) for c in cases]
    per_method: dict[str, list[Run]] = {}
    for label in labels:
        name, params = policy_for(label)
        if name.startswith("sbg"):
            per_method[label] = [run_traced(sc, label, trace_every, f"imazu:{c}") for sc, c in zip(scs, cases, strict=True)]
        else:
            batch: list[ScenarioLike] = list(scs)
            eps = simulate_many(batch, Policy(name, **params), threads=1)
            per_method[label] = [Run(f"imazu:{c}", label, ep) for ep, c in zip(eps, cases, strict=True)]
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


def imazu_summary(rows: list[dict[str, Any]], labels: Sequence[str]) -> dict[str, Any]:
    """Per method, the collision counts (all, single-, multi-target, by the role of the target hit),
    distances, goal times, mean overall score and, for SBG, the :func:`sbg_at_contact` diagnoses."""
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
            "diagnoses": {k: sum(1 for x in ms if (x["sbg_at_contact"] or {}).get("diagnosis") == k) for k in DIAGNOSES}
            if any(x["sbg_at_contact"] for x in ms) else None,
        }
    return out


# --------------------------------------------------------------------------------------------------
# Claim evidence: the numbers behind each finding of the thesis's Chapters 6-8


def _get(rows: Mapping[str, Mapping[str, Any]], s: str, m: str) -> Mapping[str, Any] | None:
    return rows.get(s, {}).get(m)


def _value(row: Mapping[str, Any], key: str) -> Any:
    """A row's column, or the per-target list of a target column."""
    if key in row:
        return row[key]
    return [t.get(key) for t in row["targets"]]


def claim_evidence(result: Mapping[str, Any]) -> dict[str, Any]:
    """Per claim, the measured numbers (only what the runs that were made can show)."""
    rows = result["thesis"]
    sits = list(result["situations"])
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
    ev["C6_speed_and_heading_combined"] = compare(("speed_reversals", "u_min_mps", "reversals_first_30s", "t_on_heading_s"),
                                                  [s for s in ("combined",) if s in sits])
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
