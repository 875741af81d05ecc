"""The figures of the thesis reproduction (matplotlib, Agg backend, 128-colour PNGs): the trajectory
close-ups of Figures 6.1-6.8 with the pilots' VO cones and SBG circles, the combined situation's
Figures 6.9-6.13, an overview grid, and the Imazu figures.

This module imports matplotlib and selects the Agg backend; :mod:`.thesis` imports it only when it
draws, so the tables need no matplotlib. Frame: NED, ``x`` north, ``y`` east; the plots put east
on the horizontal axis.
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402  (a matplotlib dependency)

from colregs_gym import scenarios  # noqa: E402
from colregs_gym.episode import Episode  # noqa: E402
from colregs_gym.tools.plots import METHOD_COLOURS, TARGET_COLOURS  # noqa: E402

from .measure import closest_approach, force_limits, speed_over_ground  # noqa: E402
from .runs import SBG_INNER_M, SBG_OUTER_M, Run, run_traced  # noqa: E402

__all__ = [
    "draw_encounter",
    "trajectory_figure",
    "overview_figure",
    "combined_figures",
    "imazu_overlap_figure",
    "imazu_distance_figure",
]

_GLYPH_SCALE = 2.0  # ship glyphs are drawn this many times the hull size
_ZOOM_HALF_M = 150.0  # half-width of the encounter close-ups [m]
_WINDOW = 0.9  # a snapshot is drawn when the own ship is within this fraction of the close-up's half-width
_SNAPSHOT_GAP_S = 3.0  # snapshots closer in time than this are drawn once [s]
_SNAPSHOT_LEAD_S = 8.0  # without pilot action, a snapshot this long before the closest approach [s]
_ARROW_S = 8.0  # VO's chosen velocity is drawn as the distance it covers in this time [s]
_IMAZU_HALF_M = 450.0  # half-width of the Imazu overlap panels round the meeting point [m]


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
    last acts on it inside the close-up window, and the closest approach (:data:`_SNAPSHOT_LEAD_S` before it
    as well if the pilot never acts)."""
    ep = run.episode
    _, i_cpa = closest_approach(ep, k)
    t_cpa = float(ep.t[i_cpa])
    centre = ep.own[i_cpa, :2]

    def in_window(t: float) -> bool:
        i = int(np.argmin(np.abs(ep.t - t)))
        return bool(np.all(np.abs(ep.own[i, :2] - centre) <= _WINDOW * _ZOOM_HALF_M))

    act = [t for t, d in run.trace if _attends(d, k) and in_window(t)]
    cands = [act[0], t_cpa, act[-1]] if act else [max(0.0, t_cpa - _SNAPSHOT_LEAD_S), t_cpa]
    picked: list[float] = []
    for c in sorted(cands):
        if all(abs(c - p) >= _SNAPSHOT_GAP_S for p in picked):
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
    velocities, i.e. the VO translated by -v_B) and the chosen velocity (arrow, :data:`_ARROW_S` long); SBG: the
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
            ln = _ARROW_S * ch["u_mps"]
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


def draw_encounter(ax: Any, run: Run, k: int, title: str | None = None, labels: bool = True) -> None:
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
    side = 2 * _ZOOM_HALF_M
    fig.suptitle(f"Close-ups ({side:g} m x {side:g} m, east right, north up) of each encounter: own track (colour = method), "
                 f"targets (green, brown), snapshots of ships ({_GLYPH_SCALE:g}x hull size) and pilot state; x = collision", fontsize=7)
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
    ax.plot(ref.t[m], speed_over_ground(ref)[m], color="0.45", lw=1, ls="--", label="path following (no targets)")
    for run in runs:
        ax.plot(run.episode.t, speed_over_ground(run.episode), color=METHOD_COLOURS.get(run.label), lw=1, ls=_ls(run.label), label=run.label)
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
        lim = force_limits(ep)
        c = METHOD_COLOURS.get(run.label)
        ax_x.plot(ep.t[:-1], ep.tau[:-1, 0] / lim["fx_max"], color=c, lw=0.9, ls=_ls(run.label), label=run.label)
        ax_y.plot(ep.t[:-1], ep.tau[:-1, 1] / lim["fy_max"], color=c, lw=0.9, ls=_ls(run.label), label=run.label)
    lim = force_limits(runs[0].episode)  # the methods share the scenario's vessel
    ax_x.set_ylabel(f"F_x / {lim['fx_max']:g} N", fontsize=7)
    ax_y.set_ylabel(f"F_y / {lim['fy_max']:g} N\n(= N / (l_r {lim['fy_max']:g} N))", fontsize=7)


