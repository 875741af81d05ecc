"""Path following in a current: plain LOS against its sideslip-compensated and integral (ILOS) forms.

``python -m thesis.disturbances --out docs/figures/disturbance_los_ilos.png``
prints the steady cross-track errors of docs/environment.md and draws its figure (``--baselines N``
adds the baselines on N random encounters in a random current): (a) the
cross-track error over time in a 1 m/s current across the path, (b) the steady cross-track error
against the current's speed, with plain LOS's analytic value ``Δ V_c / sqrt(u_r² − V_c²)`` (``u_r``
the surge speed through the water, measured) beside the simulated one.

Frame: NED; the path runs north from the origin, the current flows east (to starboard of the path).
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from colregs_gym import scenarios
from colregs_gym.sim import simulate, simulate_many

__all__ = ["MODES", "crossing_current", "steady_cross_track", "measure", "figure", "baselines", "main"]

MODES = ("none", "sideslip", "integral")
LOOKAHEAD_M = 40.0


def crossing_current(
    mode: str, current_mps: float, cruise_mps: float = 8.0, duration_s: float = 300.0, wind_mps: float = 0.0
) -> dict[str, Any]:
    """A straight path north at ``cruise_mps`` with a current of ``current_mps`` flowing east (and a
    wind of ``wind_mps`` from the west), no targets."""
    doc: dict[str, Any] = {
        "name": f"crossing-current-{mode}-{current_mps:g}",
        "dt_s": 0.1,
        "duration_s": duration_s,
        "stop_at_goal": False,
        "own_ship": {
            "position_m": [0, 0],
            "heading_deg": 0,
            "speed_mps": cruise_mps,
            "waypoints_m": [[0, 0], [cruise_mps * duration_s * 2, 0]],
            "cruise_speed_mps": cruise_mps,
        },
        "los": {"compensation": mode},
    }
    env: dict[str, Any] = {}
    if current_mps > 0:
        env["current"] = {"speed_mps": current_mps, "direction_deg": 90}
    if wind_mps > 0:
        env["wind"] = {"speed_mps": wind_mps, "direction_deg": 270}
    if env:
        doc["environment"] = env
    return doc


def steady_cross_track(
    mode: str, current_mps: float, cruise_mps: float = 8.0, last_s: float = 60.0, wind_mps: float = 0.0
) -> tuple[float, float]:
    """Mean cross-track error [m] over the last ``last_s`` seconds, and the mean surge speed through
    the water ``u_r = u − u_c`` [m/s] over them."""
    return _steady(mode, current_mps, cruise_mps, last_s, wind_mps)[:2]


def _steady(mode: str, current_mps: float, cruise_mps: float, last_s: float, wind_mps: float) -> tuple[float, float, float]:
    """``(mean e, mean u_r, max |e − mean e|)`` over the last ``last_s`` seconds."""
    ep = simulate(crossing_current(mode, current_mps, cruise_mps, wind_mps=wind_mps))
    k = int(round(last_s / ep.dt))
    psi, u = ep.own[-k:, 2], ep.own[-k:, 3]
    u_c = current_mps * np.sin(psi)  # the east-going current along the bow
    e = ep.cross_track[-k:]
    m = float(np.mean(e))
    return m, float(np.mean(u - u_c)), float(np.max(np.abs(e - m)))


def measure(speeds: Sequence[float] = (0.25, 0.5, 1.0, 1.5, 2.0), cruise_mps: float = 8.0) -> list[dict[str, float]]:
    """One row per current speed: the steady cross-track error of each mode and plain LOS's analytic one."""
    rows = []
    for v in speeds:
        row: dict[str, float] = {"current_mps": v}
        for mode in MODES:
            e, u_r, swing = _steady(mode, v, cruise_mps, 60.0, 0.0)
            row[mode] = e
            row[f"{mode}_swing"] = swing
            if mode == "none":
                row["analytic_none"] = LOOKAHEAD_M * v / math.sqrt(u_r * u_r - v * v)
        rows.append(row)
    return rows


