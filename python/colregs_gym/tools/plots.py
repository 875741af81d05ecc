"""Matplotlib figures of episodes and of the benchmark (``pip install colregs-gym[plot]``).

* :func:`episode_figure`: one episode: the tracks with hull outlines at regular times, each pair's
  closest point of approach, situation and role, the nominal (LOS) path, the pilot's safety circles,
  and time series of range, heading and speed with the manoeuvre onset marked.
* :func:`compare_figure`: several policies on one scenario, with a table of their COLREGs scores.
* :func:`benchmark_plots`: the benchmark's figures: trajectory grids, encounter close-ups, score
  distributions (overall and per rule) and route keeping.

Everything is read from the episode record and its COLREGs report (``Episode.colregs``, from the
core's encounter tracker): the times and ranges at CPA, the manoeuvre onset, the situation and the
role are the scorer's, never recomputed here. Plots use east as the horizontal axis and north as the
vertical one, so the pictures read like a chart.
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402
from PIL import Image  # noqa: E402  (a matplotlib dependency)

from .. import _core  # noqa: E402
from ..episode import Episode  # noqa: E402
from ..metrics import RULES, episode_metrics  # noqa: E402

__all__ = [
    "plot_tracks",
    "plot_encounter",
    "episode_figure",
    "compare_figure",
    "benchmark_plots",
    "method_colours",
    "encounter_box",
    "safety_radii",
    "draw_land",
    "coastal_figure",
    "FORMATS",
    "METHOD_COLOURS",
    "TARGET_COLOURS",
]

#: File formats the figures are written in (by the file name's extension).
FORMATS = (".png", ".svg", ".pdf")

METHOD_COLOURS = {
    "los": "0.45",
    "vo:thesis": "tab:orange",
    "vo:improved": "tab:red",
    "sbg:thesis": "tab:blue",
    "sbg:improved": "tab:purple",
    "sbmpc": "darkgoldenrod",
}
#: Other methods (a trained model, a custom policy), in the order they appear.
EXTRA_COLOURS = ("black", "tab:cyan", "tab:pink", "tab:olive", "tab:green", "tab:brown")
TARGET_COLOURS = ("tab:green", "tab:brown", "tab:olive", "tab:cyan", "tab:pink")
#: The own ship's colour in a one-episode figure (the renderer's own-ship blue).
OWN_COLOUR = "#1955c8"

_MIN_HALF_M = 150.0  # least half-width of an encounter close-up [m]
_PAD_M = 120.0  # free sea round the closest-approach positions in a close-up [m]


def method_colours(methods: Sequence[str]) -> dict[str, str]:
    """A colour per method: the fixed ones of :data:`METHOD_COLOURS`, then :data:`EXTRA_COLOURS` in order."""
    out: dict[str, str] = {}
    extra = 0
    for m in methods:
        if m in out:
            continue
        # "vo" and "sbg" are the thesis presets.
        c = METHOD_COLOURS.get(m) or METHOD_COLOURS.get(f"{m}:thesis")
        if c is None:
            c = EXTRA_COLOURS[extra % len(EXTRA_COLOURS)]
            extra += 1
        out[m] = c
    return out


def _target_colour(k: int) -> str:
    return TARGET_COLOURS[k % len(TARGET_COLOURS)]


# -- reading the record ------------------------------------------------------------------------------


def _index(ep: Episode, t: float) -> int:
    """The sample nearest to time ``t`` [s]."""
    i = int(np.searchsorted(ep.t, t))
    if i >= len(ep):
        return len(ep) - 1
    if i > 0 and t - ep.t[i - 1] < ep.t[i] - t:
        return i - 1
    return i


def _pos(track: np.ndarray, ep: Episode, t: float) -> np.ndarray:
    """``[north, east]`` of a recorded track at time ``t``, linear between samples [m]."""
    return np.array([np.interp(t, ep.t, track[:, 0]), np.interp(t, ep.t, track[:, 1])])


def _pairs(ep: Episode) -> list[dict[str, Any]]:
    """The report's encounter pairs (none without a report)."""
    return list((ep.colregs or {}).get("pairs", []))


def _cpa_points(ep: Episode) -> list[tuple[dict[str, Any], np.ndarray, np.ndarray]]:
    """Per reported pair: ``(pair, own position, target position)`` at the pair's CPA time."""
    out = []
    for p in _pairs(ep):
        k, t = p.get("target"), p.get("t_cpa_s")
        if k is None or t is None or not 0 <= k < ep.targets.shape[0]:
            continue
        out.append((p, _pos(ep.own, ep, t), _pos(ep.targets[k], ep, t)))
    return out