def combined_figures(runs: Sequence[Run], ref: Episode, out: str, prefix_runs: Sequence[Run]) -> list[str]:
    """Figures 6.9-6.13 for ``prefix_runs`` (the thesis presets) and the one-page time series of
    ``runs`` (every avoiding preset)."""
    written = []
    # 6.9: positions of path following and each method.
    fig, axes = plt.subplots(1, len(prefix_runs), figsize=(3.2 * len(prefix_runs), 4.2), squeeze=False)
    t_end = max(r.episode.t[-1] for r in prefix_runs)
    m = ref.t <= t_end
    for ax, run in zip(axes[0], prefix_runs, strict=True):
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
    for name, fn in (
        ("fig6_10_combined_position_difference.png", _plot_position_difference),
        ("fig6_11_combined_speed.png", _plot_speed),
        ("fig6_12_combined_heading.png", _plot_heading),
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
    for ax, lab in zip(axes, ("Fig. 6.10", "Fig. 6.11", "Fig. 6.12", "Fig. 6.13", "Fig. 6.13"), strict=True):
        ax.tick_params(labelsize=6)
        ax.grid(alpha=0.3)
        ax.text(0.995, 0.95, lab, transform=ax.transAxes, ha="right", va="top", fontsize=6, color="0.3")
    axes[1].legend(fontsize=6, loc="lower left", ncol=3)
    axes[-1].set_xlabel("t [s]", fontsize=7)
    fig.suptitle("combined situation: reference p_ref = path following with the targets removed", fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    written.append(_save(fig, os.path.join(out, "combined_timeseries.png"), dpi=80))
    return written


def imazu_overlap_figure(rows: list[dict[str, Any]], path: str, max_cases: int = 6) -> str | None:
    """Multi-target Imazu cases where ``sbg:thesis`` is hit by one target while avoiding another (see
    :func:`.measure.sbg_at_contact`): its track, ``sbg:improved``'s and ``vo:thesis``'s, with the thesis's
    SBG outer and inner circles (:data:`.runs.SBG_OUTER_M`, :data:`.runs.SBG_INNER_M`) round every target
    at the contact."""
    cases = [r["case"] for r in rows if ((r["methods"].get("sbg:thesis") or {}).get("sbg_at_contact") or {})
             .get("diagnosis") == "avoiding another target"][:max_cases]
    if not cases:
        return None
    cols = 3
    nrows = math.ceil(len(cases) / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(3.1 * cols, 3.2 * nrows), squeeze=False)
    for ax in axes.flat[len(cases):]:
        ax.axis("off")
    for ax, c in zip(axes.flat, cases, strict=False):  # the grid may have more panels than cases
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
        ax.set_xlim(-_IMAZU_HALF_M, _IMAZU_HALF_M)
        ax.set_ylim(-_IMAZU_HALF_M, _IMAZU_HALF_M)
        ax.set_aspect("equal")
        m = next(r for r in rows if r["case"] == c)["methods"]["sbg:thesis"]
        a = m["sbg_at_contact"]
        ax.set_title(f"Imazu {c}: sbg:thesis hit by T{a['hit_target']} at {hit.t[-1]:.0f} s\nwhile avoiding "
                     f"T{a['avoiding_target']} ({a['situation']}); {m['overlap_s']:.0f} s inside 2 outer circles", fontsize=6.5)
        ax.tick_params(labelsize=5)
    axes.flat[0].legend(fontsize=5.5, loc="lower left")
    side = 2 * _IMAZU_HALF_M
    fig.suptitle(f"Imazu cases where sbg:thesis, avoiding one target, is hit by another (circles: {SBG_OUTER_M:g} m / "
                 f"{SBG_INNER_M:g} m round each target at the contact; {side:g} m x {side:g} m round the meeting point)", fontsize=7)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return _save(fig, path, dpi=80)


def imazu_distance_figure(rows: list[dict[str, Any]], labels: Sequence[str], path: str) -> str:
    """Bars of the minimum distance to any target per Imazu case and method (x: a collision)."""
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
    ax.set_title(f"Imazu: minimum centre distance to any target (x = collision; dashed: SBG inner radius {SBG_INNER_M:g} m)",
                 fontsize=8)
    fig.tight_layout()
    return _save(fig, path, dpi=80)