def figure(path: str, rows: Sequence[dict[str, float]], cruise_mps: float = 8.0) -> None:
    """Draws the two panels into ``path`` (any matplotlib format)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    colours = {"none": "tab:red", "sideslip": "tab:blue", "integral": "tab:green"}
    labels = {"none": "LOS (thesis eq. 5.1)", "sideslip": "LOS − β (eq. 3.22)", "integral": "ILOS (κ = 1 m/s)"}
    for mode in MODES:
        ep = simulate(crossing_current(mode, 1.0, cruise_mps))
        a.plot(ep.t, ep.cross_track, color=colours[mode], label=labels[mode])
    a.axhline(0.0, color="0.6", lw=0.8)
    a.set_xlabel("time [s]")
    a.set_ylabel("cross-track error e [m] (+ downstream)")
    a.set_title(f"(a) 1 m/s current across the path, {cruise_mps:g} m/s")
    a.legend()
    v = [r["current_mps"] for r in rows]
    for mode in MODES:
        b.plot(v, [r[mode] for r in rows], "o-", color=colours[mode], label=labels[mode])
    b.plot(v, [r["analytic_none"] for r in rows], "k--", lw=1, label="Δ V_c / √(u_r² − V_c²)")
    b.set_xlabel("current speed V_c [m/s]")
    b.set_ylabel("steady cross-track error [m]")
    b.set_title("(b) steady state (mean of the last 60 s of 300 s)")
    b.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


#: The settings of :func:`baselines`: (label, random generator options, surge feedforward, LOS compensation).
BASELINE_SETTINGS: tuple[tuple[str, dict[str, Any], str, str], ...] = (
    ("calm", {}, "ground", "none"),
    ("current", {"current_speed_mps": [0.5, 1.5]}, "ground", "none"),
    ("current, feedforward water", {"current_speed_mps": [0.5, 1.5]}, "water", "none"),
    ("current, feedforward water, ILOS", {"current_speed_mps": [0.5, 1.5]}, "water", "integral"),
)


def baselines(n: int, policies: Sequence[str] = ("los", "vo:improved", "sbg:improved")) -> list[dict[str, Any]]:
    """Outcomes of ``policies`` on random encounters 0..n-1 calm and in a random current (0.5-1.5 m/s,
    any direction), with the thesis's controller and guidance and with the compensations: one row per
    (policy, setting) with the goal, collision and time-limit counts and the mean |cross-track| [m]."""
    rows = []
    for pol in policies:
        for label, cfg, ff, comp in BASELINE_SETTINGS:
            docs = []
            for i in range(n):
                d = scenarios.random(i, **cfg).data
                if ff != "ground":
                    d.setdefault("controller", {})["surge_feedforward"] = ff
                if comp != "none":
                    d.setdefault("los", {})["compensation"] = comp
                docs.append(d)
            eps = simulate_many(docs, pol)
            outcomes = [e.outcome for e in eps]
            rows.append(
                {
                    "policy": pol,
                    "setting": label,
                    "goal": outcomes.count("goal"),
                    "collision": outcomes.count("collision"),
                    "time_limit": outcomes.count("time_limit"),
                    "mean_abs_cross_track_m": float(np.mean([np.mean(np.abs(e.cross_track)) for e in eps])),
                }
            )
    return rows


def main(argv: Sequence[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="write the figure here")
    ap.add_argument("--cruise", type=float, default=8.0, help="cruise speed [m/s]")
    ap.add_argument("--baselines", type=int, default=0, metavar="N", help="also run the baselines on N random encounters")
    args = ap.parse_args(argv)
    rows = measure(cruise_mps=args.cruise)
    print("steady cross-track error e [m], mean (± largest swing about it) over the last 60 s of 300 s")
    print("| current [m/s] | LOS | LOS analytic | LOS − β | ILOS |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['current_mps']:g} | {r['none']:.3f} (± {r['none_swing']:.3f}) | {r['analytic_none']:.3f} "
            f"| {r['sideslip']:.3f} (± {r['sideslip_swing']:.2f}) | {r['integral']:.3f} (± {r['integral_swing']:.3f}) |"
        )
    wind = [_steady(mode, 0.0, args.cruise, 60.0, 10.0) for mode in MODES]
    print(
        f"| no current, 10 m/s wind from the beam | {wind[0][0]:.3f} (± {wind[0][2]:.3f}) | "
        f"| {wind[1][0]:.3f} (± {wind[1][2]:.2f}) | {wind[2][0]:.3f} (± {wind[2][2]:.3f}) |"
    )
    if args.out:
        figure(args.out, rows, args.cruise)
        print(f"wrote {args.out}")
    if args.baselines:
        print(f"\nrandom encounters 0-{args.baselines - 1}, current 0.5-1.5 m/s in any direction")
        print("| policy | setting | goal | collision | time limit | mean abs cross-track [m] |")
        print("|---|---|---:|---:|---:|---:|")
        for b in baselines(args.baselines):
            print(
                f"| `{b['policy']}` | {b['setting']} | {b['goal']} | {b['collision']} | {b['time_limit']} "
                f"| {b['mean_abs_cross_track_m']:.1f} |"
            )


if __name__ == "__main__":
    main()