def _contact_point(ep: Episode) -> np.ndarray | None:
    if not ep.contact:
        return None
    return _pos(ep.own, ep, float(ep.contact["t"]))


def encounter_box(eps: Sequence[Episode]) -> tuple[float, float, float]:
    """The square close-up of the encounters: ``(north, east, half-width)`` [m] round every pair's
    positions at CPA (and any contact) of every episode, with :data:`_PAD_M` of sea round them and at
    least :data:`_MIN_HALF_M` half-width. An episode without reported pairs contributes its tracks."""
    pts: list[np.ndarray] = []
    for ep in eps:
        for _, a, b in _cpa_points(ep):
            pts += [a, b]
        c = _contact_point(ep)
        if c is not None:
            pts.append(c)
    if not pts:
        for ep in eps:
            pts += list(ep.own[:, :2])
            for tr in ep.targets:
                pts += list(tr[:, :2])
    p = np.array(pts)
    lo, hi = p.min(axis=0), p.max(axis=0)
    centre = (lo + hi) / 2
    half = max(float(np.max(hi - lo)) / 2 + _PAD_M, _MIN_HALF_M)
    return float(centre[0]), float(centre[1]), half


def _zoom(ax: Any, box: tuple[float, float, float]) -> None:
    n, e, h = box
    ax.set_xlim(e - h, e + h)
    ax.set_ylim(n - h, n + h)
    ax.set_aspect("equal", adjustable="box")


def safety_radii(policy: str) -> list[tuple[str, float]]:
    """The radii round a target that a scripted pilot keeps (its reported parameters,
    ``PilotCore.params()``): SBG's inner and outer circles, VO's combined collision radius. Empty
    for other policies (path following, models)."""
    try:
        params = _core.PilotCore(policy, None).params()
    except (_core.ColregsError, TypeError):
        return []
    out = []
    if "inner_radius_m" in params:
        out.append(("SBG inner circle", float(params["inner_radius_m"])))
    if "outer_radius_m" in params:
        out.append(("SBG outer circle", float(params["outer_radius_m"])))
    if "own_radius_m" in params and "target_radius_m" in params:
        out.append(("VO collision radius", float(params["own_radius_m"]) + float(params["target_radius_m"])))
    return out


def _hull(ax: Any, n: float, e: float, psi: float, length: float, beam: float, colour: str, alpha: float = 1.0) -> None:
    """A hull outline (pointed bow) at ``(north n, east e)`` with heading ``psi`` [rad]."""
    L, B = length, beam
    body = np.array([[L / 2, 0], [L / 6, B / 2], [-L / 2, B / 2], [-L / 2, -B / 2], [L / 6, -B / 2]])
    c, s = math.cos(psi), math.sin(psi)
    x = n + c * body[:, 0] - s * body[:, 1]
    y = e + s * body[:, 0] + c * body[:, 1]
    ax.add_patch(Polygon(np.column_stack([y, x]), closed=True, fill=True, fc=colour, ec=colour, lw=0.8,
                         alpha=alpha, zorder=6))


def _nice_step(x: float) -> float:
    for s in (1, 2, 5, 10, 15, 20, 30, 60, 120, 300, 600):
        if s >= x:
            return float(s)
    return 600.0


def _snapshot_times(ep: Episode, box: tuple[float, float, float], count: int = 8) -> list[float]:
    """Regular times (a round step) while the own ship is inside the close-up."""
    n, e, h = box
    inside = (np.abs(ep.own[:, 0] - n) <= h) & (np.abs(ep.own[:, 1] - e) <= h)
    if not inside.any():
        return []
    t0, t1 = float(ep.t[inside][0]), float(ep.t[inside][-1])
    step = _nice_step(max((t1 - t0) / count, ep.dt))
    first = math.ceil(t0 / step) * step
    return [float(t) for t in np.arange(first, t1 + 1e-9, step)]


LAND_COLOUR = "#e2d3a8"
LAND_EDGE = "#826e46"


def draw_land(ax: Any, scenario_data: dict[str, Any]) -> None:
    """The scenario's land and static obstacles (its ``obstacles`` polygons), filled, under everything
    else; nothing in open sea. Does not change the axes' limits."""
    from matplotlib.patches import Polygon

    for i, ob in enumerate(scenario_data.get("obstacles", [])):
        v = np.asarray(ob["vertices_m"], dtype=float)
        ax.add_patch(Polygon(v[:, ::-1], closed=True, fc=LAND_COLOUR, ec=LAND_EDGE, lw=0.8, zorder=0.5,
                             label="land" if i == 0 else None))


def _grounding_mark(ax: Any, ep: Episode, colour: str = "saddlebrown", ms: float = 11) -> None:
    """A marker at the own ship's position at grounding."""
    if ep.grounding and ep.grounding_contact is not None:
        i = _index(ep, float(ep.grounding_contact["t"]))
        ax.plot([ep.own[i, 1]], [ep.own[i, 0]], "P", color=colour, ms=ms, mec="k", mew=0.8, zorder=11,
                label="grounding")


def _path(ax: Any, ep: Episode) -> None:
    draw_land(ax, ep.scenario.data)
    wps = np.array(ep.scenario.data["own_ship"]["waypoints_m"])
    ax.plot(wps[:, 1], wps[:, 0], ":", color="0.55", lw=1, label="LOS path", zorder=1)
    ax.plot(wps[:, 1], wps[:, 0], "o", mfc="none", color="0.55", ms=4, zorder=1)


def _legend(ax: Any, **kw: Any) -> None:
    """A legend when anything is labelled (an empty sea has no range to plot)."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(**kw)


def _style_map(ax: Any, title: str, fontsize: float = 8) -> None:
    ax.set_title(title, fontsize=fontsize)
    ax.tick_params(labelsize=6)
    ax.set_xlabel("east [m]", fontsize=7)
    ax.set_ylabel("north [m]", fontsize=7)
    ax.grid(True, lw=0.3, alpha=0.5)


def _save(fig: Any, path: str | os.PathLike | None, dpi: int) -> Any:
    """Writes ``fig`` to ``path`` (by its extension; a PNG with a 128-colour palette, a third of the
    size of a full-colour one) and closes it; returns the figure."""
    if path is None:
        return fig
    path = os.fspath(path)
    if path.lower().endswith(".png"):
        buf = io.BytesIO()
        fig.savefig(buf, dpi=dpi, format="png")
        buf.seek(0)
        with Image.open(buf) as im:
            im.convert("RGB").quantize(colors=128, method=Image.Quantize.MEDIANCUT).save(path, optimize=True)
    else:
        fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return fig


# -- one episode -------------------------------------------------------------------------------------


def _draw_episode_map(ax: Any, ep: Episode, box: tuple[float, float, float], circles: bool) -> str:
    """The close-up of one episode; returns the note on the hull scale."""
    vessel = ep.scenario.data.get("vessel", {})
    length, beam = float(vessel.get("length", 8.5)), float(vessel.get("beam", 3.0))
    _, _, half = box
    scale = max(1, math.ceil(2 * half / 30 / length))  # a hull at least ~1/30 of the view
    _path(ax, ep)
    for k, tr in enumerate(ep.targets):
        ax.plot(tr[:, 1], tr[:, 0], "-", color=_target_colour(k), lw=1.1, label=f"T{k + 1} track")
    if ep.target_estimates is not None:
        # What the own ship's sensors made of each target, dotted beside its truth (gaps: no track).
        for k in range(ep.target_estimates.shape[1]):
            est = ep.target_estimates[:, k]
            ax.plot(est[:, 1], est[:, 0], ":", color=_target_colour(k), lw=1.0, label=f"T{k + 1} estimate")
    ax.plot(ep.own[:, 1], ep.own[:, 0], "-", color=OWN_COLOUR, lw=1.4, label=f"own ship ({ep.policy})")
    for t in _snapshot_times(ep, box):
        i = _index(ep, t)
        _hull(ax, ep.own[i, 0], ep.own[i, 1], ep.own[i, 2], length * scale, beam * scale, OWN_COLOUR, 0.55)
        ax.annotate(f"{ep.t[i]:.0f} s", (ep.own[i, 1], ep.own[i, 0]), xytext=(4, -8), textcoords="offset points",
                    fontsize=5.5, color=OWN_COLOUR, zorder=7)
        for k, tr in enumerate(ep.targets):
            _hull(ax, tr[i, 0], tr[i, 1], tr[i, 2], length * scale, beam * scale, _target_colour(k), 0.55)
    radii = safety_radii(ep.policy) if circles else []
    styles = ("--", ":", "-.")
    for n_pair, (p, own, tgt) in enumerate(_cpa_points(ep)):
        k = int(p["target"])
        c = _target_colour(k)
        ax.plot([own[1], tgt[1]], [own[0], tgt[0]], "-", color="k", lw=0.9, zorder=8)
        ax.plot([own[1]], [own[0]], "o", color=OWN_COLOUR, ms=4, zorder=9)
        ax.plot([tgt[1]], [tgt[0]], "o", color=c, ms=4, zorder=9)
        mid = (own + tgt) / 2
        ax.annotate(f"CPA {p['r_cpa_m']:.0f} m\nt = {p['t_cpa_s']:.0f} s", (mid[1], mid[0]), xytext=(-8, 4),
                    textcoords="offset points", fontsize=6, zorder=10, ha="right",
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "0.6", "lw": 0.5, "alpha": 0.85})
        role = p.get("role") or "no role"
        ax.annotate(f"T{k + 1}: {p.get('situation', '?')}, own ship {role}", (tgt[1], tgt[0]), xytext=(6, -12),
                    textcoords="offset points", fontsize=6.5, color=c, weight="bold", zorder=10)
        for j, (name, r) in enumerate(radii):
            ax.add_patch(Circle((tgt[1], tgt[0]), r, fill=False, ec=c, lw=0.8, ls=styles[j % len(styles)],
                                zorder=4, label=f"{name} ({r:.0f} m)" if n_pair == 0 else None))
    c_pt = _contact_point(ep)
    if c_pt is not None:
        ax.plot([c_pt[1]], [c_pt[0]], "X", color="red", ms=11, mec="k", mew=0.8, zorder=11, label="collision")
    _grounding_mark(ax, ep)
    _zoom(ax, box)
    return f"hulls drawn ×{scale}" if scale > 1 else "hulls to scale"


def _draw_overview(ax: Any, ep: Episode, box: tuple[float, float, float]) -> None:
    _path(ax, ep)
    for k, tr in enumerate(ep.targets):
        ax.plot(tr[:, 1], tr[:, 0], "-", color=_target_colour(k), lw=0.9)
        ax.plot(tr[0, 1], tr[0, 0], "o", color=_target_colour(k), ms=3)
    ax.plot(ep.own[:, 1], ep.own[:, 0], "-", color=OWN_COLOUR, lw=1.1)
    ax.plot(ep.own[0, 1], ep.own[0, 0], "o", color=OWN_COLOUR, ms=3)
    n, e, h = box
    ax.add_patch(Rectangle((e - h, n - h), 2 * h, 2 * h, fill=False, ec="k", lw=0.8, ls="--", zorder=5))
    ax.set_aspect("equal", adjustable="datalim")
    _style_map(ax, "whole route (dashed: close-up)", 7)


def _onsets(ep: Episode) -> list[tuple[int, float]]:
    """``(target, t_maneuver_s)`` of every pair with a reported manoeuvre."""
    return [(int(p["target"]), float(p["t_maneuver_s"])) for p in _pairs(ep) if p.get("t_maneuver_s") is not None]


def _mark_events(ax: Any, ep: Episode, label: bool) -> None:
    for k, t in _onsets(ep):
        ax.axvline(t, color=_target_colour(k), ls="--", lw=0.9, label=f"manoeuvre onset (T{k + 1})" if label else None)
    if ep.contact:
        ax.axvline(float(ep.contact["t"]), color="red", lw=1.2, label="collision" if label else None)


def _log_metres(ax: Any) -> None:
    """A logarithmic range axis labelled in plain metres (5, 10, 20, 50, 100 ...)."""
    ax.set_yscale("log")
    ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_formatter(NullFormatter())


def _range_series(ax: Any, ep: Episode) -> None:
    for k, tr in enumerate(ep.targets):
        d = np.linalg.norm(tr[:, :2] - ep.own[:, :2], axis=1)
        ax.plot(ep.t, d, color=_target_colour(k), lw=1.1, label=f"range to T{k + 1}")
    for p in _pairs(ep):
        if p.get("t_cpa_s") is not None:
            ax.plot([p["t_cpa_s"]], [p["r_cpa_m"]], "o", color=_target_colour(int(p["target"])), mec="k", ms=4)
    _mark_events(ax, ep, label=True)
    _log_metres(ax)
    ax.set_ylabel("range [m]", fontsize=7)


def _min_span(ax: Any, span: float) -> None:
    """At least ``span`` between the y limits (a constant heading is not drawn at a 0.01° scale)."""
    lo, hi = ax.get_ylim()
    if hi - lo < span:
        mid = (lo + hi) / 2
        ax.set_ylim(mid - span / 2, mid + span / 2)


def episode_figure(ep: Episode, path: str | os.PathLike | None = None, *, circles: bool = True, dpi: int = 100) -> Any:
    """One episode in one figure: a close-up of the encounters (tracks, hull outlines at regular times,
    the own and target positions at each pair's CPA joined by a line labelled with the range, each
    target's situation and role, the LOS path, the pilot's safety circles round the targets at CPA when
    ``circles``), an overview of the whole route, and time series of the range to each target, the
    heading and the speed with the manoeuvre onsets (from the report) and any collision marked.
    Written to ``path`` (its extension picks PNG, SVG or PDF) when given; returns the figure."""
    fig = plt.figure(figsize=(10, 10.5))
    gs = fig.add_gridspec(4, 2, height_ratios=[4.2, 1.2, 1.2, 1.2], width_ratios=[1, 2.1], hspace=0.3, wspace=0.18)
    box = encounter_box([ep])
    ax_map = fig.add_subplot(gs[0, 1])
    note = _draw_episode_map(ax_map, ep, box, circles)
    _style_map(ax_map, f"encounter close-up ({note})", 8)
    _legend(ax_map, fontsize=6, loc="upper left", framealpha=0.85)
    ax_ov = fig.add_subplot(gs[0, 0])
    _draw_overview(ax_ov, ep, box)
    ax_r = fig.add_subplot(gs[1, :])
    _range_series(ax_r, ep)
    _legend(ax_r, fontsize=6, loc="upper right", ncol=3)
    ax_h = fig.add_subplot(gs[2, :], sharex=ax_r)
    ax_h.plot(ep.t, np.degrees(np.unwrap(ep.own[:, 2])), color=OWN_COLOUR, lw=1.1, label="heading ψ")
    ax_h.plot(ep.t, np.degrees(np.unwrap(ep.setpoint[:, 1])), color="0.4", lw=0.8, ls=":", label="course set-point")
    _mark_events(ax_h, ep, label=False)
    ax_h.set_ylabel("heading [deg]", fontsize=7)
    ax_h.legend(fontsize=6, loc="upper right", ncol=2)
    ax_s = fig.add_subplot(gs[3, :], sharex=ax_r)
    ax_s.plot(ep.t, np.hypot(ep.own[:, 3], ep.own[:, 4]), color=OWN_COLOUR, lw=1.1, label="speed")
    ax_s.plot(ep.t, ep.setpoint[:, 0], color="0.4", lw=0.8, ls=":", label="speed set-point")
    _mark_events(ax_s, ep, label=False)
    ax_s.set_ylabel("speed [m/s]", fontsize=7)
    ax_s.set_xlabel("time [s]", fontsize=7)
    ax_s.legend(fontsize=6, loc="upper right", ncol=2)
    _min_span(ax_h, 10.0)
    _min_span(ax_s, 1.0)
    for ax in (ax_r, ax_h, ax_s):
        ax.tick_params(labelsize=6)
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.set_xlim(float(ep.t[0]), float(ep.t[-1]))
    overall = (ep.colregs or {}).get("overall")
    score = f", COLREGs overall {overall:.2f}" if overall is not None else ""
    fig.suptitle(f"{ep.scenario.name} — {ep.policy}: {ep.outcome} at t = {ep.t[-1]:.1f} s{score}", fontsize=11)
    fig.subplots_adjust(left=0.08, right=0.97, top=0.94, bottom=0.05)
    return _save(fig, path, dpi)


# -- several policies on one scenario ------------------------------------------------------------------


def plot_encounter(ax: Any, eps: Sequence[Episode], title: str = "", legend: bool = False,
                   colours: dict[str, str] | None = None) -> None:
    """Several methods on one scenario, zoomed on the encounter (:func:`encounter_box`): the nominal
    path, the targets' tracks (of the longest episode), each method's own-ship track with its positions
    at the reported CPAs, and a cross where it collided."""
    colours = colours or method_colours([ep.policy for ep in eps])
    ref = max(eps, key=len)  # the targets' whole tracks: an episode that ended at a contact cuts them short
    _path(ax, ref)
    for k, tr in enumerate(ref.targets):
        ax.plot(tr[:, 1], tr[:, 0], "--", color=_target_colour(k), lw=1)
        ax.plot(tr[0, 1], tr[0, 0], ">", color=_target_colour(k), ms=4)
    for ep in eps:
        c = colours[ep.policy]
        ax.plot(ep.own[:, 1], ep.own[:, 0], color=c, lw=1.2, label=ep.policy)
        for _, own, _ in _cpa_points(ep):
            ax.plot([own[1]], [own[0]], "o", color=c, ms=3, zorder=6)
        c_pt = _contact_point(ep)
        if c_pt is not None:
            ax.plot([c_pt[1]], [c_pt[0]], "X", color=c, ms=9, mec="k", mew=0.7, zorder=7)
    _zoom(ax, encounter_box(eps))
    ax.set_title(title, fontsize=8)
    ax.tick_params(labelsize=6)
    if legend:
        ax.legend(fontsize=6, loc="best")


def _score_cells(ep: Episode) -> list[str]:
    m = episode_metrics(ep)

    def f(v: float) -> str:
        return "—" if not math.isfinite(v) else f"{v:.2f}"

    return [ep.policy, ep.outcome, f"{m['min_range_m']:.0f}" if math.isfinite(m["min_range_m"]) else "—",
            f(m["overall"])] + [f(m[r]) for r in RULES]


def compare_figure(eps: Sequence[Episode], path: str | os.PathLike | None = None, dpi: int = 100) -> Any:
    """Several policies on one scenario: the encounter close-up with each policy's track in its own
    colour (:func:`plot_encounter`), the range to the nearest target over time with each policy's
    first manoeuvre onset, and a table of their COLREGs scores (the report's minimum over pairs, per
    rule). Written to ``path`` when given; returns the figure."""
    if not eps:
        raise _core.invalid_value("episodes", "[]", "at least one episode")
    colours = method_colours([ep.policy for ep in eps])
    fig = plt.figure(figsize=(11, 9.5))
    gs = fig.add_gridspec(3, 2, height_ratios=[4, 1.5, 1.3], width_ratios=[1.5, 1], hspace=0.35, wspace=0.2)
    ax_map = fig.add_subplot(gs[0, 0])
    plot_encounter(ax_map, eps, legend=True, colours=colours)
    _style_map(ax_map, "encounter close-up (dots: own ship at each CPA, X: collision)", 8)
    ax_ov = fig.add_subplot(gs[0, 1])
    ref = max(eps, key=len)
    _path(ax_ov, ref)
    for k, tr in enumerate(ref.targets):
        ax_ov.plot(tr[:, 1], tr[:, 0], "--", color=_target_colour(k), lw=0.9, label=f"T{k + 1}")
    for ep in eps:
        ax_ov.plot(ep.own[:, 1], ep.own[:, 0], color=colours[ep.policy], lw=1)
    n, e, h = encounter_box(eps)
    ax_ov.add_patch(Rectangle((e - h, n - h), 2 * h, 2 * h, fill=False, ec="k", lw=0.8, ls="--"))
    ax_ov.set_aspect("equal", adjustable="datalim")
    _style_map(ax_ov, "whole route", 8)
    _legend(ax_ov, fontsize=6, loc="best")
    ax_r = fig.add_subplot(gs[1, :])
    for ep in eps:
        c = colours[ep.policy]
        if ep.targets.shape[0]:
            d = np.linalg.norm(ep.targets[:, :, :2] - ep.own[None, :, :2], axis=2).min(axis=0)
            ax_r.plot(ep.t, d, color=c, lw=1.1, label=ep.policy)
        on = _onsets(ep)
        if on:
            ax_r.axvline(min(t for _, t in on), color=c, ls="--", lw=0.9)
        if ep.contact:
            ax_r.plot([float(ep.contact["t"])], [float(ep.min_range.min())], "X", color=c, mec="k", ms=8)
    _log_metres(ax_r)
    ax_r.set_ylabel("range to nearest target [m]", fontsize=7)
    ax_r.set_xlabel("time [s] (dashed: first manoeuvre onset)", fontsize=7)
    ax_r.tick_params(labelsize=6)
    ax_r.grid(True, lw=0.3, alpha=0.5)
    _legend(ax_r, fontsize=6, loc="upper right", ncol=min(len(eps), 6))
    ax_t = fig.add_subplot(gs[2, :])
    ax_t.axis("off")
    head = ["policy", "outcome", "d_min [m]", "overall"] + list(RULES)
    table = ax_t.table(cellText=[_score_cells(ep) for ep in eps], colLabels=head, loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(7.5)
    table.scale(1, 1.25)
    for i, ep in enumerate(eps):
        table[i + 1, 0].get_text().set_color(colours[ep.policy])
        table[i + 1, 0].get_text().set_fontweight("bold")
    ax_t.set_title("COLREGs scores (per rule: the minimum over the episode's encounters; — : not applicable)", fontsize=8)
    fig.suptitle(f"{eps[0].scenario.name}: {len(eps)} policies", fontsize=11)
    fig.subplots_adjust(left=0.07, right=0.97, top=0.93, bottom=0.03)
    return _save(fig, path, dpi)


# -- the benchmark -------------------------------------------------------------------------------------


def coastal_figure(path: str | os.PathLike | None = None, methods: Sequence[str] = ("los", "vo:improved"),
                   dpi: int = 100) -> Any:
    """The coastal presets (:func:`colregs_gym.scenarios.coastal_names`), one panel each: the land,
    the path, the target's track and each method's own-ship track (x: collision, +: grounding).
    Written to ``path`` when given; returns the figure
    (``docs/figures/coastal_presets.png`` is ``coastal_figure(path, ["los", "vo:improved",
    "sbg:improved", "sbmpc"])``)."""
    import matplotlib.pyplot as plt

    from .. import scenarios
    from ..sim import simulate

    names = scenarios.coastal_names()
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 4.6))
    for ax, name in zip(np.atleast_1d(axes), names, strict=True):
        sc = scenarios.coastal(name)
        eps = [simulate(sc, policy=m) for m in methods]
        plot_tracks(ax, eps, title=f"coastal:{name}", legend=name == names[0])
        ax.set_xlabel("east [m]", fontsize=7)
        ax.set_ylabel("north [m]", fontsize=7)
    fig.tight_layout()
    return _save(fig, path, dpi)


def plot_tracks(ax: Any, eps: Sequence[Episode], title: str = "", legend: bool = False) -> None:
    """Own-ship tracks of several methods on one scenario, with the targets' tracks (from the first),
    at the scale of the whole route."""
    colours = method_colours([ep.policy for ep in eps])
    ref = eps[0]
    draw_land(ax, ref.scenario.data)
    wps = np.array(ref.scenario.data["own_ship"]["waypoints_m"])
    ax.plot(wps[:, 1], wps[:, 0], ":", color="0.6", lw=1)
    ax.plot(wps[:, 1], wps[:, 0], "o", mfc="none", color="0.6", ms=4)
    for i, tr in enumerate(ref.targets):
        c = _target_colour(i)
        ax.plot(tr[:, 1], tr[:, 0], "--", color=c, lw=1)
        ax.plot(tr[0, 1], tr[0, 0], ">", color=c, ms=4)
    for ep in eps:
        colour = colours[ep.policy]
        ax.plot(ep.own[:, 1], ep.own[:, 0], color=colour, lw=1.2, label=ep.policy)
        if ep.collision:
            ax.plot(ep.own[-1, 1], ep.own[-1, 0], "x", color=colour, ms=7, mew=2)
        elif ep.grounding:
            ax.plot(ep.own[-1, 1], ep.own[-1, 0], "P", color=colour, ms=7, mec="k", mew=0.6)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title, fontsize=8)
    ax.tick_params(labelsize=6)
    if legend:
        ax.legend(fontsize=6, loc="best")


def _grid(result: dict[str, Any], suite: str, draw: Any, caption: str, path: str) -> str:
    methods = result["methods"]
    per_method = [result["episodes"][(suite, m)] for m in methods]
    n = len(per_method[0])
    shown = min(n, 25)
    cols = min(5, shown)
    rows = math.ceil(shown / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), squeeze=False)
    for k in range(rows * cols):
        ax = axes[k // cols][k % cols]
        if k >= shown:
            ax.axis("off")
            continue
        draw(ax, [eps[k] for eps in per_method], per_method[0][k].scenario.name, k == 0)
    fig.suptitle(f"{suite}: {caption}" + (f" (the first {shown} of {n})" if shown < n else ""), fontsize=10)
    fig.tight_layout()
    _save(fig, path, 110)
    return path


def _score_figure(result: dict[str, Any], key: str, title: str, path: str) -> str:
    """Per suite, the distribution of one score per method (box, mean, and every episode as a dot; n:
    the episodes the score applies to)."""
    rows, methods, suites = result["rows"], result["methods"], result["suites"]
    colours = method_colours(methods)
    fig, axes = plt.subplots(1, len(suites), figsize=(4.5 * len(suites), 3.6), squeeze=False)
    rng = np.random.default_rng(0)  # the dots' horizontal jitter only
    for ax, suite in zip(axes[0], suites, strict=True):
        data, pos, ticks = [], [], []
        for j, m in enumerate(methods):
            vals = [r[key] for r in rows if r["suite"] == suite and r["method"] == m and not math.isnan(r[key])]
            ticks.append(f"{m}\nn={len(vals)}")
            if vals:
                data.append(vals)
                pos.append(j + 1)
                ax.plot(j + 1 + rng.uniform(-0.18, 0.18, len(vals)), vals, ".", color=colours[m], ms=3, alpha=0.5)
        if data:
            ax.boxplot(data, positions=pos, showmeans=True, widths=0.6, showfliers=False)
        else:
            ax.text(0.5, 0.5, "not applicable in this suite", ha="center", va="center", fontsize=8,
                    transform=ax.transAxes)
        ax.set_xticks(range(1, len(methods) + 1), ticks, rotation=30, fontsize=7)
        ax.set_xlim(0.4, len(methods) + 0.6)
        ax.set_ylim(-0.05, 1.05)
        ax.set_title(f"{suite}: {title}", fontsize=9)
        ax.tick_params(labelsize=7)
    fig.tight_layout()
    _save(fig, path, 110)
    return path


def _route_keeping_figure(result: dict[str, Any], path: str) -> str:
    """Per suite, the cross-track error over time: the median |e| over the episodes still running
    at each second (while at least a quarter of them run), and the band between the 25th and 75th
    percentiles, per method."""
    methods, suites = result["methods"], result["suites"]
    colours = method_colours(methods)
    fig, axes = plt.subplots(1, len(suites), figsize=(5 * len(suites), 3.6), squeeze=False)
    for ax, suite in zip(axes[0], suites, strict=True):
        for m in methods:
            eps = result["episodes"][(suite, m)]
            t_end = max(float(ep.t[-1]) for ep in eps)
            grid = np.arange(0.0, t_end + 1e-9, 1.0)
            e = np.full((len(eps), grid.size), np.nan)
            for i, ep in enumerate(eps):
                running = grid <= ep.t[-1]
                e[i, running] = np.abs(np.interp(grid[running], ep.t, ep.cross_track))
            # Only while at least a quarter of the episodes (and two) still run: a median of the few
            # longest episodes is not the method's.
            count = np.sum(~np.isnan(e), axis=0)
            ok = count >= max(2, math.ceil(0.25 * len(eps))) if len(eps) > 1 else count > 0
            g, ee = grid[ok], e[:, ok]
            q25, med, q75 = (np.nanpercentile(ee, q, axis=0) for q in (25, 50, 75))
            ax.plot(g, med, color=colours[m], lw=1.2, label=m)
            ax.fill_between(g, q25, q75, color=colours[m], alpha=0.15, lw=0)
        ax.set_title(f"{suite}: |cross-track error| (median, 25-75 %)", fontsize=9)
        ax.set_xlabel("time [s]", fontsize=7)
        ax.set_ylabel("|e| [m]", fontsize=7)
        ax.tick_params(labelsize=7)
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.legend(fontsize=6, loc="upper right")
    fig.tight_layout()
    _save(fig, path, 110)
    return path


def benchmark_plots(result: dict[str, Any], out_dir: str) -> list[str]:
    """The benchmark's figures in ``out_dir``: per suite, ``tracks_SUITE.png`` (every method's track at
    the route's scale) and ``encounters_SUITE.png`` (the same, zoomed on the encounters, with the
    own ship at each CPA and collisions marked); ``scores.png`` (the overall COLREGs score) and
    ``scores_RULE.png`` per rule (distributions per method and suite); ``route_keeping.png``
    (cross-track error over time)."""
    written = []
    for suite in result["suites"]:
        written.append(_grid(result, suite, plot_tracks, "own-ship tracks (x = collision)",
                             os.path.join(out_dir, f"tracks_{suite}.png")))
        written.append(_grid(result, suite, plot_encounter,
                             "encounter close-ups (dots: own ship at each CPA, X = collision)",
                             os.path.join(out_dir, f"encounters_{suite}.png")))
    written.append(_score_figure(result, "overall", "overall COLREGs score", os.path.join(out_dir, "scores.png")))
    for rule in RULES:
        written.append(_score_figure(result, rule, f"{rule} score", os.path.join(out_dir, f"scores_{rule}.png")))
    written.append(_route_keeping_figure(result, os.path.join(out_dir, "route_keeping.png")))
    return written
